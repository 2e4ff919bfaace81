#include "flemc/logs/ulog_flight_log.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "flemc/model/ned_frames.hpp"

namespace flemc {
namespace {

constexpr double kSecondsPerMicrosecond = 1e-6;
constexpr double kRadPerSecondPerRpm = 2.0 * std::numbers::pi / 60.0;
// sensor_combined marks an accelerometer stamp as missing with INT32_MAX.
constexpr double kRelativeTimestampInvalid = 2147483647.0;
// PX4's OutputFunction value of Motor1 (Motor k = 101 + k - 1) in esc_report.actuator_function.
constexpr double kActuatorFunctionMotor1 = 101.0;
constexpr int kMaxOutputChannels = 16;  // actuator_outputs.output[16]
// A logged attitude quaternion further than this from unit norm is corrupt, not rounded [-].
constexpr double kQuaternionNormTolerance = 1e-2;

// A signal on its topic's own clock, already in flemc frames.
struct Source {
  std::string name;                 // topic name for messages and gap reports
  std::vector<double> t_s;          // strictly increasing
  Eigen::MatrixXd x;                // rows = samples
  bool limits_grid = true;          // slow event-driven signals do not
};

std::string formatSeconds(double s) {
  std::ostringstream o;
  o.precision(3);
  o << s << " s";
  return o.str();
}

class Extractor {
 public:
  Extractor(const ULogData& ulog, const ULogFlightLogOptions& options, FlightLog& log)
      : ulog_(ulog), options_(options), log_(log) {}

  // Sample times of a topic in seconds since the log start.
  std::vector<double> times(const ULogTopic& topic) const {
    std::vector<double> t = topic.timesSeconds(ulog_.start_timestamp_us);
    const int sample_col = topic.columnIndex("timestamp_sample");
    if (options_.use_sample_timestamps && sample_col >= 0) {
      const auto& ts = topic.columns[static_cast<std::size_t>(sample_col)];
      const double origin = static_cast<double>(ulog_.start_timestamp_us);
      for (std::size_t i = 0; i < t.size() && i < ts.size(); ++i)
        if (ts[i] > 0.0) t[i] = (ts[i] - origin) * kSecondsPerMicrosecond;
    }
    return t;
  }

  // Columns of a topic as a source; nullopt (with a warning where useful) if not usable.
  // nan_as_zero: NaN means "off" (actuator_motors), else rows with NaN are dropped.
  std::optional<Source> take(const std::string& topic_name, std::uint8_t instance,
                             const std::vector<std::string>& columns, bool nan_as_zero = false,
                             std::vector<double> time_offsets_s = {}) {
    const ULogTopic* topic = ulog_.findTopic(topic_name, instance);
    if (topic == nullptr || topic->timestamp_us.empty()) return std::nullopt;
    const std::string label =
        instance == 0 ? topic_name : topic_name + "[" + std::to_string(instance) + "]";
    if (!topic->decoded) {
      log_.warnings.push_back(ulog_.source + ": " + label +
                              " was not decoded by the reader (topic filter); signal not used");
      return std::nullopt;
    }
    for (const std::string& c : columns)
      if (topic->columnIndex(c) < 0) {
        log_.warnings.push_back(ulog_.source + ": " + label + " has no field '" + c +
                                "'; signal not used");
        return std::nullopt;
      }
    std::vector<double> t = times(*topic);
    for (std::size_t i = 0; i < time_offsets_s.size() && i < t.size(); ++i) t[i] += time_offsets_s[i];
    // Drop rows with NaN (unless NaN means zero), then non-increasing stamps.
    std::vector<std::size_t> finite_rows;
    std::size_t nan_rows = 0, nan_zeroed = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      bool ok = true;
      for (const std::string& c : columns) {
        const double v = topic->column(c)[i];
        if (std::isnan(v) && nan_as_zero) {
          ++nan_zeroed;
        } else if (!std::isfinite(v)) {
          ok = false;
        }
      }
      if (ok) finite_rows.push_back(i);
      else ++nan_rows;
    }
    std::vector<double> t_finite(finite_rows.size());
    for (std::size_t k = 0; k < finite_rows.size(); ++k) t_finite[k] = t[finite_rows[k]];
    std::size_t unordered = 0;
    const std::vector<std::size_t> keep = strictlyIncreasingIndices(t_finite, &unordered);
    if (nan_rows > 0)
      log_.warnings.push_back(ulog_.source + ": " + label + ": dropped " +
                              std::to_string(nan_rows) + " message(s) with NaN values");
    if (nan_zeroed > 0)
      log_.warnings.push_back(ulog_.source + ": " + label + ": " + std::to_string(nan_zeroed) +
                              " NaN value(s) (disabled outputs) read as 0");
    if (unordered > 0)
      log_.warnings.push_back(ulog_.source + ": " + label + ": dropped " +
                              std::to_string(unordered) +
                              " message(s) whose timestamp did not increase");
    if (keep.size() < 2) {
      log_.warnings.push_back(ulog_.source + ": " + label + " has fewer than 2 usable messages; "
                              "signal not used");
      return std::nullopt;
    }
    Source s;
    s.name = label;
    s.t_s.resize(keep.size());
    s.x.resize(static_cast<Eigen::Index>(keep.size()), static_cast<Eigen::Index>(columns.size()));
    for (std::size_t k = 0; k < keep.size(); ++k) {
      const std::size_t row = finite_rows[keep[k]];
      s.t_s[k] = t[row];
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const double v = topic->column(columns[c])[row];
        s.x(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) = std::isnan(v) ? 0.0 : v;
      }
    }
    return s;
  }

  // Applies S = diag(1, -1, -1) to each consecutive triple of columns starting at `first`.
  static void flipTriples(Source& s, int first = 0) {
    for (Eigen::Index r = 0; r < s.x.rows(); ++r) {
      const Vec3 v = s.x.block<1, 3>(r, first).transpose();
      s.x.block<1, 3>(r, first) = flipYZ(v).transpose();
    }
  }

  std::optional<Source> position() {
    auto s = take("vehicle_local_position", 0, {"x", "y", "z", "vx", "vy", "vz"});
    if (!s) return s;
    flipTriples(*s, 0);  // NED -> W
    flipTriples(*s, 3);
    return s;
  }

  std::optional<Source> attitude() {
    auto s = take("vehicle_attitude", 0, {"q[0]", "q[1]", "q[2]", "q[3]"});
    if (!s) return s;
    // Keep only quaternions that are unit up to float rounding and logging noise.
    Source kept = *s;
    Eigen::Index m = 0;
    for (Eigen::Index r = 0; r < s->x.rows(); ++r) {
      const Vec4 q = s->x.row(r).transpose();
      if (std::abs(q.norm() - 1.0) > kQuaternionNormTolerance) continue;
      kept.t_s[static_cast<std::size_t>(m)] = s->t_s[static_cast<std::size_t>(r)];
      kept.x.row(m++) = attitudeWxyzFromNedFrd(q).normalized().transpose();
    }
    if (m < s->x.rows())
      log_.warnings.push_back(ulog_.source + ": vehicle_attitude: dropped " +
                              std::to_string(s->x.rows() - m) + " quaternion(s) not of unit norm");
    if (m < 2) return std::nullopt;
    kept.t_s.resize(static_cast<std::size_t>(m));
    kept.x.conservativeResize(m, Eigen::NoChange);
    return kept;
  }

  std::optional<Source> bodyRate() {
    std::optional<Source> s;
    if (options_.body_rate_source == BodyRateSource::kVehicleAngularVelocity)
      s = take("vehicle_angular_velocity", 0, {"xyz[0]", "xyz[1]", "xyz[2]"});
    if (!s) s = take("sensor_combined", 0, {"gyro_rad[0]", "gyro_rad[1]", "gyro_rad[2]"});
    if (s) flipTriples(*s);  // FRD -> FLU
    return s;
  }

  std::optional<Source> specificForce() {
    const ULogTopic* topic = ulog_.findTopic("sensor_combined", 0);
    std::vector<double> offsets;
    if (topic != nullptr && topic->columnIndex("accelerometer_timestamp_relative") >= 0) {
      for (double rel : topic->column("accelerometer_timestamp_relative"))
        offsets.push_back(rel == kRelativeTimestampInvalid ? 0.0 : rel * kSecondsPerMicrosecond);
    }
    auto s = take("sensor_combined", 0,
                  {"accelerometer_m_s2[0]", "accelerometer_m_s2[1]", "accelerometer_m_s2[2]"},
                  false, offsets);
    if (s) flipTriples(*s);  // FRD -> FLU
    return s;
  }

  std::vector<std::string> channelColumns(const std::string& field) const {
    std::vector<std::string> cols;
    for (int ch : options_.motor_output_channels) cols.push_back(field + "[" + std::to_string(ch) + "]");
    return cols;
  }

  std::optional<Source> motorCommands(MotorCommandUnit& unit) {
    std::optional<Source> s;
    if (options_.prefer_actuator_motors) {
      s = take("actuator_motors", 0, channelColumns("control"), true);
      unit = MotorCommandUnit::kNormalized;
    }
    if (!s) {
      s = take("actuator_outputs", options_.actuator_outputs_instance, channelColumns("output"));
      unit = MotorCommandUnit::kPwmMicroseconds;
    }
    if (!s && !options_.prefer_actuator_motors) {
      s = take("actuator_motors", 0, channelColumns("control"), true);
      unit = MotorCommandUnit::kNormalized;
    }
    if (!s) unit = MotorCommandUnit::kNone;
    return s;
  }

  std::optional<Source> rotorSpeeds() {
    const ULogTopic* topic = ulog_.findTopic("esc_status", 0);
    if (topic == nullptr || topic->timestamp_us.empty()) return std::nullopt;
    if (topic->columnIndex("esc_count") >= 0) {
      const auto& count = topic->column("esc_count");
      if (count.empty() || *std::max_element(count.begin(), count.end()) < kNumMotors) {
        log_.warnings.push_back(ulog_.source + ": esc_status reports fewer than 4 ESCs; "
                                "rotor speeds not used");
        return std::nullopt;
      }
    }
    // ESC index of each motor: by actuator_function (first message) when logged, else by order.
    std::vector<std::string> cols;
    for (int k = 0; k < kNumMotors; ++k) {
      int esc = k;
      for (int e = 0; e < kMaxEscs; ++e) {
        const int c = topic->columnIndex("esc[" + std::to_string(e) + "].actuator_function");
        if (c >= 0 && !topic->columns[static_cast<std::size_t>(c)].empty() &&
            topic->columns[static_cast<std::size_t>(c)].front() == kActuatorFunctionMotor1 + k) {
          esc = e;
          break;
        }
      }
      cols.push_back("esc[" + std::to_string(esc) + "].esc_rpm");
    }
    auto s = take("esc_status", 0, cols);
    if (s) s->x *= kRadPerSecondPerRpm;
    return s;
  }

  std::optional<Source> batteryVoltage() {
    const ULogTopic* topic = ulog_.findTopic("battery_status", 0);
    if (topic == nullptr) return std::nullopt;
    const char* field = topic->columnIndex("voltage_v") >= 0 ? "voltage_v" : "voltage_filtered_v";
    auto s = take("battery_status", 0, {field});
    if (s) s->limits_grid = false;
    return s;
  }

  std::optional<Source> landed() {
    auto s = take("vehicle_land_detected", 0, {"landed"});
    if (s) s->limits_grid = false;
    return s;
  }

  static constexpr int kNumMotors = 4;
  static constexpr int kMaxEscs = 8;  // esc_status.esc[8]

 private:
  const ULogData& ulog_;
  const ULogFlightLogOptions& options_;
  FlightLog& log_;
};

std::span<const double> span(const Source& s) { return {s.t_s.data(), s.t_s.size()}; }

}  // namespace

void ULogFlightLogOptions::validate() const {
  if (!(grid_rate_hz >= 0.0 && std::isfinite(grid_rate_hz)))
    throw std::invalid_argument("ULog flight log: grid_rate_hz must be >= 0 (0 = automatic)");
  if (!(max_grid_rate_hz > 0.0 && std::isfinite(max_grid_rate_hz)))
    throw std::invalid_argument("ULog flight log: max_grid_rate_hz must be positive");
  if (!(max_grid_samples >= 2.0))
    throw std::invalid_argument("ULog flight log: max_grid_samples must be at least 2");
  if (!(max_grid_samples_per_logged_sample >= 1.0))
    throw std::invalid_argument("ULog flight log: max_grid_samples_per_logged_sample must be >= 1");
  if (!(gap_factor > 1.0)) throw std::invalid_argument("ULog flight log: gap_factor must exceed 1");
  for (int ch : motor_output_channels)
    if (ch < 0 || ch >= kMaxOutputChannels)
      throw std::invalid_argument("ULog flight log: motor_output_channels must lie in 0..15");
  airborne.validate();
}

const std::vector<std::string>& ulogFlightTopics() {
  static const std::vector<std::string> topics{
      "vehicle_local_position", "vehicle_attitude", "vehicle_angular_velocity",
      "sensor_combined",        "actuator_outputs", "actuator_motors",
      "esc_status",             "battery_status",   "vehicle_land_detected"};
  return topics;
}

FlightLog flightLogFromULog(const ULogData& ulog, const ULogFlightLogOptions& options) {
  options.validate();
  FlightLog log;
  log.source = ulog.source;
  for (const ULogIssue& issue : ulog.issues) log.warnings.push_back(issue.message);
  if (!ulog.dropouts.empty())
    log.warnings.push_back(ulog.source + ": " + std::to_string(ulog.dropouts.size()) +
                           " logger dropout(s), " + formatSeconds(ulog.totalDropoutSeconds()) +
                           " of data lost");

  Extractor ex(ulog, options, log);
  auto pos = ex.position();
  auto att = ex.attitude();
  if (!pos && !att)
    throw std::invalid_argument(ulog.source + ": the log has neither vehicle_local_position nor "
                                "vehicle_attitude with usable data");
  auto rate = ex.bodyRate();
  auto accel = ex.specificForce();
  MotorCommandUnit unit = MotorCommandUnit::kNone;
  auto motors = ex.motorCommands(unit);
  auto rotors = ex.rotorSpeeds();
  auto battery = ex.batteryVoltage();
  auto land = ex.landed();

  std::vector<const Source*> all;
  for (const auto* s : {&pos, &att, &rate, &accel, &motors, &rotors, &battery, &land})
    if (*s) all.push_back(&**s);

  // Grid span: where every grid-limiting signal has data.
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  for (const Source* s : all)
    if (s->limits_grid) {
      t0 = std::max(t0, s->t_s.front());
      t1 = std::min(t1, s->t_s.back());
    }
  if (!(t1 > t0))
    throw std::invalid_argument(ulog.source + ": the flight signals share no common time span");

  double rate_hz = options.grid_rate_hz;
  std::size_t densest_samples = 0;  // logged samples of the densest kinematic signal
  for (const auto* s : {&pos, &att, &rate, &accel}) {
    if (!*s) continue;
    densest_samples = std::max(densest_samples, (*s)->t_s.size());
    if (options.grid_rate_hz == 0.0) rate_hz = std::max(rate_hz, 1.0 / medianSpacing(span(**s)));
  }
  if (options.grid_rate_hz == 0.0) rate_hz = std::min(rate_hz, options.max_grid_rate_hz);
  const double samples = std::floor((t1 - t0) * rate_hz) + 1.0;
  const double samples_allowed =
      std::min(options.max_grid_samples, options.max_grid_samples_per_logged_sample *
                                             static_cast<double>(densest_samples));
  if (!(samples <= samples_allowed)) {
    std::ostringstream why;
    why.precision(3);
    why << ulog.source << ": the flight signals span " << formatSeconds(t1 - t0)
        << "; a grid at " << rate_hz << " Hz would hold " << samples << " samples, more than the "
        << samples_allowed << " allowed (max_grid_samples " << options.max_grid_samples << ", "
        << options.max_grid_samples_per_logged_sample << " per logged sample of the densest of "
        << densest_samples << "): corrupted timestamps or a long gap?";
    throw std::invalid_argument(why.str());
  }
  const auto n = static_cast<Eigen::Index>(samples);
  log.t_s.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) log.t_s[i] = t0 + static_cast<double>(i) / rate_hz;
  const std::span<const double> grid(log.t_s.data(), static_cast<std::size_t>(n));

  if (pos) {
    const Eigen::MatrixXd x = interpolateLinear(span(*pos), pos->x, grid);
    log.p_W_m = x.leftCols<3>();
    log.v_W_mps = x.rightCols<3>();
  }
  if (att) log.q_WB_wxyz = interpolateQuaternionWxyz(span(*att), att->x, grid);
  if (rate) log.w_B_radps = interpolateLinear(span(*rate), rate->x, grid);
  if (accel) log.f_B_mps2 = interpolateLinear(span(*accel), accel->x, grid);
  if (motors) {
    log.motor_cmd = interpolateLinear(span(*motors), motors->x, grid);
    log.motor_cmd_unit = unit;
  }
  if (rotors) log.rotor_speed_radps = interpolateLinear(span(*rotors), rotors->x, grid);
  if (battery) log.battery_voltage_V = interpolateLinear(span(*battery), battery->x, grid);

  // Gaps per grid-limiting topic, and the grid samples inside any of them.
  log.in_gap = FlightLog::BoolArray::Constant(n, false);
  for (const Source* s : all) {
    if (!s->limits_grid) continue;
    GapReport report = findGaps(s->name, span(*s), options.gap_factor);
    const std::vector<bool> inside = insideGaps(report, grid);
    for (Eigen::Index i = 0; i < n; ++i) log.in_gap[i] = log.in_gap[i] || inside[static_cast<std::size_t>(i)];
    if (!report.gaps.empty())
      log.warnings.push_back(ulog.source + ": " + s->name + ": " +
                             std::to_string(report.gaps.size()) + " gap(s) longer than " +
                             std::to_string(static_cast<int>(options.gap_factor)) +
                             " x its period " + formatSeconds(report.nominal_period_s) +
                             ", longest " + formatSeconds(report.longest_gap_s));
    log.gaps.push_back(std::move(report));
  }

  if (land) {
    const Eigen::MatrixXd landed = holdPrevious(span(*land), land->x, grid);
    log.airborne = landed.col(0).array() < 0.5;
    log.airborne_source = AirborneSource::kLandDetector;
  } else {
    detectAirborneByThreshold(log, options.airborne);
  }
  log.validate();
  return log;
}

FlightLog readULogFlightLog(const std::string& path, const ULogFlightLogOptions& options) {
  ULogReadOptions read;
  read.topics = ulogFlightTopics();
  return flightLogFromULog(readULog(path, read), options);
}

}  // namespace flemc
