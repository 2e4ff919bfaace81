#include "flemc/logs/ulog_writer.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include "flemc/logs/atomic_file.hpp"
#include "flemc/logs/ulog_format.hpp"
#include "flemc/model/ned_frames.hpp"

namespace flemc {
namespace {

constexpr std::array<std::uint8_t, 7> kFileMagic{0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35};
constexpr std::uint8_t kFileVersion = 1;
constexpr std::size_t kFlagBitsBytes = 8 + 8 + 3 * 8;  // compat, incompat, appended offsets
constexpr double kMicrosecondsPerSecond = 1e6;
constexpr double kRpmPerRadPerSecond = 60.0 / (2.0 * std::numbers::pi);
// PX4's OutputFunction of Motor1 (Motor k is 101 + k - 1), the reader's ESC-to-motor match.
constexpr std::uint8_t kActuatorFunctionMotor1 = 101;
constexpr int kMotors = 4;
constexpr int kEscSlots = 8;             // esc_status.esc[8] in PX4
constexpr int kActuatorMotorSlots = 12;  // actuator_motors.control[12] in PX4
// A rate is compared with a sample time in units of the topic's period; this slack keeps a
// sample that lies on its due time (up to double rounding of t * rate) from being skipped.
constexpr double kDueTimeSlackPeriods = 1e-9;

static_assert(std::endian::native == std::endian::little,
              "ULog is little endian; the writer stores values in native order");

// Appends raw bytes (resize + memcpy: GCC 12 misreads vector::insert of a few bytes as an
// overflow under -Werror=stringop-overflow).
void appendRaw(std::vector<std::uint8_t>& out, const void* bytes, std::size_t count) {
  if (count == 0) return;
  const std::size_t at = out.size();
  out.resize(at + count);
  std::memcpy(out.data() + at, bytes, count);
}

// Message bytes, little endian.
class Bytes {
 public:
  template <typename T>
  void put(T value) {
    const auto raw = std::bit_cast<std::array<std::uint8_t, sizeof(T)>>(value);
    appendRaw(data, raw.data(), raw.size());
  }
  void putText(std::string_view s) { appendRaw(data, s.data(), s.size()); }
  void putFloat(double v) { put(static_cast<float>(v)); }
  template <int N>
  void putFloats(const Eigen::Matrix<double, N, 1>& v) {
    for (int k = 0; k < N; ++k) putFloat(v[k]);
  }
  std::vector<std::uint8_t> data;
};

// A message: [uint16 size][uint8 type][payload].
void appendMessage(std::vector<std::uint8_t>& out, char type, const std::vector<std::uint8_t>& payload) {
  if (payload.size() > kULogMaxMessageBytes)
    throw std::logic_error("ULog writer: message larger than 65535 bytes");
  Bytes header;
  header.put(static_cast<std::uint16_t>(payload.size()));
  header.put(static_cast<std::uint8_t>(type));
  appendRaw(out, header.data.data(), header.data.size());
  appendRaw(out, payload.data(), payload.size());
}

struct Sample {
  const FlightLog& log;
  Eigen::Index i;
  std::uint64_t timestamp_us;
};

// One topic: its format (PX4 field names and types; padding keeps PX4's alignment), the
// signal it needs, and how a sample becomes its payload (after the timestamp fields).
struct TopicSpec {
  std::string_view name;
  std::string_view fields;  // the format after "name:"
  std::vector<FlightSignal> signals;  // all needed for the topic to be written
  std::function<void(const Sample&, const ULogWriteOptions&, Bytes&)> payload;
};

Vec3 row3(const FlightLog::Matrix3Col& m, Eigen::Index i) { return m.row(i).transpose(); }

const std::vector<TopicSpec>& topicSpecs() {
  static const std::vector<TopicSpec> specs{
      {"vehicle_local_position",
       "uint64_t timestamp;uint64_t timestamp_sample;float x;float y;float z;float vx;float vy;"
       "float vz;",
       {FlightSignal::kPosition, FlightSignal::kVelocity},
       [](const Sample& s, const ULogWriteOptions&, Bytes& b) {
         b.put(s.timestamp_us);
         b.putFloats<3>(nedFromWorld(row3(s.log.p_W_m, s.i)));
         b.putFloats<3>(nedFromWorld(row3(s.log.v_W_mps, s.i)));
       }},
      {"vehicle_attitude", "uint64_t timestamp;uint64_t timestamp_sample;float[4] q;",
       {FlightSignal::kAttitude},
       [](const Sample& s, const ULogWriteOptions&, Bytes& b) {
         b.put(s.timestamp_us);
         b.putFloats<4>(nedFrdWxyzFromAttitude(s.log.q_WB_wxyz.row(s.i).transpose()));
       }},
      {"vehicle_angular_velocity", "uint64_t timestamp;uint64_t timestamp_sample;float[3] xyz;",
       {FlightSignal::kBodyRate},
       [](const Sample& s, const ULogWriteOptions&, Bytes& b) {
         b.put(s.timestamp_us);
         b.putFloats<3>(frdFromBody(row3(s.log.w_B_radps, s.i)));
       }},
      // sensor_combined has no timestamp_sample: its timestamp is the gyro sample time.
      {"sensor_combined",
       "uint64_t timestamp;float[3] gyro_rad;uint32_t gyro_integral_dt;"
       "int32_t accelerometer_timestamp_relative;float[3] accelerometer_m_s2;"
       "uint32_t accelerometer_integral_dt;",
       {FlightSignal::kBodyRate, FlightSignal::kSpecificForce},
       [](const Sample& s, const ULogWriteOptions&, Bytes& b) {
         b.putFloats<3>(frdFromBody(row3(s.log.w_B_radps, s.i)));
         b.put(std::uint32_t{0});  // integral dt: the simulator samples, it does not integrate
         b.put(std::int32_t{0});   // accelerometer sampled with the gyro
         b.putFloats<3>(frdFromBody(row3(s.log.f_B_mps2, s.i)));
         b.put(std::uint32_t{0});
       }},
      {"actuator_motors",
       "uint64_t timestamp;uint64_t timestamp_sample;uint16_t reversible_flags;"
       "uint8_t[2] _padding0;float[12] control;",
       {FlightSignal::kMotorCommand},
       [](const Sample& s, const ULogWriteOptions& o, Bytes& b) {
         b.put(s.timestamp_us);
         b.put(std::uint16_t{0});
         b.put(std::uint16_t{0});  // padding
         for (int k = 0; k < kActuatorMotorSlots; ++k)
           b.putFloat(k < kMotors ? s.log.motor_cmd(s.i, k) / o.motor_speed_max_radps
                                  : std::nan(""));  // NaN: output not used, as PX4 logs it
       }},
      {"esc_status",
       "uint64_t timestamp;uint16_t counter;uint8_t esc_count;uint8_t esc_online_flags;"
       "uint8_t[4] _padding0;esc_report[8] esc;",
       {FlightSignal::kRotorSpeed},
       [](const Sample& s, const ULogWriteOptions&, Bytes& b) {
         b.put(static_cast<std::uint16_t>(s.i));  // counter (wraps, as PX4's)
         b.put(static_cast<std::uint8_t>(kMotors));
         b.put(static_cast<std::uint8_t>((1u << kMotors) - 1u));
         b.put(std::uint32_t{0});  // padding
         for (int e = 0; e < kEscSlots; ++e) {
           b.put(e < kMotors ? s.timestamp_us : std::uint64_t{0});
           const double rpm = e < kMotors ? s.log.rotor_speed_radps(s.i, e) * kRpmPerRadPerSecond : 0.0;
           b.put(static_cast<std::int32_t>(std::lround(rpm)));
           b.put(static_cast<std::uint8_t>(e < kMotors ? kActuatorFunctionMotor1 + e : 0));
           b.put(std::array<std::uint8_t, 3>{});  // padding
         }
       }},
  };
  return specs;
}

// Nested formats the topics use.
constexpr std::string_view kEscReportFormat =
    "esc_report:uint64_t timestamp;int32_t esc_rpm;uint8_t actuator_function;uint8_t[3] _padding0;";

void appendInfo(std::vector<std::uint8_t>& out, std::string_view key, std::string_view value) {
  Bytes p;
  const std::string typed_key = "char[" + std::to_string(value.size()) + "] " + std::string(key);
  p.put(static_cast<std::uint8_t>(typed_key.size()));
  p.putText(typed_key);
  p.putText(value);
  appendMessage(out, 'I', p.data);
}

bool wanted(const TopicSpec& spec, const FlightLog& log, const ULogWriteOptions& options) {
  for (FlightSignal signal : spec.signals) {
    if (!log.has(signal)) return false;
    if (signal == FlightSignal::kMotorCommand && !(options.motor_speed_max_radps > 0.0)) return false;
  }
  return true;
}

}  // namespace

const std::vector<std::string>& ulogWriterTopics() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const TopicSpec& s : topicSpecs()) n.emplace_back(s.name);
    return n;
  }();
  return names;
}

const std::map<std::string, double>& ulogDefaultRatesHz() {
  // PX4's logger default profile (src/modules/logger/logged_topics.cpp, v1.16):
  // vehicle_local_position every 100 ms, vehicle_attitude 50 ms, vehicle_angular_velocity 20 ms,
  // actuator_motors 100 ms. sensor_combined and esc_status are logged there at the rate they
  // are published: sensor_combined at the IMU integration rate (IMU_INTEG_RATE, 200 Hz by
  // default); esc_status depends on the ESC protocol's telemetry, here a slow 4 Hz (which
  // identify refuses as an input: a user's log with such telemetry gets the same answer).
  static const std::map<std::string, double> rates{
      {"vehicle_local_position", 10.0}, {"vehicle_attitude", 20.0},
      {"vehicle_angular_velocity", 50.0}, {"sensor_combined", 200.0},
      {"actuator_motors", 10.0},        {"esc_status", 4.0}};
  return rates;
}

void ULogWriteOptions::validate() const {
  for (const auto& [topic, rate] : rates_hz) {
    bool known = false;
    for (const std::string& t : ulogWriterTopics()) known = known || t == topic;
    if (!known) throw std::invalid_argument("ULog writer: unknown topic '" + topic + "' in rates_hz");
    if (!(rate > 0.0 && std::isfinite(rate)))
      throw std::invalid_argument("ULog writer: rates_hz." + topic + " must be positive and finite");
  }
  if (!(motor_speed_max_radps >= 0.0 && std::isfinite(motor_speed_max_radps)))
    throw std::invalid_argument("ULog writer: motor_speed_max_radps must be >= 0 and finite");
}

std::vector<std::uint8_t> ulogBytesFromFlightLog(const FlightLog& log,
                                                 const ULogWriteOptions& options) {
  options.validate();
  log.validate();
  if (!log.has(FlightSignal::kPosition) && !log.has(FlightSignal::kAttitude))
    throw std::invalid_argument(log.source + ": a ULog needs position or attitude");
  if (log.size() > 0 && !(log.t_s[0] >= 0.0))
    throw std::invalid_argument(log.source + ": the ULog writer needs times t >= 0 s");
  if (options.motor_speed_max_radps > 0.0 && log.has(FlightSignal::kMotorCommand) &&
      log.motor_cmd_unit != MotorCommandUnit::kRotorSpeedRadPerS)
    throw std::invalid_argument(log.source + ": actuator_motors is written from rotor speed "
                                "commands [rad/s], this log has " +
                                std::string(motorCommandUnitName(log.motor_cmd_unit)));

  std::vector<std::uint8_t> out(kFileMagic.begin(), kFileMagic.end());
  out.push_back(kFileVersion);
  {
    Bytes ts;
    ts.put(options.start_timestamp_us);
    appendRaw(out, ts.data.data(), ts.data.size());
  }
  appendMessage(out, 'B', std::vector<std::uint8_t>(kFlagBitsBytes, 0));  // no flags set

  // Definitions: the nested format first, then one format per topic written.
  struct Active {
    const TopicSpec* spec;
    double rate_hz;
    std::uint16_t msg_id;
    double next_due_periods = 0.0;  // next due time in periods of the topic
  };
  std::vector<Active> active;
  for (const TopicSpec& spec : topicSpecs()) {
    if (!wanted(spec, log, options)) continue;
    const auto rate = options.rates_hz.find(std::string(spec.name));
    const double rate_hz =
        rate != options.rates_hz.end() ? rate->second : ulogDefaultRatesHz().at(std::string(spec.name));
    active.push_back({&spec, rate_hz, static_cast<std::uint16_t>(active.size())});
  }
  const auto format_message = [&out](std::string_view name, std::string_view fields) {
    Bytes p;
    p.putText(name);
    p.putText(":");
    p.putText(fields);
    appendMessage(out, 'F', p.data);
  };
  format_message("esc_report", kEscReportFormat.substr(kEscReportFormat.find(':') + 1));
  for (const Active& a : active) format_message(a.spec->name, a.spec->fields);
  appendInfo(out, "sys_name", options.sys_name);
  appendInfo(out, "ver_sw", options.ver_sw);
  for (const Active& a : active) {
    Bytes p;
    p.put(std::uint8_t{0});  // multi_id: instance 0
    p.put(a.msg_id);
    p.putText(a.spec->name);
    appendMessage(out, 'A', p.data);
  }

  // Data in time order, each topic at its rate.
  Bytes d;
  for (Eigen::Index i = 0; i < log.size(); ++i) {
    const double t_s = log.t_s[i];
    const Sample sample{log, i,
                        options.start_timestamp_us +
                            static_cast<std::uint64_t>(std::llround(t_s * kMicrosecondsPerSecond))};
    for (Active& a : active) {
      const double t_periods = t_s * a.rate_hz;
      if (t_periods + kDueTimeSlackPeriods < a.next_due_periods) continue;
      // Next due time: the first period boundary after this sample (no burst after a gap).
      a.next_due_periods = std::floor(t_periods + kDueTimeSlackPeriods) + 1.0;
      d.data.clear();
      d.put(a.msg_id);
      d.put(sample.timestamp_us);
      a.spec->payload(sample, options, d);
      appendMessage(out, 'D', d.data);
    }
  }
  return out;
}

void writeFlightLogULog(const std::filesystem::path& path, const FlightLog& log,
                        const ULogWriteOptions& options) {
  const std::vector<std::uint8_t> bytes = ulogBytesFromFlightLog(log, options);
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace flemc
