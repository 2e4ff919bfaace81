#pragma once
// One uncertain scalar of a Monte Carlo campaign: fixed, uniform, normal or log-normal, the last
// two truncated to [lower, upper] (rejection sampling, so the draws follow the truncated law
// exactly). Config struct (schema/fields.hpp):
//   {distribution: uniform, lower: 0.7, upper: 1.3}
//   {distribution: normal, mean: 1.0, sigma: 0.1, lower: 0.7, upper: 1.3}
//   {distribution: log_normal, mean: 1.0, sigma: 0.2, lower: 0.5, upper: 2.0}  # median, sigma of ln
//   {distribution: fixed, value: 1.0}

#include <array>
#include <string_view>
#include <utility>

#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/sim/random.hpp"

namespace flemc {

enum class DistributionKind { kFixed, kUniform, kNormal, kLogNormal };

template <>
struct EnumNames<DistributionKind> {
  static constexpr std::array<std::pair<DistributionKind, std::string_view>, 4> kNames{
      {{DistributionKind::kFixed, "fixed"},
       {DistributionKind::kUniform, "uniform"},
       {DistributionKind::kNormal, "normal"},
       {DistributionKind::kLogNormal, "log_normal"}}};
};

struct ScalarDistribution {
  DistributionKind kind = DistributionKind::kFixed;
  double value = 0.0;  ///< the value of a fixed distribution
  double lower = 0.0;  ///< smallest value drawn (uniform, normal, log-normal)
  double upper = 0.0;  ///< largest value drawn
  double mean = 0.0;   ///< normal: the mean; log-normal: the median exp(mu)
  double sigma = 0.0;  ///< normal: the standard deviation; log-normal: that of ln(x)

  /// A fixed value (the nominal one of a campaign axis).
  static ScalarDistribution fixed(double v) { return {DistributionKind::kFixed, v}; }
  static ScalarDistribution uniform(double lo, double hi) {
    return {DistributionKind::kUniform, 0.0, lo, hi};
  }

  template <class V>
  void visit(V& v) {
    v.field("distribution", kind,
            "the law; normal and log_normal are truncated to [lower, upper]");
    v.field("value", value, "the value of a fixed distribution");
    v.field("lower", lower, "smallest value drawn (uniform, normal, log_normal)");
    v.field("upper", upper, "largest value drawn (>= lower)");
    v.field("mean", mean, "normal: the mean; log_normal: the median");
    v.field("sigma", sigma, "normal: the standard deviation; log_normal: that of ln(x)",
            NonNegative{});
  }
  /// Bounds ordered; sigma positive for normal and log-normal; log-normal bounds and median
  /// positive; at least kMinTruncatedMass of the untruncated law inside the bounds (else the
  /// bounds and the law disagree, and rejection would hardly ever accept).
  void check(const CheckContext& c) const;
  /// One draw from `random`.
  double draw(RandomSource& random) const;
  /// The same law over a range `factor` (>= 1) times as wide about its centre (normal and
  /// log-normal: sigma widened too, log-normal in ln), its lower bound kept at or above `floor`.
  ScalarDistribution widened(double factor, double floor) const;
  /// Smallest and largest value a draw can take.
  double minimum() const { return kind == DistributionKind::kFixed ? value : lower; }
  double maximum() const { return kind == DistributionKind::kFixed ? value : upper; }
  bool operator==(const ScalarDistribution&) const = default;
};

/// Least probability of the untruncated normal or log-normal law inside [lower, upper].
inline constexpr double kMinTruncatedMass = 1e-3;

}  // namespace flemc
