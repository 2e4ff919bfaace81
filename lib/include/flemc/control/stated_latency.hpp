#pragma once
// The sensor latency that a controller flying on the raw samples (SE(3), INDI) is told and
// compensates. The position sample feeds the velocity estimator, whose predictor then runs that
// many control steps in the past and predicts forward over the accelerations since
// (emc_channel.hpp): a known position latency costs the estimate nothing. The attitude sample is
// carried forward by the latest body rate over its latency, as FL-EMC does. The gyro and the
// accelerometer are taken as current. The controller never reads the simulated truth's sensor
// settings: an unstated latency stays a model error.

#include <string>

#include "flemc/model/types.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

struct StatedLatency {
  double position_s = 0.0;  ///< position sensor latency [s]
  double attitude_s = 0.0;  ///< attitude sensor latency [s]

  template <class V>
  void visit(V& v) {
    v.field("position", position_s, "position sensor latency the estimator compensates [s]",
            NonNegative{});
    v.field("attitude", attitude_s,
            "attitude sensor latency, carried forward by the body rate [s]", NonNegative{});
  }
  /// Both latencies within what the estimator compensates at `control_rate_hz`; throws
  /// ConfigError naming `path`.position / .attitude.
  void validate(double control_rate_hz, const std::string& path) const;

  bool operator==(const StatedLatency&) const = default;
};

/// A latency in whole control steps (rounded), as the predictors count it.
int latencySteps(double latency_s, double step_s);

/// The attitude `age_s` after a sample R_WB_sample, turning at the body rate w_B [rad/s]
/// (constant over the age; exact for a constant rate).
Mat3 attitudeAfter(const Mat3& R_WB_sample, const Vec3& w_B, double age_s);

}  // namespace flemc
