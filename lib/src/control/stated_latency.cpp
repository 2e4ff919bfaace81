#include "flemc/control/stated_latency.hpp"

#include <cmath>
#include <utility>

#include <Eigen/Geometry>

#include "flemc/control/emc_model.hpp"
#include "flemc/schema/error.hpp"

namespace flemc {

void StatedLatency::validate(double control_rate_hz, const std::string& path) const {
  const double step_s = 1.0 / control_rate_hz;
  const std::pair<const char*, double> latencies[] = {{"position", position_s},
                                                       {"attitude", attitude_s}};
  for (const auto& [key, latency_s] : latencies) {
    if (!(latency_s >= 0.0) || !std::isfinite(latency_s)) {
      throw ConfigError({}, path + "." + key,
                        "must be a finite latency >= 0 s, got " + formatConfigNumber(latency_s));
    }
    const int steps = latencySteps(latency_s, step_s);
    if (steps > kMaxCompensatedDelay) {
      throw ConfigError({}, path + "." + key,
                        formatConfigNumber(latency_s) + " s is " + std::to_string(steps) +
                            " control steps at " + formatConfigNumber(control_rate_hz) +
                            " Hz, more than the " + std::to_string(kMaxCompensatedDelay) +
                            " the estimator compensates");
    }
  }
}

int latencySteps(double latency_s, double step_s) {
  return static_cast<int>(std::lround(latency_s / step_s));
}

Mat3 attitudeAfter(const Mat3& R_WB_sample, const Vec3& w_B, double age_s) {
  const Vec3 rotation_B = w_B * age_s;
  const double angle = rotation_B.norm();
  if (!(angle > 0.0)) return R_WB_sample;
  return R_WB_sample * Eigen::AngleAxisd(angle, rotation_B / angle).toRotationMatrix();
}

}  // namespace flemc
