// The simulation: config section: it reads into scenarios, and bad scenario configs give a
// message naming the key, the file and the line.
#include <gtest/gtest.h>

#include <string>

#include "flemc/config/config.hpp"
#include "flemc/schema/error.hpp"

namespace flemc {
namespace {

const std::string kGood = R"(vehicle: hummingbird
simulation:
  controllers: [se3]
  hover: {position: [0, 0, 2], yaw: 0.5, duration: 4}
  scenarios:
    - name: windy
      duration: 3
      controller_rate: 250
      wind:
        mean: [3, 0, 0]
        turbulence: {intensity: [0.5, 0.5, 0.2], length_scale: 20}
        gusts:
          - {start: 1, duration: 0.5, amplitude: [0, 2, 0]}
      mismatch: {mass_scale: 1.2, com_offset: [0.01, 0, 0]}
      sensors:
        position: {rate: 100, latency: 0.02, noise: 0.002}
        gyro: {noise: 0.005, bias: [0.01, 0, 0]}
      seed: 42
      metrics_start: 1.5
    - name: calm
)";

TEST(SimConfig, ReadsTheSimulationSection) {
  const Config config = loadConfigString(kGood, "good.yaml");
  const SimulationConfig& sim = config.simulation;
  ASSERT_EQ(sim.controllers.size(), 1u);
  EXPECT_EQ(sim.controllers[0], ControllerKind::kSe3);
  ASSERT_TRUE(sim.hover.has_value());
  EXPECT_EQ(sim.hover->position_W_m, Vec3(0, 0, 2));
  EXPECT_FALSE(sim.trajectory.has_value());
  ASSERT_EQ(sim.scenarios.size(), 2u);
  const Scenario& s = sim.scenarios[0];
  EXPECT_EQ(s.name, "windy");
  EXPECT_EQ(s.controller_rate_hz, 250.0);
  EXPECT_EQ(s.physics_rate_hz, 1000.0);  // default kept
  EXPECT_EQ(s.wind.turbulence.intensity_m_s, Vec3(0.5, 0.5, 0.2));
  ASSERT_EQ(s.wind.gusts.size(), 1u);
  EXPECT_EQ(s.wind.gusts[0].amplitude_W_m_s, Vec3(0, 2, 0));
  EXPECT_EQ(s.mismatch.mass_scale, 1.2);
  EXPECT_EQ(s.sensors.position.latency_s, 0.02);
  EXPECT_EQ(s.sensors.gyro.bias_B_rad_s, Vec3(0.01, 0, 0));
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(sim.scenarios[1].name, "calm");
  EXPECT_EQ(sim.scenarios[1].duration_s, 0.0);
  // What the writer prints reads back to the same section.
  const Config again = loadConfigString(configToYaml(config), "again.yaml");
  EXPECT_EQ(again.simulation.scenarios[0].wind.gusts[0].start_s, 1.0);
  EXPECT_EQ(again.simulation.scenarios[0].sensors.position.noise_sigma_m, 0.002);
}

/// The error message of loading kGood with `from` replaced by `to` ("" if it loads).
std::string errorAfter(const std::string& from, const std::string& to) {
  std::string text = kGood;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    loadConfigString(text, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expectError(const std::string& message, const std::string& key, int line) {
  SCOPED_TRACE(key);
  EXPECT_NE(message.find(key), std::string::npos) << message;
  EXPECT_NE(message.find("bad.yaml:" + std::to_string(line)), std::string::npos) << message;
}

TEST(SimConfig, BadScenarioConfigsNameKeyFileAndLine) {
  expectError(errorAfter("controller_rate: 250", "controller_rate: 300"),
              "simulation.scenarios[0].controller_rate", 8);
  expectError(errorAfter("controller_rate: 250", "controller_rate: -1"),
              "simulation.scenarios[0].controller_rate", 8);
  expectError(errorAfter("duration: 3", "durations: 3"), "simulation.scenarios[0].durations", 7);
  expectError(errorAfter("length_scale: 20", "length_scale: 0"),
              "simulation.scenarios[0].wind.turbulence.length_scale", 11);
  expectError(errorAfter("duration: 0.5", "duration: .nan"),
              "simulation.scenarios[0].wind.gusts[0].duration", 13);
  expectError(errorAfter("mass_scale: 1.2", "mass_scale: 0"),
              "simulation.scenarios[0].mismatch.mass_scale", 14);
  expectError(errorAfter("latency: 0.02", "latency: 3"),
              "simulation.scenarios[0].sensors.position.latency", 16);
  expectError(errorAfter("gyro: {noise", "gyro: {rate: 5000, noise"),
              "simulation.scenarios[0].sensors.gyro.rate", 17);
  expectError(errorAfter("seed: 42", "seed: many"), "simulation.scenarios[0].seed", 18);
  expectError(errorAfter("name: calm", "name: windy"), "simulation.scenarios[1].name", 20);
  expectError(errorAfter("name: calm", "name: a/b"), "simulation.scenarios[1].name", 20);
  expectError(errorAfter("- name: calm", "- duration: 1"), "simulation.scenarios[1].name", 20);
  expectError(errorAfter("[se3]", "[se3, lqr]"), "simulation.controllers[1]", 3);
  expectError(errorAfter("[se3]", "[se3, se3]"), "simulation.controllers[1]", 3);
  expectError(errorAfter("[se3]", "[]"), "simulation.controllers", 3);
  expectError(errorAfter("  hover:", "  trajectory: t.yaml\n  hover:"), "simulation.hover", 5);
  expectError(errorAfter("  hover:", "  figure_eight: {period: 4}\n  hover:"),
              "simulation.figure_eight", 4);
  expectError(errorAfter("  hover: {position: [0, 0, 2], yaw: 0.5, duration: 4}",
                         "  figure_eight: {amplitude: [2, 1, 1]}"),
              "simulation.figure_eight.amplitude", 4);
}

TEST(SimConfig, DefaultsAreValid) {
  EXPECT_NO_THROW(validateConfig(Config{}));
  EXPECT_NO_THROW(loadConfigString(defaultConfigYaml(), "defaults.yaml"));
}

}  // namespace
}  // namespace flemc
