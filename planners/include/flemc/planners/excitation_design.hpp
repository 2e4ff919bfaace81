#pragma once
// The identification manoeuvre of `flemc plan` mode excitation. Four channels (x, y, z of the
// position and the yaw psi: the flat outputs, so attitude and thrust are excited through the
// flat map) each carry a multisine on their own harmonics of 1 / duration inside the band
// (interleaved, so no two channels share a frequency), with Schroeder phases (low peak for the
// spectrum). The signal is tapered to rest at both ends by C^4 smooth steps and fitted by the
// minimum-derivative polynomial through knots at fixed times (starting and ending at rest, so
// the same files as any plan). For a design (per channel: a weight on the requested amplitude
// and a spectral slope, amplitude ~ f^-slope) the largest scale <= 1 at which every plan limit
// holds on the feasibility check (and every rotor speed inside the rotor range) is found by
// bisection; from the best of the flat spectrum and uniform slopes 1 and 2, a compass search
// over the designs
// maximises the information gain log det(I + P^1/2 F P^1/2) of identification_information.hpp
// at that scale. The result is checked densely and shrunk until every limit holds.

#include <array>
#include <stdexcept>
#include <string>

#include "flemc/config/plan.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/planners/feasibility.hpp"
#include "flemc/planners/identification_information.hpp"
#include "flemc/planners/multisine.hpp"
#include "flemc/planners/trajectory.hpp"

namespace flemc {

/// The limits leave too little of the requested amplitudes; the message names the limiting one.
class ExcitationInfeasible : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Samples per knot interval of the feasibility check inside the search (the knots resolve the
/// fastest sinusoid with >= 8 per period, so 2 per interval is >= 16 per period).
inline constexpr int kExcitationSearchSamplesPerKnot = 2;
/// Samples per knot interval of the final dense check (>= 160 per period of max_frequency).
inline constexpr int kExcitationFinalSamplesPerKnot = 20;

struct ExcitationDesign {
  PlannedTrajectory trajectory;
  std::array<Multisine, kExcitationChannels> channels;  ///< as flown: x, y, z [m], psi [rad]
  std::array<double, kExcitationChannels> log_weights{};  ///< ln(channel peak / requested), before scale
  std::array<double, kExcitationChannels> slopes{};
  double scale = 0.0;            ///< the common factor the limits allowed (<= 1)
  std::string limiting;  ///< the limit with the smallest margin ("amplitude" at scale 1, "rotor_speed")
  double initial_gain = 0.0;     ///< information gain of the flat-spectrum design [nats]
  double gain = 0.0;             ///< of the result [nats]
  int evaluations = 0;           ///< designs scored
  FeasibilityReport feasibility;  ///< the final dense check of the plan limits
  /// Worst margin of the rotor speeds^2 against [min^2, max^2] narrowed by config.rotor_margin
  /// at each end, on the same samples, relative to max^2 (the plan's zeta and per-axis torque
  /// limits do not bound them in combination).
  double rotor_speed_margin = 0.0;
  IdentificationVector prior_sigma;
  IdentificationVector posterior_sigma;  ///< what a fit of the noise model would report
  double solve_time_ms = 0.0;
};

/// Designs the manoeuvre. Throws std::invalid_argument for input the designer cannot use (the
/// config's check rules, a vehicle that cannot hover inside the limits) and ExcitationInfeasible
/// when the flat-spectrum design fits the limits only below config.min_amplitude_fraction.
ExcitationDesign designExcitation(const PlanExcitationConfig& config, const PlanOrderConfig& order,
                                  const DynamicLimits& limits, const Vehicle& vehicle);

/// The knots' signal: w(t) m(t) with the C^4 taper w of the header (exposed for tests).
double excitationTaper(double t_s, double duration_s, double ramp_s);

}  // namespace flemc
