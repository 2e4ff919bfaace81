#pragma once
// A minimal forward-mode dual number for the core tests: Dual<T> = v + d eps with eps^2 = 0.
// Nesting (Dual<Dual<double>>, ...) gives higher derivatives, which the tests use to take
// Lie derivatives of the extended model's vector field to 4th order. Test-only; independent of
// any library code.

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace flemc::test {

template <typename T>
struct Dual {
  T v{};  ///< value
  T d{};  ///< derivative (coefficient of eps)

  Dual() = default;
  // Implicit from double so that Eigen and the library can write Scalar(0), Scalar(2).
  Dual(double value) : v(value), d(0.0) {}  // NOLINT(google-explicit-constructor)
  Dual(const T& value, const T& deriv) : v(value), d(deriv) {}

  Dual& operator+=(const Dual& b) { return *this = *this + b; }
  Dual& operator-=(const Dual& b) { return *this = *this - b; }
  Dual& operator*=(const Dual& b) { return *this = *this * b; }
  Dual& operator/=(const Dual& b) { return *this = *this / b; }

  friend Dual operator+(const Dual& a, const Dual& b) { return {a.v + b.v, a.d + b.d}; }
  friend Dual operator-(const Dual& a, const Dual& b) { return {a.v - b.v, a.d - b.d}; }
  friend Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
  friend Dual operator*(const Dual& a, const Dual& b) { return {a.v * b.v, a.v * b.d + a.d * b.v}; }
  friend Dual operator/(const Dual& a, const Dual& b) {
    const T q = a.v / b.v;
    return {q, (a.d - q * b.d) / b.v};
  }
  // Comparisons look at the value only (what Eigen needs; the FL math itself never branches).
  friend bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
  friend bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
  friend bool operator<=(const Dual& a, const Dual& b) { return a.v <= b.v; }
  friend bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }
  friend bool operator==(const Dual& a, const Dual& b) { return a.v == b.v; }
  friend bool operator!=(const Dual& a, const Dual& b) { return a.v != b.v; }

  friend Dual sin(const Dual& a) {
    using std::cos;
    using std::sin;
    return {sin(a.v), cos(a.v) * a.d};
  }
  friend Dual cos(const Dual& a) {
    using std::cos;
    using std::sin;
    return {cos(a.v), -sin(a.v) * a.d};
  }
  friend Dual sqrt(const Dual& a) {
    using std::sqrt;
    const T s = sqrt(a.v);
    return {s, a.d / (T(2.0) * s)};
  }
  friend Dual asin(const Dual& a) {
    using std::asin;
    using std::sqrt;
    return {asin(a.v), a.d / sqrt(T(1.0) - a.v * a.v)};
  }
  friend Dual atan2(const Dual& y, const Dual& x) {
    using std::atan2;
    return {atan2(y.v, x.v), (x.v * y.d - y.v * x.d) / (x.v * x.v + y.v * y.v)};
  }
  friend Dual abs(const Dual& a) { return a.v < T(0.0) ? -a : a; }
};

/// Plain value of a (possibly nested) dual.
inline double value(double x) { return x; }
template <typename T>
double value(const Dual<T>& x) {
  return value(x.v);
}

}  // namespace flemc::test

namespace Eigen {
template <typename T>
struct NumTraits<flemc::test::Dual<T>> : GenericNumTraits<flemc::test::Dual<T>> {
  using Real = flemc::test::Dual<T>;
  using NonInteger = Real;
  using Nested = Real;
  using Literal = Real;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 2,
    MulCost = 4
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static int digits10() { return std::numeric_limits<double>::digits10; }
};
}  // namespace Eigen
