#include "flemc/planners/allocation_constraints.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <utility>

#include "flemc/model/flat_map_math.hpp"
#include "flemc/planners/forward_dual.hpp"

namespace flemc {

namespace {

using Dual = ForwardDual<kLimitInputs>;

// Brent's method stops when the peak is bracketed to this width (fraction of the segment).
constexpr double kPeakFractionTol = 1e-7;
constexpr int kPeakMaxIterations = 40;

/// A point where the function was already evaluated (e.g. a grid neighbour of the peak).
struct KnownPoint {
  double x = 0.0;
  double f = 0.0;
};

/// Brent's method (parabolic interpolation with golden-section safeguard) for the maximum of f
/// on [a, b] starting from x0 with f(x0) = f_best; returns the arg max, updates f_best. `known`
/// (0 to 2 grid points inside [a, b], not better than x0) seed the parabola, so that the first
/// step is already parabolic instead of golden-section: fewer evaluations, the same stopping
/// rule (bracket narrower than kPeakFractionTol).
template <typename F>
double brentMaximize(F&& f, double a, double b, double x0, double& f_best,
                     std::span<const KnownPoint> known) {
  constexpr double kGolden = 0.3819660112501051;
  double x = x0, w = x0, v = x0;
  double fx = -f_best, fw = fx, fv = fx;  // minimise -f
  double d = 0.0, e = 0.0;
  if (known.size() == 2) {
    // w the better of the two, v the other; e = the bracket so that the parabola is tried.
    const bool first_better = known[0].f >= known[1].f;
    const KnownPoint& better = first_better ? known[0] : known[1];
    const KnownPoint& other = first_better ? known[1] : known[0];
    w = better.x, fw = -better.f, v = other.x, fv = -other.f;
    e = b - a;
  }
  for (int iter = 0; iter < kPeakMaxIterations; ++iter) {
    const double mid = 0.5 * (a + b);
    const double tol1 = kPeakFractionTol, tol2 = 2.0 * tol1;
    if (std::abs(x - mid) <= tol2 - 0.5 * (b - a)) break;
    bool golden = true;
    if (std::abs(e) > tol1) {
      double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double e_old = e;
      e = d;
      if (std::abs(p) < std::abs(0.5 * q * e_old) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = mid > x ? tol1 : -tol1;
        golden = false;
      }
    }
    if (golden) {
      e = x >= mid ? a - x : b - x;
      d = kGolden * e;
    }
    const double u = std::abs(d) >= tol1 ? x + d : x + (d > 0.0 ? tol1 : -tol1);
    const double fu = -f(u);
    if (fu <= fx) {
      (u >= x ? a : b) = x;
      v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw, w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  f_best = -fx;
  return x;
}

/// d^q/dtau^q of sum_m c_m tau^m for a Dim x ncoef column-major block at c.
template <int Dim>
Eigen::Matrix<double, Dim, 1> hornerDerivative(const double* c, int ncoef, int q, double tau) {
  Eigen::Matrix<double, Dim, 1> v = Eigen::Matrix<double, Dim, 1>::Zero();
  for (int m = ncoef - 1; m >= q; --m) {
    const double f = fallingFactorial(m, q);
    for (int d = 0; d < Dim; ++d) v[d] = v[d] * tau + f * c[m * Dim + d];
  }
  return v;
}

/// Coefficient sensitivities dc_j/dT_l (Dim x 2k per (j, l)) of one minimum-derivative solve, for
/// |j - l| <= band: out holds, per segment j, `stride` blocks for l = max(0, j - band) onwards.
template <int Dim>
void coefficientSensitivities(const MinDerivativeProblem<Dim>& problem,
                              const MinDerivativeSolution<Dim>& solution, MinDerivativeWorkspace& ws,
                              int band, int stride, Eigen::Matrix<double, Dim, Eigen::Dynamic>& sens,
                              std::vector<double>& out) {
  const int n = problem.numSegments();
  const int k = problem.order;
  const int block = Dim * 2 * k;
  out.resize(static_cast<std::size_t>(n) * stride * block);
  Eigen::Matrix<double, Dim, Eigen::Dynamic> end(Dim, k);
  for (int l = 0; l < n; ++l) {
    int first = 0;  // waypoint of sens's first column block
    minDerivativeDurationSensitivityWindow(problem, solution, ws, l, band, sens, first);
    for (int j = std::max(0, l - band); j <= std::min(n - 1, l + band); ++j) {
      end = sens.middleCols(static_cast<Eigen::Index>(j + 1 - first) * k, k);
      if (j == l) {
        // Moving the end of segment j at fixed end-point data: the end derivatives of dp/dT are
        // -p^(m+1)(T_j), its start derivatives zero.
        for (int m = 0; m < k; ++m) {
          end.col(m) -= solution.polynomial.evaluateLocal(j, problem.durations_s[j], m + 1);
        }
      }
      const int column = l - std::max(0, j - band);
      Eigen::Map<Eigen::Matrix<double, Dim, Eigen::Dynamic>> dc(
          out.data() + (static_cast<std::size_t>(j) * stride + column) * block, Dim, 2 * k);
      hermiteCoefficients<Dim>(k, problem.durations_s[j],
                               sens.middleCols(static_cast<Eigen::Index>(j - first) * k, k), end, dc);
    }
  }
}

template <typename S>
DomainStatus limitValuesT(const Eigen::Matrix<S, kLimitInputs, 1>& x, double mass_kg, const Mat3& J,
                          const Mat3& J_inv, YawMode mode, const FollowVelocityOptions& follow,
                          std::array<S, kNumLimits>& g) {
  FlatOutputsT<S> y;
  y.v_W = x.template segment<3>(0);
  y.a_W = x.template segment<3>(3);
  y.jerk_W = x.template segment<3>(6);
  y.snap_W = x.template segment<3>(9);
  const TimeJet<S> source{x[12], x[13], x[14]};
  const TimeJet<S> psi = mode == YawMode::kFollowVelocity ? followVelocityPsi(y, source, follow) : source;
  y.psi = psi.v;
  y.psi_rate = psi.d1;
  y.psi_acc = psi.d2;
  // The limits read no Euler angle: the map without them (two atan2 fewer, the same values).
  const FlatMapPartsT<S> parts =
      flatMapMath<S, false>(y, S(mass_kg), J.cast<S>(), J_inv.cast<S>());
  g = limitValues<S>(parts, y.v_W, y.a_W);
  return DomainStatus::kInside;
}

/// The limits of the stages up to `stage` (the others are left as they are), with limitValues'
/// expressions on the same intermediate results, so that each value is the same as the whole map's.
template <typename S>
void stageLimitValuesT(const Eigen::Matrix<S, kLimitInputs, 1>& x, LimitStage stage, double mass_kg,
                       const Mat3& J, const Mat3& J_inv, YawMode mode, const FollowVelocityOptions& follow,
                       std::array<S, kNumLimits>& g) {
  if (stage == LimitStage::kInput) {
    limitValuesT<S>(x, mass_kg, J, J_inv, mode, follow, g);
    return;
  }
  FlatOutputsT<S> y;
  y.v_W = x.template segment<3>(0);
  y.a_W = x.template segment<3>(3);
  const ThrustVectorT<S> thrust = thrustVectorMath<S>(y.a_W);
  g[static_cast<int>(LimitId::kZeta)] = thrust.zeta;
  g[static_cast<int>(LimitId::kTilt)] = (thrust.t_W / thrust.zeta).eval()[2];  // flatAttitudeMath's n_W
  g[static_cast<int>(LimitId::kVelocity)] = y.v_W.squaredNorm();
  g[static_cast<int>(LimitId::kAcceleration)] = y.a_W.squaredNorm();
  if (stage == LimitStage::kThrust) return;
  y.jerk_W = x.template segment<3>(6);
  y.snap_W = x.template segment<3>(9);
  const TimeJet<S> source{x[12], x[13], x[14]};
  const TimeJet<S> psi = mode == YawMode::kFollowVelocity ? followVelocityPsi(y, source, follow) : source;
  const FlatAttitudeT<S> att = flatAttitudeMath<S, false>(thrust, y.jerk_W, psi.v, psi.d1);
  g[static_cast<int>(LimitId::kBodyRateXy)] = att.w_B[0] * att.w_B[0] + att.w_B[1] * att.w_B[1];
  g[static_cast<int>(LimitId::kBodyRateZ)] = att.w_B[2];
}

/// Whether limit c is computed at this stage.
bool inStage(int c, LimitStage stage) { return limitStage(static_cast<LimitId>(c)) <= stage; }

}  // namespace

LimitStage limitStage(LimitId limit) {
  switch (limit) {
    case LimitId::kZeta:
    case LimitId::kTilt:
    case LimitId::kVelocity:
    case LimitId::kAcceleration: return LimitStage::kThrust;
    case LimitId::kBodyRateXy:
    case LimitId::kBodyRateZ: return LimitStage::kAttitude;
    default: return LimitStage::kInput;
  }
}

std::vector<SamplePoint> uniformSamplePoints(int num_segments, int per_segment) {
  std::vector<SamplePoint> points;
  points.reserve(static_cast<std::size_t>(num_segments) * per_segment + 1);
  for (int j = 0; j < num_segments; ++j) {
    for (int i = 0; i < per_segment; ++i) points.push_back({j, static_cast<double>(i) / per_segment});
  }
  points.push_back({num_segments - 1, 1.0});
  return points;
}

LimitFunctions::LimitFunctions(const Vehicle& vehicle, const DynamicLimits& limits, YawMode yaw_mode,
                               const FollowVelocityOptions& follow)
    : mass_kg_(vehicle.mass_kg),
      J_(vehicle.inertia_kgm2),
      J_inv_(vehicle.inertia_kgm2.inverse()),
      bounds_(LimitBounds::fromLimits(limits)),
      yaw_mode_(yaw_mode),
      follow_(follow) {}

DomainStatus LimitFunctions::evaluate(const LimitInputs& x, std::array<double, kNumLimits>& g,
                                      Eigen::Matrix<double, kNumLimits, kLimitInputs>* dg_dx,
                                      LimitStage stage) const {
  // The thrust stage reads v and a only; the others everything (follow_velocity's psi: all).
  if (!(stage == LimitStage::kThrust ? x.head<6>().allFinite() : x.allFinite())) return DomainStatus::kNonFinite;
  const DomainStatus status = checkThrustVector(thrustVectorMath<double>(x.segment<3>(3)));
  if (status != DomainStatus::kInside) return status;
  g.fill(0.0);
  if (dg_dx == nullptr) {
    stageLimitValuesT<double>(x, stage, mass_kg_, J_, J_inv_, yaw_mode_, follow_, g);
  } else {
    dg_dx->setZero();
    Eigen::Matrix<Dual, kLimitInputs, 1> xd;
    for (int i = 0; i < kLimitInputs; ++i) xd[i] = Dual::variable(x[i], i);
    std::array<Dual, kNumLimits> gd;
    stageLimitValuesT<Dual>(xd, stage, mass_kg_, J_, J_inv_, yaw_mode_, follow_, gd);
    for (int c = 0; c < kNumLimits; ++c) {
      if (!inStage(c, stage)) continue;
      g[c] = gd[c].v;
      for (int i = 0; i < kLimitInputs; ++i) (*dg_dx)(c, i) = gd[c].d[i];
    }
  }
  for (int c = 0; c < kNumLimits; ++c) {
    if (!inStage(c, stage)) continue;
    const double inv = 1.0 / bounds_.scale[c];
    g[c] *= inv;
    if (dg_dx != nullptr) dg_dx->row(c) *= inv;
    if (!std::isfinite(g[c])) return DomainStatus::kNonFinite;
  }
  return DomainStatus::kInside;
}

DomainStatus LimitFunctions::evaluateOne(const LimitInputs& x, LimitId limit, double& g) const {
  std::array<double, kNumLimits> all;
  const DomainStatus status = evaluate(x, all, nullptr, limitStage(limit));
  g = all[static_cast<int>(limit)];
  return status;
}

AllocationConstraints::AllocationConstraints(const Vehicle& vehicle, const DynamicLimits& limits,
                                             const PlanProblem& problem, int grid_per_segment)
    : functions_(vehicle, limits, problem.yaw_mode, problem.follow),
      grid_per_segment_((std::max(grid_per_segment, 1) + kPeakWindows - 1) / kPeakWindows * kPeakWindows) {
  num_segments_ = problem.numSegments();
  const LimitBounds& b = functions_.bounds();
  for (int j = 0; j < problem.numSegments(); ++j) {
    for (int w = 0; w < kPeakWindows; ++w) {
      for (int c = 0; c < kNumLimits; ++c) {
        if (std::isfinite(b.upper[c])) all_rows_.push_back({j, w, static_cast<LimitId>(c), true});
        if (std::isfinite(b.lower[c])) all_rows_.push_back({j, w, static_cast<LimitId>(c), false});
      }
    }
  }
  setRows(all_rows_);
}

void AllocationConstraints::setRows(std::vector<PeakRow> rows) {
  assert(std::is_sorted(rows.begin(), rows.end(),
                        [](const PeakRow& a, const PeakRow& b) { return a.segment < b.segment; }));
  rows_ = std::move(rows);
  peak_fraction_.assign(rows_.size(), 0.0);
}

double AllocationConstraints::rowBound(int i) const {
  const PeakRow& r = row(i);
  const int c = static_cast<int>(r.limit);
  return r.is_max ? bounds().upper[c] : bounds().lower[c];
}

double AllocationConstraints::rowCloseness(int i, double v) const {
  const int c = static_cast<int>(row(i).limit);
  const double h = bounds().hover[c];
  const double span = rowBound(i) - h;  // signed: positive for a max row above hover
  return span != 0.0 ? (v - h) / span : 0.0;
}

double AllocationConstraints::rowViolation(int i, double v) const {
  return row(i).is_max ? v - rowBound(i) : rowBound(i) - v;
}

bool AllocationConstraints::violatesARow(const Eigen::VectorXd& g) const {
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    if (rowViolation(static_cast<int>(i), g[i]) > 0.0) return true;
  }
  return false;
}

void AllocationConstraints::prepare(TrajectoryBuilder& builder) {
  num_segments_ = builder.numSegments();
  const int stride = jacobianStride();
  coefficientSensitivities<3>(builder.positionProblem(), builder.positionSolution(),
                              builder.positionWorkspace(), effectiveBand(), stride, sens3_, position_dc_);
  if (builder.yawIsSolved()) {
    coefficientSensitivities<1>(builder.yawProblem(), builder.yawSolution(), builder.yawWorkspace(),
                                effectiveBand(), stride, sens1_, yaw_dc_);
  }
}

void AllocationConstraints::sampleInputsBand(const TrajectoryBuilder& builder, const SamplePoint& p,
                                             LimitInputs& x,
                                             Eigen::Matrix<double, kLimitInputs, Eigen::Dynamic>* dx_dT) const {
  const int j = p.segment;
  const double T = builder.positionProblem().durations_s[j];
  const double tau = p.fraction * T;
  const PiecewisePolynomial<3>& pos = builder.positionSolution().polynomial;
  Vec3 position_orders[4];  // v, a, jerk, snap
  pos.evaluateLocalOrders(j, tau, 1, position_orders);
  for (int q = 0; q < 4; ++q) x.segment<3>(3 * q) = position_orders[q];
  const bool yaw_solved = builder.yawIsSolved();
  if (yaw_solved) {
    Eigen::Matrix<double, 1, 1> yaw_orders[3];  // psi, its rate and acceleration
    builder.yawSolution().polynomial.evaluateLocalOrders(j, tau, 0, yaw_orders);
    for (int q = 0; q < 3; ++q) x[12 + q] = yaw_orders[q][0];
  } else {
    x.segment<3>(12) << builder.problem().yaw_rad, 0.0, 0.0;
  }
  if (dx_dT == nullptr) return;
  assert(num_segments_ == builder.numSegments());
  const auto [first, count] = jacobianColumns(j);
  dx_dT->resize(kLimitInputs, count);
  const int kp = builder.positionProblem().order;
  const int ky = builder.yawProblem().order;
  const std::size_t stride = static_cast<std::size_t>(jacobianStride());
  for (int c = 0; c < count; ++c) {
    const int l = first + c;
    const double* dc = position_dc_.data() + (static_cast<std::size_t>(j) * stride + c) * 3 * 2 * kp;
    for (int q = 1; q <= 4; ++q) {
      Eigen::Vector3d d = hornerDerivative<3>(dc, 2 * kp, q, tau);
      if (l == j) d += p.fraction * pos.evaluateLocal(j, tau, q + 1);  // the sample moves with T_j
      dx_dT->block<3, 1>(3 * (q - 1), c) = d;
    }
    if (yaw_solved) {
      const double* dy = yaw_dc_.data() + (static_cast<std::size_t>(j) * stride + c) * 2 * ky;
      for (int q = 0; q < 3; ++q) {
        double d = hornerDerivative<1>(dy, 2 * ky, q, tau)[0];
        if (l == j) d += p.fraction * builder.yawSolution().polynomial.evaluateLocal(j, tau, q + 1)[0];
        (*dx_dT)(12 + q, c) = d;
      }
    } else {
      dx_dT->block<3, 1>(12, c).setZero();
    }
  }
}

void AllocationConstraints::sampleInputs(const TrajectoryBuilder& builder, const SamplePoint& p,
                                         LimitInputs& x,
                                         Eigen::Matrix<double, kLimitInputs, Eigen::Dynamic>* dx_dT) const {
  if (dx_dT == nullptr) {
    sampleInputsBand(builder, p, x, nullptr);
    return;
  }
  Eigen::Matrix<double, kLimitInputs, Eigen::Dynamic> band;
  sampleInputsBand(builder, p, x, &band);
  const auto [first, count] = jacobianColumns(p.segment);
  dx_dT->setZero(kLimitInputs, builder.numSegments());
  dx_dT->middleCols(first, count) = band;
}

bool AllocationConstraints::evaluatePointLimit(const TrajectoryBuilder& builder, const SamplePoint& p,
                                               LimitId limit, double& g) const {
  LimitInputs x;
  if (limitStage(limit) == LimitStage::kThrust) {
    // v and a only; the rest stays unread.
    const int j = p.segment;
    const double tau = p.fraction * builder.positionProblem().durations_s[j];
    Vec3 orders[2];
    builder.positionSolution().polynomial.evaluateLocalOrders(j, tau, 1, orders);
    x.segment<3>(0) = orders[0];
    x.segment<3>(3) = orders[1];
  } else {
    sampleInputs(builder, p, x, nullptr);
  }
  return functions_.evaluateOne(x, limit, g) == DomainStatus::kInside;
}

bool AllocationConstraints::evaluatePointBand(const TrajectoryBuilder& builder, const SamplePoint& p,
                                              std::array<double, kNumLimits>& g,
                                              Eigen::Matrix<double, kNumLimits, Eigen::Dynamic>& dg_dT,
                                              LimitStage stage) const {
  LimitInputs x;
  Eigen::Matrix<double, kLimitInputs, Eigen::Dynamic> dx_dT;
  Eigen::Matrix<double, kNumLimits, kLimitInputs> dg_dx;
  sampleInputsBand(builder, p, x, &dx_dT);
  if (functions_.evaluate(x, g, &dg_dx, stage) != DomainStatus::kInside) return false;
  // Coefficient-wise product: a 13 x 15 times 15 x N product is too small for the blocked GEMM.
  dg_dT.resize(kNumLimits, dx_dT.cols());
  dg_dT.noalias() = dg_dx.lazyProduct(dx_dT);
  return true;
}

bool AllocationConstraints::evaluatePoint(const TrajectoryBuilder& builder, const SamplePoint& p,
                                          std::array<double, kNumLimits>& g, Eigen::MatrixXd* dg_dT,
                                          LimitStage stage) const {
  if (dg_dT == nullptr) {
    LimitInputs x;
    sampleInputs(builder, p, x, nullptr);
    return functions_.evaluate(x, g, nullptr, stage) == DomainStatus::kInside;
  }
  Eigen::Matrix<double, kNumLimits, Eigen::Dynamic> band;
  if (!evaluatePointBand(builder, p, g, band, stage)) return false;
  const auto [first, count] = jacobianColumns(p.segment);
  dg_dT->setZero(kNumLimits, builder.numSegments());
  dg_dT->middleCols(first, count) = band;
  return true;
}

bool AllocationConstraints::evaluate(TrajectoryBuilder& builder, Eigen::VectorXd& g, Eigen::MatrixXd* dg_dT) {
  if (!peakValues(builder, g)) return false;
  return dg_dT == nullptr || peakJacobian(builder, *dg_dT);
}

bool AllocationConstraints::peakValues(const TrajectoryBuilder& builder, Eigen::VectorXd& g) {
  const int n = builder.numSegments();
  const int m = grid_per_segment_;
  g.resize(numConstraints());
  Eigen::Matrix<double, Eigen::Dynamic, kNumLimits> grid(m + 1, kNumLimits);
  std::array<double, kNumLimits> gp;
  bool ok = true;
  std::size_t r = 0;
  for (int j = 0; j < n; ++j) {
    if (r >= rows_.size() || rows_[r].segment != j) continue;  // no rows on this segment
    // The grid goes as far into the flat map as this segment's rows need.
    LimitStage stage = LimitStage::kThrust;
    for (std::size_t q = r; q < rows_.size() && rows_[q].segment == j; ++q) {
      stage = std::max(stage, limitStage(rows_[q].limit));
    }
    for (int i = 0; i <= m; ++i) {
      if (!evaluatePoint(builder, {j, static_cast<double>(i) / m}, gp, nullptr, stage)) return false;
      for (int c = 0; c < kNumLimits; ++c) grid(i, c) = gp[c];
    }
    for (; r < rows_.size() && rows_[r].segment == j; ++r) {
      const int c = static_cast<int>(rows_[r].limit);
      const double sign = rows_[r].is_max ? 1.0 : -1.0;
      const int per_window = m / kPeakWindows;
      const Eigen::Index w_lo = static_cast<Eigen::Index>(rows_[r].window) * per_window;
      const Eigen::Index w_hi = w_lo + per_window;
      Eigen::Index best = 0;
      (sign * grid.col(c).segment(w_lo, per_window + 1)).maxCoeff(&best);
      best += w_lo;
      double value = grid(best, c);
      double where = static_cast<double>(best) / m;
      if (rowCloseness(static_cast<int>(r), value) >= refine_closeness_) {
        const auto f = [&](double sigma) {
          double gs = 0.0;
          if (!evaluatePointLimit(builder, {j, sigma}, rows_[r].limit, gs)) {
            ok = false;
            return -std::numeric_limits<double>::infinity();
          }
          return sign * gs;
        };
        const double lo = static_cast<double>(std::max<Eigen::Index>(best - 1, w_lo)) / m;
        const double hi = static_cast<double>(std::min<Eigen::Index>(best + 1, w_hi)) / m;
        double f_best = sign * value;
        KnownPoint known[2];
        const bool interior = best - 1 >= w_lo && best + 1 <= w_hi;
        if (interior) {
          known[0] = {static_cast<double>(best - 1) / m, sign * grid(best - 1, c)};
          known[1] = {static_cast<double>(best + 1) / m, sign * grid(best + 1, c)};
        }
        const double x = brentMaximize(f, lo, hi, where, f_best,
                                       std::span<const KnownPoint>(known, interior ? 2 : 0));
        if (!ok) return false;
        if (f_best > sign * value) {
          value = sign * f_best;
          where = x;
        }
      }
      g[static_cast<Eigen::Index>(r)] = value;
      peak_fraction_[r] = where;
    }
  }
  return true;
}

template <class Include, class Use>
bool AllocationConstraints::forEachPeakJacobianRow(TrajectoryBuilder& builder, Include include,
                                                   Use use) {
  prepare(builder);
  std::array<double, kNumLimits> gp;
  Eigen::Matrix<double, kNumLimits, Eigen::Dynamic> point_jac;
  std::size_t r = 0;
  while (r < rows_.size()) {
    const int j = rows_[r].segment;
    const std::size_t first = r;
    while (r < rows_.size() && rows_[r].segment == j) ++r;
    // One dual evaluation per distinct peak location of this segment's included rows.
    for (std::size_t a = first; a < r; ++a) {
      if (!include(a)) continue;
      const auto shares_peak = [&](std::size_t q) {
        return include(q) && peak_fraction_[q] == peak_fraction_[a];
      };
      bool done = false;
      for (std::size_t q = first; q < a; ++q) done = done || shares_peak(q);
      if (done) continue;
      // The dual evaluation goes as far into the flat map as the rows there need.
      LimitStage stage = LimitStage::kThrust;
      for (std::size_t q = a; q < r; ++q) {
        if (shares_peak(q)) stage = std::max(stage, limitStage(rows_[q].limit));
      }
      if (!evaluatePointBand(builder, {j, peak_fraction_[a]}, gp, point_jac, stage)) return false;
      for (std::size_t q = a; q < r; ++q) {
        if (shares_peak(q)) use(q, point_jac.row(static_cast<int>(rows_[q].limit)));
      }
    }
  }
  return true;
}

bool AllocationConstraints::peakJacobian(TrajectoryBuilder& builder, Eigen::MatrixXd& dg_dT) {
  dg_dT.setZero(numConstraints(), builder.numSegments());
  return forEachPeakJacobianRow(
      builder, [](std::size_t) { return true; },
      [&](std::size_t q, const auto& jacobian_row) {
        const auto [first, count] = jacobianColumns(rows_[q].segment);
        dg_dT.row(static_cast<Eigen::Index>(q)).segment(first, count) = jacobian_row;
      });
}

int AllocationConstraints::jacobianNonZeros() const {
  int nnz = 0;
  for (const PeakRow& r : rows_) nnz += jacobianColumns(r.segment).second;
  return nnz;
}

bool AllocationConstraints::peakJacobianBand(TrajectoryBuilder& builder, std::vector<double>& values) {
  values.resize(static_cast<std::size_t>(jacobianNonZeros()));
  // Offsets of each row's band in `values` (rows in order, each its segment's columns).
  std::vector<std::size_t> offset(rows_.size() + 1, 0);
  for (std::size_t q = 0; q < rows_.size(); ++q) {
    offset[q + 1] = offset[q] + static_cast<std::size_t>(jacobianColumns(rows_[q].segment).second);
  }
  return forEachPeakJacobianRow(
      builder, [](std::size_t) { return true; },
      [&](std::size_t q, const auto& jacobian_row) {
        for (Eigen::Index c = 0; c < jacobian_row.size(); ++c) {
          values[offset[q] + static_cast<std::size_t>(c)] = jacobian_row[c];
        }
      });
}

std::pair<int, int> AllocationConstraints::jacobianColumns(int segment) const {
  const int band = effectiveBand();
  const int first = std::max(0, segment - band);
  const int last = std::min(num_segments_ - 1, segment + band);
  return {first, last - first + 1};
}

int AllocationConstraints::jacobianStride() const { return std::min(num_segments_, 2 * effectiveBand() + 1); }

int AllocationConstraints::effectiveBand() const { return jacobianIsBanded() ? band_ : num_segments_; }

void AllocationConstraints::setPeakRefineCloseness(double closeness) {
  if (!(closeness >= 0.0 && closeness <= 1.0)) {
    throw std::invalid_argument("peak refinement closeness must be in [0, 1]");
  }
  refine_closeness_ = closeness;
}

void AllocationConstraints::setJacobianBand(int half_width_segments) {
  if (half_width_segments < 0) throw std::invalid_argument("Jacobian band half-width must be >= 0");
  band_ = half_width_segments;
}

namespace {

/// Carries weights on one segment's polynomial coefficients (Dim x 2k, ascending powers) back to
/// its end-point derivatives through the Hermite map, which is linear in them: accumulates the
/// start-side weights into waypoint j's columns and the end-side ones into waypoint j+1's of
/// `waypoint_weights` (Dim x k(N+1)). Returns the weights on the end-side derivatives (Dim x k),
/// which the caller also needs for the explicit dependence on T_j.
template <int Dim>
Eigen::Matrix<double, Dim, Eigen::Dynamic> hermiteAdjoint(
    int order, double duration_s, int j, const Eigen::Matrix<double, Dim, Eigen::Dynamic>& coefficient_weights,
    Eigen::Matrix<double, Dim, Eigen::Dynamic>& waypoint_weights) {
  const int k = order;
  Eigen::Matrix<double, 1, Eigen::Dynamic> start = Eigen::RowVectorXd::Zero(k), end = start;
  Eigen::Matrix<double, 1, Eigen::Dynamic> basis(1, 2 * k);
  Eigen::Matrix<double, Dim, Eigen::Dynamic> end_weights(Dim, k);
  for (int side = 0; side < 2; ++side) {
    for (int m = 0; m < k; ++m) {
      (side == 0 ? start : end)[m] = 1.0;
      hermiteCoefficients<1>(k, duration_s, start, end, basis);
      (side == 0 ? start : end)[m] = 0.0;
      const Eigen::Matrix<double, Dim, 1> w = coefficient_weights * basis.transpose();
      waypoint_weights.col(static_cast<Eigen::Index>(j + side) * k + m) += w;
      if (side == 1) end_weights.col(m) = w;
    }
  }
  return end_weights;
}

/// Weights on a segment's coefficients from weights on the derivatives of orders q0.. of its
/// polynomial at local time tau (d^q/dtau^q of sum_m c_m tau^m).
template <int Dim>
void addDerivativeWeights(const Eigen::Matrix<double, Dim, 1>& weight, int q, double tau,
                          Eigen::Matrix<double, Dim, Eigen::Dynamic>& coefficient_weights) {
  double tau_pow = 1.0;
  for (int m = q; m < coefficient_weights.cols(); ++m) {
    coefficient_weights.col(m) += fallingFactorial(m, q) * tau_pow * weight;
    tau_pow *= tau;
  }
}

}  // namespace

bool AllocationConstraints::peakJacobianTransposeTimes(TrajectoryBuilder& builder, const Eigen::VectorXd& w,
                                                       Eigen::VectorXd& wT_dg_dT) {
  // Reverse mode, O(N): every weighted row's gradient w.r.t. the inputs at its peak is carried
  // to its segment's coefficients, through the Hermite map to the end-point derivatives (plus the
  // explicit dependence on T_j), and from there to every duration by one adjoint solve of the
  // banded system. The forward Jacobian (peakJacobian) needs every dc/dT, O(N^2).
  assert(w.size() == numConstraints());
  const int n = builder.numSegments();
  wT_dg_dT.setZero(n);
  if ((w.array() == 0.0).all()) return true;
  const bool yaw_solved = builder.yawIsSolved();
  const int kp = builder.positionProblem().order;
  const int ky = builder.yawProblem().order;
  const PiecewisePolynomial<3>& pos = builder.positionSolution().polynomial;
  Eigen::Matrix3Xd position_weights = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(kp) * (n + 1));
  Eigen::Matrix<double, 1, Eigen::Dynamic> yaw_weights =
      Eigen::RowVectorXd::Zero(static_cast<Eigen::Index>(ky) * (n + 1));
  Eigen::Matrix3Xd position_coefficient_weights(3, 2 * kp);
  Eigen::Matrix<double, 1, Eigen::Dynamic> yaw_coefficient_weights(1, 2 * ky);
  std::array<double, kNumLimits> g;
  Eigen::Matrix<double, kNumLimits, kLimitInputs> dg_dx;
  std::size_t r = 0;
  while (r < rows_.size()) {
    const int j = rows_[r].segment;
    const double T = builder.positionProblem().durations_s[j];
    position_coefficient_weights.setZero();
    yaw_coefficient_weights.setZero();
    bool any = false;
    for (; r < rows_.size() && rows_[r].segment == j; ++r) {
      const double weight = w[static_cast<Eigen::Index>(r)];
      if (weight == 0.0) continue;
      any = true;
      const double fraction = peak_fraction_[r];
      const double tau = fraction * T;
      LimitInputs x;
      sampleInputs(builder, {j, fraction}, x, nullptr);
      if (functions_.evaluate(x, g, &dg_dx, limitStage(rows_[r].limit)) != DomainStatus::kInside) {
        return false;
      }
      const Eigen::Matrix<double, 1, kLimitInputs> dg = weight * dg_dx.row(static_cast<int>(rows_[r].limit));
      for (int q = 1; q <= 4; ++q) {  // v, a, jerk, snap
        const Eigen::Vector3d wq = dg.segment<3>(3 * (q - 1)).transpose();
        addDerivativeWeights<3>(wq, q, tau, position_coefficient_weights);
        wT_dg_dT[j] += fraction * wq.dot(pos.evaluateLocal(j, tau, q + 1));  // the sample moves with T_j
      }
      if (yaw_solved) {
        const PiecewisePolynomial<1>& yaw = builder.yawSolution().polynomial;
        for (int q = 0; q < 3; ++q) {  // psi, its rate and acceleration
          const Eigen::Matrix<double, 1, 1> wq(dg[12 + q]);
          addDerivativeWeights<1>(wq, q, tau, yaw_coefficient_weights);
          wT_dg_dT[j] += fraction * dg[12 + q] * yaw.evaluateLocal(j, tau, q + 1)[0];
        }
      }
    }
    if (!any) continue;
    // Moving the end of segment j at fixed end-point data: the end derivatives of dp/dT_j are
    // -p^(m+1)(T_j), its start derivatives zero (as in coefficientSensitivities).
    const Eigen::Matrix3Xd end_weights =
        hermiteAdjoint<3>(kp, T, j, position_coefficient_weights, position_weights);
    for (int m = 0; m < kp; ++m) wT_dg_dT[j] -= end_weights.col(m).dot(pos.evaluateLocal(j, T, m + 1));
    if (yaw_solved) {
      const PiecewisePolynomial<1>& yaw = builder.yawSolution().polynomial;
      const Eigen::Matrix<double, 1, Eigen::Dynamic> yaw_end =
          hermiteAdjoint<1>(ky, T, j, yaw_coefficient_weights, yaw_weights);
      for (int m = 0; m < ky; ++m) wT_dg_dT[j] -= yaw_end[m] * yaw.evaluateLocal(j, T, m + 1)[0];
    }
  }
  Eigen::VectorXd through_solve;
  minDerivativeDurationGradient(builder.positionProblem(), builder.positionSolution(),
                                builder.positionWorkspace(), position_weights, through_solve);
  wT_dg_dT += through_solve;
  if (yaw_solved) {
    minDerivativeDurationGradient(builder.yawProblem(), builder.yawSolution(), builder.yawWorkspace(),
                                  yaw_weights, through_solve);
    wT_dg_dT += through_solve;
  }
  return true;
}

}  // namespace flemc
