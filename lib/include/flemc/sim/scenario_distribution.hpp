#pragma once
// The uncertainty distribution of a Monte Carlo campaign: what varies from one simulated flight
// to the next (the truth's mismatch, sensor noise and unstated latency, wind, the initial error),
// each quantity a ScalarDistribution (fixed at its nominal value unless the config says
// otherwise). A run's draw depends only on (campaign seed, run index, quantity): every quantity
// draws from its own random stream, so widening one range never changes what the others draw,
// and any run can be drawn again alone.
//
//   uncertainty:
//     mass_scale: {distribution: uniform, lower: 0.8, upper: 1.2}   # truth / model
//     wind_speed: {distribution: uniform, lower: 0, upper: 8}       # [m/s], direction uniform
//     unstated_latency: {distribution: uniform, lower: 0, upper: 0.01}  # [s]
//     figure_eight_share: 0.3    # of the runs fly a random figure-eight instead of the reference
//     figure_eight_amplitude: {distribution: uniform, lower: 0.5, upper: 2}  # [m]

#include <array>
#include <cstdint>
#include <string_view>

#include "flemc/schema/rules.hpp"
#include "flemc/sim/distribution.hpp"
#include "flemc/sim/scenario.hpp"

namespace flemc {

/// The drawn quantities of one run, in the order of ScenarioDistribution::kParameterNames
/// (the columns of a campaign's runs.csv).
inline constexpr int kNumDrawnParameters = 17;
using DrawnParameters = std::array<double, kNumDrawnParameters>;

struct ScenarioDistribution {
  ScalarDistribution mass_scale = ScalarDistribution::fixed(1.0);
  ScalarDistribution inertia_scale = ScalarDistribution::fixed(1.0);
  ScalarDistribution thrust_coefficient_scale = ScalarDistribution::fixed(1.0);
  ScalarDistribution drag_torque_coefficient_scale = ScalarDistribution::fixed(1.0);
  ScalarDistribution rotor_lag_scale = ScalarDistribution::fixed(1.0);
  ScalarDistribution rotor_drag_scale = ScalarDistribution::fixed(1.0);
  ScalarDistribution com_offset_m = ScalarDistribution::fixed(0.0);
  ScalarDistribution unstated_latency_s = ScalarDistribution::fixed(0.0);
  ScalarDistribution sensor_noise_scale = ScalarDistribution::fixed(1.0);
  ScalarDistribution wind_speed_m_s = ScalarDistribution::fixed(0.0);
  ScalarDistribution turbulence_intensity = ScalarDistribution::fixed(0.0);
  ScalarDistribution initial_position_error_m = ScalarDistribution::fixed(0.0);
  /// Shares of the runs that fly a figure-eight, or hover, instead of the configured reference
  /// (ScenarioReference: from its start point, with its heading and duration).
  double figure_eight_share = 0.0;
  double hover_share = 0.0;
  ScalarDistribution figure_eight_amplitude_m = ScalarDistribution::fixed(1.0);
  ScalarDistribution figure_eight_period_s = ScalarDistribution::fixed(10.0);

  /// Column names of DrawnParameters: the quantities above plus the directions drawn with
  /// the centre-of-mass offset and the wind, and the reference a run flies (reference_kind 0:
  /// the configured one, 1: a figure-eight, 2: hover; the figure-eight's size and period are 0
  /// in runs that do not fly one).
  static constexpr std::array<std::string_view, kNumDrawnParameters> kParameterNames{
      "mass_scale",           "inertia_scale",         "thrust_coefficient_scale",
      "drag_torque_coefficient_scale", "rotor_lag_scale", "rotor_drag_scale",
      "com_offset_m",         "com_direction_rad",     "unstated_latency_s",
      "sensor_noise_scale",   "wind_speed_m_s",        "wind_direction_rad",
      "turbulence_intensity", "initial_position_error_m", "reference_kind",
      "figure_eight_amplitude_m", "figure_eight_period_s"};

  template <class V>
  void visit(V& v) {
    v.field("mass_scale", mass_scale, "truth mass / the controller's mass");
    v.field("inertia_scale", inertia_scale, "truth inertia / the controller's inertia");
    v.field("thrust_coefficient_scale", thrust_coefficient_scale, "truth k_f / nominal k_f");
    v.field("drag_torque_coefficient_scale", drag_torque_coefficient_scale,
            "truth k_m / nominal k_m");
    v.field("rotor_lag_scale", rotor_lag_scale, "truth rotor lag / the vehicle's");
    v.field("rotor_drag_scale", rotor_drag_scale, "truth rotor drag / the vehicle's");
    v.field("com_offset", com_offset_m,
            "horizontal centre-of-mass offset [m], in a uniformly drawn direction in B");
    v.field("unstated_latency", unstated_latency_s,
            "latency added to the position and attitude samples, not told to the controller [s]");
    v.field("sensor_noise_scale", sensor_noise_scale,
            "factor on every sensor noise sigma of the campaign's scenario");
    v.field("wind_speed", wind_speed_m_s,
            "mean horizontal wind speed [m/s], in a uniformly drawn direction");
    v.field("turbulence_intensity", turbulence_intensity,
            "turbulence sigma as a fraction of the mean wind speed (horizontal; half of it "
            "vertical), on top of the scenario's own turbulence");
    v.field("initial_position_error", initial_position_error_m,
            "initial position offset [m], in a uniformly drawn direction");
    v.field("figure_eight_share", figure_eight_share,
            "share of the runs that fly a figure-eight through the reference's start point "
            "instead of the reference (same heading and duration)", InRange{0.0, 1.0});
    v.field("hover_share", hover_share,
            "share of the runs that hover at the reference's start point instead", InRange{0.0, 1.0});
    v.field("figure_eight_amplitude", figure_eight_amplitude_m,
            "a drawn figure-eight's half-length along x [m] (half of it across)");
    v.field("figure_eight_period", figure_eight_period_s,
            "a drawn figure-eight's period [s] (one lap: the long axis once, the short twice)");
  }
  /// Scales positive, latencies, speeds, offsets and intensities non-negative (over each
  /// distribution's whole range); figure-eight size and period positive; the reference shares
  /// add up to at most 1.
  void check(const CheckContext& c) const;

  /// Every range widened about its centre by `factor` (>= 1): scales keep a positive lower
  /// bound (at most `factor` times smaller), the other quantities a non-negative one.
  ScenarioDistribution widened(double factor) const;
  /// Draws run `run` of a campaign seeded `campaign_seed`: `base` with the drawn quantities
  /// applied, named "run_<run>", its own simulation seed. `drawn` (if given) receives them.
  Scenario draw(const Scenario& base, std::uint64_t campaign_seed, std::uint64_t run,
                DrawnParameters* drawn = nullptr) const;
  bool operator==(const ScenarioDistribution&) const = default;
};

/// The simulation seed of campaign run `run` (also the seed that reproduces it).
std::uint64_t campaignRunSeed(std::uint64_t campaign_seed, std::uint64_t run);

}  // namespace flemc
