#include "flemc/planners/piecewise_polynomial.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flemc {

template <int Dim>
PiecewisePolynomial<Dim>::PiecewisePolynomial(int degree, std::span<const double> durations_s) {
  reset(degree, durations_s);
}

template <int Dim>
void PiecewisePolynomial<Dim>::reset(int degree, std::span<const double> durations_s) {
  if (degree < 0 || degree > kMaxPolynomialDegree) {
    throw std::invalid_argument("polynomial degree " + std::to_string(degree) +
                                " outside [0, " + std::to_string(kMaxPolynomialDegree) + "]");
  }
  if (durations_s.empty()) throw std::invalid_argument("a piecewise polynomial needs a segment");
  degree_ = degree;
  const std::size_t n = durations_s.size();
  durations_s_.resize(n);
  start_times_s_.resize(n);
  double t = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double T = durations_s[i];
    if (!(std::isfinite(T) && T > 0.0)) {
      throw std::invalid_argument("segment " + std::to_string(i) + " duration " +
                                  std::to_string(T) + " s must be finite and positive");
    }
    durations_s_[i] = T;
    start_times_s_[i] = t;
    t += T;
  }
  total_s_ = t;
  coefficients_.resize(n * static_cast<std::size_t>(stride()));
}

template <int Dim>
typename PiecewisePolynomial<Dim>::CoefficientMap PiecewisePolynomial<Dim>::coefficients(int segment) {
  assert(segment >= 0 && segment < numSegments());
  return CoefficientMap(coefficients_.data() + static_cast<std::size_t>(segment) * stride(), Dim,
                        degree_ + 1);
}

template <int Dim>
typename PiecewisePolynomial<Dim>::ConstCoefficientMap PiecewisePolynomial<Dim>::coefficients(
    int segment) const {
  assert(segment >= 0 && segment < numSegments());
  return ConstCoefficientMap(coefficients_.data() + static_cast<std::size_t>(segment) * stride(),
                             Dim, degree_ + 1);
}

template <int Dim>
int PiecewisePolynomial<Dim>::segmentAt(double t_s) const {
  // Last segment whose start time is <= t.
  const auto it = std::upper_bound(start_times_s_.begin(), start_times_s_.end(), t_s);
  if (it == start_times_s_.begin()) return 0;
  return static_cast<int>(it - start_times_s_.begin()) - 1;
}

template <int Dim>
typename PiecewisePolynomial<Dim>::Point PiecewisePolynomial<Dim>::evaluateLocal(
    int segment, double tau_s, int derivative) const {
  assert(derivative >= 0);
  Point value = Point::Zero();
  if (derivative > degree_) return value;
  const double* c = coefficients_.data() + static_cast<std::size_t>(segment) * stride();
  // Horner on sum_{m >= q} c_m m!/(m-q)! tau^(m-q).
  for (int m = degree_; m >= derivative; --m) {
    const double f = fallingFactorial(m, derivative);
    for (int d = 0; d < Dim; ++d) value[d] = value[d] * tau_s + f * c[m * Dim + d];
  }
  return value;
}

template <int Dim>
typename PiecewisePolynomial<Dim>::Point PiecewisePolynomial<Dim>::evaluate(double t_s,
                                                                            int derivative) const {
  const double t = std::clamp(t_s, 0.0, total_s_);
  const int seg = segmentAt(t);
  return evaluateLocal(seg, t - start_times_s_[seg], derivative);
}

template <int Dim>
void PiecewisePolynomial<Dim>::evaluateDerivatives(
    double t_s, Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>> out) const {
  const double t = std::clamp(t_s, 0.0, total_s_);
  const int seg = segmentAt(t);
  const double tau = t - start_times_s_[seg];
  for (int q = 0; q < out.cols(); ++q) out.col(q) = evaluateLocal(seg, tau, q);
}

template <int Dim>
void PiecewisePolynomial<Dim>::sample(std::span<const double> times_s, int derivative,
                                      Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>> out) const {
  assert(static_cast<std::size_t>(out.cols()) == times_s.size());
  int seg = 0;
  const int last = numSegments() - 1;
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    const double t = std::clamp(times_s[i], 0.0, total_s_);
    assert(i == 0 || times_s[i] >= times_s[i - 1]);
    while (seg < last && t >= start_times_s_[seg + 1]) ++seg;
    out.col(static_cast<Eigen::Index>(i)) = evaluateLocal(seg, t - start_times_s_[seg], derivative);
  }
}

template <int Dim>
double PiecewisePolynomial<Dim>::segmentCost(int segment, int k) const {
  // int_0^T (sum_i a_i tau^(i-k)) (sum_j a_j tau^(j-k)) dtau with a_i = c_i i!/(i-k)!.
  const ConstCoefficientMap c = coefficients(segment);
  const double T = durations_s_[segment];
  double total = 0.0;
  for (int i = k; i <= degree_; ++i) {
    for (int j = k; j <= degree_; ++j) {
      const int e = i + j - 2 * k + 1;
      const double w = fallingFactorial(i, k) * fallingFactorial(j, k) * std::pow(T, e) / e;
      total += w * c.col(i).dot(c.col(j));
    }
  }
  return total;
}

template <int Dim>
double PiecewisePolynomial<Dim>::cost(int k) const {
  double total = 0.0;
  for (int s = 0; s < numSegments(); ++s) total += segmentCost(s, k);
  return total;
}

template class PiecewisePolynomial<1>;
template class PiecewisePolynomial<3>;

}  // namespace flemc
