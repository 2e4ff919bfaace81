#include "flemc/planners/dense_min_derivative.hpp"

#include <cmath>

#include <Eigen/LU>

namespace flemc {

template <int Dim>
DenseMinDerivativeResult<Dim> solveMinDerivativeDense(const MinDerivativeProblem<Dim>& problem) {
  const int n = problem.numSegments();
  const int k = problem.order;
  const int nc = 2 * k;  // coefficients per segment
  const int num_vars = n * nc;
  const int num_cons = 2 * k + (n - 1) * (k + 1) + static_cast<int>(problem.fixed.size());

  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(num_vars + num_cons, num_vars + num_cons);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(num_vars + num_cons, Dim);

  // Hessian of J: 2 * int_0^T p^(k) p^(k) per segment, block diagonal.
  for (int s = 0; s < n; ++s) {
    const double T = problem.durations_s[s];
    for (int a = k; a < nc; ++a) {
      for (int b = k; b < nc; ++b) {
        const int e = a + b - 2 * k + 1;
        kkt(s * nc + a, s * nc + b) =
            2.0 * fallingFactorial(a, k) * fallingFactorial(b, k) * std::pow(T, e) / e;
      }
    }
  }
  int row = num_vars;
  // Adds sign * d^m/dtau^m p_s(tau) to the current constraint row.
  const auto addDerivative = [&](int s, int m, double tau, double sign) {
    for (int j = m; j < nc; ++j) {
      const double v = sign * fallingFactorial(j, m) * std::pow(tau, j - m);
      kkt(row, s * nc + j) += v;
      kkt(s * nc + j, row) += v;
    }
  };
  const auto boundaryValue = [&](const auto& derivs, int m) -> Eigen::Matrix<double, Dim, 1> {
    if (m - 1 < derivs.cols()) return derivs.col(m - 1);
    return Eigen::Matrix<double, Dim, 1>::Zero();
  };
  for (int m = 0; m < k; ++m) {
    addDerivative(0, m, 0.0, 1.0);
    rhs.row(row++) = (m == 0 ? Eigen::Matrix<double, Dim, 1>(problem.waypoints.col(0))
                             : boundaryValue(problem.start_derivatives, m)).transpose();
    addDerivative(n - 1, m, problem.durations_s[n - 1], 1.0);
    rhs.row(row++) = (m == 0 ? Eigen::Matrix<double, Dim, 1>(problem.waypoints.col(n))
                             : boundaryValue(problem.end_derivatives, m)).transpose();
  }
  for (int i = 1; i < n; ++i) {
    const double T_prev = problem.durations_s[i - 1];
    addDerivative(i - 1, 0, T_prev, 1.0);
    rhs.row(row++) = problem.waypoints.col(i).transpose();
    addDerivative(i, 0, 0.0, 1.0);
    rhs.row(row++) = problem.waypoints.col(i).transpose();
    for (int m = 1; m < k; ++m) {
      addDerivative(i - 1, m, T_prev, 1.0);
      addDerivative(i, m, 0.0, -1.0);
      ++row;
    }
  }
  for (const FixedDerivative<Dim>& c : problem.fixed) {
    addDerivative(c.waypoint, c.order, 0.0, 1.0);
    rhs.row(row++) = c.value.transpose();
  }

  const Eigen::MatrixXd x = kkt.partialPivLu().solve(rhs);
  DenseMinDerivativeResult<Dim> result;
  result.polynomial.reset(nc - 1, std::span<const double>(problem.durations_s.data(), n));
  for (int s = 0; s < n; ++s) {
    result.polynomial.coefficients(s) = x.middleRows(s * nc, nc).transpose();
  }
  result.cost = result.polynomial.cost(k);
  return result;
}

template DenseMinDerivativeResult<1> solveMinDerivativeDense<1>(const MinDerivativeProblem<1>&);
template DenseMinDerivativeResult<3> solveMinDerivativeDense<3>(const MinDerivativeProblem<3>&);

}  // namespace flemc
