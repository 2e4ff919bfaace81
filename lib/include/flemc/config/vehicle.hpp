#pragma once
// The `vehicle:` configuration section and vehicle files (presets in data/vehicles/, the
// vehicle.yaml that identify writes). A section is one of
//   vehicle: crazyflie                      # a preset by bare name (data/vehicles/crazyflie.yaml)
//   vehicle: my_quad.yaml                   # a vehicle file, relative to the config's folder
//   vehicle: {preset: iris, mass: 1.6}      # a preset with some keys overridden
//   vehicle: {name: ..., mass: ..., ...}    # a full definition (keys of VehicleSpec below)
// Geometry is either `layout` (x | plus) + `arm_length`, or an explicit `rotors` list; the yaw
// drag is either `drag_torque_coefficient` (k_m) or `moment_constant` (k_m / k_f); the rotor
// thrust is either `thrust_coefficient` (k_f, rotor speeds known) or a `thrust_curve` of the
// normalised command (model/thrust_curve.hpp; yaw drag then as moment_constant). An override of
// one alternative on top of a preset replaces the preset's other alternative.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/model/vehicle.hpp"
#include "flemc/schema/fields.hpp"
#include "flemc/schema/reader.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

template <>
struct EnumNames<RotorLayout> {
  static constexpr std::array<std::pair<RotorLayout, std::string_view>, 2> kNames{
      {{RotorLayout::kX, "x"}, {RotorLayout::kPlus, "plus"}}};
};

template <>
struct EnumNames<SpinDirection> {
  static constexpr std::array<std::pair<SpinDirection, std::string_view>, 2> kNames{
      {{SpinDirection::kCounterClockwise, "ccw"}, {SpinDirection::kClockwise, "cw"}}};
};

struct RotorSpec {
  Vec3 position_m = Vec3::Zero();
  SpinDirection spin = SpinDirection::kCounterClockwise;

  template <class V>
  void visit(V& v) {
    v.field("position", position_m,
            "rotor hub in B from the centre of mass [m] (x forward, y left, z up)", Required{});
    v.field("spin", spin, "spin seen from above", Required{});
  }
};

/// Rotor thrust of the normalised command, for vehicles known by their commands (PWM, throttle).
struct ThrustCurveSpec {
  std::vector<double> coefficients_N;
  double command_min = 0.0;

  template <class V>
  void visit(V& v) {
    v.field("coefficients", coefficients_N,
            "[c0, c1, c2, c3]: thrust of one rotor [N] = c0 + c1 u + c2 u^2 + c3 u^3 at the "
            "normalised command u (0..1)",
            ExactSize{kThrustCurveTerms}, Required{});
    v.field("command_min", command_min, "lowest command in flight [-], below 1", NonNegative{});
  }
  /// The curve lifts at full command, is not negative at command_min and rises over
  /// [command_min, 1].
  void check(const CheckContext& c) const;
  ThrustCurve toCurve() const;
};

/// The schema of a vehicle section / file. Member initialisers are what an absent optional key
/// means; keys marked Required have no meaningful default (a preset supplies them, or the user).
struct VehicleSpec {
  static constexpr std::string_view kPresetFolder = "vehicles";

  std::string name = "custom";
  double mass_kg = 0.0;
  Mat3 inertia_kgm2 = Mat3::Zero();
  std::optional<RotorLayout> layout;
  std::optional<double> arm_length_m;
  std::optional<std::vector<RotorSpec>> rotors;
  std::optional<double> thrust_coefficient;
  std::optional<ThrustCurveSpec> thrust_curve;
  std::optional<double> drag_torque_coefficient;
  std::optional<double> moment_constant_m;
  double rotor_speed_min_rad_s = 0.0;
  double rotor_speed_max_rad_s = 0.0;
  double motor_time_constant_up_s = 0.0;
  double motor_time_constant_down_s = 0.0;
  Mat3 rotor_drag_per_s = Mat3::Zero();

  template <class V>
  void visit(V& v) {
    v.field("name", name, "vehicle name, shown in outputs");
    v.field("mass", mass_kg, "vehicle mass [kg]", Positive{}, Required{});
    v.field("inertia", inertia_kgm2,
            "inertia about the centre of mass in B [kg m^2]: [Jxx, Jyy, Jzz] or a full 3x3",
            SymmetricPositiveDefinite{}, Required{});
    v.field("layout", layout, "symmetric rotor layout, with arm_length (or give rotors)");
    v.field("arm_length", arm_length_m, "centre of mass to each rotor hub [m], with layout",
            Positive{});
    v.field("rotors", rotors,
            "explicit rotors in motor order (or give layout + arm_length)", ExactSize{kNumRotors});
    v.field("thrust_coefficient", thrust_coefficient,
            "k_f: rotor thrust = k_f Omega^2 [N/(rad/s)^2] (or give thrust_curve)", Positive{});
    v.field("thrust_curve", thrust_curve,
            "rotor thrust of the normalised command, when rotor speeds are not known (instead of "
            "thrust_coefficient and rotor_speed_min; needs moment_constant): flemc then works in "
            "equivalent rotor speeds, rotor_speed_max at full command");
    v.field("drag_torque_coefficient", drag_torque_coefficient,
            "k_m: rotor drag torque = k_m Omega^2 [N m/(rad/s)^2] (or give moment_constant)",
            Positive{});
    v.field("moment_constant", moment_constant_m,
            "k_m / k_f [m] (or give drag_torque_coefficient)", Positive{});
    v.field("rotor_speed_min", rotor_speed_min_rad_s,
            "lowest rotor speed in flight [rad/s] (with thrust_curve: from its command_min)",
            NonNegative{});
    v.field("rotor_speed_max", rotor_speed_max_rad_s,
            "highest rotor speed [rad/s] (with thrust_curve: the equivalent speed at full "
            "command)",
            Positive{}, Required{});
    v.field("motor_time_constant_up", motor_time_constant_up_s,
            "first-order rotor speed lag when speeding up [s]; 0 = instantaneous", NonNegative{});
    v.field("motor_time_constant_down", motor_time_constant_down_s,
            "first-order rotor speed lag when slowing down [s]; 0 = instantaneous",
            NonNegative{});
    v.field("rotor_drag", rotor_drag_per_s,
            "linear rotor drag D, acceleration -R D R^T v_rel [1/s]: [dx, dy, dz] or 3x3",
            DissipativeMatrix{});
  }

  /// Cross-field rules: one geometry, one yaw-drag key, one thrust key (a curve with
  /// moment_constant and no rotor_speed_min), min < max speed, a physical inertia,
  /// rotors not coincident, an invertible allocation matrix, hover inside the speed range.
  void check(const CheckContext& c) const;
  /// After overrides on a preset: drop the preset's alternatives the override replaced.
  void afterOverride(const ConfigKeySet& given);

  /// The vehicle; call only on a spec that passed check().
  Vehicle toVehicle() const;
  /// The spec of a vehicle: layout + arm_length when its rotors are exactly a layout, an explicit
  /// rotors list otherwise; k_m as drag_torque_coefficient.
  static VehicleSpec fromVehicle(const Vehicle& vehicle);
};

template <>
struct ConfigCodec<Vehicle> {
  static constexpr bool kDefined = true;
  using Schema = VehicleSpec;
  static VehicleSpec toSchema(const Vehicle& v) { return VehicleSpec::fromVehicle(v); }
  static Vehicle fromSchema(const VehicleSpec& s) { return s.toVehicle(); }
};

/// Checks a vehicle built in code with the rules of the vehicle section; throws ConfigError
/// naming the key (under `path`).
void validateVehicle(const Vehicle& vehicle, const std::string& path = "vehicle");

/// Reads a vehicle file (the keys of a vehicle section at top level; may use `preset:`).
Vehicle loadVehicleFile(const std::filesystem::path& file, const ConfigLoadOptions& options = {});
/// The same for vehicle-file text held in memory (`name` stands for the file in messages): the
/// reader and the rules `flemc config --check` applies. Throws ConfigError.
Vehicle readVehicleText(std::string_view text, const std::string& name);
/// The YAML text of a vehicle file for `vehicle` (readable by loadVehicleFile and as a section).
std::string vehicleToYaml(const Vehicle& vehicle, std::string_view header = {});

}  // namespace flemc
