// flemc.min_snap (the O(N) minimum-derivative solve), flemc.plan (the plan: section, as
// `flemc plan` plans it) and the Trajectory it returns.
#include <array>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "flemc/model/flat_map.hpp"
#include "flemc/planners/min_derivative.hpp"
#include "flemc/planners/plan_request.hpp"
#include "flemc/planners/trajectory_export.hpp"
#include "planning.hpp"

namespace flemc::python {
namespace {

using Points3 = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// An (rows, 3) C-ordered array is a column-major 3 x rows matrix: viewed, not copied.
Eigen::Map<const Points3> pointsOf(const DoubleArray& a, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 3) {
    throw std::invalid_argument(std::string(name) + ": expected an array of shape (n, 3), got " +
                                std::to_string(a.ndim()) + " dimensions");
  }
  return Eigen::Map<const Points3>(a.data(), 3, a.shape(0));
}

py::array_t<double> minSnap(const DoubleArray& waypoints, const DoubleArray& durations, int order,
                            const std::optional<DoubleArray>& start,
                            const std::optional<DoubleArray>& end) {
  MinDerivativeProblem<3> problem;
  problem.order = order;
  problem.waypoints = pointsOf(waypoints, "waypoints");
  if (durations.ndim() != 1) throw std::invalid_argument("durations: expected a 1-D array");
  problem.durations_s = Eigen::Map<const Eigen::VectorXd>(durations.data(), durations.shape(0));
  if (start) problem.start_derivatives = pointsOf(*start, "start");
  if (end) problem.end_derivatives = pointsOf(*end, "end");
  problem.validate();
  MinDerivativeSolution<3> solution;
  withoutGil([&] {
    // One workspace per thread, reused: repeated solves of one size allocate only the result.
    thread_local MinDerivativeWorkspace workspace;
    solveMinDerivative(problem, workspace, solution);
  });
  if (solution.status != MinDerivativeStatus::kSuccess) {
    throw std::runtime_error(
        "min_snap: the banded system is not positive definite (extreme duration ratios)");
  }
  const PiecewisePolynomial<3>& poly = solution.polynomial;
  const py::ssize_t n = poly.numSegments(), coefficients = poly.degree() + 1;
  const double* data = poly.coefficients(0).data();
  // Segment-major, each segment a column-major 3 x (degree + 1) block.
  return arrayView(data, {n, 3, coefficients}, {3 * coefficients, 1, 3},
                   ownerCapsule(std::move(solution.polynomial)));
}

std::vector<std::string> trajectoryColumnNames() {
  std::vector<std::string> names;
  std::stringstream all(kTrajectoryCsvColumns);
  for (std::string name; std::getline(all, name, ',');) names.push_back(name);
  return names;
}

py::dict sampleTrajectory(const py::object& self, const DoubleArray& times) {
  const PyTrajectory& traj = self.cast<const PyTrajectory&>();
  if (times.ndim() > 1) throw std::invalid_argument("t: expected a number or a 1-D array [s]");
  const auto n = static_cast<std::size_t>(times.size());
  constexpr int kColumns = kTrajectoryCsvColumnCount;
  py::array_t<double> block({static_cast<py::ssize_t>(kColumns), static_cast<py::ssize_t>(n)});
  double* out = block.mutable_data();
  const double* t = times.data();
  std::optional<std::string> outside;
  withoutGil([&] {
    const FlatMap flat_map(traj.vehicle.mass_kg, traj.vehicle.inertia_kgm2);
    for (std::size_t i = 0; i < n; ++i) {
      TrajectorySample s;
      s.t_s = t[i];
      s.flat = traj.result.trajectory.sample(t[i]);
      s.state = flat_map.evaluate(s.flat);
      if (s.state.status != DomainStatus::kInside && !outside) {
        outside = "the trajectory leaves the FL domain at t = " + std::to_string(t[i]) + " s (" +
                  describe(s.state.status) + "): no feed-forward exists there";
      }
      const auto row = trajectoryCsvRow(s);
      for (int c = 0; c < kColumns; ++c) out[static_cast<std::size_t>(c) * n + i] = row[c];
    }
  });
  if (outside) throw std::runtime_error(*outside);
  static const std::vector<std::string> names = trajectoryColumnNames();
  py::dict columns;
  for (int c = 0; c < kColumns; ++c) {
    columns[py::str(names[c])] =
        arrayView(out + static_cast<std::size_t>(c) * n,
                  times.ndim() == 0 ? std::vector<py::ssize_t>{}
                                    : std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)},
                  times.ndim() == 0 ? std::vector<py::ssize_t>{} : std::vector<py::ssize_t>{1},
                  block);
  }
  return columns;
}

py::dict planSummary(const PyTrajectory& traj) {
  const AllocationSummary& a = traj.result.allocation;
  py::dict feasibility;
  for (const LimitCheck& c : a.feasibility.checks) {
    py::dict row;
    row["value"] = c.value;
    row["limit"] = c.limit;
    row["margin"] = c.margin;
    row["unit"] = c.unit;
    row["t_s"] = c.t_s;
    row["satisfied"] = c.satisfied;
    feasibility[py::str(c.name)] = row;
  }
  py::dict s;
  s["total_time_s"] = a.total_time_s;
  s["cost"] = a.cost;
  s["cost_order"] = traj.request.problem.position_order;
  s["segments"] = a.durations_s.size();
  s["solve_time_ms"] = a.solve_time_ms;
  s["feasible"] = a.feasibility.feasible;
  s["time_allocation"] = methodName(traj.request.allocation.method);
  s["solver_status"] = a.message;
  s["iterations"] = a.iterations;
  s["converged"] = a.converged;
  s["durations_s"] = py::array_t<double>(static_cast<py::ssize_t>(a.durations_s.size()),
                                         a.durations_s.data());
  s["feasibility_samples"] = a.feasibility.samples;
  s["violations"] = a.feasibility.violations();
  s["feasibility"] = feasibility;
  return s;
}

std::vector<std::filesystem::path> writeTrajectory(const PyTrajectory& traj,
                                                   const std::filesystem::path& dir) {
  const PlanFiles files = renderPlanFiles(traj.result, traj.request, traj.vehicle);
  writeFilesAtomically(dir, files);
  std::vector<std::filesystem::path> paths;
  for (const auto& f : files.files) paths.push_back(dir / f.first);
  return paths;
}

}  // namespace

PyTrajectory planFromConfig(const PyConfig& c) {
  const std::string where = c.file ? c.file->string() : std::string("plan");
  std::optional<PyTrajectory> planned;
  try {
    PlanRequest request = planRequestFromConfig(c.config.plan, c.config.vehicle);
    PlanResult result = withoutGil([&] { return planTrajectory(request, c.config.vehicle); });
    planned.emplace(PyTrajectory{std::move(request), std::move(result), c.config.vehicle});
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  PyTrajectory& traj = *planned;
  const AllocationSummary& a = traj.result.allocation;
  if (a.status == AllocationStatus::kSolverFailure) {
    throw std::runtime_error("plan: time allocation failed: " + a.message);
  }
  // As `flemc plan`: hard limits are ipopt's promise, so a violation there is a failure.
  if (!a.feasibility.feasible && traj.request.allocation.method == AllocationMethod::kIpopt) {
    throw std::runtime_error("plan: ipopt's trajectory violates the limits: " +
                             a.feasibility.violations());
  }
  return std::move(traj);
}

void bindPlanning(py::module_& m) {
  m.def("min_snap", &minSnap, py::arg("waypoints"), py::arg("durations"), py::arg("order") = 4,
        py::arg("start") = py::none(), py::arg("end") = py::none(),
        "min_snap(waypoints, durations, order=4, start=None, end=None) -> ndarray\n\n"
        "The piecewise polynomial through the waypoints that minimises the integral of "
        "|d^order r / dt^order|^2 (order 4: minimum snap, 3: minimum jerk; 2..5), with "
        "derivatives 1..order-1 continuous at the interior waypoints; solved in O(N).\n\n"
        "waypoints: (N+1, 3) positions [m]; durations: (N,) segment durations [s], all > 0; "
        "start, end: (m, 3) derivatives at the first / last waypoint, row j holding order j+1 "
        "(velocity [m/s], acceleration [m/s^2], jerk [m/s^3]; m <= order-1, missing rows "
        "zero; None: at rest).\n\n"
        "Returns the coefficients, shape (N, 3, 2*order): [i, axis, p] multiplies tau^p on "
        "segment i, tau in [0, durations[i]] the segment's local time [s] (ascending powers).");

  py::class_<PyTrajectory>(m, "Trajectory",
                           "A planned trajectory (flemc.plan): minimum-snap position, yaw, the "
                           "time allocation's summary, and the flat map's feed-forward.")
      .def_property_readonly("duration",
                             [](const PyTrajectory& t) { return t.result.trajectory.duration_s(); },
                             "Total duration [s].")
      .def_property_readonly(
          "segments", [](const PyTrajectory& t) { return t.result.trajectory.position().numSegments(); },
          "Number of polynomial segments (waypoints - 1).")
      .def_property_readonly(
          "durations",
          [](const py::object& self) {
            const auto& p = self.cast<const PyTrajectory&>().result.trajectory.position();
            return columnView(p.durations().data(), p.durations().size(), 1, self);
          },
          "Segment durations [s], shape (segments,).")
      .def_property_readonly(
          "coefficients",
          [](const py::object& self) {
            const auto& p = self.cast<const PyTrajectory&>().result.trajectory.position();
            const py::ssize_t k = p.degree() + 1;
            return arrayView(p.coefficients(0).data(), {p.numSegments(), 3, k}, {3 * k, 1, 3},
                             self);
          },
          "Position polynomial coefficients, shape (segments, 3, degree + 1): [i, axis, p] "
          "multiplies tau^p, tau the local time of segment i [s]; positions in m.")
      .def("sample", &sampleTrajectory, py::arg("t"),
           "sample(t) -> dict of ndarray\n\n"
           "The trajectory at times t [s] (a number or a 1-D array; outside [0, duration] the end "
           "states, with the column t holding t as given) "
           "with the full feed-forward: the columns of trajectory.csv, each an array shaped "
           "like t. t [s]; x, y, z [m]; vx.. [m/s]; ax.. [m/s^2]; jx.. [m/s^3]; sx.. [m/s^4]; "
           "yaw [rad], yaw_rate [rad/s], yaw_acc [rad/s^2] (psi of R_WB = Rx Ry Rz); roll, "
           "pitch [rad]; wx, wy, wz body rates [rad/s]; zeta = thrust / mass [m/s^2]; chi "
           "[m/s^3]; u1_ddot [m/s^4]; ux, uy, uz = J^-1 tau [rad/s^2]; thrust [N]; tau_x.. "
           "[N m]. RuntimeError when a sample leaves the FL domain.")
      .def_property_readonly("summary", &planSummary,
                             "The time allocation's summary (summary.yaml of `flemc plan`): "
                             "total_time_s, cost, solve_time_ms, feasible, durations_s, and "
                             "feasibility: per limit its extreme value, limit, margin, unit "
                             "and time t_s [s].")
      .def("write", &writeTrajectory, py::arg("dir"),
           "write(dir) -> list of paths\n\n"
           "Writes the files of `flemc plan` into dir (created if missing): trajectory.csv, "
           "trajectory.yaml, crazyswarm.csv (degree <= 7) and summary.yaml, all or none.")
      .def("__repr__", [](const PyTrajectory& t) {
        return "<flemc.Trajectory " + std::to_string(t.result.trajectory.position().numSegments()) +
               " segments, " + std::to_string(t.result.trajectory.duration_s()) + " s>";
      });

  m.def("plan", &planFromConfig, py::arg("config"),
        "plan(config) -> Trajectory\n\n"
        "Plans the config's plan: section for its vehicle, as `flemc plan` does: "
        "minimum-snap position and minimum-jerk yaw through the waypoints [m, rad], segment "
        "durations [s] from the time allocation (fixed, heuristic, nlopt or ipopt). ValueError "
        "for a plan no trajectory can satisfy; RuntimeError when the allocation's solver fails "
        "or ipopt's trajectory violates a limit. Releases the GIL.");
}

}  // namespace flemc::python
