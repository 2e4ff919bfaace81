#pragma once
// A closed-loop simulation scenario: timing, initial error, wind, torque disturbance, the
// truth's mismatch against the vehicle the controller believes in, sensors, seed, divergence
// bound. Config structs (schema/fields.hpp): defaults in member initialisers, keys in visit().

#include <cstdint>
#include <string>

#include "flemc/model/types.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/schema/rules.hpp"
#include "flemc/sim/sensors.hpp"
#include "flemc/sim/wind.hpp"

namespace flemc {

/// Offset of the truth's initial state from the reference's flat state at t = 0.
struct InitialError {
  Vec3 position_W_m = Vec3::Zero();
  Vec3 velocity_W_m_s = Vec3::Zero();
  Vec3 attitude_B_rad = Vec3::Zero();     ///< rotation vector applied in B (R = R_ref Exp(e))
  Vec3 body_rate_B_rad_s = Vec3::Zero();

  template <class V>
  void visit(V& v) {
    v.field("position", position_W_m, "position offset in the world frame [m]");
    v.field("velocity", velocity_W_m_s, "velocity offset in the world frame [m/s]");
    v.field("attitude", attitude_B_rad,
            "attitude offset as a body-frame rotation vector, R = R_ref Exp(e) [rad]");
    v.field("body_rate", body_rate_B_rad_s, "body-rate offset [rad/s]");
  }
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

  template <class V>
  void visit(V& v) {
    v.field("mass_scale", mass_scale, "truth mass / the controller's mass", Positive{});
    v.field("inertia_scale", inertia_scale, "truth inertia / the controller's inertia",
            Positive{});
    v.field("thrust_coefficient_scale", thrust_coefficient_scale, "truth k_f / nominal k_f",
            Positive{});
    v.field("drag_torque_coefficient_scale", drag_torque_coefficient_scale,
            "truth k_m / nominal k_m", NonNegative{});
    v.field("com_offset", com_offset_B_m,
            "true centre of mass relative to the nominal one, in B [m] (rotors shift by -offset)");
    v.field("motor_time_constant_scale", motor_time_constant_scale,
            "truth rotor lag / nominal lag; 0 = instantaneous rotors", NonNegative{});
    v.field("rotor_drag_scale", rotor_drag_scale, "truth rotor drag D / nominal D; 0 = no drag",
            NonNegative{});
  }
  /// Throws ConfigError naming the key (under "mismatch").
  void validate() const;
};

/// The truth vehicle of a scenario: nominal with the mismatch applied.
Vehicle applyMismatch(const Vehicle& nominal, const ModelMismatch& mismatch);

/// A constant external torque on the body from start_s on.
struct TorqueDisturbanceOptions {
  Vec3 torque_B_Nm = Vec3::Zero();
  double start_s = 0.0;

  template <class V>
  void visit(V& v) {
    v.field("torque", torque_B_Nm, "constant external torque in the body frame [N m]");
    v.field("start", start_s, "time the torque starts acting [s]", NonNegative{});
  }
};

/// What a scenario flies instead of the simulation's reference (set by a Monte Carlo draw; a
/// scenario of a config always flies the configured reference).
enum class ReferenceKind { kConfigured, kFigureEight, kHover };

struct ReferenceOverride {
  ReferenceKind kind = ReferenceKind::kConfigured;
  double figure_eight_amplitude_m = 1.0;  ///< along x; across (y) half of it
  double figure_eight_period_s = 10.0;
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
  /// Not a config key: a campaign's or robust tune's draw sets it (ScenarioReference).
  ReferenceOverride reference_override;

  template <class V>
  void visit(V& v) {
    v.field("name", name, "scenario name (folder of its logs, row of the table)", NonEmpty{},
            Required{});
    v.field("duration", duration_s, "simulated time [s]; 0 = the reference's duration",
            NonNegative{});
    v.field("physics_rate", physics_rate_hz, "rigid-body RK4 rate [Hz]", Positive{});
    v.field("controller_rate", controller_rate_hz,
            "controller rate [Hz]; must divide physics_rate", Positive{});
    v.field("initial_error", initial_error, "offset of the initial state from the reference");
    v.field("wind", wind, "wind: mean + turbulence + gusts");
    v.field("torque_disturbance", torque_disturbance, "external body torque");
    v.field("mismatch", mismatch, "how the simulated truth differs from the vehicle section");
    v.field("sensors", sensors, "sensor rates, latencies, noise and biases");
    v.field("seed", seed, "random seed: one seed, one bit-identical run");
    v.field("metrics_start", metrics_start_s,
            "metrics are computed from this time on (skips a transient) [s]", NonNegative{});
    v.field("divergence_position_error", divergence_position_error_m,
            "position error that stops the run as diverged [m]", Positive{});
  }
  /// Rules across fields: controller rate divides the physics rate, sensor timing.
  void check(const CheckContext& c) const;
  /// All rules (field and cross-field); throws ConfigError naming the key.
  void validate() const;
  /// Physics steps per control step (valid after validate()).
  int physicsStepsPerControl() const;
};

}  // namespace flemc
