// Monte Carlo campaigns: bit-identical for any thread count, a run flown alone equals the same
// run inside the campaign, and the summary equals the statistics recomputed from the runs.
#include "flemc/campaign/campaign.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "flemc/control/se3_controller.hpp"
#include "flemc/logs/csv_table.hpp"
#include "flemc/sim/hover_reference.hpp"
#include "flemc/sim/run_statistics.hpp"

namespace flemc {
namespace {

CampaignConfig config(int runs, int threads) {
  CampaignConfig c;
  c.runs = runs;
  c.threads = threads;
  c.seed = 3;
  c.worst_cases = 4;
  c.uncertainty.mass_scale = ScalarDistribution::uniform(0.7, 1.3);
  c.uncertainty.wind_speed_m_s = ScalarDistribution::uniform(0.0, 6.0);
  // A wide initial error: some runs of a 1 m/s-capped hover diverge past the bound below.
  c.uncertainty.initial_position_error_m = ScalarDistribution::uniform(0.0, 1.0);
  return c;
}

Scenario baseScenario() {
  Scenario s;
  s.name = "base";
  s.duration_s = 3.0;
  s.sensors.position.noise_sigma_m = 0.002;
  s.divergence_position_error_m = 0.8;  // lets the wide initial errors count as failures
  return s;
}

const CampaignControllerFactory kFactory = [](ControllerKind, const Scenario& s) {
  return std::unique_ptr<Controller>(new Se3Controller(Se3Options{}, Vehicle{}, s.controller_rate_hz));
};

CampaignResult fly(int runs, int threads) {
  const HoverReference hover(Vec3(0.0, 0.0, 1.0), 0.0, 3.0);
  return runCampaign(config(runs, threads), baseScenario(), {ControllerKind::kSe3}, Vehicle{},
                     hover, kFactory);
}

TEST(Campaign, BitIdenticalForAnyThreadCount) {
  const CampaignResult one = fly(24, 1);
  const CampaignResult two = fly(24, 2);
  EXPECT_EQ(campaignRunsCsv(one), campaignRunsCsv(two));
}

TEST(Campaign, ARunFlownAloneIsTheSameRun) {
  const CampaignResult all = fly(12, 2);
  const HoverReference hover(Vec3(0.0, 0.0, 1.0), 0.0, 3.0);
  std::vector<SimulationLog> logs;
  const CampaignRun alone = flyCampaignRun(config(12, 1), baseScenario(), {ControllerKind::kSe3},
                                           Vehicle{}, hover, kFactory, 7, &logs);
  EXPECT_EQ(alone.drawn, all.runs[7].drawn);
  EXPECT_EQ(alone.seed, all.runs[7].seed);
  EXPECT_EQ(alone.flights[0].rms_position_error_m, all.runs[7].flights[0].rms_position_error_m);
  ASSERT_EQ(logs.size(), 1u);
  EXPECT_FALSE(logs[0].rows.empty());
}

TEST(Campaign, DrawnFigureEightsAreFlownAndReproducedAlone) {
  // Every run flies a figure-eight instead of the hover: its log moves along x, and a run flown
  // alone is the same flight.
  CampaignConfig c = config(6, 2);
  c.uncertainty.figure_eight_share = 1.0;
  c.uncertainty.figure_eight_amplitude_m = ScalarDistribution::uniform(0.5, 1.0);
  c.uncertainty.figure_eight_period_s = ScalarDistribution::uniform(4.0, 8.0);
  const HoverReference hover(Vec3(0.0, 0.0, 1.0), 0.0, 3.0);
  const CampaignResult all =
      runCampaign(c, baseScenario(), {ControllerKind::kSe3}, Vehicle{}, hover, kFactory);
  std::vector<SimulationLog> logs;
  const CampaignRun alone =
      flyCampaignRun(c, baseScenario(), {ControllerKind::kSe3}, Vehicle{}, hover, kFactory, 4, &logs);
  EXPECT_EQ(alone.flights[0].rms_position_error_m, all.runs[4].flights[0].rms_position_error_m);
  ASSERT_EQ(logs.size(), 1u);
  ASSERT_FALSE(logs[0].rows.empty());
  double reach_x_m = 0.0;
  for (const SimulationLogRow& row : logs[0].rows) reach_x_m = std::max(reach_x_m, std::abs(row[kLogPxRef]));
  EXPECT_GT(reach_x_m, 0.25) << "the reference of a drawn figure-eight run moves";
  const CampaignResult hovering = fly(6, 2);
  EXPECT_NE(all.runs[4].flights[0].rms_position_error_m, hovering.runs[4].flights[0].rms_position_error_m);
}

TEST(Campaign, SummaryIsTheStatisticsOfItsRuns) {
  const CampaignResult r = fly(40, 2);
  const std::vector<CampaignControllerSummary> s = summarizeCampaign(r, 4);
  ASSERT_EQ(s.size(), 1u);
  std::vector<double> held;
  long long diverged = 0;
  for (const CampaignRun& run : r.runs) {
    if (run.flights[0].diverged) ++diverged;
    else held.push_back(run.flights[0].rms_position_error_m);
  }
  ASSERT_GT(diverged, 0) << "the test wants some diverged runs";
  ASSERT_FALSE(held.empty());
  std::sort(held.begin(), held.end());
  EXPECT_EQ(s[0].diverged, diverged);
  EXPECT_EQ(s[0].failure_share, static_cast<double>(diverged) / 40.0);
  EXPECT_EQ(s[0].rms_p90_m, sortedQuantile(held, 0.9));
  EXPECT_EQ(s[0].rms_max_m, held.back());
  // Worst first: the diverged runs, then the largest RMS.
  ASSERT_EQ(s[0].worst_runs.size(), 4u);
  EXPECT_TRUE(r.runs[s[0].worst_runs[0]].flights[0].diverged);
  // The initial error drives the failures: its rank correlation is the largest.
  const auto column = [](std::string_view name) {
    const auto& names = ScenarioDistribution::kParameterNames;
    return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const int initial_error = column("initial_position_error_m");
  ASSERT_LT(initial_error, kNumDrawnParameters);
  for (int p = 0; p < kNumDrawnParameters; ++p)
    EXPECT_LE(std::abs(s[0].sensitivity[p]), std::abs(s[0].sensitivity[initial_error]));
}

TEST(Campaign, RunsCsvReadsBackWithOneRowPerRun) {
  const CampaignResult r = fly(8, 1);
  std::istringstream in(campaignRunsCsv(r));
  const CsvTable t = parseCsvTable(in, "runs.csv");
  EXPECT_EQ(t.names.size(), 1u + kNumDrawnParameters + 8u);
  EXPECT_EQ(t.column("run").size(), 8u);
  EXPECT_EQ(t.column("se3_rms_position_m")[5], r.runs[5].flights[0].rms_position_error_m);
}

TEST(Campaign, RunsCsvRoundTripsToTheSameRuns) {
  // What --resume continues from: every number read back exactly (shortest round-trip form).
  const CampaignResult r = fly(10, 2);
  const std::vector<CampaignRun> back =
      parseCampaignRunsCsv(campaignRunsCsv(r), r.controllers, 3, "runs.csv");
  ASSERT_EQ(back.size(), r.runs.size());
  bool some_diverged = false;
  for (std::size_t k = 0; k < back.size(); ++k) {
    EXPECT_EQ(back[k].seed, r.runs[k].seed);
    EXPECT_EQ(back[k].drawn, r.runs[k].drawn);
    const CampaignFlight &a = back[k].flights[0], &b = r.runs[k].flights[0];
    EXPECT_EQ(a.rms_position_error_m, b.rms_position_error_m);
    EXPECT_EQ(a.diverged_at_s, b.diverged_at_s);
    EXPECT_EQ(a.cause, b.cause);
    some_diverged = some_diverged || b.diverged;
  }
  EXPECT_TRUE(some_diverged);
  EXPECT_EQ(campaignRunsCsv({r.controllers, back, true}), campaignRunsCsv(r));
  EXPECT_THROW(parseCampaignRunsCsv(campaignRunsCsv(r), {ControllerKind::kFlEmc}, 3, "runs.csv"),
               std::invalid_argument);
}

}  // namespace
}  // namespace flemc
