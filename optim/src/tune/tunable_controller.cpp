#include "flemc/tune/tunable_controller.hpp"

#include <sstream>
#include <stdexcept>

namespace flemc {

TunedParameters::TunedParameters(const TunableController& design,
                                 const std::vector<TuneParameterConfig>& chosen) {
  const auto& offered = design.parameters();
  for (const auto& p : offered) base_.push_back(p.value);
  const auto findOffered = [&](const std::string& name) {
    for (std::size_t i = 0; i < offered.size(); ++i) {
      if (offered[i].name == name) return i;
    }
    std::string known;
    for (const auto& p : offered) known += (known.empty() ? "" : ", ") + p.name;
    throw std::invalid_argument("tune.parameters." + std::string(design.name()) +
                                ": unknown parameter '" + name + "' (known: " + known + ")");
  };
  std::vector<ParameterSpec> specs;
  std::vector<std::optional<double>> starts;
  if (chosen.empty()) {
    for (std::size_t i = 0; i < offered.size(); ++i) {
      if (!offered[i].tuned_by_default) continue;
      specs.push_back({offered[i].name, offered[i].lower, offered[i].upper, offered[i].scale});
      full_index_.push_back(i);
      starts.emplace_back();
    }
  } else {
    for (const auto& c : chosen) {
      full_index_.push_back(findOffered(c.name));
      const TunableParameter& p = offered[full_index_.back()];
      if (c.lower < p.lowest_allowed) {
        std::ostringstream m;
        m << "tune.parameters." << design.name() << ": the lower bound of '" << c.name << "' is "
          << c.lower << ", below the least value it may take, " << p.lowest_allowed;
        throw std::invalid_argument(m.str());
      }
      specs.push_back({c.name, c.lower, c.upper, c.scale});
      starts.push_back(c.initial);
    }
  }
  try {
    space_ = ParameterSpace(specs);
    design.checkTunable(space_.names());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("tune.parameters." + std::string(design.name()) + ": " + e.what());
  }
  for (std::size_t i = 0; i < full_index_.size(); ++i) {
    const auto& s = space_.spec(i);
    if (starts[i]) base_[full_index_[i]] = *starts[i];
    const double v = base_[full_index_[i]];
    if (!(v >= s.lower && v <= s.upper)) {
      std::ostringstream m;
      m << "tune.parameters." << design.name() << ": the initial value of '" << s.name << "' ("
        << (starts[i] ? "its initial key" : "controller." + std::string(design.name())) << ") is "
        << v << ", outside its bounds [" << s.lower << ", " << s.upper << "]";
      throw std::invalid_argument(m.str());
    }
    initial_.push_back(v);
  }
}

std::vector<double> TunedParameters::fullValues(const ParameterValues& values) const {
  if (values.size() != full_index_.size()) {
    throw std::invalid_argument("expected " + std::to_string(full_index_.size()) +
                                " tuned values, got " + std::to_string(values.size()));
  }
  std::vector<double> full = base_;
  for (std::size_t i = 0; i < values.size(); ++i) full[full_index_[i]] = values[i];
  return full;
}

}  // namespace flemc
