#include "flemc/planners/allocation_constraints.hpp"

#include <cassert>
#include <utility>

#include "flemc/core/flat_map_math.hpp"
#include "flemc/planners/forward_dual.hpp"

namespace flemc {

namespace {

using Dual = ForwardDual<kLimitInputs>;

/// d^q/dtau^q of sum_m c_m tau^m for a Dim x ncoef column-major block at c.
template <int Dim>
Eigen::Matrix<double, Dim, 1> hornerDerivative(const double* c, int ncoef, int q, double tau) {
  Eigen::Matrix<double, Dim, 1> v = Eigen::Matrix<double, Dim, 1>::Zero();
  for (int m = ncoef - 1; m >= q; --m) {
    const double f = fallingFactorial(m, q);
    for (int d = 0; d < Dim; ++d) v[d] = v[d] * tau + f * c[m * Dim + d];
  }
  return v;
}

/// Coefficient sensitivities dc_j/dT_l (Dim x 2k per (j, l)) of one minimum-derivative solve.
template <int Dim>
void coefficientSensitivities(const MinDerivativeProblem<Dim>& problem,
                              const MinDerivativeSolution<Dim>& solution, MinDerivativeWorkspace& ws,
                              Eigen::Matrix<double, Dim, Eigen::Dynamic>& sens, std::vector<double>& out) {
  const int n = problem.numSegments();
  const int k = problem.order;
  const int block = Dim * 2 * k;
  out.resize(static_cast<std::size_t>(n) * n * block);
  Eigen::Matrix<double, Dim, Eigen::Dynamic> end(Dim, k);
  for (int l = 0; l < n; ++l) {
    minDerivativeDurationSensitivity(problem, solution, ws, l, sens);
    for (int j = 0; j < n; ++j) {
      end = sens.middleCols(static_cast<Eigen::Index>(j + 1) * k, k);
      if (j == l) {
        // Moving the end of segment j at fixed end-point data: the end derivatives of dp/dT are
        // -p^(m+1)(T_j), its start derivatives zero.
        for (int m = 0; m < k; ++m) {
          end.col(m) -= solution.polynomial.evaluateLocal(j, problem.durations_s[j], m + 1);
        }
      }
      Eigen::Map<Eigen::Matrix<double, Dim, Eigen::Dynamic>> dc(
          out.data() + (static_cast<std::size_t>(j) * n + l) * block, Dim, 2 * k);
      hermiteCoefficients<Dim>(k, problem.durations_s[j], sens.middleCols(static_cast<Eigen::Index>(j) * k, k),
                               end, dc);
    }
  }
}

template <typename S>
DomainStatus limitValuesT(const Eigen::Matrix<S, kLimitInputs, 1>& x, double mass_kg, const Mat3& J,
                          const Mat3& J_inv, YawMode mode, const FollowVelocityOptions& follow,
                          std::array<S, kNumLimits>& g) {
  FlatOutputsT<S> y;
  y.v_W = x.template segment<3>(0);
  y.a_W = x.template segment<3>(3);
  y.jerk_W = x.template segment<3>(6);
  y.snap_W = x.template segment<3>(9);
  const TimeJet<S> source{x[12], x[13], x[14]};
  const TimeJet<S> psi = mode == YawMode::kFollowVelocity ? followVelocityPsi(y, source, follow) : source;
  y.psi = psi.v;
  y.psi_rate = psi.d1;
  y.psi_acc = psi.d2;
  const FlatMapPartsT<S> parts = flatMapMath<S>(y, S(mass_kg), J.cast<S>(), J_inv.cast<S>());
  g = limitValues<S>(parts, y.v_W, y.a_W);
  return DomainStatus::kInside;
}

}  // namespace

std::vector<SamplePoint> uniformSamplePoints(int num_segments, int per_segment) {
  std::vector<SamplePoint> points;
  points.reserve(static_cast<std::size_t>(num_segments) * per_segment + 1);
  for (int j = 0; j < num_segments; ++j) {
    for (int i = 0; i < per_segment; ++i) points.push_back({j, static_cast<double>(i) / per_segment});
  }
  points.push_back({num_segments - 1, 1.0});
  return points;
}

LimitFunctions::LimitFunctions(const Vehicle& vehicle, const DynamicLimits& limits, YawMode yaw_mode,
                               const FollowVelocityOptions& follow)
    : mass_kg_(vehicle.mass_kg),
      J_(vehicle.inertia_kgm2),
      J_inv_(vehicle.inertia_kgm2.inverse()),
      bounds_(LimitBounds::fromLimits(limits)),
      yaw_mode_(yaw_mode),
      follow_(follow) {}

DomainStatus LimitFunctions::evaluate(const LimitInputs& x, std::array<double, kNumLimits>& g,
                                      Eigen::Matrix<double, kNumLimits, kLimitInputs>* dg_dx) const {
  if (!x.allFinite()) return DomainStatus::kNonFinite;
  const DomainStatus status = checkThrustVector(thrustVectorMath<double>(x.segment<3>(3)));
  if (status != DomainStatus::kInside) return status;
  if (dg_dx == nullptr) {
    limitValuesT<double>(x, mass_kg_, J_, J_inv_, yaw_mode_, follow_, g);
  } else {
    Eigen::Matrix<Dual, kLimitInputs, 1> xd;
    for (int i = 0; i < kLimitInputs; ++i) xd[i] = Dual::variable(x[i], i);
    std::array<Dual, kNumLimits> gd;
    limitValuesT<Dual>(xd, mass_kg_, J_, J_inv_, yaw_mode_, follow_, gd);
    for (int c = 0; c < kNumLimits; ++c) {
      g[c] = gd[c].v;
      for (int i = 0; i < kLimitInputs; ++i) (*dg_dx)(c, i) = gd[c].d[i];
    }
  }
  for (int c = 0; c < kNumLimits; ++c) {
    const double inv = 1.0 / bounds_.scale[c];
    g[c] *= inv;
    if (dg_dx != nullptr) dg_dx->row(c) *= inv;
  }
  for (double v : g) {
    if (!std::isfinite(v)) return DomainStatus::kNonFinite;
  }
  return DomainStatus::kInside;
}

AllocationConstraints::AllocationConstraints(const Vehicle& vehicle, const DynamicLimits& limits,
                                             const PlanProblem& problem, std::vector<SamplePoint> points)
    : functions_(vehicle, limits, problem.yaw_mode, problem.follow), points_(std::move(points)) {}

void AllocationConstraints::prepare(TrajectoryBuilder& builder) {
  num_segments_ = builder.numSegments();
  coefficientSensitivities<3>(builder.positionProblem(), builder.positionSolution(),
                              builder.positionWorkspace(), sens3_, position_dc_);
  if (builder.yawIsSolved()) {
    coefficientSensitivities<1>(builder.yawProblem(), builder.yawSolution(), builder.yawWorkspace(),
                                sens1_, yaw_dc_);
  }
}

void AllocationConstraints::sampleInputs(const TrajectoryBuilder& builder, const SamplePoint& p,
                                         LimitInputs& x,
                                         Eigen::Matrix<double, kLimitInputs, Eigen::Dynamic>* dx_dT) const {
  const int n = builder.numSegments();
  const int j = p.segment;
  const double T = builder.positionProblem().durations_s[j];
  const double tau = p.fraction * T;
  const PiecewisePolynomial<3>& pos = builder.positionSolution().polynomial;
  for (int q = 1; q <= 4; ++q) x.segment<3>(3 * (q - 1)) = pos.evaluateLocal(j, tau, q);
  const bool yaw_solved = builder.yawIsSolved();
  if (yaw_solved) {
    const PiecewisePolynomial<1>& yaw = builder.yawSolution().polynomial;
    for (int q = 0; q < 3; ++q) x[12 + q] = yaw.evaluateLocal(j, tau, q)[0];
  } else {
    x.segment<3>(12) << builder.problem().yaw_rad, 0.0, 0.0;
  }
  if (dx_dT == nullptr) return;
  assert(num_segments_ == n);
  dx_dT->setZero(kLimitInputs, n);
  const int kp = builder.positionProblem().order;
  const int ky = builder.yawProblem().order;
  for (int l = 0; l < n; ++l) {
    const double* dc = position_dc_.data() + (static_cast<std::size_t>(j) * n + l) * 3 * 2 * kp;
    for (int q = 1; q <= 4; ++q) {
      Eigen::Vector3d d = hornerDerivative<3>(dc, 2 * kp, q, tau);
      if (l == j) d += p.fraction * pos.evaluateLocal(j, tau, q + 1);  // the sample moves with T_j
      dx_dT->block<3, 1>(3 * (q - 1), l) = d;
    }
    if (yaw_solved) {
      const double* dy = yaw_dc_.data() + (static_cast<std::size_t>(j) * n + l) * 2 * ky;
      for (int q = 0; q < 3; ++q) {
        double d = hornerDerivative<1>(dy, 2 * ky, q, tau)[0];
        if (l == j) d += p.fraction * builder.yawSolution().polynomial.evaluateLocal(j, tau, q + 1)[0];
        (*dx_dT)(12 + q, l) = d;
      }
    }
  }
}

bool AllocationConstraints::evaluate(TrajectoryBuilder& builder, Eigen::VectorXd& g, Eigen::MatrixXd* dg_dT) {
  const int n = builder.numSegments();
  g.resize(numConstraints());
  if (dg_dT != nullptr) {
    prepare(builder);
    dg_dT->resize(numConstraints(), n);
  }
  LimitInputs x;
  Eigen::Matrix<double, kLimitInputs, Eigen::Dynamic> dx_dT(kLimitInputs, n);
  Eigen::Matrix<double, kNumLimits, kLimitInputs> dg_dx;
  std::array<double, kNumLimits> gp;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    sampleInputs(builder, points_[i], x, dg_dT != nullptr ? &dx_dT : nullptr);
    if (functions_.evaluate(x, gp, dg_dT != nullptr ? &dg_dx : nullptr) != DomainStatus::kInside) return false;
    const Eigen::Index row = static_cast<Eigen::Index>(i) * kNumLimits;
    for (int c = 0; c < kNumLimits; ++c) g[row + c] = gp[c];
    if (dg_dT != nullptr) dg_dT->middleRows(row, kNumLimits).noalias() = dg_dx * dx_dT;
  }
  return true;
}

}  // namespace flemc
