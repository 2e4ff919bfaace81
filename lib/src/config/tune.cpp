#include "flemc/config/tune.hpp"

namespace flemc {

void TuneParameterConfig::check(const CheckContext& c) const {
  c.require(lower < upper, "upper",
            "parameter '" + name + "': upper bound " + formatConfigNumber(upper) +
                " must be above the lower bound " + formatConfigNumber(lower));
  c.require(scale != ParameterScale::kLog || lower > 0.0, "lower",
            "parameter '" + name + "': a log-scale parameter needs a positive lower bound, got " +
                formatConfigNumber(lower) + " (use scale: linear)");
  c.require(!initial || (*initial >= lower && *initial <= upper), "initial",
            "parameter '" + name + "': initial value " +
                (initial ? formatConfigNumber(*initial) : std::string()) +
                " is outside the bounds [" + formatConfigNumber(lower) + ", " +
                formatConfigNumber(upper) + "]");
}

namespace {

template <class T, class NameOf>
void requireUniqueNames(const CheckContext& c, const std::vector<T>& list, std::string_view key,
                        NameOf nameOf, std::string_view what) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      c.require(nameOf(list[i]) != nameOf(list[j]), elementKeyPath(key, i) + ".name",
                std::string(what) + " '" + nameOf(list[i]) + "' is listed twice");
    }
  }
}

}  // namespace

void TuneParameterSets::check(const CheckContext& c) const {
  const auto name = [](const TuneParameterConfig& p) { return p.name; };
  requireUniqueNames(c, fl_emc, "fl_emc", name, "parameter");
  requireUniqueNames(c, se3, "se3", name, "parameter");
  requireUniqueNames(c, indi, "indi", name, "parameter");
}

void TuneConfig::check(const CheckContext& c) const {
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      c.require(controllers[i] != controllers[j], elementKeyPath("controllers", i),
                "controller '" + std::string(enumName(controllers[i])) + "' is listed twice");
    }
  }
  const auto name = [](const Scenario& s) { return s.name; };
  requireUniqueNames(c, training, "training", name, "scenario");
  requireUniqueNames(c, validation, "validation", name, "scenario");
}

}  // namespace flemc
