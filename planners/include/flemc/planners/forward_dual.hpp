#pragma once
// Forward-mode dual number with N partial derivatives: x = v + sum_i d_i eps_i, eps_i eps_j = 0.
// The planners push it through the scalar-generic flat map (flat_map_math.hpp) to get exact
// Jacobians of zeta, body rates, tilt and u_B with respect to the flat outputs. Fixed size, no
// allocation; comparisons look at the value only (what Eigen's generic code needs).

#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace flemc {

template <int N>
struct ForwardDual {
  double v = 0.0;              ///< value
  std::array<double, N> d{};   ///< partial derivatives

  ForwardDual() = default;
  // Implicit from double so that generic code can write Scalar(0), Scalar(2).
  ForwardDual(double value) : v(value) {}  // NOLINT(google-explicit-constructor)

  /// The i-th independent variable with value x.
  static ForwardDual variable(double x, int i) {
    ForwardDual out(x);
    out.d[static_cast<std::size_t>(i)] = 1.0;
    return out;
  }

  ForwardDual& operator+=(const ForwardDual& b) {
    v += b.v;
    for (int i = 0; i < N; ++i) d[i] += b.d[i];
    return *this;
  }
  ForwardDual& operator-=(const ForwardDual& b) {
    v -= b.v;
    for (int i = 0; i < N; ++i) d[i] -= b.d[i];
    return *this;
  }
  ForwardDual& operator*=(const ForwardDual& b) { return *this = *this * b; }
  ForwardDual& operator/=(const ForwardDual& b) { return *this = *this / b; }

  friend ForwardDual operator+(ForwardDual a, const ForwardDual& b) { return a += b; }
  friend ForwardDual operator-(ForwardDual a, const ForwardDual& b) { return a -= b; }
  friend ForwardDual operator-(const ForwardDual& a) { return scaled(a, -1.0, -a.v); }
  friend ForwardDual operator*(const ForwardDual& a, const ForwardDual& b) {
    ForwardDual out(a.v * b.v);
    for (int i = 0; i < N; ++i) out.d[i] = a.v * b.d[i] + a.d[i] * b.v;
    return out;
  }
  friend ForwardDual operator/(const ForwardDual& a, const ForwardDual& b) {
    const double inv = 1.0 / b.v;
    const double q = a.v * inv;
    ForwardDual out(q);
    for (int i = 0; i < N; ++i) out.d[i] = (a.d[i] - q * b.d[i]) * inv;
    return out;
  }

  friend bool operator<(const ForwardDual& a, const ForwardDual& b) { return a.v < b.v; }
  friend bool operator>(const ForwardDual& a, const ForwardDual& b) { return a.v > b.v; }
  friend bool operator<=(const ForwardDual& a, const ForwardDual& b) { return a.v <= b.v; }
  friend bool operator>=(const ForwardDual& a, const ForwardDual& b) { return a.v >= b.v; }
  friend bool operator==(const ForwardDual& a, const ForwardDual& b) { return a.v == b.v; }
  friend bool operator!=(const ForwardDual& a, const ForwardDual& b) { return a.v != b.v; }

  friend ForwardDual sin(const ForwardDual& a) { return scaled(a, std::cos(a.v), std::sin(a.v)); }
  friend ForwardDual cos(const ForwardDual& a) { return scaled(a, -std::sin(a.v), std::cos(a.v)); }
  friend ForwardDual sqrt(const ForwardDual& a) {
    const double s = std::sqrt(a.v);
    return scaled(a, 0.5 / s, s);
  }
  friend ForwardDual atan2(const ForwardDual& y, const ForwardDual& x) {
    const double r2 = x.v * x.v + y.v * y.v;
    ForwardDual out(std::atan2(y.v, x.v));
    for (int i = 0; i < N; ++i) out.d[i] = (x.v * y.d[i] - y.v * x.d[i]) / r2;
    return out;
  }
  friend ForwardDual abs(const ForwardDual& a) { return a.v < 0.0 ? -a : a; }

 private:
  /// f(a) with f(a.v) = value and f'(a.v) = slope.
  static ForwardDual scaled(const ForwardDual& a, double slope, double value) {
    ForwardDual out(value);
    for (int i = 0; i < N; ++i) out.d[i] = slope * a.d[i];
    return out;
  }
};

/// Value of a double or of a dual.
inline double valueOf(double x) { return x; }
template <int N>
double valueOf(const ForwardDual<N>& x) {
  return x.v;
}

}  // namespace flemc

namespace Eigen {
template <int N>
struct NumTraits<flemc::ForwardDual<N>> : NumTraits<double> {
  using Real = flemc::ForwardDual<N>;
  using NonInteger = flemc::ForwardDual<N>;
  using Nested = flemc::ForwardDual<N>;
  using Literal = flemc::ForwardDual<N>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1 + N,
    MulCost = 1 + 2 * N,
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static int digits10() { return std::numeric_limits<double>::digits10; }
};

template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<flemc::ForwardDual<N>, double, BinaryOp> {
  using ReturnType = flemc::ForwardDual<N>;
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, flemc::ForwardDual<N>, BinaryOp> {
  using ReturnType = flemc::ForwardDual<N>;
};
}  // namespace Eigen
