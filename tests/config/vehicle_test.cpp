// The vehicle section: presets (numbers checked against their published sources), preset
// lookup and overrides, every class of bad input with its key path and line, vehicle files.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "support/config_test_util.hpp"
#include "flemc/config/config.hpp"
#include "flemc/config/vehicle.hpp"

namespace flemc {
namespace {

using testing::expectConfigError;
using testing::TempFolder;

const std::filesystem::path kDataDir = std::filesystem::path(FLEMC_SOURCE_DIR) / "data";
const std::filesystem::path kVehiclesDir = kDataDir / "vehicles";

// Preset values are written with 8 significant digits where they were converted (rpm -> rad/s).
constexpr double kConvertedRelTolerance = 1e-7;
// Derived figures in presets (drag, max speed) are written with 4-5 significant digits.
constexpr double kRoundedRelTolerance = 5e-4;
// Vehicle::hoverRotorSpeed and hoverSpeed() below evaluate one formula: only rounding differs.
constexpr double kSameFormulaRelTolerance = 1e-12;
// cf2x.urdf states arm = 0.0397 m but places props at (+-0.028, +-0.028): 0.0396 m.
constexpr double kCrazyflieArmRoundingM = 2e-4;
// Thrust-to-weight of flying quadrotors: enough to climb and manoeuvre, below racing quads.
constexpr double kMinThrustToWeight = 1.5;
constexpr double kMaxThrustToWeight = 5.0;

ConfigLoadOptions sourceTreeOptions() {
  ConfigLoadOptions options;
  options.data_dirs = {kDataDir};
  return options;
}

Config load(const std::string& text, const std::string& name = "test.yaml") {
  return loadConfigString(text, name, sourceTreeOptions());
}

Vehicle preset(const std::string& name) { return load("vehicle: " + name + "\n").vehicle; }

void expectError(const std::string& text, const std::string& key, int line,
                 const std::string& fragment = "") {
  expectConfigError([&] { load(text); }, key, line, "test.yaml", fragment);
}

/// Rotor speed at which 4 k_f Omega^2 = m g, computed here independently of Vehicle.
double hoverSpeed(double mass_kg, double k_f) { return std::sqrt(mass_kg * 9.81 / (4.0 * k_f)); }

void expectPlausible(const Vehicle& v) {
  SCOPED_TRACE(v.name);
  EXPECT_NO_THROW(validateVehicle(v));
  const double hover = v.hoverRotorSpeed();
  EXPECT_NEAR(hover, hoverSpeed(v.mass_kg, v.thrust_coefficient), kSameFormulaRelTolerance * hover);
  EXPECT_GT(hover, v.rotor_speed_min_rad_s);
  EXPECT_LT(hover, v.rotor_speed_max_rad_s);
  EXPECT_GT(v.zetaMax(), kMinThrustToWeight * kGravity);
  EXPECT_LT(v.zetaMax(), kMaxThrustToWeight * kGravity);
  EXPECT_LT(v.zetaMin(), kGravity);
  const Vec3 tau = v.torqueLimits();
  for (int axis = 0; axis < 3; ++axis) EXPECT_GT(tau[axis], 0.0);
  // The mixer can realise any thrust/torque: allocation matrix well conditioned.
  EXPECT_GT(std::abs(v.allocationMatrix().determinant()), 0.0);
}

TEST(VehiclePresets, CrazyflieMatchesGymPybulletDrones) {
  const Vehicle v = preset("crazyflie");
  expectPlausible(v);
  EXPECT_EQ(v.name, "crazyflie");
  EXPECT_EQ(v.mass_kg, 0.027);
  EXPECT_EQ(v.inertia_kgm2, Mat3(Vec3(1.4e-5, 1.4e-5, 2.17e-5).asDiagonal()));
  const double rpm_to_rad_s = 2.0 * std::numbers::pi / 60.0;
  const double k_f = 3.16e-10 / (rpm_to_rad_s * rpm_to_rad_s);  // cf2x.urdf kf [N/rpm^2]
  const double k_m = 7.94e-12 / (rpm_to_rad_s * rpm_to_rad_s);  // cf2x.urdf km
  EXPECT_NEAR(v.thrust_coefficient, k_f, kConvertedRelTolerance * k_f);
  EXPECT_NEAR(v.drag_torque_coefficient, k_m, kConvertedRelTolerance * k_m);
  // gym-pybullet-drones: MAX_RPM = sqrt(thrust2weight * m * 9.8 / (4 kf)) = 21702 rpm.
  const double max_rpm = std::sqrt(2.25 * 0.027 * 9.8 / (4.0 * 3.16e-10));
  EXPECT_NEAR(v.rotor_speed_max_rad_s, max_rpm * rpm_to_rad_s,
              kRoundedRelTolerance * v.rotor_speed_max_rad_s);
  // Arm length of the urdf (0.0397 m) within the rounding of its prop positions (0.028 m).
  for (const auto& r : v.rotors) EXPECT_NEAR(r.position_B.norm(), 0.0397, kCrazyflieArmRoundingM);
  // Drag linearised at hover: D = coeff * 4 * Omega_hover / m.
  const double hover = hoverSpeed(0.027, v.thrust_coefficient);
  const double d_xy = 9.1785e-7 * 4 * hover / 0.027;
  const double d_z = 10.311e-7 * 4 * hover / 0.027;
  EXPECT_NEAR(v.rotor_drag_per_s(0, 0), d_xy, kRoundedRelTolerance * d_xy);
  EXPECT_NEAR(v.rotor_drag_per_s(2, 2), d_z, kRoundedRelTolerance * d_z);
  // Firmware motor order: M1 front-right ccw, then rear-right, rear-left, front-left.
  EXPECT_EQ(v.rotors[0].position_B, Vec3(0.028, -0.028, 0.0));
  EXPECT_EQ(v.rotors[0].spin, SpinDirection::kCounterClockwise);
  EXPECT_EQ(v.rotors[1].spin, SpinDirection::kClockwise);
}

TEST(VehiclePresets, HummingbirdMatchesRotorS) {
  const Vehicle v = preset("hummingbird");
  expectPlausible(v);
  EXPECT_EQ(v.mass_kg, 0.68);
  EXPECT_EQ(v.inertia_kgm2, Mat3(Vec3(0.007, 0.007, 0.012).asDiagonal()));
  EXPECT_EQ(v.rotors, makeRotorLayout(RotorLayout::kPlus, 0.17));
  EXPECT_EQ(v.thrust_coefficient, 8.54858e-6);
  EXPECT_DOUBLE_EQ(v.drag_torque_coefficient, 0.016 * 8.54858e-6);
  EXPECT_EQ(v.rotor_speed_max_rad_s, 838.0);
  EXPECT_EQ(v.motor_time_constant_up_s, 0.0125);
  EXPECT_EQ(v.motor_time_constant_down_s, 0.025);
  const double d_xy = 4.0 * hoverSpeed(0.68, 8.54858e-6) * 8.06428e-5 / 0.68;
  EXPECT_NEAR(v.rotor_drag_per_s(0, 0), d_xy, kRoundedRelTolerance * d_xy);
  EXPECT_EQ(v.rotor_drag_per_s(2, 2), 0.0);
  // RotorS spins: front and back cw, left and right ccw.
  for (const auto& r : v.rotors) {
    const bool on_x_axis = std::abs(r.position_B.x()) > std::abs(r.position_B.y());
    EXPECT_EQ(r.spin, on_x_axis ? SpinDirection::kClockwise : SpinDirection::kCounterClockwise);
  }
}

TEST(VehiclePresets, IrisMatchesPx4Sitl) {
  const Vehicle v = preset("iris");
  expectPlausible(v);
  EXPECT_EQ(v.mass_kg, 1.5);
  EXPECT_EQ(v.inertia_kgm2, Mat3(Vec3(0.029125, 0.029125, 0.055225).asDiagonal()));
  EXPECT_EQ(v.rotors[0].position_B, Vec3(0.13, -0.22, 0.023));
  EXPECT_EQ(v.rotors[1].position_B, Vec3(-0.13, 0.20, 0.023));
  EXPECT_EQ(v.rotors[2].spin, SpinDirection::kClockwise);
  EXPECT_EQ(v.thrust_coefficient, 5.84e-6);
  EXPECT_DOUBLE_EQ(v.drag_torque_coefficient, 0.06 * 5.84e-6);
  EXPECT_EQ(v.rotor_speed_max_rad_s, 1100.0);
  const double d_xy = 4.0 * hoverSpeed(1.5, 5.84e-6) * 1.75e-4 / 1.5;
  EXPECT_NEAR(v.rotor_drag_per_s(1, 1), d_xy, kRoundedRelTolerance * d_xy);
  // PX4 quad-x spins: front-right and back-left ccw.
  EXPECT_EQ(v.rotors[0].spin, SpinDirection::kCounterClockwise);
  EXPECT_EQ(v.rotors[1].spin, SpinDirection::kCounterClockwise);
}

TEST(VehiclePresets, YawTorqueSignFollowsSpin) {
  // Speeding up the cw rotors must yaw the body positively (reaction torque opposes spin).
  for (const std::string name : {"crazyflie", "hummingbird", "iris"}) {
    const Vehicle v = preset(name);
    const Mat4 M = v.allocationMatrix();
    for (int i = 0; i < kNumRotors; ++i) {
      EXPECT_EQ(M(3, i) > 0.0, v.rotors[i].spin == SpinDirection::kClockwise) << name << " " << i;
    }
  }
}

TEST(VehiclePresets, DefaultVehicleIsTheHummingbirdGeometry) {
  const Vehicle defaults;
  const Vehicle hb = preset("hummingbird");
  EXPECT_EQ(defaults.rotors, hb.rotors);
  EXPECT_EQ(defaults.mass_kg, hb.mass_kg);
  EXPECT_NO_THROW(validateVehicle(defaults));
}

TEST(VehicleSection, FullDefinitionWithLayoutOrRotors) {
  const Config a = load(R"(vehicle:
  name: quad
  mass: 1.0
  inertia: [0.01, 0.01, 0.018]
  layout: x
  arm_length: 0.2
  thrust_coefficient: 1.0e-5
  drag_torque_coefficient: 2.0e-7
  rotor_speed_max: 1000
)");
  EXPECT_EQ(a.vehicle.rotors, makeRotorLayout(RotorLayout::kX, 0.2));
  EXPECT_EQ(a.vehicle.rotor_speed_min_rad_s, 0.0);
  EXPECT_EQ(a.vehicle.motor_time_constant_up_s, 0.0);
  EXPECT_EQ(a.vehicle.rotor_drag_per_s, Mat3::Zero());

  const Config b = load(R"(vehicle:
  name: quad
  mass: 1.0
  inertia: [[0.01, 0.001, 0], [0.001, 0.01, 0], [0, 0, 0.018]]
  rotors:
    - {position: [0.1, -0.1, 0], spin: ccw}
    - {position: [-0.1, 0.1, 0], spin: ccw}
    - {position: [0.1, 0.1, 0], spin: cw}
    - {position: [-0.1, -0.1, 0], spin: cw}
  thrust_coefficient: 1.0e-5
  moment_constant: 0.02
  rotor_speed_min: 100
  rotor_speed_max: 1000
  rotor_drag: [[0.3, 0.01, 0], [0.01, 0.3, 0], [0, 0, 0.1]]
)");
  EXPECT_EQ(b.vehicle.rotors[3].position_B, Vec3(-0.1, -0.1, 0.0));
  EXPECT_EQ(b.vehicle.inertia_kgm2(0, 1), 0.001);
  EXPECT_DOUBLE_EQ(b.vehicle.drag_torque_coefficient, 0.02 * 1.0e-5);
  EXPECT_EQ(b.vehicle.rotor_drag_per_s(1, 0), 0.01);
}

TEST(VehicleSection, PresetOverrides) {
  const Vehicle iris = preset("iris");
  const Config c = load("vehicle: {preset: iris, mass: 1.6, name: heavy iris}\n");
  Vehicle expected = iris;
  expected.mass_kg = 1.6;
  expected.name = "heavy iris";
  EXPECT_EQ(c.vehicle, expected);

  // An override of one alternative replaces the preset's other one.
  const Config layout = load("vehicle:\n  preset: iris\n  layout: x\n  arm_length: 0.25\n");
  EXPECT_EQ(layout.vehicle.rotors, makeRotorLayout(RotorLayout::kX, 0.25));
  const Config km = load("vehicle:\n  preset: hummingbird\n  drag_torque_coefficient: 2e-7\n");
  EXPECT_EQ(km.vehicle.drag_torque_coefficient, 2e-7);
  const Config mc = load("vehicle:\n  preset: crazyflie\n  moment_constant: 0.005\n");
  EXPECT_DOUBLE_EQ(mc.vehicle.drag_torque_coefficient, 0.005 * mc.vehicle.thrust_coefficient);
  const Config rotors = load(R"(vehicle:
  preset: hummingbird
  rotors:
    - {position: [0.17, 0, 0], spin: cw}
    - {position: [0, 0.17, 0], spin: ccw}
    - {position: [-0.17, 0, 0], spin: cw}
    - {position: [0, -0.17, 0], spin: ccw}
)");
  EXPECT_EQ(rotors.vehicle.rotors[1].position_B, Vec3(0.0, 0.17, 0.0));
}

// A vehicle known by its commands: the curve's thrust at full command is the top of the speed
// box, the lowest command its bottom, and the yaw drag follows as a ratio.
TEST(VehicleThrustCurve, FullDefinitionGivesTheEquivalentRotorModel) {
  const Config c = load(R"(vehicle:
  name: pwm quad
  mass: 1.0
  inertia: [0.01, 0.01, 0.018]
  layout: x
  arm_length: 0.2
  thrust_curve: {coefficients: [0.1, 1.0, 6.0, 0.5], command_min: 0.1}
  moment_constant: 0.016
  rotor_speed_max: 1000
  motor_time_constant_up: 0.03
  motor_time_constant_down: 0.03
)");
  const Vehicle& v = c.vehicle;
  ASSERT_TRUE(v.thrust_curve.has_value());
  const double full_N = 0.1 + 1.0 + 6.0 + 0.5;
  const double low_N = 0.1 + 1.0 * 0.1 + 6.0 * 0.01 + 0.5 * 0.001;
  // One division and one square root apart from the closed forms: rounding only.
  constexpr double kRoundingRel = 1e-14;
  EXPECT_NEAR(v.thrust_coefficient, full_N / 1.0e6, kRoundingRel * v.thrust_coefficient);
  EXPECT_NEAR(v.rotor_speed_min_rad_s, 1000.0 * std::sqrt(low_N / full_N), 1e-10);
  EXPECT_EQ(v.rotor_speed_max_rad_s, 1000.0);
  EXPECT_DOUBLE_EQ(v.drag_torque_coefficient, 0.016 * v.thrust_coefficient);
  EXPECT_NEAR(v.zetaMax(), 4.0 * full_N / v.mass_kg, kRoundingRel * v.zetaMax());
  EXPECT_NEAR(v.zetaMin(), 4.0 * low_N / v.mass_kg, 1e-12);

  // Written back as given, and read back bit for bit.
  TempFolder dir;
  const std::string yaml = vehicleToYaml(v);
  EXPECT_NE(yaml.find("\nthrust_curve:"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("\nthrust_coefficient:"), std::string::npos) << yaml;
  EXPECT_EQ(loadVehicleFile(dir.write("pwm.yaml", yaml), sourceTreeOptions()), v);

  // A copy whose k_f no longer is the curve's (a scaled truth) is written as k_f.
  Vehicle scaled = v;
  scaled.thrust_coefficient *= 1.1;
  const std::string scaled_yaml = vehicleToYaml(scaled);
  EXPECT_EQ(scaled_yaml.find("\nthrust_curve:"), std::string::npos) << scaled_yaml;
  Vehicle expected = scaled;
  expected.thrust_curve.reset();
  EXPECT_EQ(loadVehicleFile(dir.write("scaled.yaml", scaled_yaml), sourceTreeOptions()), expected);
}

TEST(VehicleThrustCurve, OnAPresetItReplacesTheSpeedModelAndKeepsTheTorquePerThrust) {
  const Vehicle cf = preset("crazyflie");
  const Config c = load(
      "vehicle: {preset: crazyflie, thrust_curve: {coefficients: [0, 0.02, 0.13, 0], "
      "command_min: 0.05}}\n");
  const Vehicle& v = c.vehicle;
  ASSERT_TRUE(v.thrust_curve.has_value());
  EXPECT_EQ(v.rotor_speed_max_rad_s, cf.rotor_speed_max_rad_s);
  EXPECT_NEAR(v.thrust_coefficient * v.rotor_speed_max_rad_s * v.rotor_speed_max_rad_s, 0.15,
              1e-15);
  // The preset's k_m / k_f carries over: torque per thrust is the propeller's.
  EXPECT_NEAR(v.drag_torque_coefficient / v.thrust_coefficient,
              cf.drag_torque_coefficient / cf.thrust_coefficient,
              1e-12 * cf.drag_torque_coefficient / cf.thrust_coefficient);
  EXPECT_EQ(v.motor_time_constant_up_s, cf.motor_time_constant_up_s);
  EXPECT_GT(v.rotor_speed_min_rad_s, 0.0);
  // And a thrust_coefficient override on a curve vehicle file drops the curve.
  TempFolder dir;
  dir.write("pwm_cf.yaml", vehicleToYaml(v));
  const Config back =
      loadConfigString("vehicle: {preset: pwm_cf.yaml, thrust_coefficient: 3e-8}\n",
                       (dir.path() / "c.yaml").string(), sourceTreeOptions());
  EXPECT_FALSE(back.vehicle.thrust_curve.has_value());
  EXPECT_EQ(back.vehicle.thrust_coefficient, 3e-8);
}

TEST(VehicleThrustCurve, EachBadCurveIsRefusedNamingTheKey) {
  const std::string base = "vehicle:\n  preset: crazyflie\n  thrust_curve:\n";
  expectError(base + "    coefficients: [0, 0.1, 0.1]\n", "vehicle.thrust_curve.coefficients", 4,
              "exactly 4 entries");
  expectError(base + "    coefficients: [0, 0.3, -0.2, 0]\n", "vehicle.thrust_curve.coefficients",
              4, "must rise with the command");
  expectError(base + "    coefficients: [-0.01, 0.0, 0.15, 0]\n    command_min: 0.1\n",
              "vehicle.thrust_curve.coefficients", 4, "cannot pull down");
  expectError(base + "    coefficients: [0, 0, 0, 0]\n", "vehicle.thrust_curve.coefficients", 4,
              "at full command is 0 N");
  expectError(base + "    coefficients: [0, 0, 0.15, 0]\n    command_min: 1\n",
              "vehicle.thrust_curve.command_min", 5, "below the full command");
  // Too weak to lift 27 g: 4 x 0.05 N.
  // A rule between the curve and other keys names the curve's mapping (line 4).
  expectError(base + "    coefficients: [0, 0, 0.05, 0]\n", "vehicle.thrust_curve", 4,
              "cannot lift itself");
  expectError(base + "    coefficients: [0, 0, 0.15, 0]\n  thrust_coefficient: 3e-8\n",
              "vehicle.thrust_curve", 4, "not both");
  expectError(base + "    coefficients: [0, 0, 0.15, 0]\n  rotor_speed_min: 100\n",
              "vehicle.rotor_speed_min", 5, "command_min");
  expectError(base + "    coefficients: [0, 0, 0.15, 0]\n  drag_torque_coefficient: 7e-10\n",
              "vehicle.drag_torque_coefficient", 5, "moment_constant");
}

TEST(VehicleSection, PresetLookupBesideTheConfigThenInTheDataFolder) {
  TempFolder dir;
  dir.write("mine.yaml", "preset: hummingbird\nname: mine\n");
  dir.write("sub/other.yaml", "preset: ../mine.yaml\nmass: 0.7\n");
  dir.write("iris.yaml", "preset: crazyflie\nname: local iris\n");  // shadows the data preset
  const auto a = loadConfigFile(dir.write("a.yaml", "vehicle: mine\n"), sourceTreeOptions());
  EXPECT_EQ(a.vehicle.name, "mine");
  const auto b = loadConfigFile(dir.write("b.yaml", "vehicle: sub/other.yaml\n"), sourceTreeOptions());
  EXPECT_EQ(b.vehicle.name, "mine");
  EXPECT_EQ(b.vehicle.mass_kg, 0.7);
  const auto c = loadConfigFile(dir.write("c.yaml", "vehicle: iris\n"), sourceTreeOptions());
  EXPECT_EQ(c.vehicle.name, "local iris");
  const auto d = loadConfigFile(dir.write("d.yaml", "vehicle: crazyflie.yaml\n"), sourceTreeOptions());
  EXPECT_EQ(d.vehicle.name, "crazyflie");
  // A string config resolves relative paths against base_dir.
  ConfigLoadOptions options = sourceTreeOptions();
  options.base_dir = dir.path();
  EXPECT_EQ(loadConfigString("vehicle: sub/other\n", "<text>", options).vehicle.mass_kg, 0.7);
}

TEST(VehicleSection, UnknownPresetListsTheAvailableOnes) {
  expectError("vehicle: irsi\n", "vehicle", 1, "available presets: crazyflie, hummingbird, iris");
  expectError("vehicle: irsi\n", "vehicle", 1, "did you mean 'iris'?");
  expectError("vehicle:\n  preset: nothing_like_it\n  mass: 1\n", "vehicle.preset", 2, "no preset");
  expectError("vehicle:\n  preset: [iris]\n", "vehicle.preset", 2, "expected a string");
}

TEST(VehicleSection, PresetCycleIsAnError) {
  TempFolder dir;
  dir.write("a.yaml", "preset: b\n");
  dir.write("b.yaml", "preset: a\n");
  expectConfigError(
      [&] { loadConfigFile(dir.write("config.yaml", "vehicle: a\n"), sourceTreeOptions()); },
      "vehicle.preset", 1, "b.yaml", "preset cycle");
}

TEST(VehicleSection, AConfigNamedLikeAPresetLoadsThePreset) {
  // "vehicle: iris" inside iris.yaml is the iris preset, not the config itself.
  TempFolder dir;
  const Config c = loadConfigFile(dir.write("iris.yaml", "vehicle: iris\n"), sourceTreeOptions());
  EXPECT_EQ(c.vehicle.name, "iris");
}

TEST(VehicleSection, ErrorInsideAPresetNamesThePresetFile) {
  TempFolder dir;
  dir.write("broken.yaml", "preset: iris\n\nmass: -3\n");
  expectConfigError(
      [&] { loadConfigFile(dir.write("config.yaml", "vehicle: broken\n"), sourceTreeOptions()); },
      "vehicle.mass", 3, "broken.yaml", "must be > 0");
}

TEST(VehicleSection, EachClassOfBadInput) {
  // unknown key
  expectError("vehicle:\n  preset: iris\n  mas: 1.6\n", "vehicle.mas", 3, "did you mean 'mass'?");
  // wrong type
  expectError("vehicle:\n  preset: iris\n  mass: heavy\n", "vehicle.mass", 3, "expected a number");
  expectError("vehicle:\n  preset: iris\n  layout: h\n", "vehicle.layout", 3, "x | plus");
  expectError("vehicle: 3\n", "vehicle", 1, "no preset '3'");
  expectError("vehicle: [iris]\n", "vehicle", 1, "expected a mapping of keys or the name of a preset");
  // NaN and infinity
  expectError("vehicle:\n  preset: iris\n  mass: .nan\n", "vehicle.mass", 3, "must be finite");
  expectError("vehicle:\n  preset: iris\n  rotor_speed_max: .inf\n", "vehicle.rotor_speed_max", 3,
              "must be finite");
  expectError("vehicle:\n  preset: iris\n  inertia:\n    - [0.03, 0, 0]\n    - [0, nan, 0]\n"
              "    - [0, 0, 0.05]\n",
              "vehicle.inertia[1][1]", 5, "must be finite");
  // negative values
  expectError("vehicle:\n  preset: iris\n  mass: -1.5\n", "vehicle.mass", 3, "must be > 0, got -1.5");
  expectError("vehicle:\n  preset: iris\n  motor_time_constant_up: -0.01\n",
              "vehicle.motor_time_constant_up", 3, ">= 0");
  expectError("vehicle:\n  preset: iris\n  thrust_coefficient: 0\n", "vehicle.thrust_coefficient",
              3, "> 0");
  // missing required key (a full definition without a preset)
  expectError("vehicle:\n  name: x\n  inertia: [1, 1, 1]\n", "vehicle.mass", 2,
              "missing required key 'mass'");
  expectError(R"(vehicle:
  mass: 1
  inertia: [0.01, 0.01, 0.018]
  layout: x
  arm_length: 0.2
  drag_torque_coefficient: 2e-7
  rotor_speed_max: 1000
)",
              "vehicle", 2, "missing rotor thrust: give thrust_coefficient");
  expectError("vehicle:\n  preset: iris\n  rotors:\n    - {position: [0.1, 0, 0]}\n",
              "vehicle.rotors[0].spin", 4, "missing required key 'spin'");
  // reversed min / max
  expectError("vehicle:\n  preset: iris\n  rotor_speed_min: 1200\n", "vehicle.rotor_speed_min", 3,
              "must be greater than rotor_speed_min");
  expectError("vehicle:\n  preset: iris\n  rotor_speed_max: 50\n  rotor_speed_min: 100\n",
              "vehicle.rotor_speed_max", 3, "must be greater than rotor_speed_min");
  // non-SPD and non-physical inertia
  expectError("vehicle:\n  preset: iris\n  inertia: [0.03, -0.03, 0.05]\n", "vehicle.inertia", 3,
              "positive definite");
  expectError("vehicle:\n  preset: iris\n  inertia: [[0.03, 0.01, 0], [0, 0.03, 0], [0, 0, 0.05]]\n",
              "vehicle.inertia[1][0]", 3, "symmetric");
  expectError("vehicle:\n  preset: iris\n  inertia: [0.01, 0.01, 0.05]\n", "vehicle.inertia", 3,
              "J1 + J2 >= J3");
  // non-dissipative drag
  expectError("vehicle:\n  preset: iris\n  rotor_drag: [0.3, -0.1, 0]\n", "vehicle.rotor_drag", 3,
              "semidefinite");
}

TEST(VehicleSection, GeometryAndAllocationRules) {
  expectError("vehicle:\n  preset: iris\n  layout: x\n", "vehicle.layout", 3, "needs arm_length");
  expectError("vehicle:\n  preset: iris\n  arm_length: 0.2\n", "vehicle.arm_length", 3,
              "needs layout");
  expectError(R"(vehicle:
  preset: iris
  layout: x
  arm_length: 0.2
  rotors:
    - {position: [0.1, 0, 0], spin: cw}
    - {position: [0, 0.1, 0], spin: ccw}
    - {position: [-0.1, 0, 0], spin: cw}
    - {position: [0, -0.1, 0], spin: ccw}
)",
              "vehicle.layout", 3, "not both");
  expectError("vehicle:\n  preset: iris\n  rotors: []\n", "vehicle.rotors", 3, "exactly 4");
  expectError("vehicle:\n  preset: iris\n  drag_torque_coefficient: 1e-7\n  moment_constant: 0.01\n",
              "vehicle.moment_constant", 4, "not both");
  expectError(R"(vehicle:
  preset: iris
  rotors:
    - {position: [0.1, 0.1, 0], spin: cw}
    - {position: [0.1, 0.1, 0], spin: ccw}
    - {position: [0.1, 0.1, 0], spin: cw}
    - {position: [0.1, 0.1, 0], spin: ccw}
)",
              "vehicle.rotors", 4, "same position");
  // All spins alike: thrust and yaw rows are proportional, the mixer cannot yaw.
  expectError(R"(vehicle:
  preset: iris
  rotors:
    - {position: [0.1, 0, 0], spin: cw}
    - {position: [0, 0.1, 0], spin: cw}
    - {position: [-0.1, 0, 0], spin: cw}
    - {position: [0, -0.1, 0], spin: cw}
)",
              "vehicle.rotors", 4, "allocation matrix singular");
  // All rotors on the x axis: no roll torque.
  expectError(R"(vehicle:
  preset: iris
  rotors:
    - {position: [0.1, 0, 0], spin: cw}
    - {position: [0.2, 0, 0], spin: ccw}
    - {position: [-0.1, 0, 0], spin: cw}
    - {position: [-0.2, 0, 0], spin: ccw}
)",
              "vehicle.rotors", 4, "allocation matrix singular");
  expectError("vehicle:\n  preset: iris\n  mass: 10\n", "vehicle.mass", 3, "cannot lift itself");
  expectError("vehicle:\n  preset: iris\n  rotor_speed_min: 900\n", "vehicle.rotor_speed_min", 3,
              "cannot descend");
  expectError(R"(vehicle:
  mass: 1
  inertia: [0.01, 0.01, 0.018]
  thrust_coefficient: 1e-5
  moment_constant: 0.02
  rotor_speed_max: 1000
)",
              "vehicle", 2, "missing rotor geometry");
}

TEST(VehicleFiles, WriteAndReadBackEveryPreset) {
  TempFolder dir;
  for (const std::string name : {"crazyflie", "hummingbird", "iris"}) {
    const Vehicle v = preset(name);
    const auto file = dir.write(name + "_out.yaml", vehicleToYaml(v, "written by a test"));
    EXPECT_EQ(loadVehicleFile(file, sourceTreeOptions()), v) << name;
  }
  // A vehicle no layout reproduces is written as an explicit rotors list.
  Vehicle odd = preset("hummingbird");
  odd.rotors[0].position_B.z() = 0.01;
  odd.inertia_kgm2(0, 1) = odd.inertia_kgm2(1, 0) = 1e-4;
  const std::string yaml = vehicleToYaml(odd);
  EXPECT_NE(yaml.find("rotors:"), std::string::npos);
  EXPECT_EQ(loadVehicleFile(dir.write("odd.yaml", yaml), sourceTreeOptions()), odd);
}

TEST(VehicleFiles, ValidateVehicleBuiltInCode) {
  Vehicle v;
  v.rotor_speed_max_rad_s = 100.0;
  expectConfigError([&] { validateVehicle(v); }, "vehicle.rotor_speed_max", 0, "", "cannot lift");
  v = Vehicle{};
  v.mass_kg = std::nan("");
  expectConfigError([&] { validateVehicle(v); }, "vehicle.mass", 0, "", "finite");
  v = Vehicle{};
  v.rotors = {};
  expectConfigError([&] { validateVehicle(v); }, "vehicle.rotors", 0, "", "same position");
}

// Vehicles no rotor can fly: every derived limit must be a finite, physical number, and the
// inertia must suit the vehicle's size, so that what passes here can be planned and flown.
TEST(VehicleSection, DerivedLimitsMustBeFiniteAndTheInertiaNotDegenerate) {
  // rotor_speed_max 1e300: thrust k_f Omega^2 overflows.
  expectError("vehicle: {preset: iris, rotor_speed_max: 1e300}\n", "vehicle.rotor_speed_max", 1,
              "not finite");
  // mass 5e-324 (the smallest double): thrust / mass overflows.
  expectError("vehicle: {preset: iris, mass: 5e-324}\n", "vehicle.mass", 1, "");
  // arm_length 1e308: the torque limits overflow (and the inertia is tiny for such a size).
  expectError("vehicle: {preset: hummingbird, arm_length: 1e308}\n", "vehicle.arm_length", 1,
              "radius of gyration");
  // 1e-300: a body that would spin up faster than any step; 1e308: refused for its size, not
  // for a NaN eigenvalue.
  expectError("vehicle: {preset: iris, inertia: [1e-300, 1e-300, 1e-300]}\n", "vehicle.inertia",
              1, "radius of gyration");
  expectError("vehicle: {preset: iris, inertia: [1e308, 1e308, 1e308]}\n", "vehicle.inertia", 1,
              "radius of gyration");
  try {
    load("vehicle: {preset: iris, inertia: [1e308, 1e308, 1e308]}\n");
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find("nan"), std::string::npos) << e.what();
  }
  // Every preset sits well inside the gyration band (about half its arm).
  for (const char* name : {"crazyflie", "hummingbird", "iris"}) {
    const Vehicle v = preset(name);
    const double arm = v.rotors[0].position_B.norm();
    for (int i = 0; i < 3; ++i) {
      const double gyration = std::sqrt(v.inertia_kgm2(i, i) / v.mass_kg);
      EXPECT_GT(gyration, 0.1 * arm) << name;
      EXPECT_LT(gyration, 10.0 * arm) << name;
    }
  }
}

}  // namespace
}  // namespace flemc
