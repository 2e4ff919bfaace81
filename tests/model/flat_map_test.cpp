// The flat map against derivatives of the extended model by autodiff, against RK4 simulation of
// the extended model driven by its own command, its scalar-generic form under a dual number, and
// its domain statuses.
#include "flemc/model/flat_map.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "model/dual.hpp"
#include "model/fl_samples.hpp"
#include "flemc/model/normal_form.hpp"
#include "flemc/model/rotations.hpp"
#include "model/reference_model.hpp"

namespace flemc {
namespace {

using std::numbers::pi;

constexpr int kNumSamples = 1000;
/// Flat map o T (issue 2: 1e-9): exact algebra in double, amplified by tan(theta) <= 14.
constexpr double kRoundTripRelTol = 1e-9;
/// RK4 reproduction of the flat outputs (issue 2): 1e-6 m and 1e-6 rad over 2 s at 1 kHz.
/// The RK4 global error is O(h^4 x^(5)) ~ 1e-12 * O(10^2) here; the bound is the issue's.
constexpr double kRk4PositionTol_m = 1e-6;
constexpr double kRk4HeadingTol_rad = 1e-6;
constexpr double kRk4Step_s = 1e-3;
constexpr double kRk4Duration_s = 2.0;
/// Dual-number derivative against central differences with step kFdStep: truncation
/// O(h^2 f''') ~ 1e-12 * O(10^3), round-off O(1e-16 |f| / h) ~ 1e-8 for |f| ~ 10^2.
constexpr double kFdStep = 1e-6;
constexpr double kDualVsFdRelTol = 1e-6;
/// Same arithmetic on two paths, or values exact up to a few ulps of O(10) quantities.
constexpr double kUlpTol = 1e-14;

const Mat3 kHummingbirdInertia = Vec3(0.007, 0.007, 0.012).asDiagonal();
constexpr double kHummingbirdMass_kg = 0.68;

template <typename A, typename B>
double relErr(const A& a, const B& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

Vec4 inputVector(const ExtendedInput& u) { return {u.u1_ddot, u.u_B[0], u.u_B[1], u.u_B[2]}; }

// ---- Flat map o T against autodiff of the extended model --------------------------------------

TEST(FlatMap, RecoversStateAndInputFromAutodiffDerivatives) {
  // Flat outputs r..r^(4), psi..psi'' computed from (x, u) by autodiff of the reference ODE
  // (independent of T and of the normal form); the flat map must return exactly (x, u).
  test::FlSampler sampler(41);
  for (int i = 0; i < kNumSamples; ++i) {
    const Mat3 J = sampler.inertia();
    const double mass = sampler.uniform(0.03, 3.0);
    const FlatMap map(mass, J);
    const ExtendedState x = sampler.state();
    const ExtendedInput u = sampler.input();
    test::ReferenceInputs in;
    in.J = J;
    in.u1_ddot = u.u1_ddot;
    in.u_B = u.u_B;
    const Vec14 xp = x.pack();
    FlatOutputs y;
    y.r_W = x.r_W;
    y.v_W = test::lieDerivative<1, double>(xp, in, test::PositionOutput{});
    y.a_W = test::lieDerivative<2, double>(xp, in, test::PositionOutput{});
    y.jerk_W = test::lieDerivative<3, double>(xp, in, test::PositionOutput{});
    y.snap_W = test::lieDerivative<4, double>(xp, in, test::PositionOutput{});
    y.psi = x.euler_xyz[2];
    y.psi_rate = test::lieDerivative<1, double>(xp, in, test::HeadingOutput{})[0];
    y.psi_acc = test::lieDerivative<2, double>(xp, in, test::HeadingOutput{})[0];

    const FlatMapResult res = map.evaluate(y);
    ASSERT_EQ(res.status, DomainStatus::kInside) << describe(res.status);
    EXPECT_LT(relErr(res.x.pack(), xp), kRoundTripRelTol) << "sample " << i;
    EXPECT_LT(relErr(inputVector(res.u_bar), inputVector(u)), kRoundTripRelTol) << "sample " << i;
    EXPECT_NEAR(res.thrust_N, mass * x.zeta, kRoundTripRelTol * mass * x.zeta);
    EXPECT_LT(relErr(res.torque_B_Nm, J * u.u_B), kRoundTripRelTol);
    const Mat3 R = rotationFromEulerXyz(x.euler_xyz);
    EXPECT_NEAR(res.cos_tilt, R(2, 2), kRoundTripRelTol);
    // The sines and cosines that come with the angles are theirs.
    const EulerXyzTrigT<double> trig = eulerXyzTrig(x.euler_xyz);
    const std::array<double, 6> got{res.trig.s_phi, res.trig.c_phi, res.trig.s_theta,
                                    res.trig.c_theta, res.trig.s_psi, res.trig.c_psi};
    const std::array<double, 6> want{trig.s_phi, trig.c_phi, trig.s_theta,
                                     trig.c_theta, trig.s_psi, trig.c_psi};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(got[k], want[k], kRoundTripRelTol) << "sample " << i;

    // The same y through T^-1 gives the same state (one implementation, two entry points).
    FlatState z;
    z.r_W = y.r_W;
    z.v_W = y.v_W;
    z.a_W = y.a_W;
    z.jerk_W = y.jerk_W;
    z.psi = y.psi;
    z.eta = y.psi_rate;
    const ExtendedStateResult xs = fromFlatState(z);
    ASSERT_EQ(xs.status, DomainStatus::kInside);
    EXPECT_EQ(xs.x.pack(), res.x.pack());
  }
}

// ---- RK4 simulation of a polynomial trajectory -------------------------------------------------

/// A polynomial in t with coefficients of ascending powers, and its derivatives.
struct Polynomial {
  std::array<double, 8> c{};
  double derivative(double t, int order) const {
    double sum = 0.0;
    for (int k = static_cast<int>(c.size()) - 1; k >= order; --k) {
      double factor = 1.0;
      for (int j = 0; j < order; ++j) {
        factor *= static_cast<double>(k - j);
      }
      sum = sum * t + c[k] * factor;
    }
    return sum;
  }
};

/// A 7th-degree trajectory in x, y, z and psi over 2 s with tilt up to ~22 deg, body rates up to
/// ~1 rad/s and a yaw swing of ~1.3 rad: every term of the flat map is exercised.
struct PolynomialTrajectory {
  std::array<Polynomial, 3> position{
      Polynomial{{0.0, 0.8, 1.9, -1.0, -0.5, 0.4, -0.08, 0.003}},
      Polynomial{{1.0, -0.5, -1.3, 1.8, -0.7, 0.03, 0.05, -0.01}},
      Polynomial{{2.0, 0.2, 0.9, -0.7, 0.35, -0.08, 0.004, 0.0005}}};
  Polynomial heading{{0.3, 0.8, -0.5, 0.6, -0.2, -0.04, 0.03, -0.004}};

  FlatOutputs at(double t) const {
    FlatOutputs y;
    for (int axis = 0; axis < 3; ++axis) {
      y.r_W[axis] = position[axis].derivative(t, 0);
      y.v_W[axis] = position[axis].derivative(t, 1);
      y.a_W[axis] = position[axis].derivative(t, 2);
      y.jerk_W[axis] = position[axis].derivative(t, 3);
      y.snap_W[axis] = position[axis].derivative(t, 4);
    }
    y.psi = heading.derivative(t, 0);
    y.psi_rate = heading.derivative(t, 1);
    y.psi_acc = heading.derivative(t, 2);
    return y;
  }
};

TEST(FlatMap, Rk4SimulationOfTheCommandReproducesTheFlatOutputs) {
  const FlatMap map(kHummingbirdMass_kg, kHummingbirdInertia);
  const ExtendedModel& model = map.model();
  const PolynomialTrajectory traj;
  auto command = [&](double t) {
    const FlatMapResult r = map.evaluate(traj.at(t));
    EXPECT_EQ(r.status, DomainStatus::kInside) << "t = " << t;
    return r;
  };
  auto rate = [&](const Vec14& x, double t) {
    return model.derivative(ExtendedState::unpack(x), command(t).u_bar);
  };

  Vec14 x = command(0.0).x.pack();
  const int steps = static_cast<int>(std::lround(kRk4Duration_s / kRk4Step_s));
  const double h = kRk4Step_s;
  double worst_position = 0.0;
  double worst_heading = 0.0;
  double max_tilt = 0.0;
  double max_rate = 0.0;
  for (int n = 0; n < steps; ++n) {
    const double t = n * h;
    const Vec14 k1 = rate(x, t);
    const Vec14 k2 = rate(x + 0.5 * h * k1, t + 0.5 * h);
    const Vec14 k3 = rate(x + 0.5 * h * k2, t + 0.5 * h);
    const Vec14 k4 = rate(x + h * k3, t + h);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

    const FlatMapResult ref = command(t + h);
    const ExtendedState xs = ExtendedState::unpack(x);
    worst_position = std::max(worst_position, (xs.r_W - ref.x.r_W).norm());
    worst_heading = std::max(worst_heading, std::abs(xs.euler_xyz[2] - ref.x.euler_xyz[2]));
    max_tilt = std::max(max_tilt, std::acos(ref.cos_tilt));
    max_rate = std::max(max_rate, ref.x.w_B.norm());
  }
  EXPECT_LT(worst_position, kRk4PositionTol_m);
  EXPECT_LT(worst_heading, kRk4HeadingTol_rad);
  // The trajectory is as described (so the test exercises what it claims to).
  EXPECT_GT(max_tilt, 0.25);
  EXPECT_LT(max_tilt, 0.8);
  EXPECT_GT(max_rate, 0.8);
  std::ostringstream text;
  text << std::scientific << worst_position << " m, " << worst_heading << " rad; max tilt "
       << max_tilt << " rad, max rate " << max_rate << " rad/s";
  RecordProperty("worst_rk4_error", text.str());
}

// ---- The scalar-generic flat map under a dual number -------------------------------------------

using D1 = test::Dual<double>;

FlatOutputsT<D1> seeded(const FlatOutputs& y, const FlatOutputs& dir) {
  FlatOutputsT<D1> yd;
  for (int k = 0; k < 3; ++k) {
    yd.r_W[k] = D1(y.r_W[k], dir.r_W[k]);
    yd.v_W[k] = D1(y.v_W[k], dir.v_W[k]);
    yd.a_W[k] = D1(y.a_W[k], dir.a_W[k]);
    yd.jerk_W[k] = D1(y.jerk_W[k], dir.jerk_W[k]);
    yd.snap_W[k] = D1(y.snap_W[k], dir.snap_W[k]);
  }
  yd.psi = D1(y.psi, dir.psi);
  yd.psi_rate = D1(y.psi_rate, dir.psi_rate);
  yd.psi_acc = D1(y.psi_acc, dir.psi_acc);
  return yd;
}

FlatOutputs shifted(const FlatOutputs& y, const FlatOutputs& dir, double s) {
  FlatOutputs out = y;
  out.r_W += s * dir.r_W;
  out.v_W += s * dir.v_W;
  out.a_W += s * dir.a_W;
  out.jerk_W += s * dir.jerk_W;
  out.snap_W += s * dir.snap_W;
  out.psi += s * dir.psi;
  out.psi_rate += s * dir.psi_rate;
  out.psi_acc += s * dir.psi_acc;
  return out;
}

/// The quantities a planner constrains, as one vector: zeta, chi, phi, theta, psi, w_B, u1_ddot,
/// u_B, n_z, thrust, torque.
template <typename S>
Eigen::Matrix<S, 17, 1> plannerQuantities(const FlatMapPartsT<S>& p) {
  Eigen::Matrix<S, 17, 1> q;
  q << p.zeta, p.chi, p.phi, p.theta, p.psi, p.w_B, p.u1_ddot, p.u_B, p.cos_tilt, p.thrust_N,
      p.torque_B_Nm;
  return q;
}

Eigen::Matrix<double, 17, 1> plannerQuantities(const FlatMapResult& r) {
  Eigen::Matrix<double, 17, 1> q;
  q << r.x.zeta, r.x.chi, r.x.euler_xyz, r.x.w_B, r.u_bar.u1_ddot, r.u_bar.u_B, r.cos_tilt,
      r.thrust_N, r.torque_B_Nm;
  return q;
}

/// Flat outputs of a random state and input inside D (through T and the normal form).
FlatOutputs randomFlatOutputs(test::FlSampler& sampler, const ExtendedModel& model) {
  const ExtendedState x = sampler.state();
  const ExtendedInput u = sampler.input();
  const FlatState z = toFlatState(x).z;
  const Vec4 acc = normalForm(model, x).terms.flatAccelerations(u);
  FlatOutputs y;
  y.r_W = z.r_W;
  y.v_W = z.v_W;
  y.a_W = z.a_W;
  y.jerk_W = z.jerk_W;
  y.snap_W = acc.head<3>();
  y.psi = z.psi;
  y.psi_rate = z.eta;
  y.psi_acc = acc[3];
  return y;
}

TEST(FlatMapMath, DualNumberDerivativesMatchFiniteDifferences) {
  test::FlSampler sampler(42);
  const Mat3 J = sampler.inertia();
  const double mass = 1.2;
  const FlatMap map(mass, J);
  const Mat3T<D1> J_d = J.cast<D1>();
  for (int i = 0; i < 200; ++i) {
    const FlatOutputs y = randomFlatOutputs(sampler, map.model());
    FlatOutputs dir;
    dir.r_W = sampler.uniformVec3(1.0);
    dir.v_W = sampler.uniformVec3(1.0);
    dir.a_W = sampler.uniformVec3(1.0);
    dir.jerk_W = sampler.uniformVec3(1.0);
    dir.snap_W = sampler.uniformVec3(1.0);
    dir.psi = sampler.uniform(-1.0, 1.0);
    dir.psi_rate = sampler.uniform(-1.0, 1.0);
    dir.psi_acc = sampler.uniform(-1.0, 1.0);

    const FlatMapPartsT<D1> parts = flatMapMath<D1>(seeded(y, dir), D1(mass), J_d);
    const auto q = plannerQuantities(parts);
    Eigen::Matrix<double, 17, 1> value;
    Eigen::Matrix<double, 17, 1> derivative;
    for (int k = 0; k < 17; ++k) {
      value[k] = q[k].v;
      derivative[k] = q[k].d;
    }
    const FlatMapResult plus = map.evaluate(shifted(y, dir, kFdStep));
    const FlatMapResult minus = map.evaluate(shifted(y, dir, -kFdStep));
    ASSERT_EQ(plus.status, DomainStatus::kInside);
    ASSERT_EQ(minus.status, DomainStatus::kInside);
    const auto fd = ((plannerQuantities(plus) - plannerQuantities(minus)) / (2 * kFdStep)).eval();
    EXPECT_LT(relErr(value, plannerQuantities(map.evaluate(y))), kRoundTripRelTol);
    EXPECT_LT(relErr(derivative, fd), kDualVsFdRelTol) << "sample " << i;
  }
}

TEST(FlatMapMath, DoubleTemplateEqualsEvaluate) {
  const FlatMap map(kHummingbirdMass_kg, kHummingbirdInertia);
  const FlatOutputs y = PolynomialTrajectory{}.at(1.3);
  const FlatMapPartsT<double> p = flatMapMath<double>(y, kHummingbirdMass_kg, kHummingbirdInertia);
  EXPECT_LT(relErr(plannerQuantities(p), plannerQuantities(map.evaluate(y))), kUlpTol);
  EXPECT_NEAR(p.n_W.norm(), 1.0, kUlpTol);
  EXPECT_LT((p.R_WB.col(2) - p.n_W).norm(), kUlpTol);
}

TEST(FlatMapMath, WithoutAnglesIsTheSameMapBitForBit) {
  // The planners' limit searches skip phi and theta; everything else must not move by one ulp.
  const Mat3 J_inv = kHummingbirdInertia.inverse();
  for (double t : {0.2, 1.3, 2.9}) {
    const FlatOutputs y = PolynomialTrajectory{}.at(t);
    const FlatMapPartsT<double> with = flatMapMath<double>(y, kHummingbirdMass_kg, kHummingbirdInertia, J_inv);
    const FlatMapPartsT<double> without =
        flatMapMath<double, false>(y, kHummingbirdMass_kg, kHummingbirdInertia, J_inv);
    EXPECT_EQ(without.phi, 0.0);
    EXPECT_EQ(without.theta, 0.0);
    EXPECT_EQ(with.R_WB, without.R_WB);
    EXPECT_EQ(with.w_B, without.w_B);
    EXPECT_EQ(with.u_B, without.u_B);
    EXPECT_EQ(with.torque_B_Nm, without.torque_B_Nm);
    EXPECT_EQ(with.cos_tilt, without.cos_tilt);
    EXPECT_EQ(with.zeta, without.zeta);
  }
}

// ---- Domain, NaN, batch ------------------------------------------------------------------------

FlatOutputs hoverOutputs() {
  FlatOutputs y;
  y.r_W = Vec3(1.0, 2.0, 3.0);
  y.psi = 0.4;
  return y;
}

void expectDefaultFields(const FlatMapResult& r) {
  const FlatMapResult d;
  EXPECT_EQ(r.x.pack(), d.x.pack());
  EXPECT_EQ(inputVector(r.u_bar), inputVector(d.u_bar));
  EXPECT_EQ(r.thrust_N, d.thrust_N);
  EXPECT_EQ(r.torque_B_Nm, d.torque_B_Nm);
  EXPECT_EQ(r.cos_tilt, d.cos_tilt);
}

TEST(FlatMapDomain, HoverIsInside) {
  const FlatMap map(kHummingbirdMass_kg, kHummingbirdInertia);
  const FlatMapResult r = map.evaluate(hoverOutputs());
  ASSERT_EQ(r.status, DomainStatus::kInside);
  EXPECT_LT((r.x.euler_xyz - Vec3(0.0, 0.0, 0.4)).norm(), kUlpTol);
  EXPECT_NEAR(r.x.zeta, kGravity, kUlpTol);
  EXPECT_NEAR(r.thrust_N, kHummingbirdMass_kg * kGravity, kUlpTol);
  EXPECT_EQ(r.cos_tilt, 1.0);
}

TEST(FlatMapDomain, BoundaryCasesGiveTheDocumentedStatus) {
  const FlatMap map(kHummingbirdMass_kg, kHummingbirdInertia);
  struct Case {
    Vec3 t_W;  // a - g_W
    DomainStatus status;
  };
  const std::array<Case, 10> cases{{
      {Vec3::Zero(), DomainStatus::kThrustTooSmall},                   // zeta = 0: free fall
      {Vec3(0.0, 0.0, 0.5 * kMinZeta), DomainStatus::kThrustTooSmall},
      {Vec3(3.0, 0.0, 0.0), DomainStatus::kPitchSingular},             // theta = +pi/2
      {Vec3(-3.0, 0.0, 0.0), DomainStatus::kPitchSingular},            // theta = -pi/2
      {Vec3(3.0, 0.0, 0.1 * kMinDomainCos), DomainStatus::kPitchSingular},  // in the band
      {Vec3(0.0, 5.0, 0.0), DomainStatus::kRollSingular},              // phi = -pi/2
      {Vec3(0.0, -5.0, 0.0), DomainStatus::kRollSingular},             // phi = +pi/2
      {Vec3(1.0, 2.0, -0.5), DomainStatus::kRollSingular},             // |phi| > pi/2
      {Vec3(0.0, 0.0, -9.81), DomainStatus::kRollSingular},            // thrust straight down
      {Vec3(0.0, 1.0, 0.1 * kMinDomainCos), DomainStatus::kRollSingular},   // in the band
  }};
  for (const Case& c : cases) {
    FlatOutputs y = hoverOutputs();
    y.a_W = c.t_W + gravityW();
    y.jerk_W = Vec3(1.0, -2.0, 3.0);
    y.snap_W = Vec3(4.0, 5.0, -6.0);
    const FlatMapResult r = map.evaluate(y);
    EXPECT_EQ(r.status, c.status) << c.t_W.transpose() << ": " << describe(r.status);
    expectDefaultFields(r);
  }
  // Just inside the cone edges.
  FlatOutputs y = hoverOutputs();
  y.a_W = Vec3(3.0, 0.0, 1e-6) + gravityW();
  EXPECT_EQ(map.evaluate(y).status, DomainStatus::kInside);
  y.a_W = Vec3(0.0, 1.0, 1e-6) + gravityW();
  EXPECT_EQ(map.evaluate(y).status, DomainStatus::kInside);
}

TEST(FlatMapDomain, NonFiniteInputsAreRejected) {
  const FlatMap map(kHummingbirdMass_kg, kHummingbirdInertia);
  const std::array<double, 2> bad{std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::infinity()};
  for (const double b : bad) {
    for (int field = 0; field < 18; ++field) {
      FlatOutputs y = hoverOutputs();
      y.a_W.z() = -kGravity;  // zeta = 0 as well: NaN must win
      if (field < 15) {
        std::array<Vec3*, 5> vecs{&y.r_W, &y.v_W, &y.a_W, &y.jerk_W, &y.snap_W};
        (*vecs[field / 3])[field % 3] = b;
      } else {
        std::array<double*, 3> scalars{&y.psi, &y.psi_rate, &y.psi_acc};
        *scalars[field - 15] = b;
      }
      const FlatMapResult r = map.evaluate(y);
      EXPECT_EQ(r.status, DomainStatus::kNonFinite) << "field " << field;
      expectDefaultFields(r);
    }
  }
}

TEST(FlatMapDomain, OverflowIsReportedNotReturned) {
  const FlatMap map(kHummingbirdMass_kg, kHummingbirdInertia);
  FlatOutputs y = hoverOutputs();
  y.jerk_W = Vec3(1e300, 1e300, 0.0);
  y.snap_W = Vec3(1e300, 0.0, 1e300);
  FlatMapResult r = map.evaluate(y);
  EXPECT_EQ(r.status, DomainStatus::kNonFinite);
  expectDefaultFields(r);
  y = hoverOutputs();
  y.a_W = Vec3(1e200, 1e200, 1e200);  // |t|^2 overflows
  r = map.evaluate(y);
  EXPECT_EQ(r.status, DomainStatus::kNonFinite);
  expectDefaultFields(r);
}

TEST(FlatMapDomain, BatchEqualsSingleEvaluation) {
  const FlatMap map(kHummingbirdMass_kg, kHummingbirdInertia);
  const PolynomialTrajectory traj;
  std::vector<FlatOutputs> in;
  for (int i = 0; i < 50; ++i) {
    in.push_back(traj.at(0.04 * i));
  }
  FlatOutputs outside = hoverOutputs();
  outside.a_W = gravityW();
  in.insert(in.begin() + 7, outside);
  FlatOutputs nan = hoverOutputs();
  nan.psi_acc = std::nan("");
  in.insert(in.begin() + 20, nan);
  std::vector<FlatMapResult> out(in.size());
  map.evaluateBatch(in, out);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const FlatMapResult single = map.evaluate(in[i]);
    EXPECT_EQ(out[i].status, single.status);
    EXPECT_EQ(out[i].x.pack(), single.x.pack());
    EXPECT_EQ(inputVector(out[i].u_bar), inputVector(single.u_bar));
    EXPECT_EQ(out[i].thrust_N, single.thrust_N);
    EXPECT_EQ(out[i].torque_B_Nm, single.torque_B_Nm);
  }
  EXPECT_EQ(out[7].status, DomainStatus::kThrustTooSmall);
  EXPECT_EQ(out[20].status, DomainStatus::kNonFinite);
  std::vector<FlatMapResult> short_out(in.size() - 1);
  EXPECT_THROW(map.evaluateBatch(in, short_out), std::invalid_argument);
}

TEST(FlatMapDomain, ConstructorRejectsInvalidVehicle) {
  EXPECT_THROW(FlatMap(0.0, kHummingbirdInertia), std::invalid_argument);
  EXPECT_THROW(FlatMap(-1.0, kHummingbirdInertia), std::invalid_argument);
  EXPECT_THROW(FlatMap(std::nan(""), kHummingbirdInertia), std::invalid_argument);
  EXPECT_THROW(FlatMap(1.0, -kHummingbirdInertia), std::invalid_argument);
}

}  // namespace
}  // namespace flemc
