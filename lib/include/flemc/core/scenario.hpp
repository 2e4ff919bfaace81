#pragma once
// A closed-loop simulation scenario: timing, initial error, wind, torque disturbance, the
// truth's mismatch against the vehicle the controller believes in, sensors, seed, divergence
// bound. Plain data with defaults in member initialisers and a validate() naming the broken rule.

#include <cstdint>
#include <string>

#include "flemc/core/sensors.hpp"
#include "flemc/core/types.hpp"
#include "flemc/core/vehicle.hpp"
#include "flemc/core/wind.hpp"

namespace flemc {

/// Offset of the truth's initial state from the reference's flat state at t = 0.
struct InitialError {
  Vec3 position_W_m = Vec3::Zero();
  Vec3 velocity_W_m_s = Vec3::Zero();
  Vec3 attitude_B_rad = Vec3::Zero();     ///< rotation vector applied in B (R = R_ref Exp(e))
  Vec3 body_rate_B_rad_s = Vec3::Zero();
};

/// How the truth differs from the nominal vehicle (the one the controller is built with).
/// Scales multiply the nominal value; 1 (and a zero offset) means "truth = nominal".
struct ModelMismatch {
  double mass_scale = 1.0;                  ///< truth mass / nominal mass
  double inertia_scale = 1.0;               ///< truth J / nominal J
  double thrust_coefficient_scale = 1.0;    ///< truth k_f / nominal k_f
  double drag_torque_coefficient_scale = 1.0;  ///< truth k_m / nominal k_m
  /// Truth centre of mass relative to the nominal one, in B [m]: the rotors sit at
  /// nominal position - offset from the true CoM.
  Vec3 com_offset_B_m = Vec3::Zero();
  double motor_time_constant_scale = 1.0;   ///< truth lag / nominal lag (0 = instantaneous rotors)
  double rotor_drag_scale = 1.0;            ///< truth D / nominal D (0 = no rotor drag)
  void validate() const;
};

/// The truth vehicle of a scenario: nominal with the mismatch applied.
Vehicle applyMismatch(const Vehicle& nominal, const ModelMismatch& mismatch);

/// A constant external torque on the body from start_s on.
struct TorqueDisturbanceOptions {
  Vec3 torque_B_Nm = Vec3::Zero();
  double start_s = 0.0;
};

struct Scenario {
  std::string name = "nominal";
  /// Simulated time [s]; 0 means the reference's duration.
  double duration_s = 0.0;
  double physics_rate_hz = 1000.0;    ///< RK4 step = 1 / physics_rate_hz
  double controller_rate_hz = 500.0;  ///< must divide the physics rate
  InitialError initial_error;
  WindOptions wind;
  TorqueDisturbanceOptions torque_disturbance;
  ModelMismatch mismatch;
  SensorOptions sensors;
  std::uint64_t seed = 1;
  /// Metrics are accumulated from this time on (excludes an initial transient) [s].
  double metrics_start_s = 0.0;
  /// A position error above this bound stops the run as diverged [m].
  double divergence_position_error_m = 5.0;

  /// Throws std::invalid_argument naming the broken rule (key names as in the config).
  void validate() const;
  /// Physics steps per control step (valid after validate()).
  int physicsStepsPerControl() const;
};

}  // namespace flemc
