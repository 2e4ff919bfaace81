#pragma once
// Wind: a constant vector, turbulence as a first-order Gauss-Markov process per world axis
// (discretised exactly, stationary from t = 0) and discrete 1 - cos gusts. Seeded.

#include <cstdint>
#include <vector>

#include "flemc/model/types.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/sim/random.hpp"

namespace flemc {

struct TurbulenceOptions {
  /// Standard deviation of the turbulent wind per W axis [m/s]; zero disables turbulence.
  Vec3 intensity_m_s = Vec3::Zero();
  /// Turbulence length scale L [m]: the correlation time is L / V, V the mean wind speed
  /// (Taylor's frozen-turbulence hypothesis), floored at min_airspeed_m_s.
  double length_scale_m = 10.0;
  double min_airspeed_m_s = 1.0;  ///< floor of V [m/s] (hover in calm air still decorrelates)

  template <class V>
  void visit(V& v) {
    v.field("intensity", intensity_m_s,
            "standard deviation of the turbulent wind per world axis [m/s]; 0 = none",
            NonNegative{});
    v.field("length_scale", length_scale_m,
            "turbulence length scale L [m]; correlation time L / max(|mean|, min_airspeed)",
            Positive{});
    v.field("min_airspeed", min_airspeed_m_s,
            "floor of the speed that turns L into a correlation time [m/s]", Positive{});
  }
};

/// One discrete gust: v(t) = amplitude/2 (1 - cos(2 pi (t - start)/duration)) on
/// [start, start + duration], zero outside.
struct GustOptions {
  double start_s = 0.0;
  double duration_s = 1.0;
  Vec3 amplitude_W_m_s = Vec3::Zero();  ///< peak gust velocity in W [m/s]

  template <class V>
  void visit(V& v) {
    v.field("start", start_s, "gust onset [s]", NonNegative{}, Required{});
    v.field("duration", duration_s, "gust length [s]", Positive{}, Required{});
    v.field("amplitude", amplitude_W_m_s, "peak gust velocity in the world frame [m/s]",
            Required{});
  }
};

struct WindOptions {
  Vec3 mean_W_m_s = Vec3::Zero();  ///< constant wind in W [m/s]
  TurbulenceOptions turbulence;
  std::vector<GustOptions> gusts;

  template <class V>
  void visit(V& v) {
    v.field("mean", mean_W_m_s, "constant wind in the world frame [m/s]");
    v.field("turbulence", turbulence, "first-order Gauss-Markov turbulence per world axis");
    v.field("gusts", gusts, "discrete 1 - cos gusts: {start, duration, amplitude}");
  }
  /// Throws ConfigError naming the key (under "wind") when a rule is broken.
  void validate() const;
};

class WindModel {
 public:
  /// Validates the options; step_s is the physics step at which the turbulence is sampled.
  WindModel(const WindOptions& options, double step_s, std::uint64_t seed);
  /// Back to t = 0 with a fresh turbulence draw from `seed` (its stationary distribution).
  void reset(std::uint64_t seed);
  /// Wind at the current time [m/s].
  Vec3 windW() const;
  /// Advances time by one step (exact Gauss-Markov transition).
  void advance();
  double time_s() const { return static_cast<double>(step_index_) * step_s_; }
  /// The turbulence's one-step autocorrelation a = exp(-step / correlation time).
  double stepCorrelation() const { return correlation_; }
  /// Deterministic part at time t: mean plus gusts [m/s].
  Vec3 deterministicWindW(double t_s) const;

 private:
  WindOptions options_;
  double step_s_;
  double correlation_ = 0.0;
  Vec3 innovation_sigma_m_s_ = Vec3::Zero();  ///< sigma sqrt(1 - a^2)
  bool turbulent_ = false;
  RandomSource rng_;
  Vec3 turbulence_W_m_s_ = Vec3::Zero();
  long step_index_ = 0;
};

}  // namespace flemc
