#include "flemc/model/fl_domain.hpp"

namespace flemc {

const char* describe(DomainStatus status) {
  switch (status) {
    case DomainStatus::kInside:
      return "inside the FL domain D (zeta > 0, |phi| < pi/2, |theta| < pi/2)";
    case DomainStatus::kNonFinite:
      return "outside the FL domain: an input or result is NaN or infinite";
    case DomainStatus::kThrustTooSmall:
      return "outside the FL domain: collective thrust per unit mass zeta <= kMinZeta "
             "(decoupling matrix E singular, det E = zeta^2)";
    case DomainStatus::kRollSingular:
      return "outside the FL domain: |phi| >= pi/2 (cos phi < kMinDomainCos; thrust direction at "
             "or below the horizon)";
    case DomainStatus::kPitchSingular:
      return "outside the FL domain: |theta| >= pi/2 (cos theta < kMinDomainCos; XYZ Euler "
             "singularity, b_psi and A(theta) undefined)";
  }
  return "unknown DomainStatus";
}

}  // namespace flemc
