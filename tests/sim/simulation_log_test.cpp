// Flight-log CSV: the canonical column order, round-trip numbers, atomic write.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flemc/sim/simulation_log.hpp"

namespace flemc {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

TEST(SimSimulationLog, HeaderStartsWithTheCanonicalSchema) {
  const std::string canonical =
      "t,px,py,pz,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ax,ay,az,m1,m2,m3,m4,rpm1,rpm2,rpm3,rpm4";
  const std::string csv = simulationLogCsv(SimulationLog{});
  EXPECT_EQ(csv.substr(0, canonical.size() + 1), canonical + ",");
  EXPECT_EQ(split(canonical).size(), static_cast<std::size_t>(kCanonicalLogColumnCount));
  EXPECT_EQ(csv, canonical + ",px_ref,py_ref,pz_ref,yaw_ref,dist_x,dist_y,dist_z,dist_psi\n");
}

TEST(SimSimulationLog, NumbersRoundTripAndFileIsWrittenAtomically) {
  SimulationLog log;
  SimulationLogRow row{};
  for (int c = 0; c < kLogColumnCount; ++c) row[c] = 0.1 * c - 1.0 / 3.0 + 1e-17 * c;
  log.rows.push_back(row);
  row[kLogT] = 1e-300;
  log.rows.push_back(row);

  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "flemc_log_test";
  std::filesystem::remove_all(dir);
  const std::filesystem::path path = dir / "nested" / "log.csv";
  writeSimulationLogCsv(log, path);
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(split(header).size(), static_cast<std::size_t>(kLogColumnCount));
  for (const SimulationLogRow& expected : log.rows) {
    ASSERT_TRUE(std::getline(in, line));
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), static_cast<std::size_t>(kLogColumnCount));
    for (int c = 0; c < kLogColumnCount; ++c) EXPECT_EQ(std::strtod(cells[c].c_str(), nullptr), expected[c]);
  }
  EXPECT_FALSE(std::getline(in, line));
  // Only the target is left in the folder (the temporary file was renamed).
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(path.parent_path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(SimSimulationLog, UnwritableTargetThrows) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "flemc_log_blocked";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  // A regular file in the way of the folder.
  EXPECT_THROW(writeSimulationLogCsv(SimulationLog{}, dir / "file" / "log.csv"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace flemc
