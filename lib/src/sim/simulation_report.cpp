#include "flemc/sim/simulation_report.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string_view>
#include <vector>

#include "flemc/schema/rules.hpp"

namespace flemc {
namespace {

constexpr double kMillimetresPerMetre = 1e3;
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kPercent = 100.0;
constexpr double kMilliPerUnit = 1e3;

/// A finite number in its shortest exact form (the metrics are finite by construction; a
/// non-finite value would be a bug, written as null rather than as an unreadable .nan).
std::string yamlNumber(double x) { return std::isfinite(x) ? formatConfigNumber(x) : "null"; }

std::string yamlQuoted(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

/// One metric of a run as text: its key, its value (nullopt: not applicable, e.g. the
/// divergence time of a run that held) and whether it is a string (quoted in YAML and CSV).
struct MetricField {
  std::string_view key;
  std::optional<std::string> value;
  bool quoted = false;
};

/// The metrics of one run, in file order; the one list both metrics.yaml and metrics.csv write.
std::array<MetricField, 11> metricFields(const SimulationRecord& r) {
  const SimulationMetrics& m = r.result.metrics;
  const auto number = [](double x) { return std::optional<std::string>(yamlNumber(x)); };
  const std::optional<std::string> none;
  return {{{"rms_position_error_m", number(m.rms_position_error_m)},
           {"max_position_error_m", number(m.max_position_error_m)},
           {"rms_yaw_error_rad", number(m.rms_yaw_error_rad)},
           {"max_tilt_rad", number(m.max_tilt_rad)},
           {"saturation_fraction", number(m.saturation_fraction)},
           {"rms_torque_Nm", number(m.rms_torque_Nm)},
           {"diverged", std::string(m.diverged ? "true" : "false")},
           {"diverged_at_s", m.diverged ? number(m.diverged_at_s) : none},
           {"divergence_cause",
            m.diverged ? std::optional<std::string>(describe(r.result.cause)) : none, true},
           {"simulated_s", number(r.result.simulated_s)},
           {"wall_time_s", number(m.wall_time_s)}}};
}

/// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
std::string csvField(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

/// Scenarios in first-appearance order, each with its records in order.
std::vector<std::vector<const SimulationRecord*>> groupByScenario(
    std::span<const SimulationRecord> records) {
  std::vector<std::vector<const SimulationRecord*>> groups;
  for (const SimulationRecord& r : records) {
    auto it = groups.begin();
    for (; it != groups.end(); ++it)
      if (it->front()->scenario == r.scenario) break;
    if (it == groups.end()) {
      groups.push_back({&r});
    } else {
      it->push_back(&r);
    }
  }
  return groups;
}

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), pattern, value);
  return buffer;
}

}  // namespace

std::string simulationMetricsYaml(std::span<const SimulationRecord> records) {
  std::string out =
      "# flemc simulate: metrics per scenario and controller (SI units; see the README).\n"
      "scenarios:\n";
  for (const auto& group : groupByScenario(records)) {
    out += "  " + yamlQuoted(group.front()->scenario) + ":\n";
    for (const SimulationRecord* r : group) {
      out += "    " + yamlQuoted(r->controller) + ":\n";
      for (const MetricField& field : metricFields(*r)) {
        out += "      ";
        out += field.key;
        out += ": ";
        out += !field.value ? std::string("null")
               : field.quoted ? yamlQuoted(*field.value)
                              : *field.value;
        out += "\n";
      }
    }
  }
  return out;
}

std::string simulationMetricsCsv(std::span<const SimulationRecord> records) {
  std::string out = "scenario,controller";
  for (const MetricField& field : metricFields(SimulationRecord{})) {
    out += ',';
    out += field.key;
  }
  out += "\n";
  for (const SimulationRecord& r : records) {
    out += csvField(r.scenario);
    out += ',';
    out += csvField(r.controller);
    for (const MetricField& field : metricFields(r)) {
      out += ',';
      if (field.value) out += field.quoted ? csvField(*field.value) : *field.value;
    }
    out += "\n";
  }
  return out;
}

std::string simulationMetricsTable(std::span<const SimulationRecord> records) {
  struct Column {
    const char* header;
    int width;
  };
  const std::vector<Column> columns{
      {"scenario", 14},     {"controller", 10},  {"rms pos [mm]", 13}, {"max pos [mm]", 13},
      {"rms yaw [deg]", 14}, {"max tilt [deg]", 15}, {"sat [%]", 8},    {"rms tau [mNm]", 14},
      {"diverged", 10},     {"wall [ms]", 10}};
  const auto cell = [](const std::string& text, int width) {
    std::string s = text;
    if (static_cast<int>(s.size()) < width) s.insert(0, static_cast<std::size_t>(width) - s.size(), ' ');
    return s + " ";
  };
  std::string out;
  for (const Column& c : columns) out += cell(c.header, c.width);
  out += "\n";
  for (const auto& group : groupByScenario(records)) {
    for (const SimulationRecord* r : group) {
      const SimulationMetrics& m = r->result.metrics;
      const std::vector<std::string> cells{
          r->scenario,
          r->controller,
          format("%.4g", kMillimetresPerMetre * m.rms_position_error_m),
          format("%.4g", kMillimetresPerMetre * m.max_position_error_m),
          format("%.3g", kDegreesPerRadian * m.rms_yaw_error_rad),
          format("%.3g", kDegreesPerRadian * m.max_tilt_rad),
          format("%.1f", kPercent * m.saturation_fraction),
          format("%.3g", kMilliPerUnit * m.rms_torque_Nm),
          m.diverged ? format("%.3f s", m.diverged_at_s) : std::string("no"),
          format("%.2f", kMilliPerUnit * m.wall_time_s)};
      for (std::size_t i = 0; i < cells.size(); ++i) out += cell(cells[i], columns[i].width);
      out += "\n";
    }
    if (group.size() >= 2) {
      const double base = group.front()->result.metrics.rms_position_error_m;
      std::string ratios = "  rms position error relative to " + group.front()->controller + ":";
      for (std::size_t i = 1; i < group.size(); ++i) {
        const double rms = group[i]->result.metrics.rms_position_error_m;
        ratios += " " + group[i]->controller + " " + (base > 0.0 ? format("%.3g", rms / base) : "n/a");
      }
      out += ratios + "\n";
    }
  }
  return out;
}

}  // namespace flemc
