// The FL normal form against derivatives of the extended model taken independently by nested
// forward-mode automatic differentiation (Lie derivatives of r and psi along the test's own
// transcription of the report's ODE), the transform T and its inverse, and the domain D.
#include "flemc/model/normal_form.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "model/fl_samples.hpp"
#include "flemc/model/rotations.hpp"
#include "model/reference_model.hpp"

namespace flemc {
namespace {

using std::numbers::pi;
using test::HeadingOutput;
using test::PositionOutput;

constexpr int kNumSamples = 1000;
/// E u + h and r^(4) from autodiff are two exact evaluations in double of O(10^3) quantities
/// (observed ~1e-14 relative); 1e-9 leaves room for tan(theta) up to 14 in h_psi and is 1000x
/// stricter than issue 2's 1e-6. A wrong or missing term is O(1) relative.
constexpr double kNormalFormRelTol = 1e-9;
/// det E against zeta^2 (issue 2): a 4x4 LU of O(zeta) entries, ~10 ulps.
constexpr double kDetRelTol = 1e-12;
/// T o T^-1 and T^-1 o T (issue 2: 1e-9): trig round trips amplified by tan(theta) <= 14.
constexpr double kRoundTripRelTol = 1e-9;

/// Relative error of a against b with a floor of 1 on the scale (values near zero).
template <typename A, typename B>
double relErr(const A& a, const B& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

test::ReferenceInputs inputsFor(const Mat3& J, const ExtendedInput& u,
                                const ExtendedDisturbance& d = {}) {
  test::ReferenceInputs in;
  in.J = J;
  in.u1_ddot = u.u1_ddot;
  in.u_B = u.u_B;
  in.d_B = d.d_B;
  in.a_d_W = d.a_d_W;
  return in;
}

TEST(NormalForm, MatchesAutodiffOfExtendedModelAtRandomStates) {
  test::FlSampler sampler(31);
  double worst = 0.0;
  for (int i = 0; i < kNumSamples; ++i) {
    const Mat3 J = sampler.inertia();
    const ExtendedModel model(J);
    const ExtendedState x = sampler.state();
    const ExtendedInput u = sampler.input();
    const test::ReferenceInputs in = inputsFor(J, u);

    const Vec3 r4 = test::lieDerivative<4, double>(x.pack(), in, PositionOutput{});
    const double psi2 = test::lieDerivative<2, double>(x.pack(), in, HeadingOutput{})[0];
    const Vec4 expected(r4[0], r4[1], r4[2], psi2);

    const NormalFormResult nf = normalForm(model, x);
    ASSERT_EQ(nf.status, DomainStatus::kInside);
    const Vec4 got = nf.terms.flatAccelerations(u);
    const double err = relErr(got, expected);
    worst = std::max(worst, err);
    EXPECT_LT(err, kNormalFormRelTol) << "sample " << i << " got " << got.transpose()
                                      << " autodiff " << expected.transpose();
  }
  std::ostringstream worst_text;
  worst_text << std::scientific << worst;
  RecordProperty("worst_relative_error", worst_text.str());
}

TEST(NormalForm, TransformMatchesAutodiffOfExtendedModel) {
  // z = T(x) = [r, v, a, s, psi, eta] with v = r', a = r'', s = r''', eta = psi'.
  test::FlSampler sampler(32);
  for (int i = 0; i < kNumSamples; ++i) {
    const Mat3 J = sampler.inertia();
    const ExtendedState x = sampler.state();
    const test::ReferenceInputs in = inputsFor(J, sampler.input());
    const FlatStateResult z = toFlatState(x);
    ASSERT_EQ(z.status, DomainStatus::kInside);
    const Vec14 xp = x.pack();
    EXPECT_LT(relErr(z.z.v_W, test::lieDerivative<1, double>(xp, in, PositionOutput{})),
              kNormalFormRelTol);
    EXPECT_LT(relErr(z.z.a_W, test::lieDerivative<2, double>(xp, in, PositionOutput{})),
              kNormalFormRelTol);
    EXPECT_LT(relErr(z.z.jerk_W, test::lieDerivative<3, double>(xp, in, PositionOutput{})),
              kNormalFormRelTol)
        << "sample " << i;
    const double eta = test::lieDerivative<1, double>(xp, in, HeadingOutput{})[0];
    EXPECT_LT(std::abs(z.z.eta - eta) / std::max(1.0, std::abs(eta)), kNormalFormRelTol);
    EXPECT_EQ(z.z.r_W, x.r_W);
    EXPECT_EQ(z.z.psi, x.euler_xyz[2]);
  }
}

TEST(NormalForm, AngularDisturbanceEntersAsReportsDrAndDpsi) {
  // Report eqs. (fl_com_d), (fl_heading2) with constant a_d: d_r = R [zeta d_y, -zeta d_x, 0],
  // d_psi = b_psi d. Checked against autodiff with d_B and a_d_W in the reference ODE.
  test::FlSampler sampler(33);
  for (int i = 0; i < 200; ++i) {
    const Mat3 J = sampler.inertia();
    const ExtendedState x = sampler.state();
    const ExtendedInput u = sampler.input();
    ExtendedDisturbance d;
    d.d_B = sampler.uniformVec3(10.0);
    d.a_d_W = sampler.uniformVec3(3.0);
    const test::ReferenceInputs in = inputsFor(J, u, d);
    const Vec3 r4 = test::lieDerivative<4, double>(x.pack(), in, PositionOutput{});
    const double psi2 = test::lieDerivative<2, double>(x.pack(), in, HeadingOutput{})[0];
    const NormalFormResult nf = normalForm(ExtendedModel(J), x);
    ASSERT_EQ(nf.status, DomainStatus::kInside);
    const Mat3 R = rotationFromEulerXyz(x.euler_xyz);
    const Vec3 d_r = R * Vec3(x.zeta * d.d_B[1], -x.zeta * d.d_B[0], 0.0);
    const double d_psi = (nf.terms.b_psi * d.d_B)(0, 0);
    Vec4 expected;
    expected << r4, psi2;
    Vec4 got = nf.terms.flatAccelerations(u);
    got += Vec4(d_r[0], d_r[1], d_r[2], d_psi);
    EXPECT_LT(relErr(got, expected), kNormalFormRelTol) << "sample " << i;
  }
}

TEST(NormalForm, DeterminantOfEIsZetaSquared) {
  test::FlSampler sampler(34);
  const ExtendedModel model(sampler.inertia());
  for (int i = 0; i < kNumSamples; ++i) {
    const ExtendedState x = sampler.state();
    const NormalFormResult nf = normalForm(model, x);
    ASSERT_EQ(nf.status, DomainStatus::kInside);
    const double zeta2 = x.zeta * x.zeta;
    EXPECT_NEAR(nf.terms.E().determinant(), zeta2, kDetRelTol * zeta2) << "sample " << i;
    // Structure of E: [[B_r, 0], [0, b_psi_x, b_psi_y, 1]] with b_psi = [-t c_psi, t s_psi, 1].
    EXPECT_EQ(nf.terms.E().block(0, 3, 3, 1), Vec3::Zero());
    EXPECT_EQ(nf.terms.E()(3, 0), 0.0);
    const double t = std::tan(x.euler_xyz[1]);
    const RowVec3 b(-t * std::cos(x.euler_xyz[2]), t * std::sin(x.euler_xyz[2]), 1.0);
    EXPECT_LT((nf.terms.b_psi - b).norm(), kRoundTripRelTol * (1.0 + b.norm()));
  }
}

TEST(NormalForm, InverseTransformRoundTrips) {
  test::FlSampler sampler(35);
  for (int i = 0; i < kNumSamples; ++i) {
    // T^-1 o T = id on D.
    const ExtendedState x = sampler.state();
    const FlatStateResult z = toFlatState(x);
    ASSERT_EQ(z.status, DomainStatus::kInside);
    const ExtendedStateResult back = fromFlatState(z.z);
    ASSERT_EQ(back.status, DomainStatus::kInside);
    EXPECT_LT(relErr(back.x.pack(), x.pack()), kRoundTripRelTol) << "sample " << i;

    // T o T^-1 = id on T(D): a random flat state with a - g_W inside the cone of D.
    FlatState zr;
    zr.r_W = sampler.uniformVec3(10.0);
    zr.v_W = sampler.uniformVec3(5.0);
    zr.a_W = sampler.uniformVec3(10.0);
    zr.a_W.z() = sampler.uniform(-8.0, 20.0);  // t_z = a_z + 9.81 > 0
    zr.jerk_W = sampler.uniformVec3(50.0);
    zr.psi = sampler.uniform(-3.1, 3.1);
    zr.eta = sampler.uniform(-3.0, 3.0);
    const ExtendedStateResult xr = fromFlatState(zr);
    ASSERT_EQ(xr.status, DomainStatus::kInside);
    const FlatStateResult zz = toFlatState(xr.x);
    ASSERT_EQ(zz.status, DomainStatus::kInside);
    EXPECT_LT(relErr(zz.z.pack(), zr.pack()), kRoundTripRelTol) << "sample " << i;
  }
}

// ---- Domain D ------------------------------------------------------------------------------

ExtendedState insideState() {
  ExtendedState x;
  x.euler_xyz = Vec3(0.2, -0.3, 1.0);
  x.w_B = Vec3(0.5, -0.4, 0.3);
  x.zeta = 9.0;
  x.chi = 1.0;
  return x;
}

void expectAllOutputsFinite(const ExtendedModel& model, const ExtendedState& x) {
  const NormalFormResult nf = normalForm(model, x);
  EXPECT_TRUE(nf.terms.E().allFinite() && nf.terms.h_r.allFinite() &&
              std::isfinite(nf.terms.h_psi));
  EXPECT_TRUE(toFlatState(x).z.pack().allFinite());
}

/// The state as the controller holds it: the attitude by the sines and cosines only.
AttitudeRateState attitudeRateOf(const ExtendedState& x) {
  return {eulerXyzTrig(x.euler_xyz), x.w_B, x.zeta, x.chi};
}

// Inside D (angles in their principal ranges) the trig-only entry point gives the same terms, bit
// for bit; outside it reports the same status, also for the boundary cases of the tests below.
TEST(NormalFormDomain, TrigOnlyStateMatchesTheAngleState) {
  const ExtendedModel model(Vec3(0.007, 0.007, 0.012).asDiagonal());
  test::FlSampler sampler(23);
  for (int i = 0; i < kNumSamples; ++i) {
    const ExtendedState x = sampler.state();
    const NormalFormResult angles = normalForm(model, x);
    const NormalFormResult trig = normalForm(model, attitudeRateOf(x));
    ASSERT_EQ(angles.status, DomainStatus::kInside);
    ASSERT_EQ(trig.status, DomainStatus::kInside);
    EXPECT_EQ(trig.terms.B_r, angles.terms.B_r) << "sample " << i;
    EXPECT_EQ(trig.terms.h_r, angles.terms.h_r) << "sample " << i;
    EXPECT_EQ(trig.terms.b_psi, angles.terms.b_psi) << "sample " << i;
    EXPECT_EQ(trig.terms.h_psi, angles.terms.h_psi) << "sample " << i;
    EXPECT_EQ(trig.terms.h_g, angles.terms.h_g) << "sample " << i;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double a : {pi / 2, pi / 2 - 0.5 * kMinDomainCos, pi / 2 + 1e-6, 2.0}) {
    for (const double sign : {1.0, -1.0}) {
      ExtendedState pitch = insideState();
      pitch.euler_xyz[1] = sign * a;
      EXPECT_EQ(normalForm(model, attitudeRateOf(pitch)).status, DomainStatus::kPitchSingular);
      ExtendedState roll = insideState();
      roll.euler_xyz[0] = sign * a;
      EXPECT_EQ(normalForm(model, attitudeRateOf(roll)).status, DomainStatus::kRollSingular);
    }
  }
  AttitudeRateState low = attitudeRateOf(insideState());
  low.zeta = kMinZeta;
  EXPECT_EQ(normalForm(model, low).status, DomainStatus::kThrustTooSmall);
  AttitudeRateState bad = low;  // NaN wins over another violation
  bad.trig.c_phi = nan;
  EXPECT_EQ(normalForm(model, bad).status, DomainStatus::kNonFinite);
  bad = attitudeRateOf(insideState());
  bad.w_B.y() = nan;
  EXPECT_EQ(normalForm(model, bad).status, DomainStatus::kNonFinite);
}

TEST(NormalFormDomain, ThrustAtOrBelowZeroIsReported) {
  const ExtendedModel model(Vec3(0.007, 0.007, 0.012).asDiagonal());
  const std::array<double, 4> zetas{0.0, kMinZeta, -1.0, -kGravity};
  for (const double zeta : zetas) {
    ExtendedState x = insideState();
    x.zeta = zeta;
    EXPECT_EQ(checkDomain(x), DomainStatus::kThrustTooSmall) << zeta;
    EXPECT_EQ(normalForm(model, x).status, DomainStatus::kThrustTooSmall);
    EXPECT_EQ(toFlatState(x).status, DomainStatus::kThrustTooSmall);
    expectAllOutputsFinite(model, x);
  }
  ExtendedState x = insideState();
  x.zeta = 2 * kMinZeta;
  EXPECT_EQ(checkDomain(x), DomainStatus::kInside);
}

TEST(NormalFormDomain, PitchAndRollAtOrBeyondHalfPiAreReported) {
  const ExtendedModel model(Vec3(0.007, 0.007, 0.012).asDiagonal());
  // At pi/2 (as a double, cos = 6e-17), inside the kMinDomainCos band, beyond, and far beyond.
  const std::array<double, 5> angles{pi / 2, pi / 2 - 0.5 * kMinDomainCos, pi / 2 + 1e-6, 2.0,
                                     2.0 * pi};
  for (const double a : angles) {
    for (const double sign : {1.0, -1.0}) {
      ExtendedState pitch = insideState();
      pitch.euler_xyz[1] = sign * a;
      EXPECT_EQ(checkDomain(pitch), DomainStatus::kPitchSingular) << sign * a;
      EXPECT_EQ(normalForm(model, pitch).status, DomainStatus::kPitchSingular);
      EXPECT_EQ(toFlatState(pitch).status, DomainStatus::kPitchSingular);
      expectAllOutputsFinite(model, pitch);

      ExtendedState roll = insideState();
      roll.euler_xyz[0] = sign * a;
      EXPECT_EQ(checkDomain(roll), DomainStatus::kRollSingular) << sign * a;
      EXPECT_EQ(normalForm(model, roll).status, DomainStatus::kRollSingular);
      EXPECT_EQ(toFlatState(roll).status, DomainStatus::kRollSingular);
      expectAllOutputsFinite(model, roll);
    }
  }
  // Just inside the band edge still counts as inside; psi is unrestricted.
  ExtendedState x = insideState();
  x.euler_xyz = Vec3(pi / 2 - 1e-6, -(pi / 2 - 1e-6), 25.0);
  EXPECT_EQ(checkDomain(x), DomainStatus::kInside);
  EXPECT_EQ(normalForm(model, x).status, DomainStatus::kInside);
}

TEST(NormalFormDomain, NonFiniteEntriesAreRejectedFirst) {
  const ExtendedModel model(Vec3(0.007, 0.007, 0.012).asDiagonal());
  const std::array<double, 3> bad{std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::infinity(),
                                  -std::numeric_limits<double>::infinity()};
  for (int k = 0; k < 14; ++k) {
    for (const double b : bad) {
      Vec14 xp = insideState().pack();
      xp[k] = b;
      const ExtendedState x = ExtendedState::unpack(xp);
      EXPECT_EQ(checkDomain(x), DomainStatus::kNonFinite) << "entry " << k;
      EXPECT_EQ(normalForm(model, x).status, DomainStatus::kNonFinite);
      EXPECT_EQ(toFlatState(x).status, DomainStatus::kNonFinite);
      expectAllOutputsFinite(model, x);
    }
  }
  // NaN wins over another violation.
  ExtendedState x = insideState();
  x.zeta = 0.0;
  x.chi = std::nan("");
  EXPECT_EQ(checkDomain(x), DomainStatus::kNonFinite);
}

TEST(NormalFormDomain, OverflowIsReportedNotReturned) {
  const ExtendedModel model(Vec3(0.007, 0.007, 0.012).asDiagonal());
  ExtendedState x = insideState();
  x.w_B = Vec3(1e200, 1e200, 1e200);
  EXPECT_EQ(normalForm(model, x).status, DomainStatus::kNonFinite);
  expectAllOutputsFinite(model, x);
}

TEST(NormalFormDomain, InverseTransformReportsTheThrustCone) {
  FlatState z;
  z.a_W = gravityW();  // t = 0: free fall
  EXPECT_EQ(fromFlatState(z).status, DomainStatus::kThrustTooSmall);
  z.a_W = gravityW() + Vec3(1.0, 0.0, 0.0);  // thrust along +x: theta = pi/2
  EXPECT_EQ(fromFlatState(z).status, DomainStatus::kPitchSingular);
  z.a_W = gravityW() + Vec3(-1.0, 0.0, 0.0);  // theta = -pi/2
  EXPECT_EQ(fromFlatState(z).status, DomainStatus::kPitchSingular);
  z.a_W = gravityW() + Vec3(0.0, 1.0, 0.0);  // horizontal thrust: |phi| = pi/2
  EXPECT_EQ(fromFlatState(z).status, DomainStatus::kRollSingular);
  z.a_W = gravityW() + Vec3(0.3, -1.0, -0.5);  // thrust below the horizon: |phi| > pi/2
  EXPECT_EQ(fromFlatState(z).status, DomainStatus::kRollSingular);
  z.a_W = Vec3(0.0, 0.0, -20.0);  // thrust straight down
  EXPECT_EQ(fromFlatState(z).status, DomainStatus::kRollSingular);
  z.a_W = Vec3(0.0, 0.0, std::nan(""));
  EXPECT_EQ(fromFlatState(z).status, DomainStatus::kNonFinite);
  z.a_W = Vec3::Zero();
  z.eta = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fromFlatState(z).status, DomainStatus::kNonFinite);
  z.eta = 0.0;
  EXPECT_EQ(fromFlatState(z).status, DomainStatus::kInside);
  EXPECT_TRUE(fromFlatState(z).x.pack().isApprox(ExtendedState{}.pack()));  // hover
}

TEST(NormalFormDomain, DescribeNamesEveryStatus) {
  for (const DomainStatus s :
       {DomainStatus::kInside, DomainStatus::kNonFinite, DomainStatus::kThrustTooSmall,
        DomainStatus::kRollSingular, DomainStatus::kPitchSingular}) {
    EXPECT_NE(std::string(describe(s)).find("domain"), std::string::npos);
  }
  EXPECT_NE(std::string(describe(DomainStatus::kRollSingular)).find("phi"), std::string::npos);
  EXPECT_NE(std::string(describe(DomainStatus::kPitchSingular)).find("theta"), std::string::npos);
  EXPECT_NE(std::string(describe(DomainStatus::kThrustTooSmall)).find("zeta"), std::string::npos);
}

}  // namespace
}  // namespace flemc
