#include "flemc/model/rotations.hpp"

#include <cmath>
#include <stdexcept>

namespace flemc {

Mat3 rotationX(double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Mat3 R;
  R << 1.0, 0.0, 0.0,  //
      0.0, c, -s,      //
      0.0, s, c;
  return R;
}

Mat3 rotationY(double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Mat3 R;
  R << c, 0.0, s,    //
      0.0, 1.0, 0.0,  //
      -s, 0.0, c;
  return R;
}

Mat3 rotationZ(double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Mat3 R;
  R << c, -s, 0.0,  //
      s, c, 0.0,    //
      0.0, 0.0, 1.0;
  return R;
}

Mat3 rotationFromEulerXyz(const Vec3& xyz) { return rotationFromEulerXyzTrig(eulerXyzTrig(xyz)); }

namespace {

/// Off the lock (c_theta = cosThetaOf(R) >= kEulerSingularCos): row 0 of R is
/// [c_theta c_psi, -c_theta s_psi, s_theta], column 2 [s_theta, -s_phi c_theta, c_phi c_theta];
/// divided by c_theta, the sines and cosines.
EulerXyzTrigT<double> trigOffLock(const Mat3& R, double c_theta) {
  const double inv_c_theta = 1.0 / c_theta;
  EulerXyzTrigT<double> trig;
  trig.s_theta = R(0, 2);
  trig.c_theta = c_theta;
  trig.s_phi = -R(1, 2) * inv_c_theta;
  trig.c_phi = R(2, 2) * inv_c_theta;
  trig.s_psi = -R(0, 1) * inv_c_theta;
  trig.c_psi = R(0, 0) * inv_c_theta;
  return trig;
}

/// c_theta = |(R(0,0), R(0,1))|. A rotation's entries are at most 1, so the squares cannot
/// overflow, and they underflow only for entries below 1e-154, deep inside the lock: plain sqrt,
/// as accurate as hypot here and several times faster.
double cosThetaOf(const Mat3& R) { return std::sqrt(R(0, 0) * R(0, 0) + R(0, 1) * R(0, 1)); }

}  // namespace

double headingXyz(const Mat3& R) { return std::atan2(-R(0, 1), R(0, 0)); }

EulerXyzResult eulerXyzFromRotation(const Mat3& R) {
  // R(0,2) = s_theta, R(1,2) = -s_phi c_theta, R(2,2) = c_phi c_theta. atan2 with c_theta from
  // row 0 keeps theta accurate right up to the lock.
  EulerXyzResult out;
  const double c_theta = cosThetaOf(R);
  out.xyz[1] = std::atan2(R(0, 2), c_theta);
  if (c_theta < kEulerSingularCos) {
    // R = Rx(phi) Ry(+-pi/2) Rz(psi): row 1 is [sin(phi +- psi), cos(phi +- psi), 0]. With psi = 0,
    // R(1,0) = +-s_phi and R(1,1) = c_phi, the sign being that of s_theta.
    out.singular = true;
    const double sign = R(0, 2) >= 0.0 ? 1.0 : -1.0;
    out.xyz[0] = std::atan2(sign * R(1, 0), R(1, 1));
    out.xyz[2] = 0.0;
    out.trig = eulerXyzTrig(out.xyz);
    return out;
  }
  out.xyz[0] = std::atan2(-R(1, 2), R(2, 2));
  out.xyz[2] = headingXyz(R);
  out.trig = trigOffLock(R, c_theta);
  return out;
}

HeadingTrigResult headingTrigFromRotation(const Mat3& R) {
  const double c_theta = cosThetaOf(R);
  if (c_theta < kEulerSingularCos) {
    const EulerXyzResult lock = eulerXyzFromRotation(R);  // rare: the lock's own convention
    return {lock.xyz[2], lock.trig, true};
  }
  return {headingXyz(R), trigOffLock(R, c_theta), false};
}

EulerXyzTrigT<double> eulerXyzTrigAfterStep(const EulerXyzTrigT<double>& t, const Vec3& delta) {
  // sin(a + d) = s_a c_d + c_a s_d, cos(a + d) = c_a c_d - s_a s_d.
  const auto advance = [](double& s, double& c, double angle) {
    double s_d, c_d;
    if (std::abs(angle) <= kSmallAngleSeriesMax) {
      const SincCos series = smallAngleSincCos(angle * angle);
      s_d = angle * series.sinc;
      c_d = series.c;
    } else {
      s_d = std::sin(angle);
      c_d = std::cos(angle);
    }
    const double s_new = s * c_d + c * s_d;
    c = c * c_d - s * s_d;
    s = s_new;
  };
  EulerXyzTrigT<double> out = t;
  advance(out.s_phi, out.c_phi, delta[0]);
  advance(out.s_theta, out.c_theta, delta[1]);
  advance(out.s_psi, out.c_psi, delta[2]);
  return out;
}

Quat quaternionFromRotationVector(const Vec3& phi) {
  // q = [cos(a/2), sin(a/2)/a phi], a = |phi|.
  const double half_angle2 = 0.25 * phi.squaredNorm();
  if (half_angle2 <= kSmallAngleSeriesMax * kSmallAngleSeriesMax) {
    const SincCos series = smallAngleSincCos(half_angle2);
    const Vec3 v = (0.5 * series.sinc) * phi;
    return Quat(series.c, v.x(), v.y(), v.z());
  }
  const double angle = phi.norm();
  return Quat(Eigen::AngleAxisd(angle, phi / angle));
}

Mat3 eulerXyzRateMatrix(const Vec3& xyz) { return eulerXyzRateMatrix(eulerXyzTrig(xyz)); }

Mat3 eulerXyzRateMatrix(const EulerXyzTrigT<double>& t) {
  const double tan_theta = t.s_theta / t.c_theta;
  // Report eq. (extended_quad): A = 1/c_theta [[c_psi, -s_psi, 0], [c_theta s_psi, c_theta c_psi,
  // 0], [-s_theta c_psi, s_theta s_psi, c_theta]].
  Mat3 A;
  A << t.c_psi / t.c_theta, -t.s_psi / t.c_theta, 0.0,  //
      t.s_psi, t.c_psi, 0.0,                            //
      -tan_theta * t.c_psi, tan_theta * t.s_psi, 1.0;
  return A;
}

Mat3 rotationFromEulerZyx(const Vec3& roll_pitch_yaw) {
  return rotationZ(roll_pitch_yaw[2]) * rotationY(roll_pitch_yaw[1]) * rotationX(roll_pitch_yaw[0]);
}

EulerZyxResult eulerZyxFromRotation(const Mat3& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -s_p, R(0,0) = c_p c_y, R(1,0) = c_p s_y, R(2,1) = c_p s_r,
  // R(2,2) = c_p c_r.
  EulerZyxResult out;
  const double c_pitch = std::hypot(R(0, 0), R(1, 0));
  out.roll_pitch_yaw[1] = std::atan2(-R(2, 0), c_pitch);
  if (c_pitch < kEulerSingularCos) {
    // R = Rz(yaw) Ry(+-pi/2) with roll = 0: column 1 is Rz(yaw) e2 = [-s_yaw, c_yaw, 0].
    out.singular = true;
    out.roll_pitch_yaw[0] = 0.0;
    out.roll_pitch_yaw[2] = std::atan2(-R(0, 1), R(1, 1));
    return out;
  }
  out.roll_pitch_yaw[0] = std::atan2(R(2, 1), R(2, 2));
  out.roll_pitch_yaw[2] = std::atan2(R(1, 0), R(0, 0));
  return out;
}

Quat quaternionFromWxyz(const Vec4& wxyz) {
  const double norm = wxyz.norm();
  if (!std::isfinite(norm) || norm == 0.0) {
    throw std::invalid_argument(
        "quaternion (w, x, y, z) must be finite and non-zero to describe a rotation");
  }
  const Vec4 unit = wxyz / norm;
  return Quat(unit[0], unit[1], unit[2], unit[3]);
}

Vec4 wxyzFromQuaternion(const Quat& q) {
  Vec4 wxyz(q.w(), q.x(), q.y(), q.z());
  wxyz.normalize();
  // q and -q are the same rotation: pick the representative whose first non-zero entry is > 0.
  for (int i = 0; i < 4; ++i) {
    if (wxyz[i] != 0.0) {
      if (wxyz[i] < 0.0) {
        wxyz = -wxyz;
      }
      break;
    }
  }
  return wxyz;
}

Mat3 rotationFromWxyz(const Vec4& wxyz) { return quaternionFromWxyz(wxyz).toRotationMatrix(); }

Vec4 wxyzFromRotation(const Mat3& R) { return wxyzFromQuaternion(Quat(R)); }

Mat3 skew(const Vec3& w) {
  Mat3 S;
  S << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return S;
}

}  // namespace flemc
