// What identify lets through: the log up front (airborne time, input rates measured on held,
// interpolated and full-rate inputs), each vehicle value on its own, and the yaw drag kept as
// the ratio the prior gave.
#include "flemc/identify/acceptance.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "flemc/config/vehicle.hpp"
#include "flemc/identify/identification.hpp"
#include "flemc/logs/flight_log_csv.hpp"
#include "identify/synthetic_6dof.hpp"
#include "identify/synthetic_flight_log.hpp"

namespace flemc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// `seconds` airborne at `log_hz`, one rotor input that updates at `input_hz`, either held
/// between updates or linearly interpolated onto the log grid (as the ULog reader does).
IdentificationData inputLog(double seconds, double log_hz, double input_hz, bool interpolate) {
  IdentificationData d;
  const auto n = static_cast<std::size_t>(seconds * log_hz) + 1;
  d.resize(n);
  d.has.rotor_input = true;
  auto value = [](double k) { return 400.0 + 50.0 * std::sin(1.3 * k) + 20.0 * std::cos(0.37 * k * k); };
  for (std::size_t i = 0; i < n; ++i) {
    d.t_s[i] = static_cast<double>(i) / log_hz;
    const double k = d.t_s[i] * input_hz;  // input updates elapsed
    const double u = interpolate ? value(std::floor(k)) + (k - std::floor(k)) * (value(std::floor(k) + 1) - value(std::floor(k)))
                                 : value(std::floor(k));
    d.rotor_input[i] = Vec4::Constant(u);
    d.airborne[i] = 1;
  }
  return d;
}

// The measured update rate within 10 %: a held or interpolated input loses the updates at the
// ends of the log, and on an input that updates every sample a pair of breakpoints beside an
// inflection (where the slope hardly changes) reads as one.
constexpr double kRateRelTolerance = 0.10;

TEST(LogRates, HeldInterpolatedAndFullRateInputs) {
  const LogRates held = measureLogRates(inputLog(20.0, 200.0, 10.0, false));
  EXPECT_NEAR(held.airborne_s, 20.0, 1e-9);
  EXPECT_NEAR(held.sample_rate_hz, 200.0, 1e-6);
  EXPECT_NEAR(held.input_rate_hz, 10.0, kRateRelTolerance * 10.0);
  const LogRates interpolated = measureLogRates(inputLog(20.0, 409.0, 10.0, true));
  EXPECT_NEAR(interpolated.input_rate_hz, 10.0, kRateRelTolerance * 10.0);
  const LogRates full = measureLogRates(inputLog(20.0, 200.0, 200.0, false));
  EXPECT_NEAR(full.input_rate_hz, 200.0, kRateRelTolerance * 200.0);
}

TEST(LogRates, ShortOrSlowLogIsRefusedWithItsNumbers) {
  LogRequirements req;
  req.min_airborne_s = 5.0;
  req.min_input_rate_hz = 50.0;
  try {
    requireAdequateLog(inputLog(1.0, 200.0, 10.0, true), req, "hop.ulg");
    FAIL() << "a 1 s log with 10 Hz inputs was accepted";
  } catch (const IdentificationRefused& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("hop.ulg"), std::string::npos) << m;
    EXPECT_NE(m.find("1 s airborne, the fit needs at least 5 s"), std::string::npos) << m;
    EXPECT_NE(m.find("rotor inputs change at"), std::string::npos) << m;
    EXPECT_NE(m.find("the fit needs at least 50 Hz"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(requireAdequateLog(inputLog(6.0, 200.0, 100.0, false), req, "ok.csv"));
}

/// A free, identifiable estimate.
ParameterEstimate estimate(const std::string& name, double value, double std_dev) {
  ParameterEstimate p;
  p.name = name;
  p.value = value;
  p.std_dev = std_dev;
  return p;
}

/// A translational result with every parameter free and identifiable at `theta` (input scale 1).
TranslationalFitResult translational(double c2, double drag) {
  TranslationalFitResult t;
  t.constants.input_scale = 1.0;
  t.theta.fill(0.0);
  t.theta[kThrustC2] = c2;
  t.fitted.fill(false);
  t.fitted[kThrustC2] = true;
  t.uncertainty.parameters.resize(kNumTranslationParams);
  for (int i = 0; i < kNumTranslationParams; ++i) {
    auto& p = t.uncertainty.parameters[static_cast<std::size_t>(i)];
    p.value = t.theta[static_cast<std::size_t>(i)];
    p.std_dev = 1e-3 * std::abs(p.value);
    p.fixed = true;
  }
  t.uncertainty.parameters[kThrustC2].fixed = false;
  for (int a = 0; a < 3; ++a) {
    const auto i = static_cast<std::size_t>(kDragX + a);
    t.theta[i] = drag;
    t.fitted[i] = true;
    t.uncertainty.parameters[i] = estimate("drag", drag, 0.01 * drag);
  }
  return t;
}

RotationalFitResult rotational(const Vec3& J) {
  RotationalFitResult r;
  r.fitted = {true, true, true, false};
  r.uncertainty.parameters.resize(kNumRotationParams);
  for (int a = 0; a < 3; ++a) {
    r.theta[static_cast<std::size_t>(a)] = J[a];
    r.uncertainty.parameters[static_cast<std::size_t>(a)] = estimate("J", J[a], 0.01 * J[a]);
  }
  r.uncertainty.parameters[kMomentConstant].fixed = true;
  return r;
}

const ParameterVerdict* find(const AssembledVehicle& a, const std::string& key) {
  for (const auto& v : a.verdicts) {
    if (v.key == key) return &v;
  }
  return nullptr;
}

TEST(AssembleVehicle, NegativeThrustCoefficientIsRejectedAndThePriorKept) {
  const Vehicle prior;
  const TranslationalFitResult t = translational(-1.879e-06 / prior.mass_kg, 0.3);
  IdentifiedParameters in;
  in.prior = &prior;
  in.mass_kg = prior.mass_kg;
  in.translational = &t;
  const AssembledVehicle a = assembleVehicle(in);
  ASSERT_NE(find(a, "thrust_coefficient"), nullptr);
  EXPECT_FALSE(find(a, "thrust_coefficient")->accepted);
  EXPECT_EQ(a.vehicle.thrust_coefficient, prior.thrust_coefficient);
  EXPECT_NO_THROW(validateVehicle(a.vehicle));
  EXPECT_NE(std::find(a.from_prior.begin(), a.from_prior.end(), "thrust_coefficient"), a.from_prior.end());
  EXPECT_DOUBLE_EQ(a.vehicle.rotor_drag_per_s(0, 0), 0.3);  // drag stands on its own
}

TEST(AssembleVehicle, InertiaTriangleFailureRejectsOnlyTheInertia) {
  const Vehicle prior;
  const TranslationalFitResult t = translational(prior.thrust_coefficient / prior.mass_kg, 0.25);
  const RotationalFitResult r = rotational(Vec3(0.007, 0.007, 0.03));  // 0.03 > 0.007 + 0.007
  IdentifiedParameters in;
  in.prior = &prior;
  in.mass_kg = prior.mass_kg;
  in.translational = &t;
  in.rotational = &r;
  const AssembledVehicle a = assembleVehicle(in);
  EXPECT_EQ(a.vehicle.inertia_kgm2, prior.inertia_kgm2);
  for (const char* k : {"inertia_xx", "inertia_yy", "inertia_zz"}) {
    ASSERT_NE(find(a, k), nullptr) << k;
    EXPECT_FALSE(find(a, k)->accepted) << k;
    EXPECT_NE(find(a, k)->reason.find("J_i <= J_j + J_k"), std::string::npos) << find(a, k)->reason;
  }
  for (int ax = 0; ax < 3; ++ax) EXPECT_DOUBLE_EQ(a.vehicle.rotor_drag_per_s(ax, ax), 0.25) << ax;
}

TEST(AssembleVehicle, LagAtItsBoundOrUnresolvedIsNotWritten) {
  Vehicle prior;
  prior.motor_time_constant_up_s = prior.motor_time_constant_down_s = 0.02;
  TranslationalFitResult t = translational(prior.thrust_coefficient / prior.mass_kg, 0.25);
  t.fitted[kMotorTau] = true;
  t.theta[kMotorTau] = 0.2;  // the search's upper bound
  t.uncertainty.parameters[kMotorTau] = estimate("tau", 0.2, 0.001);
  IdentifiedParameters in;
  in.prior = &prior;
  in.mass_kg = prior.mass_kg;
  in.translational = &t;
  in.motor_tau_min_s = 0.005;
  in.motor_tau_max_s = 0.2;
  in.input_rate_hz = 200.0;
  AssembledVehicle a = assembleVehicle(in);
  ASSERT_NE(find(a, "motor_time_constant"), nullptr);
  EXPECT_FALSE(find(a, "motor_time_constant")->accepted);
  EXPECT_NE(find(a, "motor_time_constant")->reason.find("bound"), std::string::npos);
  EXPECT_EQ(a.vehicle.motor_time_constant_up_s, 0.02);
  // Inside the range but shorter than the input's update period (10 Hz: 0.1 s).
  t.theta[kMotorTau] = 0.035;
  t.uncertainty.parameters[kMotorTau].value = 0.035;
  in.input_rate_hz = 10.0;
  a = assembleVehicle(in);
  EXPECT_FALSE(find(a, "motor_time_constant")->accepted);
  EXPECT_NE(find(a, "motor_time_constant")->reason.find("does not resolve"), std::string::npos);
  in.input_rate_hz = 200.0;
  a = assembleVehicle(in);
  EXPECT_TRUE(find(a, "motor_time_constant")->accepted) << find(a, "motor_time_constant")->reason;
  EXPECT_EQ(a.vehicle.motor_time_constant_up_s, 0.035);
}

TEST(AssembleVehicle, UncertainValueIsRejected) {
  const Vehicle prior;
  TranslationalFitResult t = translational(prior.thrust_coefficient / prior.mass_kg, 0.25);
  t.uncertainty.parameters[kDragY].std_dev = 0.2;  // 0.8 x the value
  t.uncertainty.parameters[kDragZ].identifiable = false;
  t.uncertainty.parameters[kDragZ].std_dev = kNaN;
  IdentifiedParameters in;
  in.prior = &prior;
  in.mass_kg = prior.mass_kg;
  in.translational = &t;
  const AssembledVehicle a = assembleVehicle(in);
  EXPECT_TRUE(find(a, "rotor_drag_x")->accepted);
  EXPECT_FALSE(find(a, "rotor_drag_y")->accepted);
  EXPECT_FALSE(find(a, "rotor_drag_z")->accepted);
  EXPECT_EQ(a.vehicle.rotor_drag_per_s(1, 1), prior.rotor_drag_per_s(1, 1));
  EXPECT_EQ(a.vehicle.rotor_drag_per_s(2, 2), prior.rotor_drag_per_s(2, 2));
}

/// A 15 s synthetic flight whose truth gives the yaw drag as k_m = 0.016 k_f, identified from a
/// prior whose k_f is 20 % low.
struct RatioCase {
  test::Synthetic6Dof truth;
  Vehicle prior;
  IdentifyConfig config;
  std::filesystem::path dir;
  explicit RatioCase(const std::string& tag) {
    constexpr double kMomentConstantM = 0.016;
    truth.duration_s = 15.0;
    truth.vehicle.drag_torque_coefficient = kMomentConstantM * truth.vehicle.thrust_coefficient;
    prior = truth.vehicle;
    prior.thrust_coefficient *= 0.8;
    prior.drag_torque_coefficient = kMomentConstantM * prior.thrust_coefficient;
    prior.inertia_kgm2 *= 1.4;
    dir = std::filesystem::temp_directory_path() / ("flemc_ratio_" + tag + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    writeFlightLogCsv(dir / "log.csv", test::toFlightLog(test::generate6Dof(truth)));
    config.log = "log.csv";
    config.airborne.min_altitude_m = -1.0;  // the flight starts in the air
    config.specific_force_noise_mps2 = truth.accel_noise_mps2;
    config.velocity_noise_mps = truth.velocity_noise_mps;
    config.output_error = false;
  }
  ~RatioCase() { std::filesystem::remove_all(dir); }
};

// The bound for each inertia on an independent synthetic log.
constexpr double kInertiaRelTolerance = 0.03;

TEST(MomentConstant, PriorRatioFollowsTheIdentifiedThrustCoefficient) {
  RatioCase c("ratio");
  ASSERT_EQ(momentConstantOf(c.prior), 0.016);
  const IdentificationSummary s = runIdentification(c.config, c.prior, c.dir);
  ASSERT_TRUE(s.has_rotational);
  ASSERT_TRUE(s.accepted());
  const Vehicle& t = c.truth.vehicle;
  EXPECT_NEAR(s.vehicle.inertia_kgm2(2, 2), t.inertia_kgm2(2, 2), kInertiaRelTolerance * t.inertia_kgm2(2, 2));
  EXPECT_NEAR(s.vehicle.thrust_coefficient, t.thrust_coefficient, 0.01 * t.thrust_coefficient);
  // vehicle.yaml keeps the ratio the user gave, on the identified k_f.
  EXPECT_EQ(momentConstantOf(s.vehicle), 0.016);
  EXPECT_NE(identifiedVehicleYaml(s).find("\nmoment_constant: 0.016"), std::string::npos);
}

TEST(MomentConstant, PriorAbsoluteDragTorqueIsKept) {
  RatioCase c("absolute");
  c.prior.drag_torque_coefficient = 1.1111111111e-7;  // not a short ratio of k_f: an absolute k_m
  ASSERT_FALSE(momentConstantOf(c.prior).has_value());
  const IdentificationSummary s = runIdentification(c.config, c.prior, c.dir);
  EXPECT_EQ(s.vehicle.drag_torque_coefficient, c.prior.drag_torque_coefficient);
}

TEST(IdentificationResult, AVehicleTheVehicleRulesRejectIsNotWritten) {
  // A prior built in code (not read through the config reader) whose rotors cannot lift it:
  // whatever the fit finds, the assembled vehicle breaks the rules `flemc config --check`
  // applies, so the result is refused and no vehicle.yaml is written.
  RatioCase c("rules");
  c.prior.rotor_speed_max_rad_s = 0.5 * c.prior.hoverRotorSpeed();
  const IdentificationSummary s = runIdentification(c.config, c.prior, c.dir);
  ASSERT_FALSE(s.accepted());
  bool named = false;
  for (const auto& r : s.refusals) named = named || r.find("flemc config --check") != std::string::npos;
  EXPECT_TRUE(named);
  writeIdentificationOutputs(s, c.dir / "out");
  EXPECT_FALSE(std::filesystem::exists(c.dir / "out" / "vehicle.yaml"));
  EXPECT_TRUE(std::filesystem::exists(c.dir / "out" / "identification.yaml"));
}

}  // namespace
}  // namespace flemc
