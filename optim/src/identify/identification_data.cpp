#include "flemc/identify/identification_data.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flemc {
namespace {

template <class T>
std::vector<T> sliceOf(const std::vector<T>& v, std::size_t begin, std::size_t end) {
  return std::vector<T>(v.begin() + static_cast<std::ptrdiff_t>(begin),
                        v.begin() + static_cast<std::ptrdiff_t>(end));
}

template <class T>
void keepRows(std::vector<T>& v, const std::vector<char>& keep) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (keep[i]) v[out++] = v[i];
  }
  v.resize(out);
}

bool finiteRow(const IdentificationData& d, std::size_t i) {
  const SignalPresence& h = d.has;
  bool ok = std::isfinite(d.t_s[i]);
  if (h.position) ok = ok && d.p_W[i].allFinite();
  if (h.velocity) ok = ok && d.v_W[i].allFinite();
  if (h.attitude) ok = ok && d.q_WB[i].coeffs().allFinite() && d.q_WB[i].norm() > 0.5;
  if (h.body_rate) ok = ok && d.w_B[i].allFinite();
  if (h.specific_force_B) ok = ok && d.f_B[i].allFinite();
  if (h.specific_force_W) ok = ok && d.f_W[i].allFinite();
  if (h.angular_acceleration_B) ok = ok && d.dw_B[i].allFinite();
  if (h.rotor_input) ok = ok && d.rotor_input[i].allFinite();
  if (h.rotor_command) ok = ok && d.rotor_command[i].allFinite();
  if (h.battery) ok = ok && std::isfinite(d.battery_V[i]);
  return ok;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

void IdentificationData::resize(std::size_t n) {
  t_s.resize(n, 0.0);
  p_W.resize(n, Vec3::Zero());
  v_W.resize(n, Vec3::Zero());
  q_WB.resize(n, Quat::Identity());
  w_B.resize(n, Vec3::Zero());
  f_B.resize(n, Vec3::Zero());
  f_W.resize(n, Vec3::Zero());
  dw_B.resize(n, Vec3::Zero());
  rotor_input.resize(n, Vec4::Zero());
  rotor_command.resize(n, Vec4::Zero());
  battery_V.resize(n, 0.0);
  airborne.resize(n, char{1});
}

IdentificationData IdentificationData::slice(std::size_t begin, std::size_t end) const {
  IdentificationData out;
  out.rotor_input_kind = rotor_input_kind;
  out.has = has;
  out.t_s = sliceOf(t_s, begin, end);
  out.p_W = sliceOf(p_W, begin, end);
  out.v_W = sliceOf(v_W, begin, end);
  out.q_WB = sliceOf(q_WB, begin, end);
  out.w_B = sliceOf(w_B, begin, end);
  out.f_B = sliceOf(f_B, begin, end);
  out.f_W = sliceOf(f_W, begin, end);
  out.dw_B = sliceOf(dw_B, begin, end);
  out.rotor_input = sliceOf(rotor_input, begin, end);
  out.rotor_command = sliceOf(rotor_command, begin, end);
  out.battery_V = sliceOf(battery_V, begin, end);
  out.airborne = sliceOf(airborne, begin, end);
  return out;
}

std::size_t IdentificationData::airborneCount() const {
  return static_cast<std::size_t>(std::count(airborne.begin(), airborne.end(), char{1}));
}

void SanitizeOptions::validate() const {
  if (!(gap_factor > 1.0)) throw std::invalid_argument("sanitize: gap_factor must be > 1");
}

std::vector<std::size_t> findGaps(const std::vector<double>& t_s, double gap_factor) {
  std::vector<double> steps;
  steps.reserve(t_s.size());
  for (std::size_t i = 1; i < t_s.size(); ++i) steps.push_back(t_s[i] - t_s[i - 1]);
  const double step = median(steps);
  std::vector<std::size_t> gaps;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i] > gap_factor * step) gaps.push_back(i);
  }
  return gaps;
}

DataQualityReport sanitize(IdentificationData& data, const SanitizeOptions& options) {
  options.validate();
  DataQualityReport report;
  const std::size_t n = data.size();
  report.rows_in = n;
  data.resize(n);  // make every array the same length
  std::vector<char> keep(n, 1);
  double last_t = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finiteRow(data, i)) {
      keep[i] = 0;
      ++report.dropped_non_finite;
    } else if (data.t_s[i] == last_t) {
      keep[i] = 0;
      ++report.dropped_duplicate_time;
    } else if (data.t_s[i] < last_t) {
      keep[i] = 0;
      ++report.dropped_non_monotonic;
    } else {
      last_t = data.t_s[i];
    }
  }
  keepRows(data.t_s, keep);
  keepRows(data.p_W, keep);
  keepRows(data.v_W, keep);
  keepRows(data.q_WB, keep);
  keepRows(data.w_B, keep);
  keepRows(data.f_B, keep);
  keepRows(data.f_W, keep);
  keepRows(data.dw_B, keep);
  keepRows(data.rotor_input, keep);
  keepRows(data.rotor_command, keep);
  keepRows(data.battery_V, keep);
  keepRows(data.airborne, keep);
  for (Quat& q : data.q_WB) q.normalize();
  report.rows_out = data.size();
  auto warn = [&](std::size_t count, const char* what) {
    if (count == 0) return;
    std::ostringstream s;
    s << "dropped " << count << " of " << n << " rows: " << what;
    report.warnings.push_back(s.str());
  };
  warn(report.dropped_non_finite, "NaN or infinite value in a used signal");
  warn(report.dropped_duplicate_time, "duplicate timestamp");
  warn(report.dropped_non_monotonic, "timestamp going backwards");
  if (report.rows_out < 2) {
    throw std::invalid_argument("identification data: fewer than two valid rows remain (" +
                                std::to_string(report.rows_out) + " of " + std::to_string(n) +
                                ")");
  }
  std::vector<double> steps;
  for (std::size_t i = 1; i < data.size(); ++i) steps.push_back(data.t_s[i] - data.t_s[i - 1]);
  report.median_step_s = median(steps);
  const auto gaps = findGaps(data.t_s, options.gap_factor);
  report.gaps = gaps.size();
  for (std::size_t g : gaps) {
    report.largest_gap_s = std::max(report.largest_gap_s, data.t_s[g + 1] - data.t_s[g]);
  }
  if (report.gaps > 0) {
    std::ostringstream s;
    s << report.gaps << " gaps longer than " << options.gap_factor << " x the median step ("
      << report.median_step_s << " s); largest " << report.largest_gap_s
      << " s; fit windows do not cross them";
    report.warnings.push_back(s.str());
  }
  return report;
}

void AirborneOptions::validate() const {
  if (!(min_thrust_fraction >= 0.0 && min_thrust_fraction < 1.0)) {
    throw std::invalid_argument("airborne: min_thrust_fraction must be in [0, 1)");
  }
  if (!(margin_s >= 0.0)) throw std::invalid_argument("airborne: margin_s must be >= 0");
  if (!std::isfinite(min_altitude_m)) {
    throw std::invalid_argument("airborne: min_altitude_m must be finite");
  }
}

std::size_t detectAirborne(IdentificationData& data, const AirborneOptions& options) {
  options.validate();
  const std::size_t n = data.size();
  data.airborne.resize(n, 1);
  if (data.has.airborne_flag && options.use_land_detector) return data.airborneCount();
  std::vector<char> flying(n, 1);
  if (data.has.position && n > 0 && options.min_altitude_m >= 0.0) {
    const double ground = data.p_W.front().z();
    for (std::size_t i = 0; i < n; ++i) {
      if (data.p_W[i].z() - ground < options.min_altitude_m) flying[i] = 0;
    }
  }
  if (data.has.rotor_input && options.min_thrust_fraction > 0.0 && n > 0) {
    std::vector<double> level(n);
    for (std::size_t i = 0; i < n; ++i) level[i] = data.rotor_input[i].mean();
    std::vector<double> sorted = level;
    const auto p95 =
        sorted.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(n - 1));
    std::nth_element(sorted.begin(), p95, sorted.end());
    const double threshold = options.min_thrust_fraction * *p95;
    for (std::size_t i = 0; i < n; ++i) {
      if (level[i] < threshold) flying[i] = 0;
    }
  }
  // Drop a margin around every transition (take-off and landing transients, ground contact).
  std::vector<char> out = flying;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (flying[i] == flying[i + 1]) continue;
    const double t_switch = data.t_s[i];
    for (std::size_t j = 0; j < n; ++j) {
      if (std::abs(data.t_s[j] - t_switch) <= options.margin_s) out[j] = 0;
    }
  }
  data.airborne = out;
  return data.airborneCount();
}

std::vector<std::array<std::size_t, 2>> airborneSegments(const IdentificationData& data,
                                                          std::size_t min_length) {
  std::vector<std::array<std::size_t, 2>> segments;
  std::size_t i = 0;
  const std::size_t n = data.size();
  while (i < n) {
    while (i < n && !data.airborne[i]) ++i;
    const std::size_t begin = i;
    while (i < n && data.airborne[i]) ++i;
    if (i > begin && i - begin >= min_length) segments.push_back({begin, i});
  }
  return segments;
}

}  // namespace flemc
