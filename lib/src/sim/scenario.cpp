#include "flemc/sim/scenario.hpp"

#include <cmath>

#include "flemc/schema/validator.hpp"

namespace flemc {
namespace {

/// Relative slack when checking that the controller rate divides the physics rate.
constexpr double kRateRatioTolerance = 1e-9;

}  // namespace

void ModelMismatch::validate() const { validateConfigStruct(*this, "mismatch"); }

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

void Scenario::check(const CheckContext& c) const {
  const double ratio = physics_rate_hz / controller_rate_hz;
  c.require(ratio >= 1.0 - kRateRatioTolerance &&
                std::abs(ratio - std::round(ratio)) <= kRateRatioTolerance * ratio,
            "controller_rate",
            "must divide physics_rate (" + formatConfigNumber(physics_rate_hz) + " Hz), got " +
                formatConfigNumber(controller_rate_hz) + " Hz");
  sensors.checkTiming(physics_rate_hz, controller_rate_hz, c, "sensors");
}

void Scenario::validate() const { validateConfigStruct(*this); }

int Scenario::physicsStepsPerControl() const {
  return static_cast<int>(std::lround(physics_rate_hz / controller_rate_hz));
}

}  // namespace flemc
