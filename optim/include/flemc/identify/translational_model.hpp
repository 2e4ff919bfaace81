#pragma once
// The translational model the identifier fits, written once as templates so the same code
// serves double evaluation and Ceres automatic differentiation.
//
//   zeta   = battery(V) * inflow(v_Bz) * sum_i poly(x_i)          collective thrust / mass [m/s^2]
//   f_B    = [0, 0, zeta] - D v_B_rel,  v_B_rel = R_WB^T (v_W - wind_W)   specific force in B
//   dv_W/dt = R_WB f_B + g_W
//   dx_i/dt = (u_i - x_i) / tau        first-order motor lag between command u and thrust input x
//   accelerometer = f_B + b_acc
// with poly(x) = c0 + c1 x + c2 x^2 + c3 x^3 on the normalised rotor input x = input / input_scale,
// battery(V) = 1 + k_V (V - V_ref) and inflow(v) = 1 - k_a |v| (thrust lost to axial inflow).

#include <array>
#include <cmath>
#include <string_view>

#include "flemc/model/types.hpp"

namespace flemc {

/// Fixed layout of the translational parameter vector (names in translationParamName()).
enum TranslationParam : int {
  kThrustC0 = 0,  ///< per-rotor thrust/mass at zero input [m/s^2]
  kThrustC1,      ///< linear coefficient [m/s^2]
  kThrustC2,      ///< quadratic coefficient [m/s^2]; k_f/m = c2 / input_scale^2 for rotor speeds
  kThrustC3,      ///< cubic coefficient [m/s^2]
  kBatteryGain,   ///< k_V: relative thrust change per volt above V_ref [1/V]
  kAxialLoss,     ///< k_a: relative thrust loss per m/s of axial airspeed [s/m]
  kDragX,         ///< rotor drag D_xx [1/s]
  kDragY,         ///< rotor drag D_yy [1/s]
  kDragZ,         ///< rotor drag D_zz [1/s]
  kAccelBiasX,    ///< accelerometer bias, body x [m/s^2]
  kAccelBiasY,
  kAccelBiasZ,
  kWindX,         ///< constant wind in W, x [m/s]
  kWindY,
  kWindZ,
  kMotorTau,      ///< motor time constant [s]
  kNumTranslationParams
};

std::string_view translationParamName(int index);

/// Constants of the model that are not fitted.
struct TranslationModelConstants {
  double input_scale = 1.0;      ///< rotor input normaliser (rad/s for rotor speeds, 1 for commands)
  double battery_ref_V = 0.0;    ///< V_ref [V]
  bool lag_in_thrust_path = true;  ///< false when measured rotor speeds feed the thrust directly
  /// Measured rotor speeds between samples (lag_in_thrust_path false): with commanded speeds in
  /// the log and a fitted motor lag (tau up > 0), the speed at a step's midpoint is the lag's
  /// response to the command; else the mean of the two samples. The rotor speeds move inside a
  /// step (12-50 ms lags against 5 ms steps): on a simulated 200 Hz log the mean biased k_f/m
  /// by +0.03 %, 16 sigma, in the output-error integration.
  double rotor_lag_tau_up_s = 0.0;
  double rotor_lag_tau_down_s = 0.0;
  int rotor_command_holds_per_step = 1;  ///< the motor-lag fit's command shape
};

template <class T>
using Vec3T = Eigen::Matrix<T, 3, 1>;
template <class T>
using Vec4T = Eigen::Matrix<T, 4, 1>;

/// R^T v and R v for a double rotation and a (possibly autodiff) vector, without casting R.
template <class T>
Vec3T<T> rotateToBody(const Mat3& R, const Vec3T<T>& v) {
  Vec3T<T> out;
  for (int a = 0; a < 3; ++a) out[a] = R(0, a) * v[0] + R(1, a) * v[1] + R(2, a) * v[2];
  return out;
}
template <class T>
Vec3T<T> rotateToWorld(const Mat3& R, const Vec3T<T>& v) {
  Vec3T<T> out;
  for (int a = 0; a < 3; ++a) out[a] = R(a, 0) * v[0] + R(a, 1) * v[1] + R(a, 2) * v[2];
  return out;
}

/// Collective thrust per unit mass zeta [m/s^2] from the normalised rotor inputs x.
template <class T>
T collectiveThrustPerMass(const T* theta, const Vec4T<T>& x, double battery_V, const T& v_axial,
                          const TranslationModelConstants& c) {
  T sum = T(0.0);
  for (int i = 0; i < 4; ++i) {
    sum += theta[kThrustC0] +
           x[i] * (theta[kThrustC1] + x[i] * (theta[kThrustC2] + x[i] * theta[kThrustC3]));
  }
  using std::abs;
  const T battery = T(1.0) + theta[kBatteryGain] * (battery_V - c.battery_ref_V);
  const T inflow = T(1.0) - theta[kAxialLoss] * abs(v_axial);
  return battery * inflow * sum;
}

/// Specific force in B [m/s^2] (without accelerometer bias).
template <class T>
Vec3T<T> specificForceB(const T* theta, const Mat3& R_WB, const Vec3T<T>& v_W,
                        const Vec4T<T>& x, double battery_V, const TranslationModelConstants& c) {
  const Vec3T<T> v_B = rotateToBody(R_WB, Vec3T<T>(v_W - Vec3T<T>(theta[kWindX], theta[kWindY], theta[kWindZ])));
  const T zeta = collectiveThrustPerMass(theta, x, battery_V, v_B.z(), c);
  Vec3T<T> f;
  for (int a = 0; a < 3; ++a) f[a] = -theta[kDragX + a] * v_B[a];
  f.z() += zeta;
  return f;
}

/// Accelerometer bias as a vector.
template <class T>
Vec3T<T> accelBias(const T* theta) {
  return {theta[kAccelBiasX], theta[kAccelBiasY], theta[kAccelBiasZ]};
}

}  // namespace flemc
