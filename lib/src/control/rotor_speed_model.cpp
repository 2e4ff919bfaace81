#include "flemc/control/rotor_speed_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flemc {
namespace {

double decayOver(double step_s, double time_constant_s) {
  return time_constant_s > 0.0 ? std::exp(-step_s / time_constant_s) : 0.0;
}

double validatedStep(double step_s) {
  if (!(step_s > 0.0) || !std::isfinite(step_s)) {
    throw std::invalid_argument("rotor speed model: step must be positive, got " +
                                std::to_string(step_s) + " s");
  }
  return step_s;
}

}  // namespace

RotorSpeedModel::RotorSpeedModel(const Vehicle& vehicle, double step_s, RotorLagModel lag)
    : speed_min_rad_s_(vehicle.rotor_speed_min_rad_s),
      speed_max_rad_s_(vehicle.rotor_speed_max_rad_s) {
  validatedStep(step_s);
  const double up_s = vehicle.motor_time_constant_up_s;
  const double down_s = vehicle.motor_time_constant_down_s;
  if (lag == RotorLagModel::kLinear) {
    decay_up_ = decay_down_ = decayOver(step_s, 0.5 * (up_s + down_s));
  } else {
    decay_up_ = decayOver(step_s, up_s);
    decay_down_ = decayOver(step_s, down_s);
  }
}

void RotorSpeedModel::advance(const RotorSpeeds& command_rad_s) {
  for (int i = 0; i < kNumRotors; ++i) {
    const double target = std::clamp(command_rad_s[i], speed_min_rad_s_, speed_max_rad_s_);
    const double decay = target >= speeds_[i] ? decay_up_ : decay_down_;
    speeds_[i] = target + (speeds_[i] - target) * decay;
  }
}

}  // namespace flemc
