#include "flemc/sim/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "flemc/model/flat_map.hpp"
#include "flemc/model/normal_form_math.hpp"
#include "flemc/model/rotations.hpp"

namespace flemc {
namespace {

/// Where the truth attitude stands w.r.t. D: the thrust direction n = R e3 decides
/// (|phi| < pi/2 and |theta| < pi/2 <=> cos(theta) > 0 and cos(phi) = n_z / cos(theta) > 0).
DomainStatus attitudeDomain(const Mat3& R_WB) {
  ThrustVectorT<double> n;
  n.t_W = R_WB.col(2);
  // n is a unit vector: no overflow, so plain sqrt (hypot is several times slower).
  n.zeta_c_theta = std::sqrt(n.t_W.y() * n.t_W.y() + n.t_W.z() * n.t_W.z());
  n.zeta = std::sqrt(n.t_W.x() * n.t_W.x() + n.zeta_c_theta * n.zeta_c_theta);
  return checkThrustVector(n);
}

bool finite(const TruthState& x) {
  return x.body.p_W.allFinite() && x.body.v_W.allFinite() && x.body.q_WB.coeffs().allFinite() &&
         x.body.w_B.allFinite() && x.rotor_speed_rad_s.allFinite();
}

/// Running sums of the metrics over the control instants.
struct MetricsAccumulator {
  double position_error2_sum = 0.0;
  double max_position_error = 0.0;
  double yaw_error2_sum = 0.0;
  double min_cos_tilt = 1.0;  ///< the largest tilt is acos of the smallest cos (acos decreases)
  double torque2_sum = 0.0;
  long saturated = 0;
  long samples = 0;

  void add(double position_error_m, double yaw_error_rad, double cos_tilt, double torque_Nm,
           bool saturated_step) {
    position_error2_sum += position_error_m * position_error_m;
    max_position_error = std::max(max_position_error, position_error_m);
    yaw_error2_sum += yaw_error_rad * yaw_error_rad;
    min_cos_tilt = std::min(min_cos_tilt, cos_tilt);
    torque2_sum += torque_Nm * torque_Nm;
    saturated += saturated_step ? 1 : 0;
    ++samples;
  }
  void writeTo(SimulationMetrics& m) const {
    if (samples == 0) return;  // nothing measured (diverged at once): zeros
    const double n = static_cast<double>(samples);
    m.rms_position_error_m = std::sqrt(position_error2_sum / n);
    m.max_position_error_m = max_position_error;
    m.rms_yaw_error_rad = std::sqrt(yaw_error2_sum / n);
    m.max_tilt_rad = std::acos(std::clamp(min_cos_tilt, -1.0, 1.0));
    m.rms_torque_Nm = std::sqrt(torque2_sum / n);
    m.saturation_fraction = static_cast<double>(saturated) / n;
  }
};

}  // namespace

const char* describe(DivergenceCause cause) {
  switch (cause) {
    case DivergenceCause::kNone: return "did not diverge";
    case DivergenceCause::kNonFiniteState: return "the truth state became NaN or infinite";
    case DivergenceCause::kLeftDomain: return "the truth attitude left the FL domain D";
    case DivergenceCause::kPositionErrorBound: return "the position error exceeded the bound";
    case DivergenceCause::kNonFiniteCommand:
      return "the controller returned a non-finite rotor speed command";
  }
  return "unknown";
}

namespace {
const Scenario& validated(const Scenario& scenario) {
  scenario.validate();
  return scenario;
}
}  // namespace

ClosedLoopSimulator::ClosedLoopSimulator(const Vehicle& nominal_vehicle, const Scenario& scenario)
    : scenario_(validated(scenario)),
      stepper_(applyMismatch(nominal_vehicle, scenario.mismatch), 1.0 / scenario.physics_rate_hz),
      wind_(scenario.wind, 1.0 / scenario.physics_rate_hz,
            deriveSeed(scenario.seed, RandomStream::kTurbulence)),
      sensors_(scenario.sensors, scenario.seed),
      steps_per_control_(scenario.physicsStepsPerControl()) {}

double ClosedLoopSimulator::controlSteps(const FlatReference& reference) const {
  const double duration_s =
      scenario_.duration_s > 0.0 ? scenario_.duration_s : reference.duration_s();
  if (!(std::isfinite(duration_s) && duration_s >= 0.0))
    throw std::invalid_argument("simulation duration must be finite and >= 0");
  return std::round(duration_s * scenario_.controller_rate_hz);
}

int ClosedLoopSimulator::controlStepCount(const FlatReference& reference) const {
  const double steps = controlSteps(reference);
  if (steps > static_cast<double>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("simulation of " + std::to_string(steps) +
                                " control steps: more than a run can hold");
  return static_cast<int>(steps);
}

std::size_t ClosedLoopSimulator::logRowCount(const FlatReference& reference) const {
  // Saturated (not wrapped) for durations no run could reach, so callers can refuse them.
  constexpr double kLargest = 1e18;
  return static_cast<std::size_t>(std::min(controlSteps(reference), kLargest));
}

TruthState ClosedLoopSimulator::initialState(const FlatReference& reference) const {
  const Vehicle& truth = truthVehicle();
  const FlatMap flat_map(truth.mass_kg, truth.inertia_kgm2);
  const FlatMapResult start = flat_map.evaluate(reference.sample(0.0));
  if (start.status != DomainStatus::kInside)
    throw std::invalid_argument(std::string("reference at t = 0 is outside the FL domain: ") +
                                describe(start.status));
  const InitialError& e = scenario_.initial_error;
  TruthState x;
  x.body.p_W = start.x.r_W + e.position_W_m;
  x.body.v_W = start.x.v_W + e.velocity_W_m_s;
  x.body.q_WB = (Quat(rotationFromEulerXyz(start.x.euler_xyz)) *
                 quaternionFromRotationVector(e.attitude_B_rad)).normalized();
  x.body.w_B = start.x.w_B + e.body_rate_B_rad_s;
  x.rotor_speed_rad_s = stepper_.model().rotorSpeedsForWrench({start.thrust_N, start.torque_B_Nm});
  return x;
}

SimulationResult ClosedLoopSimulator::run(Controller& controller, const FlatReference& reference,
                                          SimulationLog* log) {
  const auto wall_start = std::chrono::steady_clock::now();
  const int control_steps = controlStepCount(reference);
  const double control_period_s = 1.0 / scenario_.controller_rate_hz;
  const double physics_step_s = stepper_.step_s();
  const TruthModel& model = stepper_.model();

  TruthState x = initialState(reference);
  wind_.reset(deriveSeed(scenario_.seed, RandomStream::kTurbulence));
  sensors_.reset(scenario_.seed);
  controller.reset(reference);
  if (log != nullptr) {
    log->clear();
    log->reserve(static_cast<std::size_t>(control_steps));  // no-op when reserved already
  }

  TruthEnvironment environment;
  const auto torqueDisturbance = [&](double t_s) {
    return t_s + kSensorTimeTolerance_s >= scenario_.torque_disturbance.start_s
               ? scenario_.torque_disturbance.torque_B_Nm
               : Vec3::Zero().eval();
  };

  SimulationResult result;
  MetricsAccumulator metrics;       // from scenario.metrics_start_s on
  MetricsAccumulator before_start;  // before it: reported only when the run ends before it
  Vec3 wind_W = wind_.windW();  // the wind over the next physics step
  RotorWrench rotor_wrench = model.rotorWrench(x.rotor_speed_rad_s);  // at the state x
  sensors_.sample(0.0, x, rotor_wrench, model, wind_W);
  FlatOutputs y = reference.sample(0.0);
  Mat3 R_WB = x.body.q_WB.toRotationMatrix();  // of the state at the control instant
  long physics_index = 0;
  for (int k = 0; k < control_steps; ++k) {
    const double t_s = k * control_period_s;
    const Measurements measurements = sensors_.read(t_s);
    const RotorSpeeds command = controller.update(measurements, reference);
    const ControllerTelemetry telemetry = controller.telemetry();
    if (!command.allFinite()) {
      result.cause = DivergenceCause::kNonFiniteCommand;
      result.simulated_s = t_s;
      break;
    }
    const Vec4 applied = model.clampRotorCommand(command);
    const bool saturated = telemetry.saturated || applied != command;

    // Metrics and log at the control instant t_s (state before the command acts).
    const double position_error_m = (x.body.p_W - y.r_W).norm();
    const double psi = headingXyz(R_WB);  // inside D (checked at the previous step)
    const double yaw_error_rad = remainderTwoPi(psi - y.psi);
    const double torque_Nm = rotor_wrench.torque_B_Nm.norm();
    if (t_s + kSensorTimeTolerance_s >= scenario_.metrics_start_s)
      metrics.add(position_error_m, yaw_error_rad, R_WB(2, 2), torque_Nm, saturated);
    else
      before_start.add(position_error_m, yaw_error_rad, R_WB(2, 2), torque_Nm, saturated);
    if (log != nullptr) {
      SimulationLogRow row;  // every column is set below (no zeroing first)
      row[kLogT] = t_s;
      const Vec4 q = wxyzFromQuaternion(x.body.q_WB);
      const Vec3& gyro = sensors_.lastGyroB();
      const Vec3& accel = sensors_.lastAccelB();
      const bool telemetry_finite =
          telemetry.disturbance_W.allFinite() && std::isfinite(telemetry.disturbance_psi);
      for (int i = 0; i < 3; ++i) {
        row[kLogPx + i] = x.body.p_W[i];
        row[kLogVx + i] = x.body.v_W[i];
        row[kLogWx + i] = gyro[i];
        row[kLogAx + i] = accel[i];
        row[kLogPxRef + i] = y.r_W[i];
        row[kLogDistX + i] = telemetry_finite ? telemetry.disturbance_W[i] : 0.0;
      }
      for (int i = 0; i < 4; ++i) {
        row[kLogQw + i] = q[i];
        row[kLogM1 + i] = applied[i];
        row[kLogRpm1 + i] = x.rotor_speed_rad_s[i];
      }
      row[kLogYawRef] = y.psi;
      row[kLogDistPsi] = telemetry_finite ? telemetry.disturbance_psi : 0.0;
      log->rows.push_back(row);
    }

    for (int j = 0; j < steps_per_control_; ++j) {
      const double t_physics_s = static_cast<double>(physics_index) * physics_step_s;
      environment.wind_W_m_s = wind_W;
      environment.torque_disturbance_B_Nm = torqueDisturbance(t_physics_s);
      rotor_wrench = stepper_.step(x, applied, environment, rotor_wrench);
      wind_.advance();
      wind_W = wind_.windW();
      ++physics_index;
      sensors_.sample(static_cast<double>(physics_index) * physics_step_s, x, rotor_wrench, model,
                      wind_W);
    }
    result.control_steps = k + 1;
    const double t_next_s = (k + 1) * control_period_s;
    result.simulated_s = t_next_s;

    // Divergence checks on the state reached at t_next_s.
    if (!finite(x)) {
      result.cause = DivergenceCause::kNonFiniteState;
      break;
    }
    R_WB = x.body.q_WB.toRotationMatrix();
    const DomainStatus domain = attitudeDomain(R_WB);
    if (domain != DomainStatus::kInside) {
      result.cause = DivergenceCause::kLeftDomain;
      result.domain_status = domain;
      break;
    }
    y = reference.sample(t_next_s);
    if (!((x.body.p_W - y.r_W).norm() <= scenario_.divergence_position_error_m)) {
      result.cause = DivergenceCause::kPositionErrorBound;
      break;
    }
  }

  // A run that diverged before metrics_start_s is measured up to its divergence (not zeros).
  (metrics.samples > 0 ? metrics : before_start).writeTo(result.metrics);
  result.metrics.diverged = result.cause != DivergenceCause::kNone;
  result.metrics.diverged_at_s = result.metrics.diverged ? result.simulated_s : 0.0;
  result.metrics.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace flemc
