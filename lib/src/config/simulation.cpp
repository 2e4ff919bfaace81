#include "flemc/config/simulation.hpp"

#include <algorithm>
#include <sstream>

namespace flemc {

namespace {
/// A scenario name becomes a folder name: letters, digits, '_', '-', '.', and not "." or "..".
bool isFolderName(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
           ch == '_' || ch == '-' || ch == '.';
  });
}
}  // namespace

void FigureEightSpec::check(const CheckContext& c) const {
  c.require(amplitude_m.z() == 0.0, "amplitude", "the third entry must be 0 (the curve is flat)");
}

std::map<std::string, double> ULogRatesSpec::byTopic() const {
  std::map<std::string, double> rates;
  const std::vector<std::string>& topics = ulogWriterTopics();
  for (std::size_t k = 0; k < topics.size() && k < rates_hz.size(); ++k) rates[topics[k]] = rates_hz[k];
  return rates;
}

void SimulationConfig::check(const CheckContext& c) const {
  const int references = (trajectory ? 1 : 0) + (hover ? 1 : 0) + (figure_eight ? 1 : 0);
  c.require(references <= 1, figure_eight ? "figure_eight" : "hover",
            "give at most one of trajectory, hover and figure_eight");
  for (std::size_t i = 0; i < controllers.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      c.require(controllers[i] != controllers[j], elementKeyPath("controllers", i),
                "lists " + std::string(enumName(controllers[i])) + " twice");
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string key = joinKeyPath(elementKeyPath("scenarios", i), "name");
    c.require(isFolderName(scenarios[i].name), key,
              "must be a folder name (letters, digits, _ - .), got \"" + scenarios[i].name + "\"");
    for (std::size_t j = 0; j < i; ++j)
      c.require(scenarios[i].name != scenarios[j].name, key,
                "scenario name \"" + scenarios[i].name + "\" is used twice");
  }
  c.require(!ulog.write || write_logs, joinKeyPath("ulog", "write"),
            "writes log.ulg beside log.csv and needs write_logs: true");
  // The simulator logs one row per control step: a topic cannot be logged faster than that.
  const auto hz = [](double rate) {
    std::ostringstream o;
    o << rate << " Hz";
    return o.str();
  };
  if (!ulog.write) return;  // the rates matter only when a ULog is written
  const std::vector<std::string>& topics = ulogWriterTopics();
  for (std::size_t k = 0; k < topics.size(); ++k)
    for (const Scenario& scenario : scenarios)
      c.require(ulog.rates.rates_hz[k] <= scenario.controller_rate_hz,
                joinKeyPath(joinKeyPath("ulog", "rates"), topics[k]),
                "is " + hz(ulog.rates.rates_hz[k]) + ", above the log rate of scenario " +
                    scenario.name + " (its controller_rate, " + hz(scenario.controller_rate_hz) + ")");
}

}  // namespace flemc
