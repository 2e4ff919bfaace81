#include "flemc/sim/robustness_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "flemc/schema/rules.hpp"

namespace flemc {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kMilliPerUnit = 1e3;

std::string yamlNumber(double x) {
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return std::isfinite(x) ? formatConfigNumber(x) : "null";
}
std::string csvNumber(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return std::isfinite(x) ? formatConfigNumber(x) : "";
}
/// `digits` decimals, or "inf".
std::string fixed(double x, int digits) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

/// The smallest phase and gain margins over the groups.
struct WorstMargins {
  double phase_rad = std::numeric_limits<double>::infinity();
  double gain_upper = std::numeric_limits<double>::infinity();
  double gain_lower = 0.0;
};
WorstMargins worstOf(const FlEmcMargins& margins) {
  WorstMargins w;
  for (const ChannelMargins& m : margins.group) {
    w.phase_rad = std::min(w.phase_rad, m.phase_margin_rad);
    w.gain_upper = std::min(w.gain_upper, m.gain_margin_upper);
    w.gain_lower = std::max(w.gain_lower, m.gain_margin_lower);
  }
  return w;
}

std::string pointText(const UncertaintyPoint& u) {
  std::string out;
  for (int a = 0; a < kNumUncertaintyAxes; ++a) {
    if (a) out += ", ";
    out += std::string(enumName(static_cast<UncertaintyAxis>(a))) + " " +
           formatConfigNumber(u[a]);
  }
  return out;
}

/// "horizontal 12, vertical 0, yaw 3": which loops the unstable points break.
std::string perGroupText(const std::array<int, kNumChannelGroups>& counts) {
  std::string out;
  for (int g = 0; g < kNumChannelGroups; ++g) {
    if (g) out += ", ";
    out += std::string(describe(static_cast<ChannelGroup>(g))) + " " + std::to_string(counts[g]);
  }
  return out;
}

}  // namespace

std::string robustnessYaml(const RobustnessReport& r) {
  std::string out =
      "# flemc analyze: margins of the FL-EMC design's linearised loops and its stability over\n"
      "# the uncertainty set (SI units: gains are factors, phase [rad], delay [s]).\n";
  out += "control_rate_hz: " + yamlNumber(r.control_rate_hz) + "\n";
  out += "rotor_time_constant_s: " + yamlNumber(r.rotor_time_constant_s) + "\n";
  out += "stable: " + std::string(r.margins.stable() ? "true" : "false") + "\n";
  out += "delay_margin_s: " + yamlNumber(r.margins.delay_margin_s) + "\n";
  out += "delay_margin_group: " + std::string(describe(r.margins.delay_margin_group)) + "\n";
  out += "groups:\n";
  for (int g = 0; g < kNumChannelGroups; ++g) {
    const ChannelMargins& m = r.margins.group[g];
    out += "  " + std::string(describe(static_cast<ChannelGroup>(g))) + ":\n";
    out += "    spectral_radius: " + yamlNumber(m.spectral_radius) + "\n";
    out += "    gain_margin_lower: " + yamlNumber(m.gain_margin_lower) + "\n";
    out += "    gain_margin_upper: " + yamlNumber(m.gain_margin_upper) + "\n";
    out += "    phase_margin_rad: " + yamlNumber(m.phase_margin_rad) + "\n";
    out += "    delay_margin_s: " + yamlNumber(m.delay_margin_s) + "\n";
  }
  const UncertaintyResult& u = r.uncertainty;
  out += "uncertainty:\n";
  out += "  stable: " + std::string(u.stable() ? "true" : "false") + "\n";
  out += "  points: " + std::to_string(u.points) + "\n";
  out += "  unstable_points: " + std::to_string(u.unstable_points) + "\n";
  out += "  unstable_points_per_group:\n";
  for (int g = 0; g < kNumChannelGroups; ++g) {
    out += "    " + std::string(describe(static_cast<ChannelGroup>(g))) + ": " +
           std::to_string(u.unstable_points_per_group[g]) + "\n";
  }
  out += "  worst_spectral_radius: " + yamlNumber(u.worst_spectral_radius) + "\n";
  out += "  worst_group: " + std::string(describe(u.worst_group)) + "\n";
  out += "  worst_point:\n";
  for (int a = 0; a < kNumUncertaintyAxes; ++a) {
    out += "    " + std::string(enumName(static_cast<UncertaintyAxis>(a))) + ": " +
           yamlNumber(u.worst_point[a]) + "\n";
  }
  out += "  set:\n";
  for (int a = 0; a < kNumUncertaintyAxes; ++a) {
    const UncertainRange& range = r.set.range(static_cast<UncertaintyAxis>(a));
    out += "    " + std::string(enumName(static_cast<UncertaintyAxis>(a))) + ": {lower: " +
           yamlNumber(range.lower) + ", upper: " + yamlNumber(range.upper) + "}\n";
  }
  out += "    points: " + std::to_string(r.set.points) + "\n";
  return out;
}

std::string marginsCsv(const FlEmcMargins& margins) {
  std::string out =
      "group,spectral_radius,gain_margin_lower,gain_margin_upper,phase_margin_deg,"
      "delay_margin_ms\n";
  for (int g = 0; g < kNumChannelGroups; ++g) {
    const ChannelMargins& m = margins.group[g];
    out += std::string(describe(static_cast<ChannelGroup>(g))) + "," +
           csvNumber(m.spectral_radius) + "," + csvNumber(m.gain_margin_lower) + "," +
           csvNumber(m.gain_margin_upper) + "," +
           csvNumber(m.phase_margin_rad * kDegreesPerRadian) + "," +
           csvNumber(m.delay_margin_s * kMilliPerUnit) + "\n";
  }
  return out;
}

std::string stabilityMapCsv(std::span<const StabilityMapCell> cells,
                            const StabilityMapOptions& map) {
  std::string out = std::string(enumName(map.x)) + "," + std::string(enumName(map.y)) +
                    ",worst_spectral_radius,worst_group\n";
  for (const StabilityMapCell& c : cells) {
    out += csvNumber(c.x) + "," + csvNumber(c.y) + "," + csvNumber(c.worst_spectral_radius) +
           "," + describe(c.worst_group) + "\n";
  }
  return out;
}

std::string robustnessTable(const RobustnessReport& r) {
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line, "%-11s %10s %9s %9s %11s %12s\n", "group", "radius",
                "gain low", "gain high", "phase [deg]", "delay [ms]");
  out += line;
  for (int g = 0; g < kNumChannelGroups; ++g) {
    const ChannelMargins& m = r.margins.group[g];
    std::snprintf(line, sizeof line, "%-11s %10s %9s %9s %11s %12s\n",
                  describe(static_cast<ChannelGroup>(g)), fixed(m.spectral_radius, 6).c_str(),
                  fixed(m.gain_margin_lower, 3).c_str(), fixed(m.gain_margin_upper, 3).c_str(),
                  fixed(m.phase_margin_rad * kDegreesPerRadian, 1).c_str(),
                  fixed(m.delay_margin_s * kMilliPerUnit, 2).c_str());
    out += line;
  }
  const UncertaintyResult& u = r.uncertainty;
  out += "uncertainty set (" + std::to_string(u.points) + " points): " +
         (u.stable() ? std::string("stable everywhere")
                     : std::to_string(u.unstable_points) + " points unstable (" +
                           perGroupText(u.unstable_points_per_group) + ")") +
         "; worst radius " + fixed(u.worst_spectral_radius, 6) + " (" + describe(u.worst_group) +
         ") at " + pointText(u.worst_point) + "\n";
  return out;
}

std::string marginsLine(const FlEmcMargins& margins, const UncertaintyResult* uncertainty) {
  if (!margins.stable()) {
    std::string unstable;
    for (int g = 0; g < kNumChannelGroups; ++g) {
      if (!margins.group[g].stable()) {
        unstable += std::string(unstable.empty() ? "" : ", ") +
                    describe(static_cast<ChannelGroup>(g)) + " radius " +
                    fixed(margins.group[g].spectral_radius, 4);
      }
    }
    return "margins: UNSTABLE nominal loop (" + unstable + ")";
  }
  const WorstMargins w = worstOf(margins);
  std::string out = "margins: delay " + fixed(margins.delay_margin_s * kMilliPerUnit, 1) +
                    " ms (" + describe(margins.delay_margin_group) + "), phase " +
                    fixed(w.phase_rad * kDegreesPerRadian, 0) + " deg, gain x" +
                    fixed(w.gain_lower, 2) + "..x" + fixed(w.gain_upper, 2);
  if (uncertainty) {
    out += uncertainty->stable()
               ? "; stable over the uncertainty set (worst radius " +
                     fixed(uncertainty->worst_spectral_radius, 4) + ")"
               : "; UNSTABLE at " + std::to_string(uncertainty->unstable_points) + " of " +
                     std::to_string(uncertainty->points) + " uncertainty points (worst " +
                     fixed(uncertainty->worst_spectral_radius, 4) + " at " +
                     pointText(uncertainty->worst_point) + ")";
  }
  return out;
}

}  // namespace flemc
