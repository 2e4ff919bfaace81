// Figures (apps/figures): the data each figure plots, checked against independent
// computations on small hand-made output files; the gnuplot runner (PNG signature, failure
// leaves nothing, gnuplot missing); and `--plot` on each command end to end.
#include "figures/figures.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>

#include "flemc/logs/csv_table.hpp"

namespace flemc::figures {
namespace {

namespace fs = std::filesystem;

/// Round-off of a few arithmetic operations on numbers of order 1.
constexpr double kRoundOff = 1e-12;

bool isPng(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in && std::string(head, 8) == std::string("\x89PNG\r\n\x1a\n", 8) &&
         fs::file_size(file) > 1000;  // a real picture, not a header alone
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const FigureTable& table(const Figure& f, const std::string& name) {
  for (const auto& t : f.tables) {
    if (t.file_name == name) return t;
  }
  throw std::runtime_error("no table " + name + " in " + f.file_name);
}

std::size_t col(const FigureTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.names.size(); ++i) {
    if (t.names[i] == name) return i;
  }
  throw std::runtime_error("no column " + name + " in " + t.file_name);
}

class Figures : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("flemc_figures_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  void write(const fs::path& file, const std::string& text) const {
    fs::create_directories((dir_ / file).parent_path());
    std::ofstream(dir_ / file) << text;
  }
  struct RunResult {
    int exit_code = -1;
    std::string out, err;
  };
  /// Runs flemc with `args`; `env` is prepended to the shell command (e.g. "PATH=/x").
  RunResult run(const std::string& args, const std::string& env = "") const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command = env + " '" + FLEMC_BINARY + "' " + args + " >'" + out.string() +
                                "' 2>'" + err.string() + "'";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }
  fs::path dir_;
};

TEST(FigureText, QuotesAndEscapes) {
  EXPECT_EQ(gnuplotString("it's"), "'it''s'");
  EXPECT_EQ(gnuplotText("windy_seed1^2"), "'windy\\_seed1\\^2'");
  EXPECT_EQ(gnuplotNumber(0.1), "0.1");
  EXPECT_EQ(gnuplotNumber(std::nan("")), "NaN");
  EXPECT_EQ(shortNumber(35.312876550117643), "35.3");
}

TEST(FigureText, TableTextHasHeaderRowsAndGaps) {
  const double nan = std::nan("");
  const FigureTable t{"a.csv", {"t", "v"}, {{0, nan, 2}, {1.5, nan, nan}}};
  EXPECT_EQ(figureTableText(t), "# t,v\n0,1.5\n\n2,NaN\n");
  const FigureTable bad{"b.csv", {"t", "v"}, {{0, 1}, {1}}};
  EXPECT_THROW(figureTableText(bad), std::invalid_argument);
}

TEST_F(Figures, PlanDataSpeedTiltRatesAndWaypoints) {
  // x = t at 1 m/s, v = (3, 4, 0)-scaled columns chosen so every derived value is known.
  std::string csv = "t,x,y,z,vx,vy,vz,ax,ay,az,roll,pitch,wx,wy,wz,zeta\n";
  for (int i = 0; i <= 15; ++i) {
    const double t = 0.1 * i;
    csv += std::to_string(t) + "," + std::to_string(t) +
           ",2,1,3,4,0,0,-6,8,0.3,-0.4,0.6,0.8,-0.5,9.81\n";
  }
  write("plan/trajectory.csv", csv);
  write("plan/summary.yaml",
        "total_time_s: 1.5\ntime_allocation: fixed\ndurations_s: [0.5, 1.0]\nfeasibility:\n"
        "  max_speed: {value: 5, limit: 6, margin: 0.2, unit: m/s, t_s: 0}\n");
  const auto figures = planFigures(dir_ / "plan");
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_EQ(figures[0].file_name, "plan_path.png");
  EXPECT_EQ(figures[1].file_name, "plan_limits.png");
  const FigureTable& w = table(figures[0], "waypoints.csv");
  ASSERT_EQ(w.columns[0].size(), 3u);  // start + two segment ends
  const double expected_x[] = {0.0, 0.5, 1.5};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(w.columns[col(w, "x")][i], expected_x[i], 1e-6)
        << i;  // x = t, to_string's 6 digits
    EXPECT_DOUBLE_EQ(w.columns[col(w, "y")][i], 2.0);
  }
  const FigureTable& l = table(figures[1], "limits.csv");
  // Tilt: angle of the body z axis R_WB e3 from the vertical, with the report's
  // R_WB = Rx(roll) Ry(pitch) Rz(yaw) (README, Conventions): R_WB e3 = Rx(roll) Ry(pitch) e3.
  const double roll = 0.3, pitch = -0.4;
  const double z_b[3] = {std::sin(pitch), -std::sin(roll) * std::cos(pitch),
                         std::cos(roll) * std::cos(pitch)};
  const double tilt = std::atan2(std::hypot(z_b[0], z_b[1]), z_b[2]);
  for (std::size_t i = 0; i < l.columns[0].size(); ++i) {
    EXPECT_NEAR(l.columns[col(l, "speed")][i], 5.0, kRoundOff);
    EXPECT_NEAR(l.columns[col(l, "acceleration")][i], 10.0, kRoundOff);
    EXPECT_NEAR(l.columns[col(l, "tilt")][i], tilt, kRoundOff);
    EXPECT_NEAR(l.columns[col(l, "body_rate_xy")][i], 1.0, kRoundOff);
    EXPECT_NEAR(l.columns[col(l, "body_rate_z")][i], 0.5, kRoundOff);
  }
  EXPECT_NE(figures[1].script.find("limit 6 m/s"), std::string::npos);
}

TEST_F(Figures, PlanInputsMissingNameTheFile) {
  try {
    planFigures(dir_ / "nothing");
    FAIL() << "no error";
  } catch (const FigureError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv"), std::string::npos) << e.what();
  }
}

TEST_F(Figures, SimulationLogTableErrorAndThrust) {
  write("log.csv",
        "t,px,py,pz,px_ref,py_ref,pz_ref,rpm1,rpm2,rpm3,rpm4\n"
        "0,3,4,1,0,0,1,100,200,300,400\n"
        "0.5,1,1,2,1,1,1,1,1,1,1\n");
  const CsvTable log = readCsvTable(dir_ / "log.csv");
  Vehicle v;
  v.thrust_coefficient = 2e-6;
  const FigureTable t = simulationLogTable(log, "run0.csv", &v);
  EXPECT_NEAR(t.columns[col(t, "position_error_m")][0], 5.0, kRoundOff);
  EXPECT_NEAR(t.columns[col(t, "position_error_m")][1], 1.0, kRoundOff);
  EXPECT_NEAR(t.columns[col(t, "thrust_N")][0], 2e-6 * (1e4 + 4e4 + 9e4 + 16e4), kRoundOff);
  EXPECT_TRUE(std::isnan(simulationLogTable(log, "r.csv", nullptr).columns[12][0]));
}

TEST_F(Figures, SimulationNeedsLogs) {
  write("sim/metrics.yaml",
        "scenarios:\n  \"a\":\n    \"fl_emc\":\n      rms_position_error_m: 1\n");
  EXPECT_THROW(simulationFigures(dir_ / "sim"), FigureError);
}

TEST_F(Figures, TuneBestOverInitialPerController) {
  write("tune/summary.yaml",
        "status: finished\ncontrollers:\n  fl_emc:\n    global: {evaluations: 2}\n"
        "    local: {ran: true}\n  se3:\n    local: {ran: false}\n");
  const std::string h =
      "evaluation,stage,k,cost,rejected,best_cost\n0,initial,1,4,0,4\n"
      "1,global,2,8,0,4\n2,global,3,nan,1,4\n3,local,4,1,0,1\n";
  write("tune/history_fl_emc.csv", h);
  write("tune/history_se3.csv", h);
  const auto figures = tuneFigures(dir_ / "tune");
  ASSERT_EQ(figures.size(), 1u);
  ASSERT_EQ(figures[0].tables.size(), 2u);
  const FigureTable& t = figures[0].tables[0];
  ASSERT_EQ(t.columns[0].size(), 3u);  // the rejected candidate has no point
  EXPECT_DOUBLE_EQ(t.columns[col(t, "best_over_initial")][2], 0.25);
  // The local polish starts after the initial design and the 2 global evaluations.
  EXPECT_NE(figures[0].script.find("set arrow from 3, graph 0"), std::string::npos);
}

TEST_F(Figures, IdentifyRowsGapsAndHistogram) {
  std::string csv =
      "t,fit,validation,f_meas_x,f_meas_y,f_meas_z,f_model_x,f_model_y,f_model_z,"
      "f_residual_x,f_residual_y,f_residual_z\n";
  for (int i = 0; i < 20; ++i) {
    const int fit = i < 8 || (i >= 10 && i < 14);  // a gap at 8, 9; validation from 14 on
    const double meas = 9.8 + 0.01 * (i % 5), model = 9.8;
    csv += std::to_string(i) + "," + std::to_string(fit) + "," + std::to_string(i >= 14) + ",0,0," +
           std::to_string(meas) + ",0,0," + std::to_string(model) + ",0,0," +
           std::to_string(meas - model) + "\n";
  }
  write("id/residuals.csv", csv);
  write("id/identification.yaml",
        "translational: {specific_force_frame: world}\nvalidation:\n  specific_force:\n"
        "    z: {rmse: 0.1, r2: 0.9}\n");
  const auto figures = identifyFigures(dir_ / "id");
  ASSERT_EQ(figures.size(), 2u);  // no rotational columns
  const FigureTable& fit = table(figures[0], "fit.csv");
  ASSERT_EQ(fit.columns[0].size(), 13u);  // 12 fit rows and one gap row
  EXPECT_TRUE(std::isnan(fit.columns[0][8]));
  EXPECT_DOUBLE_EQ(fit.columns[0][9], 10.0);
  EXPECT_NEAR(fit.columns[col(fit, "residual_z")][3], 0.03, 1e-9);
  EXPECT_EQ(figures[0].script.find("f_x"), std::string::npos);  // only the fitted axis
  const FigureTable& h = table(figures[1], "histogram_z.csv");
  const double width = h.columns[0][1] - h.columns[0][0];
  for (const char* c : {"fit_density", "validation_density"}) {
    const auto& d = h.columns[col(h, c)];
    EXPECT_NEAR(std::accumulate(d.begin(), d.end(), 0.0) * width, 1.0, 1e-9) << c;
  }
}

TEST_F(Figures, RunnerWritesPngsOrNothing) {
  Figure good{"sub/good.png",
              400,
              300,
              "plot 'd.csv' using 1:2 with lines title 'd'\n",
              {{"d.csv", {"t", "v"}, {{0, 1, 2}, {0, 1, 4}}}}};
  const auto written = renderFigures({good}, dir_);
  ASSERT_EQ(written.size(), 1u);
  EXPECT_TRUE(isPng(dir_ / "sub/good.png"));
  Figure broken{"broken.png", 400, 300, "plot 'missing.csv' using 1:2\n", {}};
  good.file_name = "second.png";
  EXPECT_THROW(renderFigures({good, broken}, dir_), FigureError);
  EXPECT_FALSE(fs::exists(dir_ / "second.png"));  // all or nothing
  EXPECT_FALSE(fs::exists(dir_ / "broken.png"));
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary left: " << e.path();
  }
}

TEST_F(Figures, PlanPlotEndToEndAndWithoutGnuplot) {
  const std::string demo = std::string(FLEMC_SOURCE_DIR) + "/data/configs/demo.yaml";
  const fs::path out = dir_ / "plan";
  RunResult r = run("plan '" + demo + "' -o '" + out.string() + "' --plot");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("gnuplot"), std::string::npos) << "gnuplot warned: " << r.err;
  for (const char* f : {"plan_path.png", "plan_limits.png"}) EXPECT_TRUE(isPng(out / f)) << f;
  // The plotted tilt peaks where the planner's own feasibility check says: both sample the
  // same smooth curve (100 Hz here, ~120 points per segment there), so the peaks agree to the
  // curvature times the squared sample spacing, well below 1e-3 rad.
  constexpr double kSampledPeak_rad = 1e-3;
  const auto figures = planFigures(out);
  const FigureTable& l = table(figures[1], "limits.csv");
  const auto& tilt = l.columns[col(l, "tilt")];
  const std::string summary = slurp(out / "summary.yaml");
  const std::size_t at = summary.find("max_tilt: {value: ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(*std::max_element(tilt.begin(), tilt.end()), std::stod(summary.substr(at + 18)),
              kSampledPeak_rad);

  const fs::path bare = dir_ / "bare";
  r = run("plan '" + demo + "' -o '" + bare.string() + "' --plot", "PATH=/nonexistent");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("gnuplot not found"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(bare / "trajectory.csv"));  // the other outputs are written
  EXPECT_FALSE(fs::exists(bare / "plan_path.png"));
}

TEST_F(Figures, SimulateAndTunePlotEndToEnd) {
  write("c.yaml",
        "vehicle: hummingbird\nsimulation:\n  controllers: [fl_emc, se3]\n"
        "  hover: {position: [0, 0, 1], duration: 1}\n  scenarios:\n    - name: offset_1\n"
        "      initial_error: {position: [0.2, 0, -0.1]}\n"
        "tune:\n  controllers: [fl_emc, se3]\n  max_evaluations: 6\n  threads: 1\n"
        "  training:\n    - name: offset\n      initial_error: {position: [0.2, 0, 0]}\n");
  const std::string config = (dir_ / "c.yaml").string();
  RunResult r = run("simulate '" + config + "' -o '" + (dir_ / "sim").string() + "' --plot");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("gnuplot"), std::string::npos) << "gnuplot warned: " << r.err;
  for (const char* f : {"position_error.png", "offset_1/paths.png", "offset_1/rotors.png"}) {
    EXPECT_TRUE(isPng(dir_ / "sim" / f)) << f;
  }
  r = run("tune '" + config + "' -o '" + (dir_ / "tune").string() + "' --plot");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("gnuplot"), std::string::npos) << "gnuplot warned: " << r.err;
  EXPECT_TRUE(isPng(dir_ / "tune/tune_convergence.png"));
}

TEST_F(Figures, IdentifyPlotEndToEnd) {
  const std::string config =
      std::string(FLEMC_SOURCE_DIR) + "/data/configs/identify-crazyflie.yaml";
  const RunResult r = run("identify '" + config + "' -o '" + (dir_ / "id").string() + "' --plot");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("gnuplot"), std::string::npos) << "gnuplot warned: " << r.err;
  for (const char* f : {"identify_fit.png", "identify_residuals.png"}) {
    EXPECT_TRUE(isPng(dir_ / "id" / f)) << f;
  }
}

}  // namespace
}  // namespace flemc::figures
