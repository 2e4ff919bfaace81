#pragma once
// The closed-loop simulator: truth model + wind + sensors + a Controller tracking a
// FlatReference, with metrics and an optional flight log.
//
// Timing: physics (RK4) steps of 1 / physics_rate_hz; every physics_rate / controller_rate
// steps the controller reads the sensors and returns rotor speed commands, held (ZOH) until its
// next step. Sensors sample the truth after every physics step on their own schedules.
// A run stops early, cleanly, when the truth leaves the FL domain D, its position error passes
// the scenario's bound, the state becomes non-finite or the controller returns a non-finite
// command: the result says diverged, when and why; every output stays finite.
// run() allocates nothing when the log (if any) has been reserved with logRowCount() rows.

#include <cstddef>

#include "flemc/control/controller.hpp"
#include "flemc/model/fl_domain.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/sim/scenario.hpp"
#include "flemc/sim/sensors.hpp"
#include "flemc/sim/simulation_log.hpp"
#include "flemc/sim/truth_model.hpp"
#include "flemc/sim/wind.hpp"

namespace flemc {

/// Summary metrics of one run, over the control instants from scenario.metrics_start_s on (a run
/// that diverges before metrics_start_s: over the instants up to its divergence).
struct SimulationMetrics {
  double rms_position_error_m = 0.0;  ///< RMS of |p - r_ref|
  double max_position_error_m = 0.0;
  double rms_yaw_error_rad = 0.0;     ///< RMS of the wrapped XYZ-heading error psi - psi_ref
  double max_tilt_rad = 0.0;          ///< largest angle between z_B and z_W
  double saturation_fraction = 0.0;   ///< control steps clamped by the rotor limits or flagged
                                      ///< saturated by the controller, / control steps
  double rms_torque_Nm = 0.0;         ///< RMS of |tau_B| produced by the rotors
  bool diverged = false;
  double diverged_at_s = 0.0;         ///< time of divergence (meaningful only when diverged)
  double wall_time_s = 0.0;           ///< wall-clock duration of run()
};

enum class DivergenceCause {
  kNone,
  kNonFiniteState,     ///< the truth state became NaN or infinite
  kLeftDomain,         ///< the truth attitude left D (|phi| or |theta| reached pi/2)
  kPositionErrorBound, ///< |p - r_ref| exceeded scenario.divergence_position_error_m
  kNonFiniteCommand,   ///< the controller returned a NaN or infinite rotor speed
};
const char* describe(DivergenceCause cause);

struct SimulationResult {
  SimulationMetrics metrics;
  DivergenceCause cause = DivergenceCause::kNone;
  DomainStatus domain_status = DomainStatus::kInside;  ///< which D condition, for kLeftDomain
  int control_steps = 0;          ///< control steps executed
  double simulated_s = 0.0;       ///< simulated time reached
};

class ClosedLoopSimulator {
 public:
  /// The truth is applyMismatch(nominal_vehicle, scenario.mismatch); the controller passed to
  /// run() should be built from nominal_vehicle. Validates the scenario (std::invalid_argument
  /// naming the rule) and preallocates everything run() needs.
  ClosedLoopSimulator(const Vehicle& nominal_vehicle, const Scenario& scenario);

  /// Runs the scenario from t = 0. The duration is scenario.duration_s, or the reference's
  /// when that is 0. Throws std::invalid_argument if the reference at t = 0 lies outside D.
  /// If `log` is given it is cleared and receives one row per control step.
  SimulationResult run(Controller& controller, const FlatReference& reference,
                       SimulationLog* log = nullptr);

  /// Rows a log needs for this scenario and reference (reserve this many before run()); the
  /// control steps of the run.
  std::size_t logRowCount(const FlatReference& reference) const;
  /// The initial truth state of a run on this reference (reference at t = 0 + initial error,
  /// rotors at the speeds that produce the reference's thrust and torque on the truth).
  TruthState initialState(const FlatReference& reference) const;

  const Vehicle& truthVehicle() const { return stepper_.model().vehicle(); }
  const Scenario& scenario() const { return scenario_; }

 private:
  double controlSteps(const FlatReference& reference) const;  // rounded, unbounded
  int controlStepCount(const FlatReference& reference) const;  // throws beyond int

  Scenario scenario_;
  TruthStepper stepper_;
  WindModel wind_;
  SensorSuite sensors_;
  int steps_per_control_ = 1;
};

}  // namespace flemc
