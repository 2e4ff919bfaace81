// The two foreign logs of the issue reach their held-out R^2 targets through a column map.
#include <gtest/gtest.h>

#include "flemc/identify/column_map.hpp"
#include "flemc/identify/translational_fit.hpp"
#include "flemc/identify/validation.hpp"
#include "flemc/logs/csv_table.hpp"

namespace flemc {
namespace {

/// Targets from the issue: iris body-z >= 0.95 (a one-regressor fit reaches 0.83), body-x/y
/// >= 0.98; Crazyflie vertical must clearly beat the one-regressor 0.78 (we ask for 0.90).
constexpr double kIrisZTarget = 0.95;
constexpr double kIrisXYTarget = 0.98;
constexpr double kCrazyflieTarget = 0.90;

SignalMap cols(std::vector<std::string> names, const std::string& frame = "") {
  SignalMap s;
  for (auto& n : names) s.columns.push_back({n, 0.0});
  s.frame = frame;
  return s;
}

std::string logPath(const char* name) { return std::string(FLEMC_SOURCE_DIR) + "/data/logs/" + name; }

TEST(ForeignLogs, GazeboIrisHeldOutSpecificForce) {
  const CsvTable table = readCsvTable(logPath("gazebo-iris-quadrotor_model.csv"));
  ColumnMap m;
  m.time = cols({"timestamp"});
  applyUnit("us", m.time);
  m.velocity = cols({"vx", "vy", "vz"}, "ned");
  m.attitude = cols({"q0", "q1", "q2", "q3"}, "ned_frd");
  m.body_rate = cols({"ang_vel_x", "ang_vel_y", "ang_vel_z"}, "frd");
  m.specific_force = cols({"acc_b_x", "acc_b_y", "acc_b_z"}, "frd");
  m.rotor_input = cols({"u0", "u1", "u2", "u3"});
  applyUnit("pwm_us", m.rotor_input);
  m.landed = cols({"landed"});
  IdentificationData d = identificationDataFromTable(table, m);
  const DataQualityReport q = sanitize(d);
  EXPECT_EQ(q.rows_out, table.rows());
  // Interleaved 2 s blocks, every third held out: the log's vertical excitation is all in its
  // first 40 %, so a plain fraction split would validate on level flight only.
  SplitOptions so;
  so.mode = SplitMode::kBlocks;
  so.block_s = 2.0;
  so.validate_every = 3;
  const SplitData split = splitForValidation(d, so);
  TranslationalFitOptions o;
  o.thrust_terms = {true, true, true, false};  // PX4 SITL: rotor speed affine in PWM, T ~ speed^2
  o.axial_inflow_loss = true;
  const TranslationalFitResult r = fitTranslational(split.fit, o);
  const auto pred = predictSpecificForce(split.validation, r);
  const double r2x = channelMetrics(pred, split.validation.f_B, split.validation.airborne, 0).r2;
  const double r2y = channelMetrics(pred, split.validation.f_B, split.validation.airborne, 1).r2;
  const double r2z = channelMetrics(pred, split.validation.f_B, split.validation.airborne, 2).r2;
  std::printf("iris held-out R2 x %.4f y %.4f z %.4f\n", r2x, r2y, r2z);
  EXPECT_GE(r2x, kIrisXYTarget);
  EXPECT_GE(r2y, kIrisXYTarget);
  EXPECT_GE(r2z, kIrisZTarget);
  // Physics check: Gazebo's motor model loses thrust linearly with axial speed, 1/25 s/m.
  constexpr double kGazeboAxialLoss = 1.0 / 25.0;
  EXPECT_NEAR(r.theta[kAxialLoss], kGazeboAxialLoss, 0.2 * kGazeboAxialLoss);
}

TEST(ForeignLogs, CrazyflieBatteryCompensatedThrustMap) {
  const CsvTable table = readCsvTable(logPath("crazyflie-motor_E8_log00.csv"));
  ColumnMap m;
  m.time = cols({"t_s"});
  m.position = cols({"stateEstimate.x", "stateEstimate.y", "stateEstimate.z"});
  m.velocity = cols({"stateEstimate.vx", "stateEstimate.vy", "stateEstimate.vz"});
  m.acceleration_world = cols({"stateEstimate.ax", "stateEstimate.ay", "stateEstimate.az"});
  applyUnit("g", m.acceleration_world);  // the Kalman estimator logs acceleration in g
  m.attitude = cols({"stateEstimate.roll", "", "stateEstimate.yaw"});  // no pitch in this log
  applyUnit("deg", m.attitude);
  m.attitude_form = AttitudeForm::kEulerZyx;
  m.rotor_input = cols({"pwm.m1_pwm", "pwm.m2_pwm", "pwm.m3_pwm", "pwm.m4_pwm"});
  applyUnit("pwm_u16", m.rotor_input);
  m.battery_voltage = cols({"pm.vbatMV"});
  applyUnit("mV", m.battery_voltage);
  IdentificationData d = identificationDataFromTable(table, m);
  sanitize(d);
  AirborneOptions ao;
  ao.min_altitude_m = 0.1;  // out of ground effect
  ASSERT_GT(detectAirborne(d, ao), 1000u);
  const SplitData split = splitForValidation(d, SplitOptions{});
  TranslationalFitOptions o;
  o.thrust_terms = {false, true, true, false};
  o.battery_scaling = true;
  o.accel_bias = false;  // the estimator subtracts gravity itself; a bias aliases with c1
  o.specific_force_axes = {false, false, true};
  o.drag = {false, false, true};
  o.output_error = false;
  const TranslationalFitResult r = fitTranslational(split.fit, o);
  const auto pred = predictSpecificForce(split.validation, r);
  const double r2 = channelMetrics(pred, split.validation.f_W, split.validation.airborne, 2).r2;
  std::printf("crazyflie held-out vertical R2 %.4f (battery gain %.4f /V)\n", r2, r.theta[kBatteryGain]);
  EXPECT_GE(r2, kCrazyflieTarget);
  EXPECT_NE(r.theta[kBatteryGain], 0.0);
}

}  // namespace
}  // namespace flemc
