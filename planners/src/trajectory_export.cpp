#include "flemc/planners/trajectory_export.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <Eigen/Cholesky>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "flemc/planners/min_derivative.hpp"

namespace flemc {

const char* const kTrajectoryCsvColumns =
    "t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,sx,sy,sz,yaw,yaw_rate,yaw_acc,roll,pitch,wx,wy,wz,zeta,chi,"
    "u1_ddot,ux,uy,uz,thrust,tau_x,tau_y,tau_z";

namespace {

// Interior points per segment for the least-squares part of the follow_velocity yaw fit, and
// the points on which its deviation is measured.
constexpr int kYawFitPoints = 32;
constexpr int kYawFitCheckPoints = 200;
// Highest polynomial degree the Crazyswarm uav_trajectory format holds.
constexpr int kCrazyswarmDegree = 7;
// Significant digits in the CSV files: far below any physical resolution, exact enough to
// recompute derivatives from the coefficients.
constexpr int kCsvDigits = 15;

std::string num(double x) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.*g", kCsvDigits, x);
  return text;
}

void emitCoefficients(YAML::Emitter& out, const char* key, const Eigen::Ref<const Eigen::RowVectorXd>& c) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index m = 0; m < c.size(); ++m) out << c[m];
  out << YAML::EndSeq;
}

std::string trajectoryCsv(const std::vector<TrajectorySample>& samples) {
  std::ostringstream out;
  out << kTrajectoryCsvColumns << "\n";
  for (const TrajectorySample& s : samples) {
    bool first = true;
    for (double v : trajectoryCsvRow(s)) {
      out << (first ? "" : ",") << num(v);
      first = false;
    }
    out << "\n";
  }
  return out.str();
}

std::string trajectoryYaml(const PlannedTrajectory& traj, const YawExport& yaw, const Vehicle& vehicle) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "vehicle" << YAML::Value << vehicle.name;
  out << YAML::Key << "convention" << YAML::Value
      << "SI units; coefficients of ascending powers of the segment's local time; yaw is psi of "
         "R_WB = Rx(phi) Ry(theta) Rz(psi) [rad]";
  out << YAML::Key << "position_degree" << YAML::Value << traj.position().degree();
  out << YAML::Key << "yaw_degree" << YAML::Value << yaw.polynomial.degree();
  out << YAML::Key << "yaw_mode" << YAML::Value
      << (traj.yawMode() == YawMode::kConstant ? "constant"
                                                : traj.yawMode() == YawMode::kWaypoints ? "waypoints"
                                                                                        : "follow_velocity");
  if (traj.yawMode() == YawMode::kFollowVelocity) {
    out << YAML::Key << "yaw_fit_max_error_rad" << YAML::Value << yaw.max_fit_error_rad;
  }
  out << YAML::Key << "total_time_s" << YAML::Value << traj.duration_s();
  out << YAML::Key << "segments" << YAML::Value << YAML::BeginSeq;
  for (int s = 0; s < traj.position().numSegments(); ++s) {
    const auto c = traj.position().coefficients(s);
    out << YAML::BeginMap;
    out << YAML::Key << "duration" << YAML::Value << traj.position().duration(s);
    emitCoefficients(out, "x", c.row(0));
    emitCoefficients(out, "y", c.row(1));
    emitCoefficients(out, "z", c.row(2));
    emitCoefficients(out, "yaw", yaw.polynomial.coefficients(s).row(0));
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string crazyswarmCsv(const PlannedTrajectory& traj, const YawExport& yaw) {
  std::ostringstream out;
  out << "Duration";
  for (const char* axis : {"x", "y", "z", "yaw"}) {
    for (int m = 0; m <= kCrazyswarmDegree; ++m) out << "," << axis << "^" << m;
  }
  out << "\n";
  for (int s = 0; s < traj.position().numSegments(); ++s) {
    out << num(traj.position().duration(s));
    const auto p = traj.position().coefficients(s);
    const auto y = yaw.polynomial.coefficients(s);
    for (int row = 0; row < 4; ++row) {
      for (int m = 0; m <= kCrazyswarmDegree; ++m) {
        double c = 0.0;
        if (row < 3 && m < p.cols()) c = p(row, m);
        if (row == 3 && m < y.cols()) c = y(0, m);
        out << "," << num(c);
      }
    }
    out << "\n";
  }
  return out.str();
}

std::string summaryYaml(const PlanResult& result, const PlanRequest& request) {
  const AllocationSummary& a = result.allocation;
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "total_time_s" << YAML::Value << a.total_time_s;
  out << YAML::Key << "cost" << YAML::Value << a.cost;
  out << YAML::Key << "cost_order" << YAML::Value << request.problem.position_order;
  out << YAML::Key << "segments" << YAML::Value << static_cast<int>(a.durations_s.size());
  out << YAML::Key << "solve_time_ms" << YAML::Value << a.solve_time_ms;
  out << YAML::Key << "feasible" << YAML::Value << a.feasibility.feasible;
  out << YAML::Key << "time_allocation" << YAML::Value << methodName(request.allocation.method);
  out << YAML::Key << "solver_status" << YAML::Value << a.message;
  out << YAML::Key << "iterations" << YAML::Value << a.iterations;
  out << YAML::Key << "converged" << YAML::Value << a.converged;
  out << YAML::Key << "durations_s" << YAML::Value << YAML::Flow << a.durations_s;
  out << YAML::Key << "feasibility_samples" << YAML::Value << a.feasibility.samples;
  out << YAML::Key << "feasibility" << YAML::Value << YAML::BeginMap;
  for (const LimitCheck& c : a.feasibility.checks) {
    out << YAML::Key << c.name << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "value" << YAML::Value << c.value;
    out << YAML::Key << "limit" << YAML::Value << c.limit;
    out << YAML::Key << "margin" << YAML::Value << c.margin;
    out << YAML::Key << "unit" << YAML::Value << c.unit;
    out << YAML::Key << "t_s" << YAML::Value << c.t_s;
    out << YAML::EndMap;
  }
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

std::array<double, kTrajectoryCsvColumnCount> trajectoryCsvRow(const TrajectorySample& s) {
  const FlatOutputs& y = s.flat;
  const FlatMapResult& r = s.state;
  return {s.t_s,        y.r_W.x(),       y.r_W.y(),       y.r_W.z(),        y.v_W.x(),
          y.v_W.y(),    y.v_W.z(),       y.a_W.x(),       y.a_W.y(),        y.a_W.z(),
          y.jerk_W.x(), y.jerk_W.y(),    y.jerk_W.z(),    y.snap_W.x(),     y.snap_W.y(),
          y.snap_W.z(), y.psi,           y.psi_rate,      y.psi_acc,        r.x.euler_xyz[0],
          r.x.euler_xyz[1], r.x.w_B[0],  r.x.w_B[1],      r.x.w_B[2],       r.x.zeta,
          r.x.chi,      r.u_bar.u1_ddot, r.u_bar.u_B[0],  r.u_bar.u_B[1],   r.u_bar.u_B[2],
          r.thrust_N,   r.torque_B_Nm[0], r.torque_B_Nm[1], r.torque_B_Nm[2]};
}

YawExport exportYawPolynomial(const PlannedTrajectory& traj) {
  YawExport out;
  if (traj.yawMode() != YawMode::kFollowVelocity) {
    out.polynomial = traj.yawPolynomial();
    return out;
  }
  const PiecewisePolynomial<3>& pos = traj.position();
  out.polynomial.reset(kYawFitDegree, pos.durations());
  for (int s = 0; s < pos.numSegments(); ++s) {
    const double t0 = pos.startTime(s), T = pos.duration(s);
    const FlatOutputs a = traj.sample(t0), b = traj.sample(t0 + T);
    // Quintic Hermite part: psi, psi', psi'' at both ends (continuous across segments).
    Eigen::RowVector3d start(a.psi, a.psi_rate, a.psi_acc);
    Eigen::RowVector3d end(b.psi, b.psi_rate, b.psi_acc);
    Eigen::Matrix<double, 1, 6> hermite;
    hermiteCoefficients<1>(3, T, start, end, hermite);
    // tau^3 (T - tau)^3 (alpha + beta tau) vanishes to second order at both ends.
    Eigen::Matrix<double, 2, 8> basis = Eigen::Matrix<double, 2, 8>::Zero();
    const double bump[4] = {T * T * T, -3 * T * T, 3 * T, -1.0};
    for (int i = 0; i < 4; ++i) {
      basis(0, 3 + i) = bump[i];
      basis(1, 4 + i) = bump[i];
    }
    const auto horner = [](const Eigen::Ref<const Eigen::RowVectorXd>& c, double tau) {
      double v = 0.0;
      for (Eigen::Index m = c.size() - 1; m >= 0; --m) v = v * tau + c[m];
      return v;
    };
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (int i = 1; i <= kYawFitPoints; ++i) {
      const double tau = T * i / (kYawFitPoints + 1);
      const double residual = traj.sample(t0 + tau).psi - horner(hermite, tau);
      const Eigen::Vector2d phi(horner(basis.row(0), tau), horner(basis.row(1), tau));
      normal += phi * phi.transpose();
      rhs += phi * residual;
    }
    const Eigen::Vector2d ab = normal.ldlt().solve(rhs);
    auto c = out.polynomial.coefficients(s);
    c.setZero();
    c.leftCols(6) = hermite;
    c += ab[0] * basis.row(0) + ab[1] * basis.row(1);
    for (int i = 0; i <= kYawFitCheckPoints; ++i) {
      const double tau = T * i / kYawFitCheckPoints;
      out.max_fit_error_rad = std::max(out.max_fit_error_rad,
                                       std::abs(traj.sample(t0 + tau).psi - out.polynomial.evaluateLocal(s, tau)[0]));
    }
  }
  return out;
}

PlanFiles renderPlanFiles(const PlanResult& result, const PlanRequest& request, const Vehicle& vehicle) {
  const FlatMap flat_map(vehicle.mass_kg, vehicle.inertia_kgm2);
  const std::vector<TrajectorySample> samples =
      sampleWithFeedForward(result.trajectory, flat_map, request.sample_rate_hz);
  for (const TrajectorySample& s : samples) {
    if (s.state.status != DomainStatus::kInside) {
      throw std::runtime_error("the trajectory leaves the FL domain at t = " + num(s.t_s) +
                               " s (" + describe(s.state.status) + "): no feed-forward exists there");
    }
  }
  const YawExport yaw = exportYawPolynomial(result.trajectory);
  PlanFiles out;
  out.files.emplace_back("trajectory.csv", trajectoryCsv(samples));
  out.files.emplace_back("trajectory.yaml", trajectoryYaml(result.trajectory, yaw, vehicle));
  if (result.trajectory.position().degree() <= kCrazyswarmDegree && yaw.polynomial.degree() <= kCrazyswarmDegree) {
    out.files.emplace_back("crazyswarm.csv", crazyswarmCsv(result.trajectory, yaw));
  }
  out.files.emplace_back("summary.yaml", summaryYaml(result, request));
  return out;
}

void writeFilesAtomically(const std::filesystem::path& dir, const PlanFiles& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool existed = fs::exists(dir, ec);
  if (existed && !fs::is_directory(dir, ec)) {
    throw std::runtime_error("output " + dir.string() + " exists and is not a folder");
  }
  if (!existed) fs::create_directories(dir);
  std::vector<fs::path> temporaries;
  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  try {
    for (const auto& [name, contents] : files.files) {
      const fs::path tmp = dir / ("." + name + suffix);
      temporaries.push_back(tmp);
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      f << contents;
      f.close();
      if (!f) throw std::runtime_error("cannot write " + tmp.string());
    }
    for (std::size_t i = 0; i < files.files.size(); ++i) {
      fs::rename(temporaries[i], dir / files.files[i].first);
    }
  } catch (...) {
    for (const fs::path& t : temporaries) fs::remove(t, ec);
    if (!existed) fs::remove_all(dir, ec);
    throw;
  }
}

}  // namespace flemc
