#include "flemc/tune/parameter_space.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flemc {

ParameterScale parseParameterScale(std::string_view word) {
  if (const auto scale = enumFromName<ParameterScale>(word)) return *scale;
  throw std::invalid_argument("unknown parameter scale '" + std::string(word) + "' (expected " +
                              enumChoices<ParameterScale>() + ")");
}

std::string_view toString(ParameterScale scale) { return enumName(scale); }

void ParameterSpec::validate() const {
  const auto fail = [&](const std::string& rule) {
    throw std::invalid_argument("parameter '" + name + "': " + rule);
  };
  if (name.empty()) throw std::invalid_argument("parameter with an empty name");
  if (!std::isfinite(lower) || !std::isfinite(upper)) fail("bounds must be finite");
  if (!(lower < upper)) {
    std::ostringstream s;
    s << "lower bound " << lower << " must be below upper bound " << upper;
    fail(s.str());
  }
  if (scale == ParameterScale::kLog && lower <= 0.0) {
    std::ostringstream s;
    s << "a log-scale parameter needs positive bounds (lower = " << lower << ")";
    fail(s.str());
  }
}

ParameterSpace::ParameterSpace(std::vector<ParameterSpec> specs) : specs_(std::move(specs)) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    specs_[i].validate();
    for (std::size_t j = 0; j < i; ++j) {
      if (specs_[j].name == specs_[i].name) {
        throw std::invalid_argument("parameter '" + specs_[i].name + "' is listed twice");
      }
    }
  }
}

std::vector<std::string> ParameterSpace::names() const {
  std::vector<std::string> out;
  out.reserve(specs_.size());
  for (const auto& s : specs_) out.push_back(s.name);
  return out;
}

bool ParameterSpace::contains(std::string_view name) const {
  return std::any_of(specs_.begin(), specs_.end(), [&](const auto& s) { return s.name == name; });
}

std::size_t ParameterSpace::index(std::string_view name) const {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].name == name) return i;
  }
  std::string known;
  for (const auto& s : specs_) known += (known.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("unknown parameter '" + std::string(name) +
                              "' (known: " + (known.empty() ? "none" : known) + ")");
}

void ParameterSpace::checkInside(const ParameterValues& values) const {
  if (values.size() != specs_.size()) {
    throw std::invalid_argument("expected " + std::to_string(specs_.size()) +
                                " parameter values, got " + std::to_string(values.size()));
  }
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const auto& s = specs_[i];
    if (!(values[i] >= s.lower && values[i] <= s.upper)) {
      std::ostringstream m;
      m << "parameter '" << s.name << "' = " << values[i] << " is outside its bounds [" << s.lower
        << ", " << s.upper << "]";
      throw std::invalid_argument(m.str());
    }
  }
}

std::vector<double> ParameterSpace::toUnit(const ParameterValues& values) const {
  checkInside(values);
  std::vector<double> unit(specs_.size());
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const auto& s = specs_[i];
    const double u = s.scale == ParameterScale::kLog
                         ? std::log(values[i] / s.lower) / std::log(s.upper / s.lower)
                         : (values[i] - s.lower) / (s.upper - s.lower);
    unit[i] = std::clamp(u, 0.0, 1.0);
  }
  return unit;
}

ParameterValues ParameterSpace::fromUnit(const std::vector<double>& unit) const {
  if (unit.size() != specs_.size()) {
    throw std::invalid_argument("expected " + std::to_string(specs_.size()) +
                                " unit coordinates, got " + std::to_string(unit.size()));
  }
  ParameterValues values(specs_.size());
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const auto& s = specs_[i];
    const double u = std::clamp(unit[i], 0.0, 1.0);
    double v = 0.0;
    if (u == 0.0) {
      v = s.lower;
    } else if (u == 1.0) {
      v = s.upper;
    } else if (s.scale == ParameterScale::kLog) {
      v = s.lower * std::pow(s.upper / s.lower, u);
    } else {
      v = s.lower + u * (s.upper - s.lower);
    }
    values[i] = std::clamp(v, s.lower, s.upper);
  }
  return values;
}

}  // namespace flemc
