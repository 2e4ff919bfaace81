#include "flemc/sim/scenario_distribution.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "flemc/sim/random.hpp"

namespace flemc {
namespace {

/// Streams of a run's draws (deriveSeed of the run seed), one per quantity, far from the
/// simulation's own streams (RandomStream).
constexpr std::uint64_t kFirstDrawStream = 1000;
/// The initial error's direction (a unit vector, not a column of runs.csv). Fixed: the
/// quantities added later draw from the streams after it, so earlier campaigns draw the same.
constexpr std::uint64_t kInitialErrorDirectionStream = kFirstDrawStream + 14;
/// Vertical turbulence as a fraction of the horizontal one (the usual low-altitude ratio).
constexpr double kVerticalTurbulenceFraction = 0.5;

enum Parameter : int {
  kMass, kInertia, kThrust, kDragTorque, kLag, kRotorDrag, kComOffset, kComDirection,
  kLatency, kNoise, kWindSpeed, kWindDirection, kTurbulence, kInitialError,
  kReferenceKind, kEightAmplitude, kEightPeriod
};
static_assert(kEightPeriod + 1 == kNumDrawnParameters, "one Parameter per runs.csv column");

RandomSource streamOf(std::uint64_t run_seed, Parameter p) {
  const std::uint64_t stream = kFirstDrawStream + static_cast<std::uint64_t>(p);
  return RandomSource(deriveSeed(run_seed, stream < kInitialErrorDirectionStream ? stream : stream + 1));
}

/// A unit vector uniform on the sphere (uniform z and azimuth: Archimedes' hat-box theorem).
Vec3 unitVector(RandomSource& r) {
  const double z = 2.0 * r.uniform() - 1.0;
  const double phi = 2.0 * std::numbers::pi * r.uniform();
  const double s = std::sqrt(1.0 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

}  // namespace

std::uint64_t campaignRunSeed(std::uint64_t campaign_seed, std::uint64_t run) {
  return deriveSeed(campaign_seed, run);
}

void ScenarioDistribution::check(const CheckContext& c) const {
  const auto positive = [&](const char* key, const ScalarDistribution& d) {
    c.require(d.minimum() > 0.0, key,
              "a scale must stay positive, its smallest value is " +
                  formatConfigNumber(d.minimum()));
  };
  const auto nonNegative = [&](const char* key, const ScalarDistribution& d) {
    c.require(d.minimum() >= 0.0, key,
              "must stay non-negative, its smallest value is " + formatConfigNumber(d.minimum()));
  };
  positive("mass_scale", mass_scale);
  positive("inertia_scale", inertia_scale);
  positive("thrust_coefficient_scale", thrust_coefficient_scale);
  nonNegative("drag_torque_coefficient_scale", drag_torque_coefficient_scale);
  nonNegative("rotor_lag_scale", rotor_lag_scale);
  nonNegative("rotor_drag_scale", rotor_drag_scale);
  nonNegative("com_offset", com_offset_m);
  nonNegative("unstated_latency", unstated_latency_s);
  nonNegative("sensor_noise_scale", sensor_noise_scale);
  nonNegative("wind_speed", wind_speed_m_s);
  nonNegative("turbulence_intensity", turbulence_intensity);
  nonNegative("initial_position_error", initial_position_error_m);
  if (figure_eight_share > 0.0) {
    positive("figure_eight_amplitude", figure_eight_amplitude_m);
    positive("figure_eight_period", figure_eight_period_s);
  }
  c.require(figure_eight_share + hover_share <= 1.0, "hover_share",
            "figure_eight_share + hover_share = " +
                formatConfigNumber(figure_eight_share + hover_share) +
                ": the shares of runs that replace the reference add up to at most 1");
}

ScenarioDistribution ScenarioDistribution::widened(double factor) const {
  ScenarioDistribution w = *this;
  const auto scale = [&](ScalarDistribution& d) {
    d = d.widened(factor, d.minimum() / factor);
  };
  const auto nonNegative = [&](ScalarDistribution& d) { d = d.widened(factor, 0.0); };
  scale(w.mass_scale);
  scale(w.inertia_scale);
  scale(w.thrust_coefficient_scale);
  nonNegative(w.drag_torque_coefficient_scale);
  nonNegative(w.rotor_lag_scale);
  nonNegative(w.rotor_drag_scale);
  nonNegative(w.com_offset_m);
  nonNegative(w.unstated_latency_s);
  nonNegative(w.sensor_noise_scale);
  nonNegative(w.wind_speed_m_s);
  nonNegative(w.turbulence_intensity);
  nonNegative(w.initial_position_error_m);
  scale(w.figure_eight_amplitude_m);
  scale(w.figure_eight_period_s);
  return w;
}

Scenario ScenarioDistribution::draw(const Scenario& base, std::uint64_t campaign_seed,
                                    std::uint64_t run, DrawnParameters* drawn) const {
  const std::uint64_t run_seed = campaignRunSeed(campaign_seed, run);
  DrawnParameters p{};
  const auto one = [&](Parameter k, const ScalarDistribution& d) {
    RandomSource r = streamOf(run_seed, k);
    p[k] = d.draw(r);
  };
  one(kMass, mass_scale);
  one(kInertia, inertia_scale);
  one(kThrust, thrust_coefficient_scale);
  one(kDragTorque, drag_torque_coefficient_scale);
  one(kLag, rotor_lag_scale);
  one(kRotorDrag, rotor_drag_scale);
  one(kComOffset, com_offset_m);
  one(kLatency, unstated_latency_s);
  one(kNoise, sensor_noise_scale);
  one(kWindSpeed, wind_speed_m_s);
  one(kTurbulence, turbulence_intensity);
  one(kInitialError, initial_position_error_m);
  // A direction is drawn only where its magnitude can be non-zero (else it would show as a
  // quantity that varied, with nothing to vary).
  if (com_offset_m.maximum() > 0.0) {
    RandomSource com_direction = streamOf(run_seed, kComDirection);
    p[kComDirection] = 2.0 * std::numbers::pi * com_direction.uniform();
  }
  if (wind_speed_m_s.maximum() > 0.0) {
    RandomSource wind_direction = streamOf(run_seed, kWindDirection);
    p[kWindDirection] = 2.0 * std::numbers::pi * wind_direction.uniform();
  }

  // The reference: one uniform draw against the shares (only when some share is non-zero, so
  // a campaign without them shows no reference column that varied).
  if (figure_eight_share > 0.0 || hover_share > 0.0) {
    RandomSource kind = streamOf(run_seed, kReferenceKind);
    const double u = kind.uniform();
    p[kReferenceKind] = u < figure_eight_share ? static_cast<double>(ReferenceKind::kFigureEight)
                        : u < figure_eight_share + hover_share
                            ? static_cast<double>(ReferenceKind::kHover)
                            : static_cast<double>(ReferenceKind::kConfigured);
  }
  const auto reference_kind = static_cast<ReferenceKind>(static_cast<int>(p[kReferenceKind]));
  if (reference_kind == ReferenceKind::kFigureEight) {
    one(kEightAmplitude, figure_eight_amplitude_m);
    one(kEightPeriod, figure_eight_period_s);
  }

  Scenario s = base;
  s.name = "run_" + std::to_string(run);
  s.reference_override.kind = reference_kind;
  if (reference_kind == ReferenceKind::kFigureEight) {
    s.reference_override.figure_eight_amplitude_m = p[kEightAmplitude];
    s.reference_override.figure_eight_period_s = p[kEightPeriod];
  }
  s.seed = run_seed;
  ModelMismatch& m = s.mismatch;
  m.mass_scale *= p[kMass];
  m.inertia_scale *= p[kInertia];
  m.thrust_coefficient_scale *= p[kThrust];
  m.drag_torque_coefficient_scale *= p[kDragTorque];
  m.motor_time_constant_scale *= p[kLag];
  m.rotor_drag_scale *= p[kRotorDrag];
  m.com_offset_B_m += p[kComOffset] *
                      Vec3(std::cos(p[kComDirection]), std::sin(p[kComDirection]), 0.0);
  s.sensors.position.latency_s += p[kLatency];
  s.sensors.attitude.latency_s += p[kLatency];
  s.sensors.position.noise_sigma_m *= p[kNoise];
  s.sensors.attitude.noise_sigma_rad *= p[kNoise];
  s.sensors.gyro.noise_sigma_rad_s *= p[kNoise];
  s.sensors.accelerometer.noise_sigma_m_s2 *= p[kNoise];
  s.sensors.rpm.noise_sigma_rad_s *= p[kNoise];
  const Vec3 wind_direction_W(std::cos(p[kWindDirection]), std::sin(p[kWindDirection]), 0.0);
  s.wind.mean_W_m_s += p[kWindSpeed] * wind_direction_W;
  const double sigma = p[kTurbulence] * p[kWindSpeed];
  s.wind.turbulence.intensity_m_s += Vec3(sigma, sigma, kVerticalTurbulenceFraction * sigma);
  if (p[kInitialError] > 0.0) {
    RandomSource direction(deriveSeed(run_seed, kInitialErrorDirectionStream));
    s.initial_error.position_W_m += p[kInitialError] * unitVector(direction);
  }
  if (drawn) *drawn = p;
  return s;
}

}  // namespace flemc
