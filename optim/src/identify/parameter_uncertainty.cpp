#include "flemc/identify/parameter_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/ceres.h>

namespace flemc {
namespace {

/// Dense J^T J of a CRS Jacobian.
Eigen::MatrixXd normalMatrix(const ceres::CRSMatrix& J) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(J.num_cols, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r) {
    for (int a = J.rows[r]; a < J.rows[r + 1]; ++a) {
      for (int b = a; b < J.rows[r + 1]; ++b) {
        const double v = J.values[a] * J.values[b];
        H(J.cols[a], J.cols[b]) += v;
        if (J.cols[a] != J.cols[b]) H(J.cols[b], J.cols[a]) += v;
      }
    }
  }
  return H;
}

/// Andrews' (1991) plug-in constant of the Bartlett kernel's bandwidth, 1.1447 (alpha N)^(1/3).
constexpr double kBartlettBandwidthConstant = 1.1447;

/// Newey-West covariance H^+ S H^+ of all columns, with S the Bartlett-weighted sum of the
/// autocovariances of the per-block scores g_b = J_b^T r_b up to `bandwidth` blocks; the
/// bandwidth from Andrews' AR(1) plug-in on the scores of the first `nf` columns.
Eigen::MatrixXd neweyWestCovariance(const ceres::CRSMatrix& J, const std::vector<double>& r,
                                    const std::vector<int>& block_rows, const Eigen::MatrixXd& H,
                                    int nf, double max_rho, int& bandwidth) {
  const int nb = static_cast<int>(block_rows.size()) - 1;
  const int p = J.num_cols;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(p, nb);
  for (int b = 0; b < nb; ++b) {
    for (int row = block_rows[static_cast<std::size_t>(b)]; row < block_rows[static_cast<std::size_t>(b) + 1]; ++row) {
      for (int k = J.rows[row]; k < J.rows[row + 1]; ++k) g(J.cols[k], b) += J.values[k] * r[static_cast<std::size_t>(row)];
    }
  }
  // AR(1) per score component of the target block -> alpha -> bandwidth.
  double num = 0.0, den = 0.0;
  for (int a = 0; a < nf; ++a) {
    double c0 = 0.0, c1 = 0.0;
    for (int b = 0; b < nb; ++b) c0 += g(a, b) * g(a, b);
    for (int b = 1; b < nb; ++b) c1 += g(a, b) * g(a, b - 1);
    if (!(c0 > 0.0)) continue;
    const double rho = std::clamp(c1 / c0, -max_rho, max_rho);
    const double s2 = (1.0 - rho * rho) * c0 / nb;  // innovation variance
    num += 4.0 * rho * rho * s2 * s2 / (std::pow(1.0 - rho, 6) * std::pow(1.0 + rho, 2));
    den += s2 * s2 / std::pow(1.0 - rho, 4);
  }
  const double alpha = den > 0.0 ? num / den : 0.0;
  bandwidth = std::clamp(static_cast<int>(std::ceil(kBartlettBandwidthConstant * std::cbrt(alpha * nb))), 0,
                         std::max(0, nb - 1));
  Eigen::MatrixXd S = g * g.transpose();
  for (int l = 1; l <= bandwidth; ++l) {
    const double w = 1.0 - static_cast<double>(l) / (bandwidth + 1.0);
    const Eigen::MatrixXd G = g.rightCols(nb - l) * g.leftCols(nb - l).transpose();
    S += w * (G + G.transpose());
  }
  const Eigen::MatrixXd Hi = H.completeOrthogonalDecomposition().pseudoInverse();
  return Hi * S * Hi;
}

}  // namespace

void UncertaintyOptions::validate() const {
  if (!(max_score_autocorrelation > 0.0 && max_score_autocorrelation < 1.0)) {
    throw std::invalid_argument("uncertainty: max_score_autocorrelation must be in (0, 1)");
  }
  if (!(null_eigenvalue_ratio > 0.0 && null_eigenvalue_ratio < 1.0)) {
    throw std::invalid_argument("uncertainty: null_eigenvalue_ratio must be in (0, 1)");
  }
  if (!(correlation_limit > 0.0 && correlation_limit < 1.0)) {
    throw std::invalid_argument("uncertainty: correlation_limit must be in (0, 1)");
  }
  if (!(null_component_min > 0.0 && null_component_min < 1.0)) {
    throw std::invalid_argument("uncertainty: null_component_min must be in (0, 1)");
  }
}

const ParameterEstimate* UncertaintySummary::find(const std::string& name) const {
  for (const auto& p : parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

UncertaintySummary analyseUncertainty(ceres::Problem& problem, double* block,
                                      const std::vector<std::string>& names,
                                      const std::vector<bool>& fixed,
                                      const UncertaintyOptions& options) {
  options.validate();
  const int n = static_cast<int>(names.size());
  UncertaintySummary out;
  out.parameters.resize(static_cast<std::size_t>(n));
  out.correlation = Eigen::MatrixXd::Zero(n, n);
  std::vector<int> free_index;  // tangent column -> layout index
  for (int i = 0; i < n; ++i) {
    auto& p = out.parameters[static_cast<std::size_t>(i)];
    p.name = names[static_cast<std::size_t>(i)];
    p.value = block[i];
    p.fixed = fixed[static_cast<std::size_t>(i)];
    p.std_dev = p.fixed ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    if (!p.fixed) free_index.push_back(i);
  }
  const int nf = static_cast<int>(free_index.size());
  if (nf == 0) {
    out.covariance_ok = true;
    return out;
  }

  // Information matrix over all blocks, with the target block first.
  std::vector<double*> blocks;
  problem.GetParameterBlocks(&blocks);
  std::stable_partition(blocks.begin(), blocks.end(), [&](double* b) { return b == block; });
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = blocks;
  problem.GetResidualBlocks(&eval.residual_blocks);  // in the order added: time order
  double cost = 0.0;
  ceres::CRSMatrix J;
  std::vector<double> residuals;
  problem.Evaluate(eval, &cost, &residuals, nullptr, &J);
  const int dof = std::max(1, J.num_rows - J.num_cols);
  out.residual_variance_factor =
      options.scale_by_residual_variance ? 2.0 * cost / static_cast<double>(dof) : 1.0;
  Eigen::MatrixXd H = normalMatrix(J);
  // Marginalise the nuisance blocks (Schur complement; they are well determined by design, a
  // pseudo-inverse guards the rare case where they are not).
  Eigen::MatrixXd H_theta = H.topLeftCorner(nf, nf);
  const int nn = J.num_cols - nf;
  if (nn > 0) {
    const Eigen::MatrixXd Hn = H.bottomRightCorner(nn, nn);
    const Eigen::MatrixXd Hc = H.topRightCorner(nf, nn);
    H_theta -= Hc * Hn.completeOrthogonalDecomposition().pseudoInverse() * Hc.transpose();
  }

  Eigen::MatrixXd C_hac;
  if (options.correlated_residuals && J.num_cols > 0) {
    std::vector<int> block_rows{0};
    for (const auto id : eval.residual_blocks) {
      block_rows.push_back(block_rows.back() + problem.GetCostFunctionForResidualBlock(id)->num_residuals());
    }
    C_hac = neweyWestCovariance(J, residuals, block_rows, H, nf, options.max_score_autocorrelation,
                                out.hac_bandwidth_blocks);
  }

  // Rank deficiency in correlation form (units removed).
  std::vector<bool> unexcited(static_cast<std::size_t>(nf), false);
  Eigen::VectorXd scale(nf);
  for (int j = 0; j < nf; ++j) {
    const double d = H_theta(j, j);
    scale[j] = d > 0.0 ? 1.0 / std::sqrt(d) : 0.0;
    if (!(d > 0.0)) {
      unexcited[static_cast<std::size_t>(j)] = true;
      out.parameters[static_cast<std::size_t>(free_index[static_cast<std::size_t>(j)])].note =
          "not excited by this log (no sensitivity)";
    }
  }
  const Eigen::MatrixXd Hs = scale.asDiagonal() * H_theta * scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Hs);
  const double lmax = std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  for (int k = 0; k < nf; ++k) {
    if (eig.eigenvalues()[k] > options.null_eigenvalue_ratio * lmax) continue;
    std::vector<std::string> members;
    for (int j = 0; j < nf; ++j) {
      if (std::abs(eig.eigenvectors()(j, k)) < options.null_component_min || scale[j] == 0.0) {
        continue;
      }
      unexcited[static_cast<std::size_t>(j)] = true;
      members.push_back(names[static_cast<std::size_t>(free_index[static_cast<std::size_t>(j)])]);
    }
    if (members.empty()) continue;
    std::ostringstream s;
    s << "not identifiable from this log: ";
    for (std::size_t m = 0; m < members.size(); ++m) s << (m ? ", " : "") << members[m];
    s << (members.size() > 1 ? " are not separable (rank-deficient combination)"
                             : " is not excited");
    out.warnings.push_back(s.str());
    for (int j = 0; j < nf; ++j) {
      auto& p = out.parameters[static_cast<std::size_t>(free_index[static_cast<std::size_t>(j)])];
      if (unexcited[static_cast<std::size_t>(j)] && p.note.empty()) p.note = s.str();
    }
  }

  // Covariance of the identifiable parameters from ceres::Covariance; the unexcited ones are
  // held constant (conditional covariance) so the rest stay meaningful.
  std::vector<int> kept_layout;
  std::vector<int> constant_layout;
  for (int i = 0; i < n; ++i) {
    if (fixed[static_cast<std::size_t>(i)]) constant_layout.push_back(i);
  }
  for (int j = 0; j < nf; ++j) {
    const int i = free_index[static_cast<std::size_t>(j)];
    if (unexcited[static_cast<std::size_t>(j)]) {
      constant_layout.push_back(i);
    } else {
      kept_layout.push_back(i);
    }
  }
  std::sort(constant_layout.begin(), constant_layout.end());
  if (kept_layout.empty()) return out;
  const bool changed = static_cast<int>(kept_layout.size()) != nf;
  if (changed) problem.SetManifold(block, new ceres::SubsetManifold(n, constant_layout));

  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(copt);
  std::vector<std::pair<const double*, const double*>> pairs{{block, block}};
  const int nk = static_cast<int>(kept_layout.size());
  Eigen::MatrixXd C(nk, nk);
  out.covariance_ok = covariance.Compute(pairs, &problem) &&
                      covariance.GetCovarianceBlockInTangentSpace(block, block, C.data());
  if (!out.covariance_ok) {
    out.warnings.push_back(
        "ceres::Covariance failed (rank-deficient beyond the named parameters); standard "
        "deviations are not reported");
    return out;
  }
  C *= out.residual_variance_factor;
  for (int a = 0; a < nk; ++a) {
    const int i = kept_layout[static_cast<std::size_t>(a)];
    auto& p = out.parameters[static_cast<std::size_t>(i)];
    p.std_dev = std::sqrt(std::max(C(a, a), 0.0));
    if (C_hac.size() > 0) {
      // The target block's tangent column of layout entry i (free entries in layout order).
      const auto column = std::find(free_index.begin(), free_index.end(), i) - free_index.begin();
      p.std_dev_hac = std::sqrt(std::max(C_hac(column, column), 0.0));
    }
  }
  for (int a = 0; a < nk; ++a) {
    for (int b = 0; b < nk; ++b) {
      const double denom = std::sqrt(C(a, a) * C(b, b));
      out.correlation(kept_layout[static_cast<std::size_t>(a)],
                      kept_layout[static_cast<std::size_t>(b)]) = denom > 0 ? C(a, b) / denom : 0;
    }
  }
  for (int a = 0; a < nk; ++a) {
    for (int b = a + 1; b < nk; ++b) {
      const int ia = kept_layout[static_cast<std::size_t>(a)];
      const int ib = kept_layout[static_cast<std::size_t>(b)];
      const double rho = out.correlation(ia, ib);
      if (std::abs(rho) <= options.correlation_limit) continue;
      std::ostringstream s;
      s << "correlation " << rho << " between " << names[static_cast<std::size_t>(ia)]
        << " and " << names[static_cast<std::size_t>(ib)]
        << ": the log does not separate them; their standard deviations are not meaningful";
      out.warnings.push_back(s.str());
      for (int i : {ia, ib}) {
        auto& p = out.parameters[static_cast<std::size_t>(i)];
        if (p.identifiable) p.correlated = true;
        p.identifiable = false;
        if (p.note.empty()) p.note = s.str();
      }
    }
  }
  for (int j = 0; j < nf; ++j) {
    if (unexcited[static_cast<std::size_t>(j)]) {
      auto& p = out.parameters[static_cast<std::size_t>(free_index[static_cast<std::size_t>(j)])];
      p.identifiable = false;
      p.correlated = false;
    }
  }
  return out;
}

}  // namespace flemc
