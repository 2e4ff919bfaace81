// The whole pipeline on a canonical flight-log CSV (the format `flemc simulate` writes): a
// synthetic 6-DOF flight is written with the canonical writer, identified from a wrong prior,
// and the identified vehicle carries the true values.
#include "flemc/identify/identification.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "flemc/config/vehicle.hpp"
#include "flemc/logs/flight_log_csv.hpp"
#include "identify/synthetic_6dof.hpp"
#include "identify/pipeline_setup.hpp"
#include "identify/synthetic_flight_log.hpp"

namespace flemc {
namespace {

TEST(IdentificationPipeline, CanonicalLogToVehicleFile) {
  test::Synthetic6Dof truth;
  truth.duration_s = 15.0;
  const auto dir = std::filesystem::temp_directory_path() / ("flemc_pipeline_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  writeFlightLogCsv(dir / "log.csv", test::toFlightLog(test::generate6Dof(truth)));

  IdentifyConfig c = test::pipelineConfig(truth, "log.csv");
  const Vehicle prior = test::pipelinePrior(truth);
  std::vector<std::pair<std::string, std::size_t>> stages;
  const IdentificationSummary s =
      runIdentification(c, prior, dir, [&](std::string_view stage, std::size_t index) {
        stages.emplace_back(stage, index);
      });
  // Every stage once, in order.
  ASSERT_EQ(stages.size(), kIdentificationStages.size());
  for (std::size_t i = 0; i < stages.size(); ++i) {
    EXPECT_EQ(stages[i].first, kIdentificationStages[i]);
    EXPECT_EQ(stages[i].second, i);
  }
  ASSERT_TRUE(s.has_rotational);
  ASSERT_TRUE(s.has_motor_lag);
  EXPECT_TRUE(s.accepted());
  for (const auto& r : s.refusals) ADD_FAILURE() << r;
  for (const auto& v : s.verdicts) EXPECT_TRUE(v.accepted) << v.key << ": " << v.reason;
  writeIdentificationOutputs(s, dir / "out");
  const Vehicle v = loadVehicleFile(dir / "out" / "vehicle.yaml");
  const Vehicle& t = truth.vehicle;
  // The bounds: k_f (given the mass) 1 %, drag 10 %, inertia 5 %, motor lag 10 %.
  EXPECT_NEAR(v.thrust_coefficient, t.thrust_coefficient, 0.01 * t.thrust_coefficient);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(v.rotor_drag_per_s(a, a), t.rotor_drag_per_s(a, a), 0.1 * t.rotor_drag_per_s(a, a)) << a;
    EXPECT_NEAR(v.inertia_kgm2(a, a), t.inertia_kgm2(a, a), 0.05 * t.inertia_kgm2(a, a)) << a;
  }
  EXPECT_NEAR(v.motor_time_constant_up_s, t.motor_time_constant_up_s, 0.1 * t.motor_time_constant_up_s);
  EXPECT_NEAR(v.motor_time_constant_down_s, t.motor_time_constant_down_s, 0.1 * t.motor_time_constant_down_s);
  EXPECT_GT(s.validation.specific_force[2].r2, 0.95);
  EXPECT_LT(s.validation.open_loop_velocity_rmse_mps, s.validation.open_loop_velocity_rmse_baseline_mps);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace flemc
