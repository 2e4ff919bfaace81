#pragma once
// Second-order Taylor jets in time: a quantity with its first two time derivatives, propagated
// exactly through arithmetic and elementary functions by the chain rule. The yaw planner uses it
// to turn (v, a, jerk, snap) into (psi, psi_rate, psi_acc) for follow_velocity. Generic in the
// scalar (double or ForwardDual) so the time-allocation solvers can differentiate it again.

#include <cmath>

namespace flemc {

template <typename S>
struct TimeJet {
  S v{};   ///< value
  S d1{};  ///< first time derivative
  S d2{};  ///< second time derivative

  static TimeJet constant(const S& x) { return {x, S(0.0), S(0.0)}; }
};

template <typename S>
TimeJet<S> operator+(const TimeJet<S>& a, const TimeJet<S>& b) {
  return {a.v + b.v, a.d1 + b.d1, a.d2 + b.d2};
}
template <typename S>
TimeJet<S> operator-(const TimeJet<S>& a, const TimeJet<S>& b) {
  return {a.v - b.v, a.d1 - b.d1, a.d2 - b.d2};
}
template <typename S>
TimeJet<S> operator-(const TimeJet<S>& a) {
  return {-a.v, -a.d1, -a.d2};
}
template <typename S>
TimeJet<S> operator*(const TimeJet<S>& a, const TimeJet<S>& b) {
  return {a.v * b.v, a.d1 * b.v + a.v * b.d1, a.d2 * b.v + S(2.0) * a.d1 * b.d1 + a.v * b.d2};
}
template <typename S>
TimeJet<S> operator*(double k, const TimeJet<S>& a) {
  return {S(k) * a.v, S(k) * a.d1, S(k) * a.d2};
}
template <typename S>
TimeJet<S> operator/(const TimeJet<S>& a, const TimeJet<S>& b) {
  const S q = a.v / b.v;
  const S q1 = (a.d1 - q * b.d1) / b.v;
  const S q2 = (a.d2 - S(2.0) * q1 * b.d1 - q * b.d2) / b.v;
  return {q, q1, q2};
}

/// f(u) for a scalar function with value f0, slope f1 and curvature f2 at u.v.
template <typename S>
TimeJet<S> composeJet(const TimeJet<S>& u, const S& f0, const S& f1, const S& f2) {
  return {f0, f1 * u.d1, f2 * u.d1 * u.d1 + f1 * u.d2};
}

template <typename S>
TimeJet<S> sin(const TimeJet<S>& u) {
  using std::cos;
  using std::sin;
  const S s = sin(u.v), c = cos(u.v);
  return composeJet(u, s, c, -s);
}
template <typename S>
TimeJet<S> cos(const TimeJet<S>& u) {
  using std::cos;
  using std::sin;
  const S s = sin(u.v), c = cos(u.v);
  return composeJet(u, c, -s, -c);
}
/// sqrt(u) for u.v > 0: from u = f^2, f' = u'/(2f), f'' = (u'' - 2 f'^2) / (2f).
template <typename S>
TimeJet<S> sqrt(const TimeJet<S>& u) {
  using std::sqrt;
  const S f = sqrt(u.v);
  const S f1 = u.d1 / (S(2.0) * f);
  return {f, f1, (u.d2 - S(2.0) * f1 * f1) / (S(2.0) * f)};
}
/// atan2(y, x) for (x, y) != 0: theta' = (x y' - y x') / r^2, theta'' from the quotient rule.
template <typename S>
TimeJet<S> atan2(const TimeJet<S>& y, const TimeJet<S>& x) {
  using std::atan2;
  const S r2 = x.v * x.v + y.v * y.v;
  const S num = x.v * y.d1 - y.v * x.d1;
  const S num1 = x.v * y.d2 - y.v * x.d2;  // d/dt num (the x'y' terms cancel)
  const S r2_1 = S(2.0) * (x.v * x.d1 + y.v * y.d1);
  const S t1 = num / r2;
  return {atan2(y.v, x.v), t1, (num1 - t1 * r2_1) / r2};
}

/// C^4 smoothstep of x: 0 for x <= 0, 1 for x >= 1, x^5 (126 - 420x + 540x^2 - 315x^3 + 70x^4)
/// between (derivatives 1..4 vanish at both ends, so a blend through it keeps psi'' C^2 and the
/// FL model's yaw input smooth enough for high-order integrators).
template <typename S>
TimeJet<S> smoothstep9(const TimeJet<S>& x) {
  if (x.v <= S(0.0)) return TimeJet<S>::constant(S(0.0));
  if (x.v >= S(1.0)) return TimeJet<S>::constant(S(1.0));
  const S u = x.v, w = S(1.0) - x.v;
  const S u2 = u * u, w2 = w * w;
  const S f0 = u2 * u2 * u * (S(126.0) + u * (S(-420.0) + u * (S(540.0) + u * (S(-315.0) + u * S(70.0)))));
  const S f1 = S(630.0) * u2 * u2 * w2 * w2;
  const S f2 = S(2520.0) * u2 * u * w2 * w * (S(1.0) - S(2.0) * u);
  return composeJet(x, f0, f1, f2);
}

}  // namespace flemc
