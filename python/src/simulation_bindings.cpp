// flemc.simulate: the scenarios of the simulation: section flown by the configured controllers,
// through the very setup `flemc simulate` uses (apps/simulation_setup.hpp), so the logs are the
// CLI's numbers.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "flemc/config/controller.hpp"
#include "flemc/sim/simulation_log.hpp"
#include "planning.hpp"
#include "simulation_setup.hpp"

namespace flemc::python {
namespace {

namespace fs = std::filesystem;

/// A gains.yaml path, or the YAML text of one (what flemc.tune returns as gains_yaml): a str
/// holding a line break or a colon is text, any other str or path-like a file.
ControllerConfig loadGains(const py::object& gains, const fs::path& base_dir) {
  if (py::isinstance<py::str>(gains)) {
    const std::string text = gains.cast<std::string>();
    if (text.find_first_of("\n:") != std::string::npos) {
      ControllerConfig controller;
      ConfigLoadOptions options;
      options.base_dir = base_dir;
      ConfigReader(options).readString(text, "<gains>", controller);
      return controller;
    }
  }
  return loadControllerFile(gains.cast<fs::path>());
}

/// One log: views of its columns (the rows are one contiguous row-major block) and the metrics.
py::dict logDict(SimulationLog&& log, const SimulationResult& result) {
  const std::size_t rows = log.rows.size();
  const double* data = rows == 0 ? nullptr : log.rows.front().data();
  py::capsule owner = ownerCapsule(std::move(log));
  py::dict columns;
  for (std::size_t c = 0; c < kSimulationLogColumnNames.size(); ++c) {
    columns[py::str(std::string(kSimulationLogColumnNames[c]))] =
        columnView(data == nullptr ? nullptr : data + c, rows, kLogColumnCount, owner);
  }
  columns["metrics"] = metricsDict(result);
  return columns;
}

py::dict simulate(const PyConfig& c, const py::object& gains, const py::object& trajectory,
                  const py::object& progress) {
  Config config = c.config;
  std::unique_ptr<FlatReference> reference;
  if (!gains.is_none()) config.controller = loadGains(gains, c.base_dir);
  if (!trajectory.is_none() && py::isinstance<PyTrajectory>(trajectory)) {
    reference = std::make_unique<PlannedTrajectory>(
        trajectory.cast<const PyTrajectory&>().result.trajectory);
  } else {
    if (!trajectory.is_none()) {
      // As `flemc simulate --trajectory FILE`: the file replaces the config's reference.
      config.simulation.trajectory = fs::absolute(trajectory.cast<fs::path>()).string();
      config.simulation.hover.reset();
      config.simulation.figure_eight.reset();
    }
    reference = withoutGil([&] { return cli::makeSimulationReference(config, c.base_dir); });
  }
  struct Flight {
    SimulationRecord record;
    SimulationLog log;
  };
  std::vector<Flight> flights;
  const std::size_t total = config.simulation.scenarios.size() * config.simulation.controllers.size();
  withoutGil([&] {
    cli::flySimulationScenarios(config, *reference, true,
                                [&](const SimulationRecord& record, SimulationLog* log) {
                                  flights.push_back({record, std::move(*log)});
                                  if (progress.is_none()) return;
                                  py::gil_scoped_acquire gil;
                                  progress(record.scenario, record.controller, flights.size(),
                                           total);
                                });
  });
  py::dict out;
  for (Flight& f : flights) {
    const py::str scenario(f.record.scenario);
    if (!out.contains(scenario)) out[scenario] = py::dict();
    out[scenario][py::str(f.record.controller)] = logDict(std::move(f.log), f.record.result);
  }
  return out;
}

}  // namespace

py::dict metricsDict(const SimulationResult& result) {
  const SimulationMetrics& m = result.metrics;
  py::dict d;
  d["rms_position_error_m"] = m.rms_position_error_m;
  d["max_position_error_m"] = m.max_position_error_m;
  d["rms_yaw_error_rad"] = m.rms_yaw_error_rad;
  d["max_tilt_rad"] = m.max_tilt_rad;
  d["saturation_fraction"] = m.saturation_fraction;
  d["rms_torque_Nm"] = m.rms_torque_Nm;
  d["diverged"] = m.diverged;
  d["diverged_at_s"] = valueOrNone(m.diverged, m.diverged_at_s);
  d["divergence_cause"] = valueOrNone(m.diverged, std::string(describe(result.cause)));
  d["simulated_s"] = result.simulated_s;
  d["wall_time_s"] = m.wall_time_s;
  return d;
}

void bindSimulation(py::module_& m) {
  m.def("simulate", &simulate, py::arg("config"), py::arg("gains") = py::none(),
        py::arg("trajectory") = py::none(), py::arg("progress") = py::none(),
        "simulate(config, gains=None, trajectory=None, progress=None) -> dict\n\n"
        "Flies every scenario of the config's simulation: section with every listed "
        "controller, as `flemc simulate` does (same reference, controllers and seeds: the same "
        "numbers as its log.csv files).\n\n"
        "gains: a gains.yaml path, or its YAML text (flemc.tune's gains_yaml; a str with a "
        "line break or a colon is text), replacing the config's controller: section "
        "(`--gains`). trajectory: a trajectory.yaml path "
        "(`--trajectory`) or a flemc.Trajectory, replacing the config's reference. progress: "
        "called as progress(scenario, controller, done, total) after each flight.\n\n"
        "Returns {scenario: {controller: log}}; each log is a dict of arrays, one per column "
        "of the canonical flight log: t [s]; px, py, pz [m] and vx, vy, vz [m/s] in the world "
        "frame (z up); qw, qx, qy, qz = q_WB; wx, wy, wz gyro [rad/s] and ax, ay, az "
        "accelerometer [m/s^2] in the body frame, as measured; m1..m4 commanded and rpm1..rpm4 "
        "actual rotor speeds [rad/s]; px_ref, py_ref, pz_ref [m], yaw_ref [rad]; dist_x, "
        "dist_y, dist_z [m/s^4], dist_psi [rad/s^2] (disturbance estimates) -- plus "
        "'metrics': the run's metrics.yaml entry (rms_position_error_m, max_position_error_m, "
        "rms_yaw_error_rad, max_tilt_rad, saturation_fraction, rms_torque_Nm, diverged, "
        "diverged_at_s, divergence_cause, simulated_s, wall_time_s). Releases the GIL.");
}

}  // namespace flemc::python
