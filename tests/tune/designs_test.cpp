#include <gtest/gtest.h>

#include <string>

#include "flemc/config/config.hpp"
#include "flemc/schema/reader.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/tune/closed_loop_cost.hpp"
#include "flemc/tune/controller_designs.hpp"
#include "flemc/tune/fl_emc_tunable.hpp"
#include "flemc/tune/indi_tunable.hpp"
#include "flemc/tune/se3_tunable.hpp"
#include "tune/test_functions.hpp"

namespace flemc {
namespace {

Config hummingbirdConfig() { return loadConfigString("vehicle: hummingbird\n", "test.yaml"); }

std::vector<double> valuesOf(const TunableController& design) {
  std::vector<double> v;
  for (const auto& p : design.parameters()) v.push_back(p.value);
  return v;
}

std::size_t indexOf(const TunableController& design, const std::string& name) {
  const auto& p = design.parameters();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i].name == name) return i;
  }
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

Scenario hoverScenario() {
  Scenario s;
  s.name = "hover";
  s.duration_s = 3.0;
  s.initial_error.position_W_m = Vec3(0.2, -0.1, 0.1);
  return s;
}

TEST(TuneDesigns, FlEmcOffersItsBandwidthsByConfigKey) {
  const Config config = hummingbirdConfig();
  FlEmcOptions options;
  options.vertical.predictor.bandwidth_hz = 7.0;
  const FlEmcTunable design(options, config.vehicle);
  const TunedParameters defaults(design, {});
  EXPECT_EQ(
      defaults.space().names(),
      (std::vector<std::string>{"horizontal.control.bandwidth", "horizontal.predictor.bandwidth",
                                "vertical.control.bandwidth", "vertical.predictor.bandwidth",
                                "yaw.control.bandwidth", "yaw.predictor.bandwidth"}));
  EXPECT_EQ(defaults.initial()[3], 7.0);
  auto values = valuesOf(design);
  values[indexOf(design, "yaw.predictor.spread")] = 1.5;
  values[indexOf(design, "horizontal.control.bandwidth")] = 0.7;
  const FlEmcOptions o = design.optionsWith(values);
  EXPECT_EQ(o.yaw.predictor.spread, 1.5);
  EXPECT_EQ(o.horizontal.control.bandwidth_hz, 0.7);
  EXPECT_EQ(o.vertical.predictor.bandwidth_hz, 7.0);
  EXPECT_EQ(o.disturbance_order, options.disturbance_order);
}

TEST(TuneDesigns, FlEmcOffersTheStatedLatenciesOnRequest) {
  const Config config = hummingbirdConfig();
  FlEmcOptions options;
  options.measurement_latency.attitude_s = 0.004;
  const FlEmcTunable design(options, config.vehicle);
  const auto& position = design.parameters()[indexOf(design, "measurement_latency.position")];
  const auto& attitude = design.parameters()[indexOf(design, "measurement_latency.attitude")];
  EXPECT_FALSE(position.tuned_by_default);
  EXPECT_EQ(position.scale, ParameterScale::kLinear);
  EXPECT_EQ(position.value, 0.0);
  EXPECT_EQ(attitude.value, 0.004);  // the configured latency is where the search starts
  auto values = valuesOf(design);
  values[indexOf(design, "measurement_latency.position")] = 0.006;
  const FlEmcOptions o = design.optionsWith(values);
  EXPECT_EQ(o.measurement_latency.position_s, 0.006);
  EXPECT_EQ(o.measurement_latency.attitude_s, 0.004);
  EXPECT_EQ(o.measurement_latency.gyro_s, 0.0);
  EXPECT_EQ(o.horizontal.predictor.bandwidth_hz, options.horizontal.predictor.bandwidth_hz);
  const TunedParameters chosen(
      design, {test::parameter("measurement_latency.position", 0.0, 0.01, ParameterScale::kLinear)});
  EXPECT_EQ(chosen.space().names(), std::vector<std::string>{"measurement_latency.position"});
  // A latency cannot be negative: such a bound is refused before any evaluation, naming it.
  try {
    const TunedParameters negative(
        design,
        {test::parameter("measurement_latency.position", -0.01, 0.01, ParameterScale::kLinear)});
    ADD_FAILURE() << "a negative latency bound was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lower bound of 'measurement_latency.position'"),
              std::string::npos)
        << e.what();
  }
}

TEST(TuneDesigns, FlEmcRefusesToTuneAnOverriddenLoop) {
  const Config config = hummingbirdConfig();
  FlEmcOptions options;
  options.yaw.control.complementary_eigenvalues = {0.02, 0.03};
  const FlEmcTunable design(options, config.vehicle);
  try {
    TunedParameters(design,
                    {test::parameter("yaw.control.bandwidth", 0.5, 5.0, ParameterScale::kLog)});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("yaw.control.complementary_eigenvalues"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(TunedParameters(
      design, {test::parameter("yaw.predictor.bandwidth", 0.5, 20.0, ParameterScale::kLog)}));
}

TEST(TuneDesigns, FlEmcPreCheckSeesTheRotorLag) {
  const Config config = hummingbirdConfig();
  const FlEmcTunable design(FlEmcOptions{}, config.vehicle);
  const Scenario scenario = hoverScenario();
  auto values = valuesOf(design);
  const auto nominal = design.linearSpectralRadius(values, scenario);
  ASSERT_TRUE(nominal.has_value());
  EXPECT_LT(*nominal, 1.0);
  // The rotor lag is in the embedded model: a control law at 5 Hz is stable on the lag the
  // design models...
  values[indexOf(design, "horizontal.control.bandwidth")] = 5.0;
  EXPECT_LT(*design.linearSpectralRadius(values, scenario), 1.0);
  // ...and unstable on rotors four times slower than that: the check sees the truth's lag.
  Scenario slow_rotors = scenario;
  slow_rotors.mismatch.motor_time_constant_scale = 4.0;
  EXPECT_GE(*design.linearSpectralRadius(values, slow_rotors), 1.0);
}

TEST(TuneDesigns, EveryDesignFliesItsDefaultsAndPlugsIntoTheCost) {
  const Config config = hummingbirdConfig();
  const HoverReference reference(Vec3(0.0, 0.0, 1.0), 0.2, 3.0);
  for (const auto kind : {ControllerKind::kFlEmc, ControllerKind::kSe3, ControllerKind::kIndi}) {
    const auto design = makeTunableController(kind, config);
    const TunedParameters tuned(*design, {});
    const ClosedLoopCostEvaluator evaluator(*design, tuned, config.vehicle, reference,
                                            {hoverScenario()}, {});
    const auto result = evaluator.simulate(tuned.initial(), 0);
    EXPECT_FALSE(result.metrics.diverged) << design->name();
    EXPECT_LT(evaluator.scenarioCost(tuned.initial(), 0), TuneCostConfig{}.divergence)
        << design->name();
  }
}

TEST(TuneDesigns, Se3OffersLeesGains) {
  const Config config = hummingbirdConfig();
  const Se3Tunable design(Se3Options{}, config.vehicle);
  const TunedParameters defaults(design, {});
  EXPECT_EQ(defaults.space().names(), (std::vector<std::string>{"kx", "kv", "kR", "kOmega", "ki"}));
  auto values = valuesOf(design);
  values[indexOf(design, "kR")] = 250.0;
  EXPECT_EQ(design.optionsWith(values).kR_per_s2, 250.0);
  EXPECT_FALSE(design.linearSpectralRadius(values, hoverScenario()).has_value());
}

TEST(TuneDesigns, IndiOffersItsGainsAndTheFilter) {
  const Config config = hummingbirdConfig();
  const IndiTunable design(IndiOptions{}, config.vehicle);
  EXPECT_EQ(design.name(), "indi");
  const TunedParameters defaults(design, {});
  EXPECT_EQ(defaults.space().names(),
            (std::vector<std::string>{"kx", "kv", "kR", "kOmega", "filter_cutoff"}));
  auto values = valuesOf(design);
  values[indexOf(design, "filter_cutoff")] = 12.5;
  values[indexOf(design, "estimator_bandwidth")] = 3.0;
  const IndiOptions o = design.optionsWith(values);
  EXPECT_EQ(o.filter_cutoff_hz, 12.5);
  EXPECT_EQ(o.estimator_bandwidth_hz, 3.0);
  EXPECT_EQ(o.kx_per_s2, IndiOptions{}.kx_per_s2);
  EXPECT_FALSE(design.linearSpectralRadius(values, hoverScenario()).has_value());
}

/// SE(3) and INDI offer the latencies they compensate, on request, under the same names,
/// bounds and scale as FL-EMC, starting from the configured value.
template <class Tunable, class Options>
void expectStatedLatenciesOnRequest() {
  const Config config = hummingbirdConfig();
  Options options;
  options.measurement_latency.attitude_s = 0.004;
  const Tunable design(options, config.vehicle);
  const FlEmcTunable fl_emc(FlEmcOptions{}, config.vehicle);
  for (const char* name : {"measurement_latency.position", "measurement_latency.attitude"}) {
    const TunableParameter& p = design.parameters()[indexOf(design, name)];
    const TunableParameter& reference = fl_emc.parameters()[indexOf(fl_emc, name)];
    EXPECT_FALSE(p.tuned_by_default) << name;
    EXPECT_EQ(p.scale, ParameterScale::kLinear) << name;
    EXPECT_EQ(p.lower, reference.lower) << name;
    EXPECT_EQ(p.upper, reference.upper) << name;
    EXPECT_EQ(p.lowest_allowed, 0.0) << name;
  }
  EXPECT_EQ(design.parameters()[indexOf(design, "measurement_latency.attitude")].value, 0.004);
  auto values = valuesOf(design);
  values[indexOf(design, "measurement_latency.position")] = 0.006;
  const Options o = design.optionsWith(values);
  EXPECT_EQ(o.measurement_latency.position_s, 0.006);
  EXPECT_EQ(o.measurement_latency.attitude_s, 0.004);
  EXPECT_EQ(o.kR_per_s2, options.kR_per_s2);
  EXPECT_THROW(design.optionsWith(std::span<const double>(values).first(values.size() - 1)),
               std::invalid_argument);
}

TEST(TuneDesigns, Se3OffersTheStatedLatenciesOnRequest) {
  expectStatedLatenciesOnRequest<Se3Tunable, Se3Options>();
}

TEST(TuneDesigns, IndiOffersTheStatedLatenciesOnRequest) {
  expectStatedLatenciesOnRequest<IndiTunable, IndiOptions>();
}

/// The sections of gains.yaml, read back with the config reader.
struct GainsFile {
  FlEmcOptions fl_emc;
  Se3Options se3;
  IndiOptions indi;
  template <class V>
  void visit(V& v) {
    v.field("fl_emc", fl_emc, "");
    v.field("se3", se3, "");
    v.field("indi", indi, "");
  }
};

TEST(TuneDesigns, GainsYamlReadsBackWithTheTunedValues) {
  const Config config = hummingbirdConfig();
  const auto fl = makeTunableController(ControllerKind::kFlEmc, config);
  const auto se3 = makeTunableController(ControllerKind::kSe3, config);
  auto fl_values = valuesOf(*fl);
  fl_values[indexOf(*fl, "vertical.control.bandwidth")] = 0.123456789012345;
  auto se3_values = valuesOf(*se3);
  se3_values[indexOf(*se3, "kx")] = 31.0 / 3.0;
  const auto indi = makeTunableController(ControllerKind::kIndi, config);
  auto indi_values = valuesOf(*indi);
  indi_values[indexOf(*indi, "kR")] = 1000.0 / 7.0;
  const std::string yaml = tunedControllerYaml(config, {{ControllerKind::kFlEmc, fl_values},
                                                        {ControllerKind::kSe3, se3_values},
                                                        {ControllerKind::kIndi, indi_values}});
  GainsFile back;
  ConfigReader reader;
  reader.readString(yaml, "gains.yaml", back);
  EXPECT_EQ(back.fl_emc.vertical.control.bandwidth_hz, 0.123456789012345);
  EXPECT_EQ(back.se3.kx_per_s2, 31.0 / 3.0);
  EXPECT_EQ(back.se3.kv_per_s, Se3Options{}.kv_per_s);
  EXPECT_EQ(back.indi.kR_per_s2, 1000.0 / 7.0);
  EXPECT_EQ(back.indi.filter_cutoff_hz, IndiOptions{}.filter_cutoff_hz);
}

// The options the tuner does not search come from the config's controller: section.
TEST(TuneDesigns, DesignsStartFromTheControllerSection) {
  Config config = hummingbirdConfig();
  config.controller.fl_emc.cancel_known_terms = !FlEmcOptions{}.cancel_known_terms;
  config.controller.se3.kv_per_s = 2.0 * Se3Options{}.kv_per_s;
  const auto fl = makeTunableController(ControllerKind::kFlEmc, config);
  const auto se3 = makeTunableController(ControllerKind::kSe3, config);
  const std::string yaml = tunedControllerYaml(
      config, {{ControllerKind::kFlEmc, valuesOf(*fl)}, {ControllerKind::kSe3, valuesOf(*se3)}});
  GainsFile back;
  ConfigReader reader;
  reader.readString(yaml, "gains.yaml", back);
  EXPECT_EQ(back.fl_emc.cancel_known_terms, config.controller.fl_emc.cancel_known_terms);
  EXPECT_EQ(back.se3.kv_per_s, config.controller.se3.kv_per_s);
  EXPECT_EQ(valuesOf(*se3)[indexOf(*se3, "kv")], config.controller.se3.kv_per_s);
}

}  // namespace
}  // namespace flemc
