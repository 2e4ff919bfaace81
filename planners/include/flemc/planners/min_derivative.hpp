#pragma once
// Minimum-derivative piecewise polynomials through waypoints for fixed segment durations:
//   minimise  J = sum_i int_0^{T_i} || p_i^(k)(tau) ||^2 dtau
// over polynomials of degree 2k-1 with p(t_i) = w_i, derivatives 1..k-1 continuous at interior
// waypoints, boundary derivatives fixed (default: at rest) and optional fixed derivatives at
// interior waypoints. k = 4 is minimum snap, k = 3 minimum jerk.
//
// Method (O(N) time and memory): the unknowns are the free derivatives 1..k-1 at the waypoints.
// For given end-point derivatives the optimal segment is the Hermite interpolant, whose cost is a
// quadratic form in the 2k end-point values with a closed form in T. Stationarity gives a
// block-tridiagonal SPD system with (k-1)x(k-1) blocks, solved by block Cholesky (block Thomas)
// with one factorisation shared by the Dim right-hand sides. Fixed derivatives become identity
// rows. Everything runs in a time unit normalised by the mean duration (conditioning); no
// allocation inside solve() once the workspace and solution have reached the problem size.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "flemc/planners/piecewise_polynomial.hpp"

namespace flemc {

/// Supported minimisation orders k (degree 2k-1 <= kMaxPolynomialDegree).
inline constexpr int kMinDerivativeOrderMin = 2;
inline constexpr int kMinDerivativeOrderMax = 5;

/// A derivative fixed at an interior waypoint (e.g. a velocity through a gate).
template <int Dim>
struct FixedDerivative {
  int waypoint = 1;  ///< waypoint index, 1 .. N-1 (interior)
  int order = 1;     ///< derivative order, 1 .. k-1 (1 = velocity, 2 = acceleration)
  Eigen::Matrix<double, Dim, 1> value = Eigen::Matrix<double, Dim, 1>::Zero();  ///< SI units
};

template <int Dim>
struct MinDerivativeProblem {
  using Points = Eigen::Matrix<double, Dim, Eigen::Dynamic>;
  int order = 4;                ///< k: minimise int ||p^(k)||^2 (4: snap, 3: jerk)
  Points waypoints;             ///< Dim x (N+1) positions, N >= 1 segments
  Eigen::VectorXd durations_s;  ///< N segment durations [s]
  /// Derivatives of orders 1..k-1 at the first/last waypoint as Dim x (k-1) (column m-1 holds
  /// order m). An empty matrix means zero (at rest); fewer columns than k-1 leave the rest 0.
  Points start_derivatives;
  Points end_derivatives;
  std::vector<FixedDerivative<Dim>> fixed;  ///< optional interior constraints

  int numSegments() const { return static_cast<int>(durations_s.size()); }
  /// Throws std::invalid_argument naming the broken rule.
  void validate() const;
};

enum class MinDerivativeStatus {
  kSuccess,
  kNotPositiveDefinite,  ///< the banded system lost definiteness (extreme duration ratios)
};

template <int Dim>
struct MinDerivativeSolution {
  MinDerivativeStatus status = MinDerivativeStatus::kSuccess;
  int order = 0;
  double cost = 0.0;  ///< J summed over the Dim outputs [unit^2 / s^(2k-1)]
  /// Dim x (k (N+1)): column i*k + m holds the m-th derivative at waypoint i (m = 0: position).
  Eigen::Matrix<double, Dim, Eigen::Dynamic> waypoint_derivatives;
  PiecewisePolynomial<Dim> polynomial;  ///< degree 2k-1

  auto derivative(int waypoint, int m) const { return waypoint_derivatives.col(waypoint * order + m); }
};

/// Preallocated buffers of the banded solve (reused across solves; grows only when needed).
/// After solve() it holds the factorisation used by durationSensitivity().
class MinDerivativeWorkspace {
 public:
  void reserve(int num_segments, int order, int dim);

 private:
  template <int Dim, int K>
  friend struct MinDerivativeKernel;
  std::vector<double> factor_;     ///< per waypoint: Cholesky factor of the Schur block
  std::vector<double> gain_;       ///< per waypoint: S_i^-1 B_i
  std::vector<double> rhs_;        ///< per waypoint: (k-1) x columns right-hand side / solution
  std::vector<double> fixed_values_;   ///< per waypoint: (k-1) x Dim fixed values (normalised)
  std::vector<std::uint8_t> fixed_mask_;  ///< per waypoint: bit m-1 set when order m is fixed
  double time_scale_s_ = 1.0;     ///< mean duration used to normalise time
  int num_segments_ = 0;
  int order_ = 0;
};

/// Solves the problem (validate() first: solve() only asserts). Allocation-free once `workspace`
/// and `solution` have held a problem of this size.
template <int Dim>
void solveMinDerivative(const MinDerivativeProblem<Dim>& problem, MinDerivativeWorkspace& workspace,
                        MinDerivativeSolution<Dim>& solution);

/// Gradients of the optimal cost J*(T, w) (envelope theorem: the partial derivatives of J at the
/// optimal end-point derivatives). dJ_dT has N entries [J/s]; dJ_dw is Dim x (N+1) [J/unit]
/// (boundary columns included: they are the sensitivity to moving the first/last waypoint).
template <int Dim>
void minDerivativeCostGradient(const MinDerivativeProblem<Dim>& problem,
                               const MinDerivativeSolution<Dim>& solution, Eigen::VectorXd& dJ_dT,
                               Eigen::Matrix<double, Dim, Eigen::Dynamic>& dJ_dw);

/// d(waypoint_derivatives)/dT_segment (Dim x k(N+1), same layout as the solution) from the
/// factorisation left in `workspace` by the last solve of this problem. Positions and fixed
/// derivatives have zero sensitivity. O(N) per segment.
template <int Dim>
void minDerivativeDurationSensitivity(const MinDerivativeProblem<Dim>& problem,
                                      const MinDerivativeSolution<Dim>& solution,
                                      MinDerivativeWorkspace& workspace, int segment,
                                      Eigen::Matrix<double, Dim, Eigen::Dynamic>& d_derivatives_dT);

/// The same sensitivity at the waypoints within `half_width` segments of the segment only:
/// [first_waypoint, segment + 1 + half_width] (clamped to [0, N]), Dim x k(count), in O(half_width).
/// The system's inverse decays geometrically away from the segment (by ~0.55 per segment on
/// minimum-snap plans), so outside the window the sensitivity is below round-off once
/// half_width is a few dozen; with half_width >= N it is the whole minDerivativeDurationSensitivity.
template <int Dim>
void minDerivativeDurationSensitivityWindow(const MinDerivativeProblem<Dim>& problem,
                                            const MinDerivativeSolution<Dim>& solution,
                                            MinDerivativeWorkspace& workspace, int segment, int half_width,
                                            Eigen::Matrix<double, Dim, Eigen::Dynamic>& d_derivatives_dT,
                                            int& first_waypoint);

/// The duration gradient of a linear function of the solution, sum over waypoints i and orders m
/// of <weights(i k + m), derivative(i, m)> (weights Dim x k(N+1), the solution's layout):
/// gradient_T[l] = <weights, minDerivativeDurationSensitivity(l)>, for all l by one adjoint solve
/// on the factorisation left in `workspace` by the last solve of this problem. O(N) in all.
template <int Dim>
void minDerivativeDurationGradient(const MinDerivativeProblem<Dim>& problem,
                                   const MinDerivativeSolution<Dim>& solution,
                                   MinDerivativeWorkspace& workspace,
                                   const Eigen::Matrix<double, Dim, Eigen::Dynamic>& weights,
                                   Eigen::VectorXd& gradient_T);

/// Coefficients of the degree 2k-1 Hermite interpolant on [0, T] from the end-point derivatives
/// (orders 0..k-1) at both ends: the map used by the solver, exposed for time allocation.
/// start/end are Dim x k, coefficients Dim x 2k (ascending powers of local time).
template <int Dim>
void hermiteCoefficients(int order, double duration_s,
                         const Eigen::Ref<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>& start,
                         const Eigen::Ref<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>& end,
                         Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>> coefficients);

}  // namespace flemc
