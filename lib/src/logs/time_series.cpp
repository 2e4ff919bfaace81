#include "flemc/logs/time_series.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace flemc {
namespace {

// Index i of the interval [t[i], t[i+1]) holding tq, advanced monotonically from `from`.
std::size_t advance(std::span<const double> t, double tq, std::size_t from) {
  std::size_t i = from;
  while (i + 1 < t.size() && t[i + 1] <= tq) ++i;
  return i;
}

void checkInputs(std::span<const double> t_src, Eigen::Index rows, const char* what) {
  if (t_src.empty() || static_cast<Eigen::Index>(t_src.size()) != rows)
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(t_src.size()) +
                                " times for " + std::to_string(rows) + " samples");
}

}  // namespace

double medianSpacing(std::span<const double> t_s) {
  if (t_s.size() < 2) return 0.0;
  std::vector<double> dt(t_s.size() - 1);
  for (std::size_t i = 1; i < t_s.size(); ++i) dt[i - 1] = t_s[i] - t_s[i - 1];
  auto mid = dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2);
  std::nth_element(dt.begin(), mid, dt.end());
  return *mid;
}

GapReport findGaps(std::string signal, std::span<const double> t_s, double gap_factor) {
  if (!(gap_factor > 1.0)) throw std::invalid_argument("findGaps: gap_factor must exceed 1");
  GapReport r;
  r.signal = std::move(signal);
  r.samples = t_s.size();
  r.gap_factor = gap_factor;
  r.nominal_period_s = medianSpacing(t_s);
  if (r.nominal_period_s <= 0.0) return r;
  const double threshold = gap_factor * r.nominal_period_s;
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    const double dt = t_s[i] - t_s[i - 1];
    if (dt <= threshold) continue;
    r.gaps.push_back({t_s[i - 1], dt});
    r.total_gap_s += dt;
    r.longest_gap_s = std::max(r.longest_gap_s, dt);
  }
  return r;
}

std::vector<std::size_t> strictlyIncreasingIndices(std::span<const double> t_s,
                                                   std::size_t* dropped) {
  std::vector<std::size_t> keep;
  keep.reserve(t_s.size());
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!std::isfinite(t_s[i])) continue;
    if (!keep.empty() && !(t_s[i] > t_s[keep.back()])) continue;
    // A lone stamp ahead of its successor, which itself continues the history, is a spike
    // (a corrupted stamp); keeping it would make every later sample look out of order.
    const bool next_continues = i + 1 < t_s.size() && std::isfinite(t_s[i + 1]) &&
                                t_s[i + 1] < t_s[i] &&
                                (keep.empty() || t_s[i + 1] > t_s[keep.back()]);
    if (next_continues) continue;
    keep.push_back(i);
  }
  if (dropped) *dropped = t_s.size() - keep.size();
  return keep;
}

Eigen::MatrixXd interpolateLinear(std::span<const double> t_src, const Eigen::MatrixXd& x,
                                  std::span<const double> t_query) {
  checkInputs(t_src, x.rows(), "interpolateLinear");
  Eigen::MatrixXd out(static_cast<Eigen::Index>(t_query.size()), x.cols());
  std::size_t i = 0;
  for (std::size_t k = 0; k < t_query.size(); ++k) {
    const double tq = t_query[k];
    const auto row = static_cast<Eigen::Index>(k);
    if (tq <= t_src.front()) {
      out.row(row) = x.row(0);
      continue;
    }
    if (tq >= t_src.back()) {
      out.row(row) = x.row(x.rows() - 1);
      continue;
    }
    i = advance(t_src, tq, i);
    const auto a = static_cast<Eigen::Index>(i);
    const double s = (tq - t_src[i]) / (t_src[i + 1] - t_src[i]);
    out.row(row) = (1.0 - s) * x.row(a) + s * x.row(a + 1);
  }
  return out;
}

Eigen::MatrixXd interpolateQuaternionWxyz(std::span<const double> t_src, const Eigen::MatrixXd& q,
                                          std::span<const double> t_query) {
  checkInputs(t_src, q.rows(), "interpolateQuaternionWxyz");
  if (q.cols() != 4) throw std::invalid_argument("interpolateQuaternionWxyz: q needs 4 columns");
  const auto quat = [&q](Eigen::Index r) {
    return Eigen::Quaterniond(q(r, 0), q(r, 1), q(r, 2), q(r, 3)).normalized();
  };
  Eigen::MatrixXd out(static_cast<Eigen::Index>(t_query.size()), 4);
  std::size_t i = 0;
  Eigen::Quaterniond previous(1.0, 0.0, 0.0, 0.0);
  for (std::size_t k = 0; k < t_query.size(); ++k) {
    const double tq = t_query[k];
    Eigen::Quaterniond r;
    if (tq <= t_src.front()) {
      r = quat(0);
    } else if (tq >= t_src.back()) {
      r = quat(q.rows() - 1);
    } else {
      i = advance(t_src, tq, i);
      const double s = (tq - t_src[i]) / (t_src[i + 1] - t_src[i]);
      // Eigen's slerp takes the shorter arc (it flips the sign of the second if needed).
      r = quat(static_cast<Eigen::Index>(i)).slerp(s, quat(static_cast<Eigen::Index>(i) + 1));
    }
    r.normalize();
    // Same hemisphere as the previous output (the first with w >= 0): continuous columns.
    if (r.coeffs().dot(previous.coeffs()) < 0.0) r.coeffs() = -r.coeffs();
    previous = r;
    out.row(static_cast<Eigen::Index>(k)) << r.w(), r.x(), r.y(), r.z();
  }
  return out;
}

Eigen::MatrixXd holdPrevious(std::span<const double> t_src, const Eigen::MatrixXd& x,
                             std::span<const double> t_query) {
  checkInputs(t_src, x.rows(), "holdPrevious");
  Eigen::MatrixXd out(static_cast<Eigen::Index>(t_query.size()), x.cols());
  std::size_t i = 0;
  for (std::size_t k = 0; k < t_query.size(); ++k) {
    i = advance(t_src, t_query[k], i);
    out.row(static_cast<Eigen::Index>(k)) = x.row(static_cast<Eigen::Index>(i));
  }
  return out;
}

std::vector<bool> insideGaps(const GapReport& report, std::span<const double> t_query) {
  std::vector<bool> inside(t_query.size(), false);
  std::size_t g = 0;
  for (std::size_t k = 0; k < t_query.size(); ++k) {
    const double tq = t_query[k];
    while (g < report.gaps.size() &&
           report.gaps[g].start_s + report.gaps[g].duration_s <= tq)
      ++g;
    if (g < report.gaps.size() && tq > report.gaps[g].start_s &&
        tq < report.gaps[g].start_s + report.gaps[g].duration_s)
      inside[k] = true;
  }
  return inside;
}

}  // namespace flemc
