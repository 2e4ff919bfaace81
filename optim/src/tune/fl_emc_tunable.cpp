#include "flemc/tune/fl_emc_tunable.hpp"

#include <array>
#include <stdexcept>

#include "flemc/control/fl_emc_controller.hpp"
#include "flemc/control/fl_emc_design.hpp"
#include "flemc/sim/loop_conditions.hpp"
#include "flemc/tune/stated_latency_parameters.hpp"

namespace flemc {

namespace {

// Default search bounds [Hz]. Control laws from a sluggish 0.1 Hz up to 5 Hz, predictors from
// 0.3 Hz up to 40 Hz: wide enough for Canuto's "control faster than predictor" and ADRC's
// "observer faster" alike; the linear pre-check rejects what the rotor lag and sensor rates do
// not allow before any simulation.
constexpr double kControlBandwidthMinHz = 0.1;
constexpr double kControlBandwidthMaxHz = 5.0;
constexpr double kPredictorBandwidthMinHz = 0.3;
constexpr double kPredictorBandwidthMaxHz = 40.0;
// Spread of neighbouring poles [-]: up to a factor 3 either way.
constexpr double kSpreadMin = 1.0 / 3.0;
constexpr double kSpreadMax = 3.0;

struct GroupRef {
  const char* name;
  ChannelGroupOptions FlEmcOptions::*group;
};
constexpr std::array<GroupRef, 3> kGroups{{{"horizontal", &FlEmcOptions::horizontal},
                                           {"vertical", &FlEmcOptions::vertical},
                                           {"yaw", &FlEmcOptions::yaw}}};
struct LoopRef {
  const char* name;
  PoleSet ChannelGroupOptions::*loop;
  double min_hz;
  double max_hz;
};
constexpr std::array<LoopRef, 2> kLoops{
    {{"control", &ChannelGroupOptions::control, kControlBandwidthMinHz, kControlBandwidthMaxHz},
     {"predictor", &ChannelGroupOptions::predictor, kPredictorBandwidthMinHz,
      kPredictorBandwidthMaxHz}}};

/// Parameter order: for every group and loop, bandwidth then spread; then the stated latencies.
constexpr std::size_t kValuesPerLoop = 2;
constexpr std::size_t kLoopValues = kGroups.size() * kLoops.size() * kValuesPerLoop;

PoleSet& loopOf(FlEmcOptions& o, std::size_t group, std::size_t loop) {
  return (o.*(kGroups[group].group)).*(kLoops[loop].loop);
}
const PoleSet& loopOf(const FlEmcOptions& o, std::size_t group, std::size_t loop) {
  return (o.*(kGroups[group].group)).*(kLoops[loop].loop);
}

}  // namespace

FlEmcTunable::FlEmcTunable(const FlEmcOptions& options, const Vehicle& vehicle)
    : options_(resolvedFlEmcOptions(options, vehicleRotorTimeConstant(vehicle))),
      vehicle_(vehicle) {
  options_.validate();
  for (std::size_t g = 0; g < kGroups.size(); ++g) {
    for (std::size_t l = 0; l < kLoops.size(); ++l) {
      const std::string key = std::string(kGroups[g].name) + "." + kLoops[l].name;
      const PoleSet& poles = loopOf(options_, g, l);
      parameters_.push_back({key + ".bandwidth",
                             std::string("bandwidth of the ") + kGroups[g].name + " " +
                                 kLoops[l].name + " poles [Hz]",
                             *poles.bandwidth_hz, kLoops[l].min_hz, kLoops[l].max_hz,
                             ParameterScale::kLog, true});
      parameters_.push_back({key + ".spread",
                             std::string("ratio of neighbouring ") + kGroups[g].name + " " +
                                 kLoops[l].name + " pole bandwidths [-]",
                             poles.spread, kSpreadMin, kSpreadMax, ParameterScale::kLog, false});
    }
  }
  appendStatedLatencyParameters(parameters_, options_.measurement_latency.position_s,
                                options_.measurement_latency.attitude_s, "the predictors compensate");
}

void FlEmcTunable::checkTunable(const std::vector<std::string>& tuned) const {
  for (const auto& name : tuned) {
    for (std::size_t i = 0; i < kLoopValues; ++i) {
      if (parameters_[i].name != name) continue;
      const std::size_t loop_index = i / kValuesPerLoop;
      const PoleSet& poles =
          loopOf(options_, loop_index / kLoops.size(), loop_index % kLoops.size());
      if (!poles.complementary_eigenvalues.empty()) {
        throw std::invalid_argument(
            "'" + name + "' cannot be tuned while controller.fl_emc." +
            name.substr(0, name.rfind('.')) +
            ".complementary_eigenvalues is given (it overrides bandwidth and spread)");
      }
    }
  }
}

FlEmcOptions FlEmcTunable::optionsWith(std::span<const double> values) const {
  if (values.size() != parameters_.size()) {
    throw std::invalid_argument("fl_emc: expected " + std::to_string(parameters_.size()) +
                                " values, got " + std::to_string(values.size()));
  }
  FlEmcOptions o = options_;
  for (std::size_t g = 0; g < kGroups.size(); ++g) {
    for (std::size_t l = 0; l < kLoops.size(); ++l) {
      const std::size_t i = (g * kLoops.size() + l) * kValuesPerLoop;
      PoleSet& poles = loopOf(o, g, l);
      poles.bandwidth_hz = values[i];
      poles.spread = values[i + 1];
    }
  }
  const auto [position_s, attitude_s] = statedLatenciesFrom(values);
  o.measurement_latency.position_s = position_s;
  o.measurement_latency.attitude_s = attitude_s;
  return o;
}

std::optional<double> FlEmcTunable::linearSpectralRadius(std::span<const double> values,
                                                         const Scenario& scenario) const {
  const FlEmcDesign design(optionsWith(values), scenario.controller_rate_hz,
                           vehicleRotorTimeConstant(vehicle_));
  return checkFlEmcStability(design, loopConditionsFromScenario(scenario, vehicle_))
      .worst_spectral_radius;
}

std::unique_ptr<Controller> FlEmcTunable::make(std::span<const double> values,
                                               const Scenario& scenario) const {
  return std::make_unique<FlEmcController>(optionsWith(values), vehicle_,
                                           scenario.controller_rate_hz);
}

}  // namespace flemc
