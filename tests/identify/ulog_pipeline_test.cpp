// The whole pipeline on a PX4 ULog written by flemc's ULog writer: the synthetic 6-DOF flight
// of pipeline_test.cpp, written as log.ulg (NED/FRD, float32 fields, normalised motor commands
// and integer-rpm ESC speeds as PX4 logs them), read by the ULog reader and identified.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "flemc/config/vehicle.hpp"
#include "flemc/identify/identification.hpp"
#include "flemc/logs/ulog_writer.hpp"
#include "identify/synthetic_6dof.hpp"
#include "identify/pipeline_setup.hpp"
#include "identify/synthetic_flight_log.hpp"

namespace flemc {
namespace {

// Full-scale rotor speed of the normalised actuator_motors commands [rad/s]: any value above
// the flight's speeds; the commands are not what the fit uses when ESC speeds are logged.
constexpr double kMotorSpeedMaxRadps = 2500.0;

struct ULogIdentification {
  IdentificationSummary summary;
  Vehicle identified;
};

ULogIdentification identifyFromULog(const test::Synthetic6Dof& truth, const ULogWriteOptions& options,
                     const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("flemc_ulog_pipeline_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  writeFlightLogULog(dir / "log.ulg", test::toFlightLog(test::generate6Dof(truth)), options);

  IdentifyConfig c = test::pipelineConfig(truth, "log.ulg");
  const Vehicle prior = test::pipelinePrior(truth);
  ULogIdentification run{runIdentification(c, prior, dir, {}), {}};
  writeIdentificationOutputs(run.summary, dir / "out");
  run.identified = loadVehicleFile(dir / "out" / "vehicle.yaml");
  std::filesystem::remove_all(dir);
  return run;
}

TEST(IdentificationPipelineULog, EveryTopicAtTheLogRateMeetsTheCsvBounds) {
  test::Synthetic6Dof truth;
  truth.duration_s = 15.0;  // as the CSV pipeline test
  ULogWriteOptions options;
  for (const std::string& topic : ulogWriterTopics()) options.rates_hz[topic] = truth.sample_rate_hz;
  options.motor_speed_max_radps = kMotorSpeedMaxRadps;
  const ULogIdentification run = identifyFromULog(truth, options, "full_rate");
  const IdentificationSummary& s = run.summary;
  for (const auto& r : s.refusals) ADD_FAILURE() << r;
  ASSERT_TRUE(s.has_rotational);
  const Vehicle& v = run.identified;
  const Vehicle& t = truth.vehicle;
  std::cout << "ULog at " << truth.sample_rate_hz << " Hz: k_f " << v.thrust_coefficient / t.thrust_coefficient - 1.0;
  for (int a = 0; a < 3; ++a)
    std::cout << ", drag[" << a << "] " << v.rotor_drag_per_s(a, a) / t.rotor_drag_per_s(a, a) - 1.0
              << ", J[" << a << "] " << v.inertia_kgm2(a, a) / t.inertia_kgm2(a, a) - 1.0;
  std::cout << " (relative errors)\n";
  // The CSV pipeline's bounds: k_f (given the mass) 1 %, drag 10 %, inertia 5 %. float32
  // rounding (1e-7 relative) and the 0.05 rad/s integer-rpm step of the ESC speeds lie far
  // below the flight's noise (rotor speeds 1 rad/s, specific force 0.05 m/s^2).
  EXPECT_NEAR(v.thrust_coefficient, t.thrust_coefficient, 0.01 * t.thrust_coefficient);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(v.rotor_drag_per_s(a, a), t.rotor_drag_per_s(a, a), 0.1 * t.rotor_drag_per_s(a, a)) << a;
    EXPECT_NEAR(v.inertia_kgm2(a, a), t.inertia_kgm2(a, a), 0.05 * t.inertia_kgm2(a, a)) << a;
  }
  EXPECT_GT(s.validation.specific_force[2].r2, 0.95);
}

}  // namespace
}  // namespace flemc
