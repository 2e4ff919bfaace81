#include "flemc/config/vehicle.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "flemc/schema/validator.hpp"
#include "flemc/schema/writer.hpp"

namespace flemc {

namespace {

// A rigid body's principal moments obey J1 + J2 >= J3; 1e-9 relative absorbs rounding of typed
// values (a thin plate sits exactly on the bound).
constexpr double kInertiaTriangleRelTolerance = 1e-9;
// Rotors closer together than this are at one point [m] (far below any real hub spacing).
constexpr double kCoincidentRotorsM = 1e-9;
// Radius of gyration sqrt(J_i / m) about each principal axis, as a share of the farthest rotor's
// distance from the centre of mass [-]. The motors alone (a few % of the mass at the rotors)
// put real vehicles near 0.5; outside [0.01, 100] the inertia is degenerate for its size (the
// body would spin up faster than any simulation step resolves, or not at all).
constexpr double kMinGyrationPerArm = 0.01;
constexpr double kMaxGyrationPerArm = 100.0;
// Reciprocal condition number of the row-scaled allocation matrix below which the mixer would
// need rotor-speed ratios beyond 1e6 to realise a unit torque: treated as singular.
constexpr double kMinAllocationReciprocalCondition = 1e-6;

std::array<Rotor, kNumRotors> rotorsOf(const VehicleSpec& s) {
  if (s.rotors) {
    std::array<Rotor, kNumRotors> out{};
    for (int i = 0; i < kNumRotors; ++i) {
      out[i].position_B = (*s.rotors)[i].position_m;
      out[i].spin = (*s.rotors)[i].spin;
    }
    return out;
  }
  return makeRotorLayout(*s.layout, *s.arm_length_m);
}

/// k_f: given, or the thrust curve's equivalent one.
double thrustCoefficientOf(const VehicleSpec& s) {
  if (s.thrust_curve)
    return equivalentRotorModel(s.thrust_curve->toCurve(), s.rotor_speed_max_rad_s).thrust_coefficient;
  return *s.thrust_coefficient;
}

double dragTorqueOf(const VehicleSpec& s) {
  return s.drag_torque_coefficient ? *s.drag_torque_coefficient
                                   : *s.moment_constant_m * thrustCoefficientOf(s);
}

/// A derived figure for a message (not to be read back): 6 significant digits.
std::string approx(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", x);
  return text;
}

/// sigma_min / sigma_max of the allocation matrix with each row scaled to unit max-norm (rows
/// carry different units: N and N m).
double allocationReciprocalCondition(const Mat4& M) {
  Mat4 scaled = M;
  for (int r = 0; r < 4; ++r) {
    const double row_max = scaled.row(r).cwiseAbs().maxCoeff();
    if (row_max > 0.0) scaled.row(r) /= row_max;
  }
  const Vec4 sigma = Eigen::JacobiSVD<Mat4>(scaled).singularValues();
  return sigma[0] > 0.0 ? sigma[3] / sigma[0] : 0.0;
}

/// The layout and arm length that reproduce `rotors` bit for bit, if any.
std::optional<std::pair<RotorLayout, double>> matchLayout(const std::array<Rotor, kNumRotors>& rotors) {
  const double norm = rotors[0].position_B.norm();
  const std::array<double, 3> arms{norm, std::nextafter(norm, 0.0),
                                   std::nextafter(norm, std::numeric_limits<double>::infinity())};
  for (const RotorLayout layout : {RotorLayout::kX, RotorLayout::kPlus}) {
    for (const double arm : arms) {
      if (arm > 0.0 && makeRotorLayout(layout, arm) == rotors) return std::pair{layout, arm};
    }
  }
  return std::nullopt;
}

/// The moment constant k_m / k_f with the fewest digits that reproduces k_m exactly, if any.
std::optional<double> exactMomentConstant(double k_f, double k_m) {
  constexpr int kMaxDigits = std::numeric_limits<double>::max_digits10;
  const double ratio = k_m / k_f;
  for (int digits = 1; digits <= kMaxDigits; ++digits) {
    char text[64];
    std::snprintf(text, sizeof(text), "%.*g", digits, ratio);
    const double candidate = std::strtod(text, nullptr);
    if (candidate * k_f == k_m) return candidate;
  }
  return std::nullopt;
}

/// exactMomentConstant when it reads shorter than k_m itself.
std::optional<double> shortMomentConstant(double k_f, double k_m) {
  const auto ratio = exactMomentConstant(k_f, k_m);
  if (ratio && formatConfigNumber(*ratio).size() < formatConfigNumber(k_m).size()) return ratio;
  return std::nullopt;
}

/// Principal moments (ascending) of a symmetric matrix, computed on the matrix scaled to unit
/// largest entry so that entries near the overflow or underflow limits stay exact.
Vec3 principalMoments(const Mat3& m) {
  const double scale = m.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return Vec3::Constant(scale > 0.0 ? scale : 0.0);
  const Mat3 unit = m / scale;
  return scale * Eigen::SelfAdjointEigenSolver<Mat3>(unit, Eigen::EigenvaluesOnly).eigenvalues();
}

bool allFinite(const Vec3& v) { return v.allFinite(); }

}  // namespace

ThrustCurve ThrustCurveSpec::toCurve() const {
  ThrustCurve curve;
  std::copy(coefficients_N.begin(), coefficients_N.end(), curve.coefficients_N.begin());
  curve.command_min = command_min;
  return curve;
}

void ThrustCurveSpec::check(const CheckContext& c) const {
  c.require(command_min < 1.0, "command_min",
            "command_min " + formatConfigNumber(command_min) + " must be below the full command 1");
  const ThrustCurve curve = toCurve();
  const double full = curve.thrustN(1.0);
  const double lowest = curve.thrustN(command_min);
  c.require(std::isfinite(full) && full > 0.0, "coefficients",
            "the thrust at full command is " + approx(full) + " N: it must be finite and positive");
  c.require(lowest >= 0.0, {"coefficients", "command_min"},
            "the thrust at command_min " + formatConfigNumber(command_min) + " is " +
                approx(lowest) + " N: a rotor cannot pull down");
  // A slope that only touches zero (a pure quadratic at u = 0) still rises: the slope is a
  // quadratic, so >= 0 over the range with T(1) > T(command_min) leaves isolated zeros only.
  const double slope = curve.leastSlopeN();
  c.require(slope >= 0.0 && full > lowest, {"coefficients", "command_min"},
            "the thrust must rise with the command over [command_min, 1]; its least slope there "
            "is " + approx(slope) + " N per unit command");
}

void VehicleSpec::check(const CheckContext& c) const {
  // Geometry: exactly one of layout + arm_length, or rotors.
  if (rotors) {
    c.require(!layout && !arm_length_m, layout ? "layout" : "arm_length",
              "give either rotors, or layout + arm_length, not both");
  } else {
    c.require(layout || arm_length_m, "",
              "missing rotor geometry: give layout (x | plus) with arm_length, or a rotors list");
    c.require(layout.has_value(), "arm_length", "arm_length needs layout (x | plus)");
    c.require(arm_length_m.has_value(), "layout", "layout needs arm_length [m]");
  }
  // Yaw drag: exactly one of k_m or k_m / k_f.
  c.require(drag_torque_coefficient || moment_constant_m, "",
            "missing yaw drag: give drag_torque_coefficient [N m/(rad/s)^2] or moment_constant [m]");
  c.require(!(drag_torque_coefficient && moment_constant_m), "moment_constant",
            "give either drag_torque_coefficient or moment_constant, not both");
  // Rotor thrust: exactly one of k_f or a thrust curve of the command.
  c.require(thrust_coefficient || thrust_curve, "",
            "missing rotor thrust: give thrust_coefficient [N/(rad/s)^2] or thrust_curve");
  c.require(!(thrust_coefficient && thrust_curve), "thrust_curve",
            "give either thrust_coefficient or thrust_curve, not both");
  if (thrust_curve) {
    // A curve's speeds are equivalent speeds: k_m in their units would mean nothing to its user.
    c.require(!drag_torque_coefficient, "drag_torque_coefficient",
              "with thrust_curve give the yaw drag as moment_constant (k_m / k_f [m])");
    c.require(rotor_speed_min_rad_s == 0.0, "rotor_speed_min",
              "with thrust_curve the lowest speed comes from thrust_curve.command_min");
  }
  const std::string_view thrust_key = thrust_curve ? "thrust_curve" : "thrust_coefficient";

  c.require(rotor_speed_max_rad_s > rotor_speed_min_rad_s, {"rotor_speed_max", "rotor_speed_min"},
            "rotor_speed_max (" + formatConfigNumber(rotor_speed_max_rad_s) +
                " rad/s) must be greater than rotor_speed_min (" +
                formatConfigNumber(rotor_speed_min_rad_s) + " rad/s)");

  const Vec3 moments = principalMoments(0.5 * inertia_kgm2 + 0.5 * inertia_kgm2.transpose());
  c.require(moments[0] + moments[1] >= moments[2] * (1.0 - kInertiaTriangleRelTolerance), "inertia",
            "principal moments " + formatConfigNumber(moments[0]) + ", " +
                formatConfigNumber(moments[1]) + ", " + formatConfigNumber(moments[2]) +
                " break J1 + J2 >= J3: no rigid body has this inertia");

  const Vehicle v = toVehicle();
  const std::string_view geometry_key = rotors ? "rotors" : "layout";
  double spread = 0.0;
  for (const auto& r : v.rotors)
    spread = std::max(spread, (r.position_B - v.rotors[0].position_B).stableNorm());
  c.require(spread > kCoincidentRotorsM, geometry_key, "all rotors are at the same position");
  const double rcond = allocationReciprocalCondition(v.allocationMatrix());
  c.require(rcond > kMinAllocationReciprocalCondition, geometry_key,
            "the rotors cannot produce independent thrust and roll, pitch, yaw torques "
            "(allocation matrix singular, reciprocal condition number " +
                approx(rcond) + "): check the rotor positions and spins");

  double arm = 0.0;
  for (const auto& r : v.rotors) arm = std::max(arm, r.position_B.stableNorm());  // 1e308: no overflow
  for (int i = 0; i < 3; ++i) {
    const double gyration = std::sqrt(moments[i] / mass_kg);
    c.require(std::isfinite(gyration) && gyration >= kMinGyrationPerArm * arm &&
                  gyration <= kMaxGyrationPerArm * arm,
              {"inertia", "mass", "arm_length", geometry_key},
              "principal moment " + formatConfigNumber(moments[i]) + " kg m^2 with mass " +
                  formatConfigNumber(mass_kg) + " kg is a radius of gyration of " +
                  approx(gyration) + " m, outside [" + approx(kMinGyrationPerArm) + ", " +
                  approx(kMaxGyrationPerArm) + "] x the rotor arm " + approx(arm) +
                  " m: no vehicle of this size has this inertia");
  }

  const double hover = v.hoverRotorSpeed();
  c.require(std::isfinite(hover), {"mass", thrust_key},
            "hover rotor speed is " + approx(hover) + " rad/s (mass " + formatConfigNumber(mass_kg) +
                " kg, thrust_coefficient " + formatConfigNumber(v.thrust_coefficient) +
                "): not a physical vehicle");
  c.require(hover < rotor_speed_max_rad_s, {"rotor_speed_max", "mass", thrust_key},
            "hovering needs " + approx(hover) + " rad/s per rotor (mass " +
                formatConfigNumber(mass_kg) + " kg, thrust_coefficient " +
                formatConfigNumber(v.thrust_coefficient) + "), above rotor_speed_max " +
                formatConfigNumber(rotor_speed_max_rad_s) + ": the vehicle cannot lift itself");
  c.require(hover > rotor_speed_min_rad_s, {"rotor_speed_min", "mass", thrust_key},
            "hovering needs " + approx(hover) + " rad/s per rotor, below rotor_speed_min " +
                formatConfigNumber(rotor_speed_min_rad_s) + ": the vehicle cannot descend");
  // The limits every command derives from the rotors must be numbers: an infinite thrust or
  // torque (rotor_speed_max 1e300, mass 5e-324, arm_length 1e308) is no vehicle.
  const double zeta_min = v.zetaMin();
  const double zeta_max = v.zetaMax();
  c.require(std::isfinite(zeta_max) && std::isfinite(zeta_min),
            {"rotor_speed_max", "mass", thrust_key},
            "the collective thrust per mass ranges over [" + approx(zeta_min) + ", " +
                approx(zeta_max) + "] m/s^2 (thrust_coefficient x rotor_speed^2 / mass): not "
                "finite, not a physical vehicle");
  const Vec3 torque = v.torqueLimits();
  c.require(allFinite(torque) && (torque.array() > 0.0).all(),
            {geometry_key, "arm_length", "rotor_speed_max", "drag_torque_coefficient",
             "moment_constant"},
            "the torque limits are [" + approx(torque.x()) + ", " + approx(torque.y()) + ", " +
                approx(torque.z()) + "] N m: each must be finite and positive");
}

void VehicleSpec::afterOverride(const ConfigKeySet& given) {
  const bool gave_rotors = given.contains("rotors");
  const bool gave_layout = given.contains("layout") || given.contains("arm_length");
  if (gave_rotors && !gave_layout) {
    layout.reset();
    arm_length_m.reset();
  }
  if (gave_layout && !gave_rotors) rotors.reset();
  const bool gave_km = given.contains("drag_torque_coefficient");
  const bool gave_moment = given.contains("moment_constant");
  if (gave_km && !gave_moment) moment_constant_m.reset();
  if (gave_moment && !gave_km) drag_torque_coefficient.reset();
  const bool gave_kf = given.contains("thrust_coefficient");
  const bool gave_curve = given.contains("thrust_curve");
  if (gave_kf && !gave_curve) thrust_curve.reset();
  if (gave_curve && !gave_kf && thrust_coefficient) {
    // The curve replaces the preset's whole speed-based thrust model: k_f, the lowest speed and
    // an absolute k_m, kept as its ratio to k_f (the propeller's torque per thrust still holds).
    if (drag_torque_coefficient && !gave_km) {
      moment_constant_m = *drag_torque_coefficient / *thrust_coefficient;
      drag_torque_coefficient.reset();
    }
    thrust_coefficient.reset();
    if (!given.contains("rotor_speed_min")) rotor_speed_min_rad_s = 0.0;
  }
}

Vehicle VehicleSpec::toVehicle() const {
  Vehicle v;
  v.name = name;
  v.mass_kg = mass_kg;
  v.inertia_kgm2 = inertia_kgm2;
  v.rotors = rotorsOf(*this);
  v.thrust_coefficient = thrustCoefficientOf(*this);
  v.drag_torque_coefficient = dragTorqueOf(*this);
  v.rotor_speed_min_rad_s = rotor_speed_min_rad_s;
  if (thrust_curve) {
    v.thrust_curve = thrust_curve->toCurve();
    v.rotor_speed_min_rad_s =
        equivalentRotorModel(*v.thrust_curve, rotor_speed_max_rad_s).rotor_speed_min_rad_s;
  }
  v.rotor_speed_max_rad_s = rotor_speed_max_rad_s;
  v.motor_time_constant_up_s = motor_time_constant_up_s;
  v.motor_time_constant_down_s = motor_time_constant_down_s;
  v.rotor_drag_per_s = rotor_drag_per_s;
  return v;
}

VehicleSpec VehicleSpec::fromVehicle(const Vehicle& v) {
  VehicleSpec s;
  s.name = v.name;
  s.mass_kg = v.mass_kg;
  s.inertia_kgm2 = v.inertia_kgm2;
  if (const auto layout = matchLayout(v.rotors)) {
    s.layout = layout->first;
    s.arm_length_m = layout->second;
  } else {
    s.rotors.emplace();
    for (const auto& r : v.rotors) s.rotors->push_back({r.position_B, r.spin});
  }
  s.rotor_speed_min_rad_s = v.rotor_speed_min_rad_s;
  s.rotor_speed_max_rad_s = v.rotor_speed_max_rad_s;
  // A vehicle given by a thrust curve reads back with it while the curve still is its rotor
  // model (a scaled truth copy's k_f is no longer the curve's) and k_m is an exact ratio.
  const auto curve_moment_constant =
      v.thrust_curve ? exactMomentConstant(v.thrust_coefficient, v.drag_torque_coefficient)
                     : std::nullopt;
  if (curve_moment_constant) {
    const EquivalentRotorModel eq = equivalentRotorModel(*v.thrust_curve, v.rotor_speed_max_rad_s);
    if (eq.thrust_coefficient == v.thrust_coefficient &&
        eq.rotor_speed_min_rad_s == v.rotor_speed_min_rad_s) {
      s.thrust_curve.emplace();
      s.thrust_curve->coefficients_N.assign(v.thrust_curve->coefficients_N.begin(),
                                            v.thrust_curve->coefficients_N.end());
      s.thrust_curve->command_min = v.thrust_curve->command_min;
      s.moment_constant_m = *curve_moment_constant;
      s.rotor_speed_min_rad_s = 0.0;
    }
  }
  if (!s.thrust_curve) {
    s.thrust_coefficient = v.thrust_coefficient;
    // A preset written with moment_constant reads back with it (when that gives k_m exactly).
    if (const auto moment_constant =
            shortMomentConstant(v.thrust_coefficient, v.drag_torque_coefficient)) {
      s.moment_constant_m = *moment_constant;
    } else {
      s.drag_torque_coefficient = v.drag_torque_coefficient;
    }
  }
  s.motor_time_constant_up_s = v.motor_time_constant_up_s;
  s.motor_time_constant_down_s = v.motor_time_constant_down_s;
  s.rotor_drag_per_s = v.rotor_drag_per_s;
  return s;
}

void validateVehicle(const Vehicle& vehicle, const std::string& path) {
  validateConfigStruct(VehicleSpec::fromVehicle(vehicle), path);
}

Vehicle loadVehicleFile(const std::filesystem::path& file, const ConfigLoadOptions& options) {
  VehicleSpec spec;
  ConfigReader reader(options);
  reader.readFile(file, spec);
  return spec.toVehicle();
}

Vehicle readVehicleText(std::string_view text, const std::string& name) {
  VehicleSpec spec;
  ConfigReader reader;
  reader.readString(text, name, spec);
  return spec.toVehicle();
}

std::string vehicleToYaml(const Vehicle& vehicle, std::string_view header) {
  return toConfigYaml(VehicleSpec::fromVehicle(vehicle), header);
}

}  // namespace flemc
