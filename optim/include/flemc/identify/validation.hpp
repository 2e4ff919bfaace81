#pragma once
// Fit on one part of a log, validate on another: the split (fraction, interleaved blocks, time
// ranges, or a second log) and the metrics (RMSE and R^2 per axis, k-step open-loop velocity
// error), beside the naive hover-thrust baseline.

#include <array>
#include <string>
#include <vector>

#include "flemc/identify/identification_data.hpp"

namespace flemc {

enum class SplitMode {
  kFraction,    ///< the first fit_fraction of the airborne time fits, the rest validates
  kBlocks,      ///< blocks of block_s; every validate_every-th block validates
  kTimeRanges,  ///< the listed ranges validate, the rest fits
};

struct SplitOptions {
  SplitMode mode = SplitMode::kFraction;
  double fit_fraction = 0.7;
  double block_s = 5.0;
  int validate_every = 4;
  std::vector<std::array<double, 2>> validation_ranges_s;  ///< [start, end] in log time [s]
  void validate() const;
};

/// Fit and validation copies of `data` whose airborne masks select each part.
struct SplitData {
  IdentificationData fit;
  IdentificationData validation;
};
SplitData splitForValidation(const IdentificationData& data, const SplitOptions& options);

struct ChannelMetrics {
  double rmse = 0.0;
  double r2 = 0.0;
  std::size_t samples = 0;
};

/// RMSE and R^2 = 1 - SSE/SST of predicted vs measured component `axis` over airborne samples.
ChannelMetrics channelMetrics(const std::vector<Vec3>& predicted, const std::vector<Vec3>& measured,
                              const std::vector<char>& mask, int axis);

struct ValidationMetrics {
  std::array<ChannelMetrics, 3> specific_force{};           ///< model, per axis
  std::array<ChannelMetrics, 3> specific_force_baseline{};  ///< hover-thrust baseline
  std::array<ChannelMetrics, 3> angular_acceleration{};     ///< rotational model, per axis
  bool has_angular_acceleration = false;
  int open_loop_steps = 0;
  double open_loop_horizon_s = 0.0;
  double open_loop_velocity_rmse_mps = 0.0;           ///< model
  double open_loop_velocity_rmse_baseline_mps = 0.0;  ///< hover-thrust baseline
  std::size_t open_loop_runs = 0;
};

}  // namespace flemc
