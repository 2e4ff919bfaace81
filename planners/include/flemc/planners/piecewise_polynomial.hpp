#pragma once
// Piecewise polynomials in R^Dim: per segment, coefficients of ascending powers of the local time
// tau in [0, T_i] (tau = t - t_i), a runtime degree up to kMaxPolynomialDegree stored in one
// contiguous buffer (no allocation per segment, none when sampling).

#include <span>
#include <vector>

#include <Eigen/Core>

namespace flemc {

/// Largest polynomial degree supported (minimum-derivative order k = 5 gives degree 2k-1 = 9).
inline constexpr int kMaxPolynomialDegree = 9;
inline constexpr int kMaxPolynomialCoefficients = kMaxPolynomialDegree + 1;

namespace detail {
constexpr double fallingFactorialProduct(int m, int q) {
  double f = 1.0;
  for (int i = 0; i < q; ++i) f *= static_cast<double>(m - i);
  return f;
}
/// The falling factorials up to the largest degree, computed at compile time: evaluation loops
/// look them up instead of multiplying q factors per coefficient (the same exact integers).
struct FallingFactorialTable {
  double value[kMaxPolynomialCoefficients][kMaxPolynomialCoefficients] = {};
  constexpr FallingFactorialTable() {
    for (int m = 0; m < kMaxPolynomialCoefficients; ++m) {
      for (int q = 0; q <= m; ++q) value[m][q] = fallingFactorialProduct(m, q);
    }
  }
};
inline constexpr FallingFactorialTable kFallingFactorialTable{};
}  // namespace detail

/// Falling factorial m! / (m - q)! (0 when q > m): the factor of tau^(m-q) in d^q/dtau^q tau^m.
constexpr double fallingFactorial(int m, int q) {
  if (q > m) return 0.0;
  if (q >= 0 && m < kMaxPolynomialCoefficients) return detail::kFallingFactorialTable.value[m][q];
  return detail::fallingFactorialProduct(m, q);
}

template <int Dim>
class PiecewisePolynomial {
 public:
  using Point = Eigen::Matrix<double, Dim, 1>;
  /// Dim x (degree+1) view of one segment's coefficients: column m multiplies tau^m.
  using CoefficientMap = Eigen::Map<Eigen::Matrix<double, Dim, Eigen::Dynamic>>;
  using ConstCoefficientMap = Eigen::Map<const Eigen::Matrix<double, Dim, Eigen::Dynamic>>;

  PiecewisePolynomial() = default;
  /// Zero polynomials of the given degree on segments of the given durations [s] (all > 0).
  PiecewisePolynomial(int degree, std::span<const double> durations_s);

  /// Re-shapes in place; reuses the storage when it is large enough (no allocation then).
  /// Coefficients are left unspecified; set them with coefficients().
  void reset(int degree, std::span<const double> durations_s);

  int degree() const { return degree_; }
  int numSegments() const { return static_cast<int>(durations_s_.size()); }
  double duration(int segment) const { return durations_s_[segment]; }
  /// Global time at which a segment starts [s]; the first starts at 0.
  double startTime(int segment) const { return start_times_s_[segment]; }
  double totalDuration() const { return total_s_; }
  std::span<const double> durations() const { return durations_s_; }

  CoefficientMap coefficients(int segment);
  ConstCoefficientMap coefficients(int segment) const;

  /// Segment holding global time t [s]; times outside [0, totalDuration()] map to the first/last.
  int segmentAt(double t_s) const;

  /// d^q p / dt^q at global time t; t is clamped to [0, totalDuration()].
  Point evaluate(double t_s, int derivative = 0) const;
  /// d^q p / dt^q of one segment at local time tau [s] (not clamped).
  Point evaluateLocal(int segment, double tau_s, int derivative = 0) const;
  /// d^q p / dtau^q for q = first .. first + Count - 1 of one segment at local time tau, in one
  /// pass over the coefficients (the hot loops need several orders at a point). Each order's sum
  /// is evaluateLocal's, operation for operation: the same values bit for bit.
  template <int Count>
  void evaluateLocalOrders(int segment, double tau_s, int first, Point (&out)[Count]) const;
  /// Derivatives 0 .. out.cols()-1 at global time t (clamped), one Horner pass per order.
  void evaluateDerivatives(double t_s, Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>> out) const;

  /// Vectorised sampling: out.col(i) = d^q p / dt^q at times_s[i]. Times must be ascending (the
  /// segment search then walks forward once); out must have times_s.size() columns.
  void sample(std::span<const double> times_s, int derivative,
              Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>> out) const;

  /// Exact integral over one segment of ||d^k p / dt^k||^2 from the coefficients.
  double segmentCost(int segment, int k) const;
  /// Exact integral over the whole polynomial of ||d^k p / dt^k||^2.
  double cost(int k) const;

 private:
  int stride() const { return Dim * (degree_ + 1); }

  int degree_ = 0;
  double total_s_ = 0.0;
  std::vector<double> durations_s_;
  std::vector<double> start_times_s_;
  std::vector<double> coefficients_;  ///< segment-major, each a column-major Dim x (degree+1)
};

template <int Dim>
template <int Count>
void PiecewisePolynomial<Dim>::evaluateLocalOrders(int segment, double tau_s, int first,
                                                   Point (&out)[Count]) const {
  for (Point& p : out) p.setZero();
  const double* c = coefficients_.data() + static_cast<std::size_t>(segment) * stride();
  for (int m = degree_; m >= first; --m) {
    for (int k = 0; k < Count && first + k <= m; ++k) {
      const double f = fallingFactorial(m, first + k);
      for (int d = 0; d < Dim; ++d) out[k][d] = out[k][d] * tau_s + f * c[m * Dim + d];
    }
  }
}

extern template class PiecewisePolynomial<1>;
extern template class PiecewisePolynomial<3>;

}  // namespace flemc
