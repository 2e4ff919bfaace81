#include "flemc/logs/csv_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "flemc/logs/atomic_file.hpp"
#include "flemc/logs/flight_log_csv.hpp"
#include "support/test_paths.hpp"

namespace flemc {
namespace {

const std::string kShared = test::sharedDir() + "/flight-logs/";

CsvTable parse(const std::string& text, const CsvReadOptions& options = {}) {
  std::istringstream in(text);
  return parseCsvTable(in, "test.csv", options);
}

// The CsvError for bad text, or a failure if none is thrown.
CsvError errorOf(const std::string& text, const CsvReadOptions& options = {}) {
  try {
    parse(text, options);
  } catch (const CsvError& e) {
    return e;
  }
  ADD_FAILURE() << "no CsvError for:\n" << text;
  return CsvError("", 0, "", "");
}

std::filesystem::path freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("flemc_csv_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(CsvTable, ReadsNumbersQuotesCommentsAndCrlf) {
  const CsvTable t = parse(
      "# a comment\r\n"
      "t, \"x\" ,flag\r\n"
      "0,1.5,true\r\n"
      "\r\n"
      "0.5, -2e-3 ,FALSE\r\n"
      "\"1\",+4,1\r\n");
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "x", "flag"}));
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.column("x"), (std::vector<double>{1.5, -2e-3, 4}));
  EXPECT_EQ(t.column("flag"), (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(t.line_numbers, (std::vector<std::size_t>{3, 5, 6}));
  EXPECT_EQ(t.skipped_lines, 2u);
}

TEST(CsvTable, ReadsOnlyRequestedColumns) {
  CsvReadOptions o;
  o.columns = {"b"};
  const CsvTable t = parse("a,b,c\nnot-a-number,2,x\n3,4,y\n", o);
  EXPECT_EQ(t.names, (std::vector<std::string>{"b"}));
  EXPECT_EQ(t.column("b"), (std::vector<double>{2, 4}));
}

TEST(CsvTable, MissingRequestedColumnNamesFileAndColumns) {
  CsvReadOptions o;
  o.columns = {"t", "vz", "qw"};
  const CsvError e = errorOf("t,vx\n0,1\n1,2\n", o);
  const std::string what = e.what();
  EXPECT_EQ(e.file(), "test.csv");
  EXPECT_EQ(e.line(), 1u);
  EXPECT_NE(what.find("'vz'"), std::string::npos) << what;
  EXPECT_NE(what.find("'qw'"), std::string::npos) << what;
  EXPECT_NE(what.find("t, vx"), std::string::npos) << what;  // lists what the header has
}

TEST(CsvTable, NonNumericCellNamesLineAndColumn) {
  const CsvError e = errorOf("t,x,y\n0,1,2\n1,abc,3\n");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.column(), "column 'x' (2)");
  EXPECT_NE(std::string(e.what()).find("test.csv:3: column 'x' (2): 'abc' is not a number"),
            std::string::npos)
      << e.what();
}

TEST(CsvTable, NanRowsRejectedOrDroppedWithACount) {
  const std::string text = "t,x\n0,1\n1,nan\n2,\n3,inf\n4,5\n";
  const CsvError e = errorOf(text);
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.column(), "column 'x' (2)");
  CsvReadOptions drop;
  drop.nan_rows = NanRowPolicy::kDrop;
  const CsvTable t = parse(text, drop);
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.dropped_nan_rows, 3u);
  EXPECT_EQ(t.column("x"), (std::vector<double>{1, 5}));
  EXPECT_EQ(t.line_numbers, (std::vector<std::size_t>{2, 6}));
}

TEST(CsvTable, TimestampsMustStrictlyIncrease) {
  CsvReadOptions o;
  o.time_column = "t";
  const CsvError dup = errorOf("x,t\n1,0\n2,0.5\n3,0.5\n", o);
  EXPECT_EQ(dup.line(), 4u);
  EXPECT_EQ(dup.column(), "column 't' (2)");
  EXPECT_NE(std::string(dup.what()).find("duplicate timestamp"), std::string::npos);
  EXPECT_NE(std::string(dup.what()).find("line 3"), std::string::npos);
  const CsvError back = errorOf("t\n0\n1\n0.5\n", o);
  EXPECT_EQ(back.line(), 4u);
  EXPECT_NE(std::string(back.what()).find("backwards"), std::string::npos);
  o.columns = {"x"};  // the time column is read even when not listed
  const CsvError missing = errorOf("x,y\n1,2\n", o);
  EXPECT_NE(std::string(missing.what()).find("'t'"), std::string::npos);
}

TEST(CsvTable, TooFewRowsAndMalformedRows) {
  CsvReadOptions o;
  o.min_rows = 3;
  const CsvError few = errorOf("t\n0\n1\n", o);
  EXPECT_EQ(few.file(), "test.csv");
  EXPECT_NE(std::string(few.what()).find("2 data row(s)"), std::string::npos);
  const CsvError cells = errorOf("a,b\n1,2\n3\n");
  EXPECT_EQ(cells.line(), 3u);
  EXPECT_NE(std::string(cells.what()).find("1 cells, the header 2"), std::string::npos);
  const CsvError dup = errorOf("a,b,a\n1,2,3\n");
  EXPECT_EQ(dup.line(), 1u);
  EXPECT_EQ(dup.column(), "column 'a' (3)");
  EXPECT_EQ(errorOf("").line(), 0u);
  EXPECT_EQ(errorOf("a\n\"1\n").line(), 2u);  // unclosed quote
  EXPECT_THROW(readCsvTable("/nonexistent/x.csv"), CsvError);
  CsvReadOptions zero_rows;
  zero_rows.min_rows = 0;
  EXPECT_THROW(zero_rows.validate(), std::invalid_argument);
}

TEST(CsvTable, WriterRoundTripsExactlyThroughATemporaryFile) {
  const auto dir = freshDir("roundtrip");
  const std::vector<std::string> names{"t", "v"};
  const std::vector<std::vector<double>> cols{
      {0.0, 0.1, 1.0 / 3.0, 1e-300},
      {-0.0, 123456789.123456789, std::numeric_limits<double>::max(), -2.5e-7}};
  const auto path = dir / "table.csv";
  writeCsvTable(path, names, cols);
  const CsvTable back = readCsvTable(path);
  EXPECT_EQ(back.names, names);
  EXPECT_EQ(back.columns, cols);  // shortest round-trip formatting: bit-exact
  // Only the target exists: the temporary file was renamed, not left behind.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "table.csv");
  }
  EXPECT_EQ(files, 1u);
  // Missing folders are created; a folder that cannot exist (a file is in the way) is an error.
  std::ofstream(dir / "blocker") << "not a folder";
  EXPECT_THROW(writeCsvTable(dir / "blocker" / "x.csv", names, cols), std::runtime_error);
  std::filesystem::remove(dir / "blocker");
  EXPECT_THROW(formatCsvTable({"a"}, {{1.0}, {2.0}}), std::invalid_argument);
  EXPECT_THROW(formatCsvTable({"a", "b"}, {{1.0}, {2.0, 3.0}}), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

TEST(CsvTable, ReadsForeignFlightLogsAsPlainTables) {
  const std::string iris = kShared + "gazebo-iris/quadrotor_model.csv";
  const std::string cf = kShared + "crazyflie/motor_E8_log00.csv";
  if (!std::filesystem::exists(iris) || !std::filesystem::exists(cf))
    GTEST_SKIP() << "shared flight logs not present next to the repository";
  CsvReadOptions o;
  o.time_column = "timestamp";
  const CsvTable a = readCsvTable(iris, o);
  EXPECT_EQ(a.names.size(), 30u);
  EXPECT_EQ(a.names.front(), "");  // pandas' unnamed index column
  EXPECT_EQ(a.rows(), 5564u);      // 5565 lines minus the header
  EXPECT_EQ(a.column("timestamp").front(), 13550000.0);
  EXPECT_TRUE(a.has("acc_b_z") && a.has("landed") && a.has("q3"));

  o.time_column = "t_s";
  const CsvTable b = readCsvTable(cf, o);
  EXPECT_EQ(b.names.size(), 21u);
  EXPECT_EQ(b.rows(), 2604u);
  EXPECT_DOUBLE_EQ(b.column("t_s").back(), 35.57253);
  EXPECT_TRUE(b.has("pm.vbatMV") && b.has("stateEstimate.vz"));
  // They are foreign schemas: the canonical reader says which column it misses.
  try {
    (void)flightLogFromCsvTable(b);
    ADD_FAILURE() << "foreign CSV accepted as canonical";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.column(), "column 't'");
  }
}

// Seeded mutation fuzzing of CSV text: every outcome is a table or a CsvError.
TEST(CsvTable, SeededMutationFuzz) {
  std::string base = "t,px,py,pz,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,ax,ay,az,m1,m2,m3,m4,rpm1,rpm2,rpm3,rpm4,extra\n";
  for (int i = 0; i < 40; ++i) {
    std::ostringstream row;
    row.precision(17);
    row << 0.01 * i << ",0.1,-0.2," << 0.01 * i << ",0,0,0.5,1,0,0,0,0.01,-0.02,0.03,0,0,9.81,"
        << "400,401,402,403,399,400,401,402," << i << "\n";
    base += row.str();
  }
  constexpr int kIterations = 400;
  constexpr int kMaxMutations = 6;
  const std::string alphabet = "0123456789.,-+eE\n\r\"# naNxtrue";
  std::mt19937 rng(4242u);
  std::size_t tables = 0;
  for (int it = 0; it < kIterations; ++it) {
    std::string text = base;
    const int mutations = 1 + static_cast<int>(rng() % kMaxMutations);
    for (int m = 0; m < mutations && !text.empty(); ++m) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 4) {
        case 0: text[at] = static_cast<char>(text[at] ^ (1 << (rng() % 7))); break;
        case 1: text.insert(text.begin() + static_cast<std::ptrdiff_t>(at),
                            alphabet[rng() % alphabet.size()]); break;
        case 2: text.erase(text.begin() + static_cast<std::ptrdiff_t>(at)); break;
        default: text[at] = alphabet[rng() % alphabet.size()]; break;
      }
    }
    CsvReadOptions o;
    o.time_column = "t";
    o.nan_rows = it % 2 ? NanRowPolicy::kDrop : NanRowPolicy::kReject;
    try {
      const CsvTable t = parse(text, o);
      ++tables;
      for (const auto& c : t.columns) ASSERT_EQ(c.size(), t.rows());
      try {
        (void)flightLogFromCsvTable(t);
      } catch (const CsvError&) {
        // a damaged header or quaternion: named in the message
      }
    } catch (const CsvError& e) {
      EXPECT_NE(std::string(e.what()).find("test.csv"), std::string::npos);
    }
  }
  EXPECT_GT(tables, 0u);
}

}  // namespace
}  // namespace flemc
