// Hostile or oversized logs: what a small file could make the ULog reader, the flight-log
// extraction and the CSV reader build or iterate is bounded by its size and the stated limits;
// devices are refused. The same inputs are in tests/fuzz/corpus (built there by make_corpus.py).
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "logs/ulog_test_builder.hpp"
#include "flemc/logs/csv_table.hpp"
#include "flemc/logs/ulog_flight_log.hpp"
#include "flemc/logs/ulog_reader.hpp"

namespace flemc {
namespace {

using test::ULogBuilder;

std::vector<std::uint8_t> attitudeSample(std::uint64_t t_us) {
  std::vector<std::uint8_t> body;
  ULogBuilder::put(body, t_us);
  for (const float q : {1.0f, 0.0f, 0.0f, 0.0f}) ULogBuilder::put(body, q);
  return body;
}

// char[0] inside an array of 65535 inside another: 65535^2 empty elements a naive flattening
// walks for every subscription; each further level multiplies that by 65535.
TEST(HostileULog, ZeroSizeNestedElementsAreNotWalked) {
  ULogBuilder b;
  b.format("l0:char[0] c");
  b.format("l1:l0[65535] a");
  b.format("l2:l1[65535] b");
  b.format("vehicle_attitude:uint64_t timestamp;l2[65535] x;float[4] q");
  for (std::uint16_t id = 0; id < 50; ++id) b.subscribe(0, id, "vehicle_attitude");
  b.data(0, attitudeSample(2000));
  const ULogData log = parseULog(b.bytes(), "fanout.ulg");
  ASSERT_EQ(log.topics.size(), 1u);
  const ULogTopic& t = log.topics[0];
  EXPECT_EQ(t.column_names, (std::vector<std::string>{"q[0]", "q[1]", "q[2]", "q[3]"}));
  ASSERT_EQ(t.timestamp_us.size(), 1u);
  EXPECT_EQ(t.column("q[0]").front(), 1.0);
}

// Four attitude samples 1 ms apart and one 99 999 s later: a 1 kHz grid of 1e8 samples.
TEST(HostileULog, AGridFarFinerThanItsDataIsRefusedWithTheEstimate) {
  ULogBuilder b(0);
  b.format("vehicle_attitude:uint64_t timestamp;float[4] q");
  b.subscribe(0, 0, "vehicle_attitude");
  for (const std::uint64_t t_us : {1000ull, 2000ull, 3000ull, 99'999'000'000ull})
    b.data(0, attitudeSample(t_us));
  const ULogData log = parseULog(b.bytes(), "grid.ulg");
  try {
    flightLogFromULog(log);
    ADD_FAILURE() << "a 1e8-sample grid was built";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("grid.ulg"), std::string::npos) << what;
    EXPECT_NE(what.find("1e+08 samples"), std::string::npos) << what;
    EXPECT_NE(what.find("corrupted timestamps"), std::string::npos) << what;
  }
  // The same data at a sane span makes a grid (the bound is relative to the data).
  ULogBuilder ok(0);
  ok.format("vehicle_attitude:uint64_t timestamp;float[4] q");
  ok.subscribe(0, 0, "vehicle_attitude");
  for (std::uint64_t k = 1; k <= 5; ++k) ok.data(0, attitudeSample(1000 * k));
  EXPECT_EQ(flightLogFromULog(parseULog(ok.bytes(), "ok.ulg")).t_s.size(), 5);
}

// One 65 527-element format subscribed 1000 times: one layout, shared; decoded columns capped.
TEST(HostileULog, OneLayoutPerFormatAndTheDecodedColumnsAreCapped) {
  ULogBuilder b;
  b.format("vehicle_local_position:uint64_t timestamp;uint8_t[65527] v");
  for (int i = 0; i < 1000; ++i)
    b.subscribe(static_cast<std::uint8_t>(i % 256), static_cast<std::uint16_t>(i),
                "vehicle_local_position");
  ULogReadOptions all;
  const ULogData log = parseULog(b.bytes(), "layout.ulg", all);
  EXPECT_EQ(log.topics.size(), 256u);
  std::size_t decoded = 0, columns = 0;
  for (const ULogTopic& t : log.topics) {
    decoded += t.decoded ? 1 : 0;
    columns += t.column_names.size();
  }
  EXPECT_EQ(decoded, all.max_decoded_columns / 65527);
  EXPECT_LE(columns, all.max_decoded_columns);
  bool reported = false;
  for (const ULogIssue& i : log.issues)
    reported = reported || i.message.find("decoded columns in all") != std::string::npos;
  EXPECT_TRUE(reported);
  // Filtered out: counted, not decoded, no columns at all.
  ULogReadOptions other;
  other.topics = {"vehicle_attitude"};
  for (const ULogTopic& t : parseULog(b.bytes(), "layout.ulg", other).topics) {
    EXPECT_FALSE(t.decoded);
    EXPECT_TRUE(t.column_names.empty());
  }
}

TEST(HostileULog, FilteredTopicsStillCountAndStampTheirMessages) {
  ULogBuilder b;
  b.format("vehicle_attitude:uint64_t timestamp;float[4] q");
  b.subscribe(0, 0, "vehicle_attitude");
  b.data(0, attitudeSample(5000));
  ULogReadOptions other;
  other.topics = {"sensor_combined"};
  const ULogData log = parseULog(b.bytes(), "filtered.ulg", other);
  ASSERT_EQ(log.topics.size(), 1u);
  EXPECT_FALSE(log.topics[0].decoded);
  EXPECT_EQ(log.topics[0].message_count, 1u);
  EXPECT_EQ(log.topics[0].timestamp_us, (std::vector<std::uint64_t>{5000}));
}

TEST(HostileLogs, DevicesAreRefusedAsInputErrors) {
  EXPECT_THROW(readULog("/dev/zero"), InputError);
  EXPECT_THROW(readCsvTable("/dev/zero"), InputError);
  EXPECT_THROW(readULog("/"), InputError);
  ULogReadOptions tiny;
  tiny.max_file_bytes = 10;
  EXPECT_THROW(readULog(std::string(FLEMC_SOURCE_DIR) + "/data/logs/cubeorange-mc-hop.ulg", tiny),
               InputError);
}

// 100 000 columns: the duplicate check is linear (a quadratic one took 21 s).
TEST(HostileCsv, AWideHeaderIsReadAndADuplicateNamesBothColumns) {
  constexpr int kColumns = 100000;
  std::string header, row;
  for (int i = 0; i < kColumns; ++i) {
    if (i > 0) header += ',';
    header += 'c';
    header += std::to_string(i);
    row += (i ? ",1" : "1");
  }
  std::istringstream wide(header + "\n" + row + "\n");
  CsvReadOptions options;
  options.min_rows = 1;
  EXPECT_EQ(parseCsvTable(wide, "wide.csv", options).names.size(), kColumns);
  std::istringstream dup(header + ",c777\n" + row + ",1\n");
  try {
    parseCsvTable(dup, "dup.csv", options);
    ADD_FAILURE() << "duplicate column accepted";
  } catch (const CsvError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("column 'c777' (" + std::to_string(kColumns + 1) + ")"), std::string::npos)
        << what;
    EXPECT_NE(what.find("also column 778"), std::string::npos) << what;
  }
  // Unnamed columns (pandas' index) may repeat.
  std::istringstream unnamed(",,t\n1,2,3\n");
  EXPECT_EQ(parseCsvTable(unnamed, "unnamed.csv", options).names.size(), 3u);
}

}  // namespace
}  // namespace flemc
