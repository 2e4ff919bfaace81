// The extended model f(x) + G(x) u_bar + disturbances against the test's own transcription of
// the report's ODE (reference_model.hpp), and its input/disturbance structure.
#include "flemc/model/extended_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "model/fl_samples.hpp"
#include "model/reference_model.hpp"

namespace flemc {
namespace {

/// Two double transcriptions of the same ODE with O(10^2) terms: agreement to ~1e-14 relative;
/// 1e-12 allows for tan(theta) up to 14 and the 3x3 solve in the reference.
constexpr double kModelRelTol = 1e-12;
constexpr int kNumSamples = 1000;

test::ReferenceInputs referenceInputs(const Mat3& J, const ExtendedInput& u,
                                      const ExtendedDisturbance& d) {
  test::ReferenceInputs in;
  in.J = J;
  in.u1_ddot = u.u1_ddot;
  in.u_B = u.u_B;
  in.d_B = d.d_B;
  in.a_d_W = d.a_d_W;
  return in;
}

TEST(ExtendedModel, PackUnpackRoundTrip) {
  test::FlSampler sampler(21);
  const ExtendedState x = sampler.state();
  const Vec14 packed = x.pack();
  EXPECT_EQ(ExtendedState::unpack(packed).pack(), packed);
  EXPECT_EQ(packed.segment<3>(ExtendedIndex::kEuler), x.euler_xyz);
  EXPECT_EQ(packed[ExtendedIndex::kChi], x.chi);
}

TEST(ExtendedModel, DerivativeMatchesReferenceOde) {
  test::FlSampler sampler(22);
  for (int i = 0; i < kNumSamples; ++i) {
    const Mat3 J = sampler.inertia();
    const ExtendedModel model(J);
    const ExtendedState x = sampler.state();
    const ExtendedInput u = sampler.input();
    ExtendedDisturbance d;
    d.d_B = sampler.uniformVec3(5.0);
    d.a_d_W = sampler.uniformVec3(3.0);
    const Vec14 lib = model.derivative(x, u, d);
    const Vec14 ref = test::referenceVectorField<double>(x.pack(), referenceInputs(J, u, d));
    EXPECT_LT((lib - ref).norm(), kModelRelTol * (1.0 + ref.norm())) << "sample " << i;
  }
}

TEST(ExtendedModel, DerivativeIsDriftPlusInputMatrixTimesInput) {
  test::FlSampler sampler(23);
  const ExtendedModel model(sampler.inertia());
  for (int i = 0; i < 100; ++i) {
    const ExtendedState x = sampler.state();
    const ExtendedInput u = sampler.input();
    const Vec4 u_bar(u.u1_ddot, u.u_B[0], u.u_B[1], u.u_B[2]);
    const Vec14 affine = model.drift(x) + model.inputMatrix(x) * u_bar;
    const Vec14 full = model.derivative(x, u);
    EXPECT_LT((affine - full).norm(), kModelRelTol * (1.0 + full.norm()));
    // Zero input: the drift alone.
    EXPECT_EQ(model.derivative(x, ExtendedInput{}), model.drift(x));
  }
}

TEST(ExtendedModel, DisturbancesEnterWhereTheReportPutsThem) {
  test::FlSampler sampler(24);
  const ExtendedModel model(sampler.inertia());
  const ExtendedState x = sampler.state();
  const ExtendedInput u = sampler.input();
  ExtendedDisturbance d;
  d.d_B = Vec3(1.0, -2.0, 3.0);
  d.a_d_W = Vec3(-0.5, 0.25, 4.0);
  const Vec14 delta = model.derivative(x, u, d) - model.derivative(x, u);
  Vec14 expected = Vec14::Zero();
  expected.segment<3>(ExtendedIndex::kW) = d.d_B;     // w' = u - h_g + d
  expected.segment<3>(ExtendedIndex::kV) = d.a_d_W;   // v' = R zeta e3 + g_W + a_d
  EXPECT_LT((delta - expected).norm(), kModelRelTol * 10.0);
  // d_B acts exactly like u_B.
  ExtendedInput u_plus_d = u;
  u_plus_d.u_B += d.d_B;
  ExtendedDisturbance only_d;
  only_d.d_B = d.d_B;
  EXPECT_EQ(model.derivative(x, u, only_d), model.derivative(x, u_plus_d));
}

TEST(ExtendedModel, HoverIsAnEquilibrium) {
  const ExtendedModel model(Vec3(0.007, 0.007, 0.012).asDiagonal());
  ExtendedState hover;
  hover.euler_xyz = Vec3(0.0, 0.0, 0.7);  // psi does not matter
  hover.zeta = kGravity;
  EXPECT_LT(model.drift(hover).norm(), kModelRelTol);
}

TEST(ExtendedModel, GyroscopicTermIsEulersEquation) {
  // J w' + w x J w = tau with w' = u - h_g and tau = J u  <=>  h_g = J^-1 (w x J w).
  test::FlSampler sampler(25);
  const Mat3 J = sampler.inertia();
  const ExtendedModel model(J);
  const Vec3 w = sampler.uniformVec3(6.0);
  const Vec3 h_g = model.gyroscopicTerm(w);
  EXPECT_LT((J * h_g - w.cross(J * w)).norm(), kModelRelTol * (1.0 + (J * h_g).norm()));
  // A spin about a principal axis of a diagonal inertia has no gyroscopic term.
  const ExtendedModel diag(Vec3(0.007, 0.008, 0.012).asDiagonal());
  EXPECT_EQ(diag.gyroscopicTerm(Vec3(0.0, 0.0, 5.0)), Vec3::Zero());
  EXPECT_LT((model.inertiaInverse() * J - Mat3::Identity()).norm(), kModelRelTol);
}

TEST(ExtendedModel, RejectsInvalidInertia) {
  Mat3 asym = Vec3(0.007, 0.007, 0.012).asDiagonal();
  asym(0, 1) = 0.001;
  EXPECT_THROW(ExtendedModel{asym}, std::invalid_argument);
  EXPECT_THROW(ExtendedModel{Mat3(Vec3(0.007, -0.007, 0.012).asDiagonal())}, std::invalid_argument);
  Mat3 nan = Mat3::Identity();
  nan(2, 2) = std::nan("");
  EXPECT_THROW(ExtendedModel{nan}, std::invalid_argument);
  EXPECT_THROW(ExtendedModel{Mat3::Zero()}, std::invalid_argument);
}

}  // namespace
}  // namespace flemc
