#pragma once
// A constant 3x3 matrix applied to vectors in the hot loops (inertia, its inverse, the rotor
// drag matrix). Vehicles almost always have diagonal ones, and then M v is computed as the
// entrywise product: 3 multiplications instead of 9 and 6 additions. The product is the same
// number either way: each dropped term is an exact zero added to a sum (no fused multiply-add
// in this build), so the diagonal path is a pure speed-up, not an approximation.

#include "flemc/model/types.hpp"

namespace flemc {

class DiagonalAwareMat3 {
 public:
  DiagonalAwareMat3() = default;
  explicit DiagonalAwareMat3(const Mat3& m)
      : full_(m), diagonal_(m.diagonal()), is_diagonal_(m.isDiagonal(0.0)) {}

  /// M v.
  Vec3 operator*(const Vec3& v) const {
    return is_diagonal_ ? Vec3(diagonal_.cwiseProduct(v)) : Vec3(full_ * v);
  }
  const Mat3& matrix() const { return full_; }
  /// Whether the off-diagonal entries are exactly zero (the fast path is taken).
  bool isDiagonal() const { return is_diagonal_; }

 private:
  Mat3 full_ = Mat3::Zero();
  Vec3 diagonal_ = Vec3::Zero();
  bool is_diagonal_ = true;
};

}  // namespace flemc
