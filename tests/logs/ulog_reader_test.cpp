#include "flemc/logs/ulog_reader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include "logs/ulog_test_builder.hpp"
#include "flemc/logs/ulog_flight_log.hpp"
#include "support/test_paths.hpp"

namespace flemc {
namespace {

using test::ULogBuilder;

const std::string kSampleLog = std::string(FLEMC_SOURCE_DIR) + "/data/logs/cubeorange-mc-hop.ulg";
const std::string kSharedPx4 = test::sharedDir() + "/flight-logs/px4/";

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Offsets of every message in a clean log, found by walking the size fields (independent of
// the reader): [offset, type].
std::vector<std::pair<std::size_t, char>> walkMessages(const std::vector<std::uint8_t>& b) {
  std::vector<std::pair<std::size_t, char>> out;
  std::size_t pos = 16;
  while (pos + 3 <= b.size()) {
    const std::size_t size = b[pos] | (std::size_t{b[pos + 1]} << 8);
    out.emplace_back(pos, static_cast<char>(b[pos + 2]));
    pos += 3 + size;
  }
  return out;
}

bool hasIssue(const ULogData& d, ULogIssue::Kind kind) {
  return std::any_of(d.issues.begin(), d.issues.end(),
                     [kind](const ULogIssue& i) { return i.kind == kind; });
}

// Structural invariants every parse result must keep, however bad the input.
void expectConsistent(const ULogData& d, std::size_t size) {
  EXPECT_LE(d.bytes_parsed, size);
  for (const ULogTopic& t : d.topics) {
    EXPECT_LE(t.timestamp_us.size(), t.message_count);
    EXPECT_EQ(t.columns.size(), t.column_names.size());
    for (const auto& c : t.columns) {
      // Decoded columns grow together with the timestamps (when the format has a timestamp).
      if (!t.timestamp_us.empty()) {
        EXPECT_EQ(c.size(), t.timestamp_us.size());
      }
    }
  }
  for (const ULogIssue& i : d.issues) EXPECT_FALSE(i.message.empty());
}

// ------------------------------------------------------------------ the real sample log

class SampleLog : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { data_ = new ULogData(readULog(kSampleLog)); }
  static void TearDownTestSuite() {
    delete data_;
    data_ = nullptr;
  }
  static const ULogData& data() { return *data_; }
  static ULogData* data_;
};
ULogData* SampleLog::data_ = nullptr;

TEST_F(SampleLog, ParsesCleanlyToTheLastByte) {
  EXPECT_TRUE(data().clean());
  EXPECT_TRUE(data().issues.empty());
  EXPECT_EQ(data().file_size, 921631u);
  EXPECT_EQ(data().bytes_parsed, data().file_size);
  EXPECT_EQ(data().version, 1);
  EXPECT_TRUE(data().flags.present);
  EXPECT_FALSE(data().flags.dataAppended());
}

TEST_F(SampleLog, MessageCountsMatchThePublishedFacts) {
  // Counts from the flemc issue (pyulog's reading of the same file).
  const struct {
    const char* topic;
    std::uint8_t instance;
    std::size_t count;
  } facts[] = {{"sensor_combined", 0, 1298},
               {"vehicle_attitude", 0, 1298},
               {"vehicle_local_position", 0, 636},
               {"vehicle_angular_velocity", 0, 1812},
               {"actuator_outputs", 0, 65}};
  for (const auto& f : facts) {
    const ULogTopic* t = data().findTopic(f.topic, f.instance);
    ASSERT_NE(t, nullptr) << f.topic;
    EXPECT_EQ(t->message_count, f.count) << f.topic;
    EXPECT_EQ(t->timestamp_us.size(), f.count) << f.topic;
    EXPECT_EQ(t->size_mismatch_count, 0u) << f.topic;
    for (const auto& c : t->columns) EXPECT_EQ(c.size(), f.count) << f.topic;
  }
  EXPECT_EQ(data().instances("actuator_outputs").size(), 2u);  // a multi-instance topic
}

TEST_F(SampleLog, InfoAndLoggedStringsAreReadable) {
  ASSERT_TRUE(data().info.count("sys_name"));
  EXPECT_EQ(data().info.at("sys_name").text, "PX4");
  EXPECT_TRUE(data().info.at("sys_name").is_text);
  ASSERT_TRUE(data().info.count("ver_hw"));
  EXPECT_EQ(data().info.at("ver_hw").text, "CUBEPILOT_CUBEORANGE");
  EXPECT_GT(data().parameters.size(), 100u);
  // The commander's takeoff and landing messages, in that order.
  std::vector<std::string> texts;
  for (const ULogLogMessage& m : data().log_messages) texts.push_back(m.text);
  ASSERT_EQ(texts.size(), 3u);
  EXPECT_NE(texts[0].find("Takeoff detected"), std::string::npos);
  EXPECT_NE(texts[1].find("Landing detected"), std::string::npos);
  EXPECT_EQ(data().dropouts.size(), 1u);
  EXPECT_GT(data().sync_count, 0u);
}

TEST_F(SampleLog, FieldValuesArePlausible) {
  // Quaternions are logged as floats: unit norm to float rounding (a few 1e-7), 1e-5 leaves
  // room for the filter's own normalisation error.
  constexpr double kUnitNormTolerance = 1e-5;
  const ULogTopic& att = *data().findTopic("vehicle_attitude");
  for (std::size_t i = 0; i < att.message_count; ++i) {
    double n2 = 0.0;
    for (int k = 0; k < 4; ++k) n2 += std::pow(att.column("q[" + std::to_string(k) + "]")[i], 2);
    ASSERT_NEAR(std::sqrt(n2), 1.0, kUnitNormTolerance) << "message " << i;
  }
  for (const char* name : {"vehicle_attitude", "sensor_combined", "vehicle_local_position",
                           "vehicle_angular_velocity"}) {
    const auto& ts = data().findTopic(name)->timestamp_us;
    EXPECT_TRUE(std::is_sorted(ts.begin(), ts.end()) &&
                std::adjacent_find(ts.begin(), ts.end()) == ts.end())
        << name << " timestamps do not strictly increase";
  }
  // On the ground before takeoff the accelerometer reads about -g along FRD z.
  constexpr double kGravityBand_mps2 = 0.5;  // sensor noise + calibration of a real IMU
  const auto& az = data().findTopic("sensor_combined")->column("accelerometer_m_s2[2]");
  for (std::size_t i = 0; i < 100; ++i) EXPECT_NEAR(az[i], -9.81, kGravityBand_mps2);
}

TEST(ULogRealLogs, OtherPx4LogsLoad) {
  const std::string f450 = kSharedPx4 + "f450-hop.ulg";
  const std::string sitl = kSharedPx4 + "sitl-x500-events.ulg";
  if (!std::filesystem::exists(f450) || !std::filesystem::exists(sitl))
    GTEST_SKIP() << "shared flight logs not present next to the repository";
  const ULogData a = readULog(f450);
  EXPECT_TRUE(a.clean());
  EXPECT_EQ(a.bytes_parsed, a.file_size);
  EXPECT_GT(a.default_parameters.size(), 0u);  // this log has 'Q' messages
  EXPECT_EQ(a.findTopic("actuator_outputs")->message_count, 91u);
  EXPECT_EQ(a.instances("estimator_status").size(), 4u);

  const ULogData b = readULog(sitl);
  EXPECT_TRUE(b.clean());
  EXPECT_EQ(b.bytes_parsed, b.file_size);
  for (const char* topic : {"actuator_motors", "esc_status", "vehicle_thrust_setpoint",
                            "vehicle_torque_setpoint", "event", "battery_status"})
    EXPECT_NE(b.findTopic(topic), nullptr) << topic;
  // esc_status nests esc_report[8]: columns are named by path.
  const ULogTopic& esc = *b.findTopic("esc_status");
  EXPECT_GE(esc.columnIndex("esc[0].esc_rpm"), 0);
  EXPECT_GE(esc.columnIndex("esc[7].esc_voltage"), 0);
  EXPECT_EQ(esc.columnIndex("esc[8].esc_rpm"), -1);
}

// ------------------------------------------------------------------ synthetic logs

// A small log exercising every message type; returns the builder for further edits.
struct Synthetic {
  ULogBuilder b{5000};
  std::size_t appended_at = 0;

  static std::vector<std::uint8_t> escBody(std::uint64_t t, std::uint8_t count,
                                           std::int32_t rpm0, float v1, bool with_padding) {
    std::vector<std::uint8_t> p;
    ULogBuilder::put(p, t);
    p.push_back(count);
    ULogBuilder::put(p, std::string("abcd"));  // char[4] label
    for (int e = 0; e < 2; ++e) {
      ULogBuilder::put(p, t + 1 + e);                       // esc[e].timestamp
      ULogBuilder::put(p, std::int32_t(e == 0 ? rpm0 : -rpm0));  // esc[e].esc_rpm
      ULogBuilder::put(p, e == 1 ? v1 : 0.5f);              // esc[e].esc_voltage
      p.insert(p.end(), 3, 0xEE);                           // esc[e]._padding0 (kept nested)
    }
    for (float f : {1.5f, -2.5f, 3.25f}) ULogBuilder::put(p, f);  // vec[3]
    if (with_padding) p.insert(p.end(), 5, 0xEE);                 // trailing _padding0
    return p;
  }

  explicit Synthetic(bool appended = false) {
    b.flagBits(appended ? 1 : 0);
    b.format("esc_report:uint64_t timestamp;int32_t esc_rpm;float esc_voltage;uint8_t[3] _padding0;");
    b.format("esc_status:uint64_t timestamp;uint8_t esc_count;char[4] label;esc_report[2] esc;"
             "float[3] vec;uint8_t[5] _padding0;");
    b.format("all_types:uint64_t timestamp;int8_t a;uint8_t b;int16_t c;uint16_t d;int32_t e;"
             "uint32_t f;int64_t g;float h;double i;bool j;float[0] none;");
    b.infoString("sys_name", "TestRig");
    b.infoUInt32("ver_sw_release", 0x01020304u);
    b.multiInfo("perf", "first part, ", false);
    b.multiInfo("perf", "continued", true);
    b.multiInfo("perf", "", true);  // PX4 writes empty char[0] pieces too
    b.multiInfo("perf", "second", false);
    b.paramFloat("MC_ROLL_P", 6.5f);
    b.paramInt("SYS_AUTOSTART", 4001);
    b.defaultParamInt(1, "SYS_AUTOSTART", 0);
    b.subscribe(0, 7, "esc_status");
    b.subscribe(1, 8, "esc_status");
    b.subscribe(0, 9, "all_types");
    b.data(7, escBody(10000, 4, 1200, 16.5f, false));  // trailing padding omitted
    b.data(8, escBody(10010, 2, 300, 12.0f, true));    // trailing padding written
    b.logString('6', 10020, "hello");
    b.sync();
    std::vector<std::uint8_t> all;
    ULogBuilder::put(all, std::uint64_t{10030});
    ULogBuilder::put(all, std::int8_t{-5});
    ULogBuilder::put(all, std::uint8_t{250});
    ULogBuilder::put(all, std::int16_t{-30000});
    ULogBuilder::put(all, std::uint16_t{60000});
    ULogBuilder::put(all, std::int32_t{-2000000000});
    ULogBuilder::put(all, std::uint32_t{4000000000u});
    ULogBuilder::put(all, std::int64_t{-(std::int64_t{1} << 40)});
    ULogBuilder::put(all, 0.25f);
    ULogBuilder::put(all, -1.0e-300);
    ULogBuilder::put(all, std::uint8_t{1});
    b.data(9, all);
    b.dropout(120);
    b.paramFloat("MC_ROLL_P", 7.0f);  // a change in the data section
    b.taggedLogString('4', 77, 10040, "tagged");
    b.data(7, escBody(10050, 4, 1300, 16.4f, false));
    if (appended) {
      // A message cut short where the logger stopped, then the appended data.
      std::vector<std::uint8_t> cut{30, 0, 'D', 7, 0, 1, 2, 3};
      b.bytes().insert(b.bytes().end(), cut.begin(), cut.end());
      appended_at = b.bytes().size();
      std::uint64_t off = appended_at;
      std::memcpy(b.bytes().data() + ULogBuilder::kAppendedOffset0Position, &off, sizeof off);
      b.data(7, escBody(10060, 4, 1400, 16.3f, false));
    }
    b.unsubscribe(8);
  }
};

TEST(ULogSynthetic, DecodesEveryMessageType) {
  Synthetic s;
  const ULogData d = parseULog(s.b.bytes(), "synthetic.ulg");
  EXPECT_TRUE(d.issues.empty()) << d.issues.front().message;
  EXPECT_EQ(d.bytes_parsed, s.b.bytes().size());
  EXPECT_EQ(d.start_timestamp_us, 5000u);
  EXPECT_EQ(d.info.at("sys_name").text, "TestRig");
  EXPECT_EQ(d.info.at("ver_sw_release").number, double(0x01020304u));
  ASSERT_EQ(d.multi_info.at("perf").size(), 2u);
  EXPECT_EQ(d.multi_info.at("perf")[0].text, "first part, continued");
  EXPECT_EQ(d.multi_info.at("perf")[1].text, "second");
  EXPECT_EQ(d.parameters.at("MC_ROLL_P"), 6.5);  // the first value
  EXPECT_EQ(d.parameters.at("SYS_AUTOSTART"), 4001.0);
  ASSERT_EQ(d.parameter_changes.size(), 1u);
  EXPECT_EQ(d.parameter_changes[0].value, 7.0);
  EXPECT_EQ(d.parameter_changes[0].timestamp_us, 10030u);
  ASSERT_EQ(d.default_parameters.size(), 1u);
  EXPECT_EQ(d.default_parameters[0].default_types, 1);
  ASSERT_EQ(d.log_messages.size(), 2u);
  EXPECT_EQ(d.log_messages[0].text, "hello");
  EXPECT_FALSE(d.log_messages[0].has_tag);
  EXPECT_EQ(d.log_messages[1].tag, 77);
  EXPECT_EQ(d.log_messages[1].timestamp_us, 10040u);
  ASSERT_EQ(d.dropouts.size(), 1u);
  EXPECT_EQ(d.dropouts[0].duration_ms, 120);
  EXPECT_EQ(d.dropouts[0].timestamp_us, 10030u);
  EXPECT_DOUBLE_EQ(d.totalDropoutSeconds(), 0.12);
  EXPECT_EQ(d.sync_count, 1u);
}

TEST(ULogSynthetic, NestedArraysPaddingAndInstances) {
  Synthetic s;
  const ULogData d = parseULog(s.b.bytes(), "synthetic.ulg");
  const ULogTopic& esc0 = *d.findTopic("esc_status", 0);
  const std::vector<std::string> expected{
      "esc_count",       "esc[0].timestamp", "esc[0].esc_rpm", "esc[0].esc_voltage",
      "esc[1].timestamp", "esc[1].esc_rpm",  "esc[1].esc_voltage", "vec[0]", "vec[1]", "vec[2]"};
  EXPECT_EQ(esc0.column_names, expected);  // no char label, no padding, timestamp apart
  ASSERT_EQ(esc0.message_count, 2u);
  EXPECT_EQ(esc0.timestamp_us, (std::vector<std::uint64_t>{10000, 10050}));
  EXPECT_EQ(esc0.column("esc[0].esc_rpm"), (std::vector<double>{1200, 1300}));
  EXPECT_EQ(esc0.column("esc[1].esc_rpm"), (std::vector<double>{-1200, -1300}));
  EXPECT_EQ(esc0.column("esc[1].timestamp")[0], 10002.0);
  EXPECT_FLOAT_EQ(static_cast<float>(esc0.column("esc[1].esc_voltage")[1]), 16.4f);
  EXPECT_EQ(esc0.column("vec[2]")[0], 3.25);
  const ULogTopic& esc1 = *d.findTopic("esc_status", 1);
  EXPECT_EQ(esc1.message_count, 1u);
  EXPECT_EQ(esc1.column("esc_count")[0], 2.0);
  EXPECT_EQ(d.instances("esc_status").size(), 2u);
  EXPECT_THROW(esc0.column("label"), std::out_of_range);
}

TEST(ULogSynthetic, AllBasicTypesDecodeExactly) {
  Synthetic s;
  const ULogData d = parseULog(s.b.bytes(), "synthetic.ulg");
  const ULogTopic& t = *d.findTopic("all_types");
  const std::pair<const char*, double> values[] = {
      {"a", -5}, {"b", 250}, {"c", -30000}, {"d", 60000}, {"e", -2000000000}, {"f", 4000000000.0},
      {"g", -1099511627776.0}, {"h", 0.25}, {"i", -1.0e-300}, {"j", 1}};
  for (const auto& [name, v] : values) EXPECT_EQ(t.column(name).at(0), v) << name;
}

TEST(ULogSynthetic, AppendedDataIsReadFromItsOffset) {
  Synthetic s(true);
  const ULogData d = parseULog(s.b.bytes(), "appended.ulg");
  EXPECT_TRUE(d.flags.dataAppended());
  EXPECT_EQ(d.flags.appended_offsets[0], s.appended_at);
  EXPECT_TRUE(d.clean());
  const ULogTopic& esc0 = *d.findTopic("esc_status", 0);
  EXPECT_EQ(esc0.timestamp_us, (std::vector<std::uint64_t>{10000, 10050, 10060}));

  // The same bytes without the DATA_APPENDED flag: the cut message is a corruption.
  std::vector<std::uint8_t> unflagged = s.b.bytes();
  unflagged[16 + 3 + 8] = 0;
  const ULogData u = parseULog(unflagged, "unflagged.ulg");
  EXPECT_FALSE(u.clean());
}

TEST(ULogSynthetic, TrailingPaddingMayBeOmittedButOtherSizesAreMismatches) {
  ULogBuilder b;
  b.format("m:uint64_t timestamp;float x;uint8_t[4] _padding0;");
  b.subscribe(0, 1, "m");
  std::vector<std::uint8_t> p;
  ULogBuilder::put(p, std::uint64_t{1});
  ULogBuilder::put(p, 2.0f);
  b.data(1, p);            // 12 bytes: padding omitted
  p.insert(p.end(), 4, 0);
  b.data(1, p);            // 16 bytes: full
  p.push_back(0);
  const std::size_t bad = b.data(1, p);  // 17 bytes: too long
  const ULogData d = parseULog(b.bytes(), "padding.ulg");
  const ULogTopic& m = *d.findTopic("m");
  EXPECT_EQ(m.message_count, 3u);
  EXPECT_EQ(m.timestamp_us.size(), 2u);
  EXPECT_EQ(m.size_mismatch_count, 1u);
  ASSERT_TRUE(hasIssue(d, ULogIssue::Kind::kSizeMismatch));
  EXPECT_EQ(d.issues.front().offset, bad);
}

TEST(ULogSynthetic, TopicFilterCountsButDoesNotDecode) {
  Synthetic s;
  ULogReadOptions options;
  options.topics = {"all_types"};
  const ULogData d = parseULog(s.b.bytes(), "filtered.ulg", options);
  const ULogTopic& esc = *d.findTopic("esc_status");
  EXPECT_FALSE(esc.decoded);
  EXPECT_TRUE(esc.columns.empty());
  EXPECT_EQ(esc.message_count, 2u);
  EXPECT_EQ(esc.timestamp_us.size(), 2u);  // stamps are kept for rates
  EXPECT_TRUE(d.findTopic("all_types")->decoded);
  ULogReadOptions empty_name;
  empty_name.topics = {""};
  EXPECT_THROW(empty_name.validate(), std::invalid_argument);
}

TEST(ULogSynthetic, UnknownNestedFormatIsReportedNotDecoded) {
  ULogBuilder b;
  b.format("outer:uint64_t timestamp;missing_t inner;");
  b.subscribe(0, 1, "outer");
  b.data(1, std::vector<std::uint8_t>(16, 0));
  const ULogData d = parseULog(b.bytes(), "nested.ulg");
  EXPECT_TRUE(hasIssue(d, ULogIssue::Kind::kUnknownFormat));
  EXPECT_EQ(d.findTopic("outer")->message_count, 1u);
  EXPECT_FALSE(d.findTopic("outer")->decoded);
}

TEST(ULogSynthetic, SelfNestingFormatDoesNotRecurseForever) {
  ULogBuilder b;
  b.format("loop:uint64_t timestamp;loop again;");
  b.format("ping:uint64_t timestamp;pong x;");
  b.format("pong:uint8_t y;ping z;");
  b.subscribe(0, 1, "loop");
  b.subscribe(0, 2, "ping");
  const ULogData d = parseULog(b.bytes(), "loop.ulg");
  std::size_t unknown = 0;
  for (const ULogIssue& i : d.issues) unknown += i.kind == ULogIssue::Kind::kUnknownFormat;
  EXPECT_EQ(unknown, 2u);
  EXPECT_FALSE(d.findTopic("loop")->decoded);
}

TEST(ULogSynthetic, NotAULogThrows) {
  EXPECT_THROW(parseULog(std::vector<std::uint8_t>(10, 0), "short.ulg"), ULogError);
  std::vector<std::uint8_t> bad(64, 0);
  EXPECT_THROW(parseULog(bad, "magic.ulg"), ULogError);
  EXPECT_THROW(readULog("/nonexistent/file.ulg"), ULogError);
  try {
    parseULog(bad, "magic.ulg");
  } catch (const ULogError& e) {
    EXPECT_NE(std::string(e.what()).find("magic.ulg"), std::string::npos);
  }
}

TEST(ULogSynthetic, UnknownIncompatibleFlagIsRefused) {
  ULogBuilder b;
  b.flagBits(0, 0, 0, /*incompat1=*/0x4);
  EXPECT_THROW(parseULog(b.bytes(), "future.ulg"), ULogError);
  ULogBuilder c;
  c.flagBits(0, 0, /*compat0=*/0xFF);  // unknown compatible flags are fine
  EXPECT_NO_THROW(parseULog(c.bytes(), "compat.ulg"));
}

TEST(ULogSynthetic, RemovedSubscriptionDataIsCorruption) {
  ULogBuilder b;
  b.format("m:uint64_t timestamp;");
  b.subscribe(0, 1, "m");
  b.data(1, std::vector<std::uint8_t>(8, 0));
  b.unsubscribe(1);
  const std::size_t at = b.data(1, std::vector<std::uint8_t>(8, 0));
  const ULogData d = parseULog(b.bytes(), "removed.ulg");
  ASSERT_TRUE(hasIssue(d, ULogIssue::Kind::kCorrupted));
  EXPECT_EQ(d.issues.front().offset, at);
  EXPECT_NE(d.issues.front().message.find("byte " + std::to_string(at)), std::string::npos);
  EXPECT_EQ(d.findTopic("m")->timestamp_us.size(), 1u);
}

// ------------------------------------------------------------------ damaged files

TEST(ULogDamage, TruncatedAtManyOffsetsNeverCrashes) {
  const std::vector<std::uint8_t> full = readBytes(kSampleLog);
  ASSERT_FALSE(full.empty());
  const ULogData whole = parseULog(full, "whole");
  const std::size_t whole_count = whole.findTopic("sensor_combined")->message_count;
  std::set<std::size_t> boundaries;
  for (const auto& [offset, type] : walkMessages(full)) boundaries.insert(offset);
  for (std::size_t cut : {std::size_t{0}, std::size_t{15}, std::size_t{16}, std::size_t{17},
                          std::size_t{18}, std::size_t{60}, std::size_t{1000}, std::size_t{30000},
                          full.size() / 3, full.size() / 2, full.size() - 1}) {
    std::vector<std::uint8_t> part(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut));
    if (cut < 16) {
      EXPECT_THROW(parseULog(part, "cut"), ULogError) << cut;
      continue;
    }
    const ULogData d = parseULog(part, "cut.ulg");
    expectConsistent(d, cut);
    if (boundaries.count(cut) || cut == 16) {
      EXPECT_EQ(d.bytes_parsed, cut) << cut;  // cut between messages: a clean shorter log
    } else {
      ASSERT_TRUE(hasIssue(d, ULogIssue::Kind::kTruncated)) << cut;
      EXPECT_NE(d.issues.back().message.find("byte "), std::string::npos);
      EXPECT_LT(d.bytes_parsed, cut);
    }
    if (const ULogTopic* t = d.findTopic("sensor_combined")) {
      EXPECT_LE(t->message_count, whole_count);
    }
  }
}

TEST(ULogDamage, CorruptedMessageIsReportedAndParsingResyncs) {
  const std::vector<std::uint8_t> full = readBytes(kSampleLog);
  const auto messages = walkMessages(full);
  // A data message in the middle of the file gets an impossible type byte.
  std::size_t target = 0;
  for (const auto& [offset, type] : messages)
    if (type == 'D' && offset > full.size() / 2) {
      target = offset;
      break;
    }
  ASSERT_GT(target, 0u);
  std::vector<std::uint8_t> bytes = full;
  bytes[target + 2] = 0x01;
  const ULogData d = parseULog(bytes, "corrupt.ulg");
  expectConsistent(d, bytes.size());
  ASSERT_FALSE(d.clean());
  EXPECT_EQ(d.issues.front().kind, ULogIssue::Kind::kCorrupted);
  EXPECT_EQ(d.issues.front().offset, target);
  EXPECT_NE(d.issues.front().message.find("byte " + std::to_string(target)), std::string::npos);
  EXPECT_NE(d.issues.front().message.find("parsed "), std::string::npos);
  ASSERT_TRUE(hasIssue(d, ULogIssue::Kind::kResynchronised));
  // The log has a sync marker every few tens of kB: most data survives.
  const std::size_t kept = d.findTopic("sensor_combined")->message_count;
  EXPECT_LT(kept, 1298u);
  EXPECT_GT(kept, 1100u);

  ULogReadOptions stop;
  stop.resync_on_corruption = false;
  const ULogData s = parseULog(bytes, "corrupt.ulg", stop);
  EXPECT_EQ(s.bytes_parsed, target);
  EXPECT_FALSE(hasIssue(s, ULogIssue::Kind::kResynchronised));
  EXPECT_LT(s.findTopic("sensor_combined")->message_count, kept);
}

// Seeded mutation fuzzing: flip, insert and delete random bytes. The reader (and the flight
// layer on top) must return or throw ULogError / std::invalid_argument, never crash; run under
// the sanitizers in CI this catches out-of-bounds reads and UB.
TEST(ULogDamage, SeededMutationFuzz) {
  const std::vector<std::uint8_t> full = readBytes(kSampleLog);
  // The first 96 KiB hold the header, every definition, the parameters and the first data; most
  // iterations use that prefix so hundreds of runs stay fast under the sanitizers.
  constexpr std::size_t kPrefixBytes = 96 * 1024;
  constexpr int kIterations = 300;
  constexpr int kFullFileEvery = 50;  // every 50th iteration mutates the whole file
  constexpr int kMaxMutations = 12;
  std::mt19937 rng(20240611u);
  std::size_t parsed_ok = 0;
  for (int it = 0; it < kIterations; ++it) {
    std::vector<std::uint8_t> bytes(full.begin(), it % kFullFileEvery == 0
                                                      ? full.end()
                                                      : full.begin() + kPrefixBytes);
    const int mutations = 1 + static_cast<int>(rng() % kMaxMutations);
    for (int m = 0; m < mutations && !bytes.empty(); ++m) {
      const std::size_t at = rng() % bytes.size();
      switch (rng() % 3) {
        case 0: bytes[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8)); break;
        case 1: bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                             static_cast<std::uint8_t>(rng())); break;
        default: bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at)); break;
      }
    }
    try {
      const ULogData d = parseULog(bytes, "fuzz.ulg");
      expectConsistent(d, bytes.size());
      ++parsed_ok;
      try {
        (void)flightLogFromULog(d);
      } catch (const std::invalid_argument&) {
        // no usable signals in a damaged prefix is a fine answer
      }
    } catch (const ULogError&) {
      // header or flag bits destroyed: a clear refusal is a fine answer
    }
  }
  EXPECT_GT(parsed_ok, static_cast<std::size_t>(kIterations / 2));  // the fuzzer reaches the parser
}

}  // namespace
}  // namespace flemc
