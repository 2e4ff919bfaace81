#include "flemc/model/diagonal_aware_mat3.hpp"

#include <gtest/gtest.h>

#include <random>

namespace flemc {
namespace {

constexpr int kSamples = 200;

Vec3 randomVec3(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// The fast path claims the same number as the full product, not a close one: compare bits.
TEST(DiagonalAwareMat3, DiagonalPathEqualsTheFullProductExactly) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 diagonal = randomVec3(rng, 1e3);
    const Mat3 m = diagonal.asDiagonal();
    const DiagonalAwareMat3 op(m);
    ASSERT_TRUE(op.isDiagonal());
    // Spread the magnitudes so that round-off would show if the sums differed.
    const Vec3 v = randomVec3(rng, 1.0).cwiseProduct(Vec3(1e-6, 1.0, 1e6));
    const Vec3 full = m * v;
    const Vec3 fast = op * v;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(fast[k], full[k]) << "sample " << i << " entry " << k;
  }
}

TEST(DiagonalAwareMat3, AnyOffDiagonalEntryTakesTheFullProduct) {
  Mat3 tiny = Mat3::Identity();
  tiny(2, 0) = 1e-300;  // the tiniest off-diagonal entry still counts
  EXPECT_FALSE(DiagonalAwareMat3(tiny).isDiagonal());

  std::mt19937_64 rng(11);
  constexpr double kOffDiagonal = 0.25;
  // Entries of size <= 1: a product and a sum each round by <= 1.1e-16.
  constexpr double kRoundOff = 1e-15;
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 diagonal = randomVec3(rng, 1.0);
    Mat3 m = diagonal.asDiagonal();
    const int row = i % 3, col = (i + 1) % 3;
    m(row, col) = kOffDiagonal;
    const DiagonalAwareMat3 op(m);
    ASSERT_FALSE(op.isDiagonal());
    const Vec3 v = randomVec3(rng, 1.0);
    const Vec3 fast = op * v;
    EXPECT_EQ(fast, Vec3(m * v)) << "sample " << i;
    // The coupling term is there: the row differs from its diagonal part by it, to round-off.
    EXPECT_NEAR(fast[row] - diagonal[row] * v[row], kOffDiagonal * v[col], kRoundOff)
        << "sample " << i;
    EXPECT_EQ(op.matrix(), m);
  }
}

TEST(DiagonalAwareMat3, DefaultIsTheZeroMatrix) {
  const DiagonalAwareMat3 op;
  EXPECT_EQ(op * Vec3(1.0, 2.0, 3.0), Vec3::Zero());
  EXPECT_EQ(op.matrix(), Mat3::Zero());
}

}  // namespace
}  // namespace flemc
