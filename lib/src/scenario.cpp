#include "flemc/core/scenario.hpp"

#include <cmath>
#include <stdexcept>

namespace flemc {
namespace {

/// Relative slack when checking that the controller rate divides the physics rate.
constexpr double kRateRatioTolerance = 1e-9;

void require(bool ok, const std::string& rule) {
  if (!ok) throw std::invalid_argument(rule);
}

void requirePositive(double value, const std::string& key) {
  require(std::isfinite(value) && value > 0.0, key + " must be positive and finite");
}

void requireNonNegative(double value, const std::string& key) {
  require(std::isfinite(value) && value >= 0.0, key + " must be finite and >= 0");
}

}  // namespace

void ModelMismatch::validate() const {
  requirePositive(mass_scale, "mismatch.mass_scale");
  requirePositive(inertia_scale, "mismatch.inertia_scale");
  requirePositive(thrust_coefficient_scale, "mismatch.thrust_coefficient_scale");
  requireNonNegative(drag_torque_coefficient_scale, "mismatch.drag_torque_coefficient_scale");
  require(com_offset_B_m.allFinite(), "mismatch.com_offset_B_m must be finite");
  requireNonNegative(motor_time_constant_scale, "mismatch.motor_time_constant_scale");
  requireNonNegative(rotor_drag_scale, "mismatch.rotor_drag_scale");
}

Vehicle applyMismatch(const Vehicle& nominal, const ModelMismatch& mismatch) {
  mismatch.validate();
  Vehicle truth = nominal;
  truth.mass_kg *= mismatch.mass_scale;
  truth.inertia_kgm2 *= mismatch.inertia_scale;
  truth.thrust_coefficient *= mismatch.thrust_coefficient_scale;
  truth.drag_torque_coefficient *= mismatch.drag_torque_coefficient_scale;
  for (Rotor& rotor : truth.rotors) rotor.position_B -= mismatch.com_offset_B_m;
  truth.motor_time_constant_up_s *= mismatch.motor_time_constant_scale;
  truth.motor_time_constant_down_s *= mismatch.motor_time_constant_scale;
  truth.rotor_drag_per_s *= mismatch.rotor_drag_scale;
  return truth;
}

void Scenario::validate() const {
  require(!name.empty(), "name must not be empty");
  requireNonNegative(duration_s, "duration_s");
  requirePositive(physics_rate_hz, "physics_rate_hz");
  requirePositive(controller_rate_hz, "controller_rate_hz");
  const double ratio = physics_rate_hz / controller_rate_hz;
  require(ratio >= 1.0 - kRateRatioTolerance &&
              std::abs(ratio - std::round(ratio)) <= kRateRatioTolerance * ratio,
          "controller_rate_hz (" + std::to_string(controller_rate_hz) +
              ") must divide physics_rate_hz (" + std::to_string(physics_rate_hz) + ")");
  require(initial_error.position_W_m.allFinite() && initial_error.velocity_W_m_s.allFinite() &&
              initial_error.attitude_B_rad.allFinite() &&
              initial_error.body_rate_B_rad_s.allFinite(),
          "initial_error values must be finite");
  require(torque_disturbance.torque_B_Nm.allFinite(), "torque_disturbance.torque_B_Nm must be finite");
  requireNonNegative(torque_disturbance.start_s, "torque_disturbance.start_s");
  requireNonNegative(metrics_start_s, "metrics_start_s");
  requirePositive(divergence_position_error_m, "divergence_position_error_m");
  mismatch.validate();
  wind.validate();
  sensors.validate(physics_rate_hz, controller_rate_hz);
}

int Scenario::physicsStepsPerControl() const {
  return static_cast<int>(std::lround(physics_rate_hz / controller_rate_hz));
}

}  // namespace flemc
