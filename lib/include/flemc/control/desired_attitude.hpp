#pragma once
// The attitude a thrust-vectoring controller asks for: the desired thrust direction b3_d and
// the reference's report-XYZ heading psi,  R_d = Rx(phi_d) Ry(theta_d) Rz(psi)  with
// R_d e3 = b3_d = [s_theta, -s_phi c_theta, c_phi c_theta] (R e3 does not depend on psi), so the
// tilt's sines and cosines come from b3_d directly. With the thrust along +-x_W (c_theta = 0)
// phi_d follows atan2's conventions at (0, 0), as the angles do.

#include "flemc/model/types.hpp"

namespace flemc {

/// b3_d: unit desired thrust direction in W; s_psi, c_psi: sine and cosine of psi.
Mat3 desiredAttitudeEulerXyz(const Vec3& b3_d, double s_psi, double c_psi);

}  // namespace flemc
