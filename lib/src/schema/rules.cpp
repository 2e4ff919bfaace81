#include "flemc/schema/rules.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <limits>

namespace flemc {

namespace {
// Off-diagonal pairs of a typed symmetric matrix agree to the digits a user types; 1e-9 relative
// accepts a matrix computed in floating point and rejects any typo.
constexpr double kSymmetryRelTolerance = 1e-9;
// Eigenvalues of a semidefinite matrix computed in double may come out at -1e-16 * |D|.
constexpr double kSemidefiniteRelTolerance = 1e-12;

std::string element(int i, int j) {
  return elementKeyPath("", i, j);
}

std::optional<RuleViolation> asymmetry(const Mat3& m) {
  const double scale = m.cwiseAbs().maxCoeff();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < i; ++j) {
      if (std::abs(m(i, j) - m(j, i)) > kSymmetryRelTolerance * scale) {
        return RuleViolation{element(i, j), "must be symmetric: " + element(j, i) + " = " +
                                                formatConfigNumber(m(j, i)) + " but " +
                                                element(i, j) + " = " + formatConfigNumber(m(i, j))};
      }
    }
  }
  return std::nullopt;
}

double smallestEigenvalueOfSymmetricPart(const Mat3& m) {
  const Mat3 sym = 0.5 * m + 0.5 * m.transpose();  // m + m^T would overflow at 1e308
  // Solved on the matrix scaled to unit largest entry: entries near the overflow limit (1e308)
  // would otherwise overflow inside the solver and give NaN.
  const double scale = sym.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return 0.0;
  Eigen::SelfAdjointEigenSolver<Mat3> solver(sym / scale, Eigen::EigenvaluesOnly);
  return scale * solver.eigenvalues().minCoeff();
}
}  // namespace

std::string formatConfigNumber(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  std::string text(buffer, result.ptr);
  // Keep doubles visibly floating point ("2.0", not "2").
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

SourceLocation locateKey(const LocationMap* where, const std::string& path) {
  if (where == nullptr) return {};
  std::string p = path;
  while (true) {
    if (auto it = where->find(p); it != where->end()) return it->second;
    if (p.empty()) return {};
    const auto cut = p.find_last_of(".[");
    p = cut == std::string::npos ? std::string() : p.substr(0, cut);
  }
}

std::string elementKeyPath(std::string_view path, std::size_t i) {
  std::string out(path);
  out.append("[").append(std::to_string(i)).append("]");
  return out;
}

std::string elementKeyPath(std::string_view path, std::size_t i, std::size_t j) {
  return elementKeyPath(elementKeyPath(path, i), j);
}

std::string joinKeyPath(std::string_view parent, std::string_view key) {
  if (key.empty()) return std::string(parent);
  if (parent.empty()) return std::string(key);
  if (key.front() == '[') return std::string(parent) + std::string(key);
  return std::string(parent) + "." + std::string(key);
}

std::optional<RuleViolation> SymmetricPositiveDefinite::violation(const Mat3& m) const {
  if (auto v = asymmetry(m)) return v;
  const double lambda_min = smallestEigenvalueOfSymmetricPart(m);
  if (lambda_min > 0.0) return std::nullopt;
  return RuleViolation{"", "must be positive definite, but its smallest eigenvalue is " +
                               formatConfigNumber(lambda_min)};
}

std::optional<RuleViolation> DissipativeMatrix::violation(const Mat3& m) const {
  const double lambda_min = smallestEigenvalueOfSymmetricPart(m);
  if (lambda_min >= -kSemidefiniteRelTolerance * m.cwiseAbs().maxCoeff()) return std::nullopt;
  return RuleViolation{"", "must have a positive semidefinite symmetric part (drag may not add "
                           "energy), but its smallest eigenvalue is " +
                               formatConfigNumber(lambda_min)};
}

std::string_view CheckContext::blame(std::initializer_list<std::string_view> keys) const {
  const std::string own_file = locateKey(where_, path_).file;
  for (const auto key : keys) {
    const std::string p = joinKeyPath(path_, key);
    if (where_ != nullptr && where_->contains(p) && where_->at(p).file == own_file) return key;
  }
  return *keys.begin();
}

void CheckContext::fail(std::string_view key, const std::string& message) const {
  const std::string p = joinKeyPath(path_, key);
  throw ConfigError(locateKey(where_, p), p, message);
}

}  // namespace flemc
