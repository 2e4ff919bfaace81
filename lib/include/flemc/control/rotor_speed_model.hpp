#pragma once
// The rotor speeds a controller believes the rotors have, modelled from its own commands
// through the vehicle's first-order rotor lag (a vehicle without rotor-speed sensing): each
// rotor follows Omega' = (Omega_cmd - Omega) / tau, the command clamped to the speed limits and
// held over the control step; the exact solution is one exponential per step. A zero time
// constant is an instantaneous rotor. Allocation-free.
//
// Two models of tau:
// - kAsymmetric: the speeding-up or the slowing-down time constant, as the simulator's truth;
// - kLinear: one time constant, the mean of the two, so the model is linear in the command
//   (Smeur et al. model the actuator as one first-order system). With a noisy command, rotors
//   that speed up faster than they slow down turn with a higher mean speed than commanded; a
//   linear model does not reproduce that rectification, so an INDI controller sees it in the
//   accelerometer and cancels it, where the exact model would hide it from the increment.

#include <array>
#include <string_view>
#include <utility>

#include "flemc/control/controller.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/schema/fields.hpp"

namespace flemc {

enum class RotorLagModel { kLinear, kAsymmetric };

template <>
struct EnumNames<RotorLagModel> {
  static constexpr std::array<std::pair<RotorLagModel, std::string_view>, 2> kNames{
      {{RotorLagModel::kLinear, "linear"}, {RotorLagModel::kAsymmetric, "asymmetric"}}};
};

class RotorSpeedModel {
 public:
  /// step_s: the control period [s] > 0 (std::invalid_argument otherwise).
  RotorSpeedModel(const Vehicle& vehicle, double step_s, RotorLagModel lag);

  void reset(const RotorSpeeds& speeds_rad_s) { speeds_ = speeds_rad_s; }
  /// The speeds one step later, after `command_rad_s` was held over the step.
  void advance(const RotorSpeeds& command_rad_s);
  const RotorSpeeds& speeds() const { return speeds_; }

 private:
  double speed_min_rad_s_;
  double speed_max_rad_s_;
  double decay_up_;    ///< exp(-T / tau_up), 0 for an instantaneous rotor
  double decay_down_;  ///< exp(-T / tau_down)
  RotorSpeeds speeds_ = RotorSpeeds::Zero();
};

}  // namespace flemc
