#include "flemc/config/simulation.hpp"

#include <algorithm>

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
}

}  // namespace flemc
