// Analytic references: each derivative is the time derivative of the one before (central
// differences), the peak speed formula, the flat map stays in D.
#include <gtest/gtest.h>

#include <cmath>

#include "flemc/model/flat_map.hpp"
#include "flemc/sim/figure_eight_reference.hpp"
#include "flemc/sim/hover_reference.hpp"

namespace flemc {
namespace {

TEST(SimReference, FigureEightDerivativesAreConsistent) {
  const FigureEightReference ref(Vec3(1.0, -1.0, 2.0), Eigen::Vector2d(2.0, 1.0), 5.0, 0.3, 10.0);
  // Central differences with h = 1e-5: truncation ~ h^2 |f'''| ~ 1e-10 * O(100), round-off
  // ~ 1e-16 * O(100) / 1e-5 ~ 1e-9 on the snap.
  constexpr double kStep_s = 1e-5;
  constexpr double kTolerance = 1e-6;
  for (const double t : {0.0, 0.7, 1.9, 3.3, 4.8}) {
    const FlatOutputs minus = ref.sample(t - kStep_s), plus = ref.sample(t + kStep_s);
    const FlatOutputs y = ref.sample(t);
    const auto diff = [&](const Vec3& a, const Vec3& b) { return Vec3((b - a) / (2.0 * kStep_s)); };
    EXPECT_LT((diff(minus.r_W, plus.r_W) - y.v_W).norm(), kTolerance) << t;
    EXPECT_LT((diff(minus.v_W, plus.v_W) - y.a_W).norm(), kTolerance) << t;
    EXPECT_LT((diff(minus.a_W, plus.a_W) - y.jerk_W).norm(), kTolerance) << t;
    EXPECT_LT((diff(minus.jerk_W, plus.jerk_W) - y.snap_W).norm(), kTolerance) << t;
    EXPECT_EQ(y.psi, 0.3);
    EXPECT_EQ(y.r_W.z(), 2.0);
  }
  EXPECT_LT((ref.sample(0.0).r_W - Vec3(1.0, -1.0, 2.0)).norm(), 1e-15);
}

TEST(SimReference, FigureEightPeakSpeedAndTilt) {
  const FigureEightReference ref(Vec3::Zero(), Eigen::Vector2d(2.0, 1.0), 4.5, 0.0, 4.5);
  const FlatMap flat_map(0.68, Vec3(0.007, 0.007, 0.012).asDiagonal());
  double peak_speed = 0.0, peak_tilt = 0.0;
  for (int i = 0; i <= 4500; ++i) {
    const FlatOutputs y = ref.sample(i * 1e-3);
    peak_speed = std::max(peak_speed, y.v_W.norm());
    const FlatMapResult r = flat_map.evaluate(y);
    ASSERT_EQ(r.status, DomainStatus::kInside);
    peak_tilt = std::max(peak_tilt, std::acos(r.cos_tilt));
  }
  EXPECT_NEAR(peak_speed, ref.peakSpeed_m_s(), 1e-9);
  // The tilt of a flat curve: atan(|a_horizontal| / g) at its largest.
  double peak_acc = 0.0;
  for (int i = 0; i <= 4500; ++i) peak_acc = std::max(peak_acc, ref.sample(i * 1e-3).a_W.norm());
  EXPECT_NEAR(peak_tilt, std::atan(peak_acc / kGravity), 1e-9);
}

TEST(SimReference, HoverHoldsItsPoint) {
  const HoverReference ref(Vec3(1.0, 2.0, 3.0), 0.5, 7.0);
  const FlatOutputs y = ref.sample(4.2);
  EXPECT_EQ(y.r_W, Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(y.v_W, Vec3::Zero());
  EXPECT_EQ(y.snap_W, Vec3::Zero());
  EXPECT_EQ(y.psi, 0.5);
  EXPECT_EQ(ref.duration_s(), 7.0);
}

}  // namespace
}  // namespace flemc
