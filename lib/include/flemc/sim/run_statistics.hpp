#pragma once
// Statistics of many simulated runs (Monte Carlo campaigns): quantiles, the confidence interval
// of a failure share, and the rank correlation that says which drawn quantity drives an error.

#include <span>
#include <vector>

namespace flemc {

/// The q-quantile (q in [0, 1]) of `sorted` (ascending, not empty), interpolated linearly
/// between order statistics as numpy's and pandas' default ("type 7" of Hyndman and Fan).
double sortedQuantile(std::span<const double> sorted, double q);

/// The mean of the ceil(share n) largest of `values` (share in (0, 1]; at least one value):
/// the conditional value at risk of a sample. 0 for no values.
double worstShareMean(std::vector<double> values, double share);

/// Wilson score interval of a binomial share (failures of n runs) at the normal quantile z
/// (1.96: 95 %); n = 0 gives [0, 1].
struct ShareInterval {
  double share = 0.0;
  double lower = 0.0;
  double upper = 1.0;
};
ShareInterval wilsonInterval(long long failures, long long n, double z = 1.96);

/// Spearman's rank correlation of x and y (same length; ties share their mean rank); 0 when
/// either is constant or there are fewer than two points.
double spearmanCorrelation(std::span<const double> x, std::span<const double> y);

/// Ranks 1..n of `values` (ties: mean rank).
std::vector<double> ranks(std::span<const double> values);

}  // namespace flemc
