#pragma once
// Sampled signals on their own clocks: gap detection and resampling onto a common time grid.
// Times are seconds, strictly increasing (strictlyIncreasingIndices() makes them so).
// Values are Eigen matrices with one row per sample and one column per component.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace flemc {

/// A stretch with no samples: from the sample at start_s to the next one, duration_s later.
struct SignalGap {
  double start_s = 0.0;
  double duration_s = 0.0;
};

/// Gaps of one signal: spacings longer than gap_factor x its nominal (median) period.
struct GapReport {
  std::string signal;                ///< e.g. "vehicle_attitude" or "csv rows"
  std::size_t samples = 0;
  double nominal_period_s = 0.0;     ///< median sample spacing [s] (0 with < 2 samples)
  double gap_factor = 0.0;           ///< threshold used, in nominal periods
  std::vector<SignalGap> gaps;
  double total_gap_s = 0.0;          ///< sum of gap durations [s]
  double longest_gap_s = 0.0;        ///< [s]

  /// Nominal rate [Hz] (0 with < 2 samples).
  double nominalRateHz() const { return nominal_period_s > 0.0 ? 1.0 / nominal_period_s : 0.0; }
};

/// Median spacing of strictly increasing times [s]; 0 with fewer than two samples.
double medianSpacing(std::span<const double> t_s);

/// Gaps of a strictly increasing time vector; gap_factor > 1.
GapReport findGaps(std::string signal, std::span<const double> t_s, double gap_factor);

/// Indices of the samples kept so that time strictly increases: a sample whose time is not
/// after the last kept one (duplicate or backwards stamp), a lone forward spike (a stamp
/// greater than the next one while the next continues the sequence) and non-finite stamps are
/// left out and counted in *dropped.
std::vector<std::size_t> strictlyIncreasingIndices(std::span<const double> t_s,
                                                   std::size_t* dropped = nullptr);

/// Linear interpolation of each column of x (rows = samples at t_src) at t_query (ascending).
/// Queries outside [t_src.front(), t_src.back()] take the end value (no extrapolation).
/// t_src must strictly increase and hold at least one sample.
Eigen::MatrixXd interpolateLinear(std::span<const double> t_src, const Eigen::MatrixXd& x,
                                  std::span<const double> t_query);

/// Quaternion interpolation (rows (w, x, y, z) at t_src) by spherical linear interpolation
/// along the shorter arc; results are unit quaternions, each in the hemisphere of the previous
/// one (the first with w >= 0), so the columns are continuous (q and -q are the same rotation).
/// Outside the span: the end values.
Eigen::MatrixXd interpolateQuaternionWxyz(std::span<const double> t_src, const Eigen::MatrixXd& q,
                                          std::span<const double> t_query);

/// Zero-order hold: the last sample at or before each query; before the first, the first.
Eigen::MatrixXd holdPrevious(std::span<const double> t_src, const Eigen::MatrixXd& x,
                             std::span<const double> t_query);

/// Marks the queries that fall strictly inside one of the gaps.
std::vector<bool> insideGaps(const GapReport& report, std::span<const double> t_query);

}  // namespace flemc
