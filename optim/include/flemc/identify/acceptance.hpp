#pragma once
// What identify lets through. Up front: a log too short in the air, or whose rotor inputs
// update slower than the fits need, is refused with its numbers (airborne seconds, Hz) before
// any fit. After the fits: every vehicle parameter is accepted or rejected on its own
// (finite, identifiable, inside its physical bounds and not on a fit bound, a standard
// deviation small against the value); the vehicle is assembled from the accepted values and
// the prior's for the rest, and says which came from where.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "flemc/identify/identification_data.hpp"
#include "flemc/identify/motor_lag_fit.hpp"
#include "flemc/identify/rotational_fit.hpp"
#include "flemc/identify/translational_fit.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc {

/// identify does not produce a result from this log or fit (exit code 1, not bad input): the
/// message says what is missing (airborne time, signal rates, excitation, fit quality).
class IdentificationRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Least a log must offer before any fit runs.
struct LogRequirements {
  /// Airborne time [s]. 5 s: with the default 70 % fit split, 3.5 s to fit and 1.5 s held out,
  /// three open-loop horizons of 0.5 s; a 1 s hop leaves a fit of a few hundred correlated
  /// samples whose held-out check means nothing.
  double min_airborne_s = 5.0;
  /// Update rate of the rotor inputs over the airborne time [Hz]. 5 Hz (a 200 ms hold): the
  /// thrust must follow the manoeuvres, whose attitude responses take 0.1-0.3 s; an input
  /// slower than that leaves the thrust between updates to the interpolation, not the log.
  /// A motor lag needs more: it is rejected on its own when the inputs change slower than
  /// once per lag (AcceptanceOptions).
  double min_input_rate_hz = 5.0;
  void validate() const;
};

/// Rates measured on the airborne part of a log.
struct LogRates {
  double airborne_s = 0.0;      ///< sum of the sample intervals that start airborne [s]
  double sample_rate_hz = 0.0;  ///< 1 / median sample step [Hz]
  /// Update rate of the rotor inputs [Hz]: breakpoints of the input per airborne second. A
  /// held input changes at its updates; a slower signal interpolated onto the log grid changes
  /// slope at them; the smaller of the two counts is the update count (both equal the sample
  /// count for an input that really updates every sample). 0 without rotor inputs.
  double input_rate_hz = 0.0;
};
LogRates measureLogRates(const IdentificationData& data);

/// Throws IdentificationRefused naming the numbers when `data` falls short of `requirements`.
void requireAdequateLog(const IdentificationData& data, const LogRequirements& requirements,
                        const std::string& source);

/// Limits a fitted value must keep to be used.
struct AcceptanceOptions {
  /// Largest standard deviation relative to |value| [-]: above 0.5 the value is not known to
  /// within half of itself (its 2-sigma interval includes zero): not a measurement.
  double max_relative_std_dev = 0.5;
  /// A value within this share of the search range of a fit bound sits on it [-] (the motor
  /// lag's golden-section search ends within 0.5 % of its range; 1 % includes that).
  double bound_margin = 0.01;
  void validate() const;
};

/// One vehicle value's verdict.
struct ParameterVerdict {
  std::string key;      ///< vehicle key, e.g. thrust_coefficient, inertia_zz, rotor_drag_x
  double value = 0.0;   ///< identified value, in the vehicle key's unit
  /// Its standard deviation (NaN when none): the larger of the naive one and the one robust
  /// to correlated residuals.
  double std_dev = 0.0;
  double std_dev_naive = 0.0;  ///< assuming independent residuals (NaN when none)
  bool accepted = false;
  std::string reason;   ///< why it was rejected (empty when accepted)
};

/// What the vehicle is assembled from.
struct IdentifiedParameters {
  const Vehicle* prior = nullptr;
  double mass_kg = 0.0;                 ///< torque and force scale (the prior's mass)
  bool rotor_speed_input = true;        ///< rotor speeds (k_f identifiable) or commands
  /// Commands: the least normalised rotor input flown airborne [-]. The identified thrust curve
  /// extends below it only as far as it stays a rotor's (no data there; a polynomial may turn
  /// down).
  double lowest_airborne_command = 0.0;
  const TranslationalFitResult* translational = nullptr;
  double motor_tau_min_s = 0.0;         ///< the translational lag search range [s]
  double motor_tau_max_s = 0.0;
  const MotorLagFitResult* motor_lag = nullptr;  ///< when commanded and measured speeds gave it
  double motor_lag_min_s = 0.0;         ///< the motor-lag fit's bounds [s]
  double motor_lag_max_s = 0.0;
  const RotationalFitResult* rotational = nullptr;
  /// Update rate of the rotor inputs (LogRates::input_rate_hz) [Hz]: a lag shorter than the
  /// input's update period completes inside one step and is not seen in the log.
  double input_rate_hz = 0.0;
  /// The prior's yaw drag as the ratio k_m / k_f [m] (`moment_constant`): k_m follows the
  /// identified k_f. Without it the prior's absolute k_m is kept.
  std::optional<double> prior_moment_constant_m;
};

struct AssembledVehicle {
  Vehicle vehicle;                        ///< accepted values, the prior's for the rest
  std::vector<ParameterVerdict> verdicts; ///< every identified value, accepted or not
  std::vector<std::string> from_prior;    ///< vehicle keys holding the prior's value
};

AssembledVehicle assembleVehicle(const IdentifiedParameters& parameters,
                                 const AcceptanceOptions& options = {});

/// The ratio k_m / k_f [m] when the vehicle's yaw drag is given as `moment_constant`: vehicle
/// files write it so exactly when k_m is a short decimal times k_f (a preset or file that gave
/// `moment_constant` reads back that way), else nullopt (an absolute k_m).
std::optional<double> momentConstantOf(const Vehicle& vehicle);

}  // namespace flemc
