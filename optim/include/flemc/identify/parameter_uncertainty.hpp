#pragma once
// Uncertainty of fitted parameters from ceres::Covariance, with honest reporting: a parameter the
// log does not excite (a near-null direction of the information matrix, or |correlation| above a
// limit) is named instead of being given a standard deviation that means nothing.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ceres {
class Problem;
}

namespace flemc {

struct UncertaintyOptions {
  /// Relative eigenvalue of the scaled information matrix below which a direction counts as
  /// not excited by the log (1e-10: ~5 significant digits of the scaled Jacobian left).
  double null_eigenvalue_ratio = 1e-10;
  /// |correlation| above which two parameters are reported as not separable.
  double correlation_limit = 0.99;
  /// Component magnitude in a null eigenvector above which a parameter is named in it.
  double null_component_min = 0.2;
  /// Scale the covariance by the fitted residual variance (chi^2 / dof) when the assumed noise
  /// levels may be wrong (foreign logs). Off when the noise is known (Monte-Carlo tests).
  bool scale_by_residual_variance = true;
  /// Also estimate a covariance robust to residuals correlated in time (Newey-West sandwich
  /// over the residual blocks in the order they were added, which every fit adds in time
  /// order). The naive covariance assumes independent residuals and under-covers when model
  /// errors are coloured (turbulence, unmodelled dynamics, a log slower than the model).
  bool correlated_residuals = true;
  /// AR(1) coefficient of the scores above which the bandwidth plug-in is evaluated at this
  /// value [-]: at rho -> 1 Andrews' formula diverges; 0.98 gives a bandwidth of about
  /// 1.1 (1e4 N)^(1/3) blocks, a sizeable share of any log.
  double max_score_autocorrelation = 0.98;
  void validate() const;
};

/// One parameter's verdict.
struct ParameterEstimate {
  std::string name;
  double value = 0.0;
  double std_dev = 0.0;    ///< NaN when not identifiable
  /// Standard deviation robust to correlated residuals (Newey-West); NaN when not computed.
  double std_dev_hac = std::numeric_limits<double>::quiet_NaN();
  /// The larger of the two: what the result is judged and reported by.
  double honestStdDev() const {
    return std::isfinite(std_dev_hac) ? std::max(std_dev, std_dev_hac) : std_dev;
  }
  bool fixed = false;      ///< held constant (not fitted)
  bool identifiable = true;
  /// Not identifiable only because it is highly correlated with another parameter: its
  /// marginal standard deviation (which carries the correlation) still bounds it.
  bool correlated = false;
  std::string note;        ///< why it is not identifiable, when it is not
};

struct UncertaintySummary {
  std::vector<ParameterEstimate> parameters;  ///< in layout order, fixed ones included
  Eigen::MatrixXd correlation;                ///< over all parameters (0 rows/cols for fixed)
  std::vector<std::string> warnings;          ///< correlation and rank-deficiency findings
  double residual_variance_factor = 1.0;      ///< chi^2 / dof applied (1 when not scaled)
  int hac_bandwidth_blocks = 0;               ///< Newey-West lag window (0: not computed)
  bool covariance_ok = false;                 ///< ceres::Covariance succeeded
  const ParameterEstimate* find(const std::string& name) const;
};

/// Analyses the parameter block `block` (size names.size(), entries with fixed[i] held constant)
/// of a solved problem. Other blocks are nuisance parameters and are marginalised.
UncertaintySummary analyseUncertainty(ceres::Problem& problem, double* block,
                                      const std::vector<std::string>& names,
                                      const std::vector<bool>& fixed,
                                      const UncertaintyOptions& options);

}  // namespace flemc
