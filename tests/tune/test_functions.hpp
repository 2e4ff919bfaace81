#pragma once
// Analytic cost evaluators for testing the tuner before (and apart from) any simulator.
// Parameters live on log scales; y_i = log10(p_i). Each "scenario" is the test function with a
// scenario-specific weight and a fixed offset drawn from the scenario's own seed (common random
// numbers), so the cost is deterministic and its minimiser is known exactly.

#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "flemc/config/tune.hpp"
#include "flemc/tune/cost_evaluator.hpp"
#include "flemc/tune/parameter_space.hpp"

namespace flemc::test {

/// prefix + number (spelled out: GCC 12 warns falsely on "x" + std::to_string(i) at -O3).
inline std::string numbered(std::string prefix, std::size_t number) {
  prefix += std::to_string(number);
  return prefix;
}

/// A tune.parameters entry.
inline TuneParameterConfig parameter(std::string name, double lower, double upper,
                                     ParameterScale scale = ParameterScale::kLog,
                                     std::optional<double> initial = std::nullopt) {
  TuneParameterConfig p;
  p.name = std::move(name);
  p.lower = lower;
  p.upper = upper;
  p.scale = scale;
  p.initial = initial;
  return p;
}

/// Log-scale parameters p0..p(n-1) in [1e-2, 1e2].
inline ParameterSpace logSpace(std::size_t n) {
  std::vector<ParameterSpec> specs;
  for (std::size_t i = 0; i < n; ++i) {
    specs.push_back({numbered("p", i), 1e-2, 1e2, ParameterScale::kLog});
  }
  return ParameterSpace(specs);
}

enum class TestFunction { kQuadratic, kRosenbrock };

class AnalyticEvaluator : public CostEvaluator {
 public:
  /// optimum_log10[i] is log10 of the minimising value of parameter i.
  AnalyticEvaluator(TestFunction function, std::vector<double> optimum_log10, std::size_t scenarios)
      : function_(function), optimum_(std::move(optimum_log10)) {
    for (std::size_t s = 0; s < scenarios; ++s) {
      std::mt19937_64 rng(1000 + s);  // the scenario's seed
      std::uniform_real_distribution<double> offset(0.0, 0.01);
      offsets_.push_back(offset(rng));
      weights_.push_back(1.0 + 0.25 * static_cast<double>(s));
    }
  }
  std::size_t scenarioCount() const override { return offsets_.size(); }
  std::string scenarioName(std::size_t s) const override { return numbered("s", s); }
  double scenarioCost(const ParameterValues& p, std::size_t s) const override {
    calls_.fetch_add(1);
    return weights_[s] * shape(p) + offsets_[s];
  }
  /// The shape without weight/offset (0 at the optimum).
  double shape(const ParameterValues& p) const {
    std::vector<double> z(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) z[i] = std::log10(p[i]) - optimum_[i];
    double f = 0.0;
    if (function_ == TestFunction::kQuadratic) {
      for (std::size_t i = 0; i < z.size(); ++i) f += (1.0 + static_cast<double>(i)) * z[i] * z[i];
    } else {
      // Rosenbrock in w = z + 1 (minimum at w = 1, i.e. z = 0).
      for (std::size_t i = 0; i + 1 < z.size(); ++i) {
        const double a = 1.0 - (z[i] + 1.0);
        const double b = (z[i + 1] + 1.0) - (z[i] + 1.0) * (z[i] + 1.0);
        f += a * a + 100.0 * b * b;
      }
    }
    return f;
  }
  /// Aggregate mean cost at the optimum.
  double minimumMeanCost() const {
    double sum = 0.0;
    for (const double o : offsets_) sum += o;
    return sum / static_cast<double>(offsets_.size());
  }
  const std::vector<double>& optimum() const { return optimum_; }
  std::size_t calls() const { return calls_.load(); }

 private:
  TestFunction function_;
  std::vector<double> optimum_;
  std::vector<double> offsets_;
  std::vector<double> weights_;
  mutable std::atomic<std::size_t> calls_{0};
};

}  // namespace flemc::test
