#pragma once
// The limit constraints of time allocation as functions of the segment durations T, with their
// exact Jacobian: at each sample point (segment j, fraction sigma of T_j) the flat outputs depend
// on T through the optimal end-point derivatives (sensitivity of the block-tridiagonal solve,
// one solve per duration, over the band of segments where it is above round-off-like size: see
// kJacobianBandSegments) and through the sample time sigma T_j; the flat map and the
// follow_velocity yaw are differentiated with ForwardDual. No finite differences anywhere.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "flemc/model/vehicle.hpp"
#include "flemc/planners/feasibility.hpp"
#include "flemc/planners/trajectory_builder.hpp"

namespace flemc {

/// Inputs of the limit functions at a sample: v, a, jerk, snap (world frame), then the yaw
/// polynomial's value, rate and acceleration (psi itself, or the follow_velocity fallback).
inline constexpr int kLimitInputs = 15;
using LimitInputs = Eigen::Matrix<double, kLimitInputs, 1>;

struct SamplePoint {
  int segment = 0;
  double fraction = 0.0;  ///< local time = fraction * T_segment, in [0, 1]
};

/// `per_segment` equally spaced points in every segment (fractions i / per_segment) plus the
/// end point of the last segment.
std::vector<SamplePoint> uniformSamplePoints(int num_segments, int per_segment);

/// How much of the flat map a limit needs: v and a (speed, acceleration, thrust, tilt), the
/// attitude (body rates), or all of it (torques). Ordered: a stage includes the ones before it.
enum class LimitStage { kThrust, kAttitude, kInput };
LimitStage limitStage(LimitId limit);

/// Limit functions (scaled by LimitBounds::scale) at a sample from its inputs, and optionally their
/// gradient. Returns the FL-domain status of the sample (values are only set when kInside).
class LimitFunctions {
 public:
  LimitFunctions(const Vehicle& vehicle, const DynamicLimits& limits, YawMode yaw_mode,
                 const FollowVelocityOptions& follow);
  /// Only the limits of `stage` and the stages before it are computed (the others are 0, their
  /// gradient rows too); each computed value and gradient is the same as with kInput (the same
  /// arithmetic on the same intermediate results).
  DomainStatus evaluate(const LimitInputs& x, std::array<double, kNumLimits>& g,
                        Eigen::Matrix<double, kNumLimits, kLimitInputs>* dg_dx,
                        LimitStage stage = LimitStage::kInput) const;
  /// One limit function (scaled) alone: evaluate() at the limit's stage.
  DomainStatus evaluateOne(const LimitInputs& x, LimitId limit, double& g) const;
  const LimitBounds& bounds() const { return bounds_; }

 private:
  double mass_kg_;
  Mat3 J_;
  Mat3 J_inv_;
  LimitBounds bounds_;
  YawMode yaw_mode_;
  FollowVelocityOptions follow_;
};

/// One constraint row: the maximum (or minimum) of one limit function over one segment.
struct PeakRow {
  int segment = 0;
  int window = 0;      ///< which of the segment's kPeakWindows equal windows
  LimitId limit = LimitId::kZeta;
  bool is_max = true;  ///< max over the window <= upper bound, else min >= lower bound
};

/// Half-width (in segments) of the band of durations whose Jacobian columns a segment's rows
/// keep. A segment's dependence on the duration of a segment d segments away decays like ~0.55^d
/// on minimum-snap plans (the end-point derivatives' sensitivity on random walks with durations
/// 0.3-3 s, 0.02-20 s and all 1 s: 1e-10 of the largest entry at d = 38). On the peak rows of
/// the 120-segment walks of BandedJacobianIsTheWholeOneWhereItIsAboveTheBandTolerance the entries
/// outside a band of 32 are at most 1e-6 of the row's largest (the test records each case's
/// worst; a band of 24 left 2.6e-5 there). The constraint values stay exact; a Jacobian error of this size only bends ipopt's
/// path, not its optimum beyond its tolerance (1e-6 on the total time). Each KKT solve costs
/// ~ band^2 per segment. Plans of up to 2 * 32 + 1 segments keep every column.
inline constexpr int kJacobianBandSegments = 32;
/// Bound on the entries outside the band relative to the row's largest (10x the worst measured).
inline constexpr double kJacobianBandTolerance = 1e-5;

/// Default of setPeakRefineCloseness: rows at least this close to their bound (0 at hover, 1 on
/// it) get their exact peak; rows farther away cannot be active at a solver's next steps.
inline constexpr double kPeakRefineCloseness = 0.25;

/// Windows per segment: each row constrains the extreme over one window, so that two separate
/// peaks of one segment are two smooth constraints rather than one max that jumps between them.
inline constexpr int kPeakWindows = 4;

/// The limit constraints of a plan as "peak" rows: for every window of every segment and every
/// bounded side of every limit, the extreme value over the window, found on a grid (at least
/// `grid_per_segment` intervals per segment, rounded up to a multiple of kPeakWindows) and, for
/// rows near their bound, refined by Brent's method to the exact peak. By
/// Danskin's theorem the gradient of a peak w.r.t. T is the partial derivative at the peak
/// (sigma* fixed), so each row needs one dual evaluation. Constraining the continuous peak makes
/// the dense check hold by construction.
class AllocationConstraints {
 public:
  AllocationConstraints(const Vehicle& vehicle, const DynamicLimits& limits,
                        const PlanProblem& problem, int grid_per_segment);

  int numConstraints() const { return static_cast<int>(rows_.size()); }
  /// Restricts the constraint set to these rows (sorted by segment), e.g. those near their bound.
  void setRows(std::vector<PeakRow> rows);
  /// Every row: each bounded side of each limit on each segment, sorted by segment.
  const std::vector<PeakRow>& allRows() const { return all_rows_; }
  const PeakRow& row(int i) const { return rows_[static_cast<std::size_t>(i)]; }
  /// Scaled bound of a row (upper for a max row, lower for a min row).
  double rowBound(int i) const;
  /// Scaled violation of row i at value v (<= 0 when satisfied).
  double rowViolation(int i, double v) const;
  /// Whether any row breaks its bound (rowViolation > 0) at the values g (one per row).
  bool violatesARow(const Eigen::VectorXd& g) const;
  /// Closeness of row i's value v to its bound: 0 at hover, 1 on the bound.
  double rowCloseness(int i, double v) const;
  const LimitBounds& bounds() const { return functions_.bounds(); }
  /// Fraction of the segment where each row's extreme lies (after evaluate()).
  const std::vector<double>& peakFractions() const { return peak_fraction_; }

  /// Peak values (scaled) of all rows for the builder's last solve and optionally their Jacobian
  /// w.r.t. the durations (numConstraints x N). Returns false when a sample leaves the FL domain.
  bool evaluate(TrajectoryBuilder& builder, Eigen::VectorXd& g, Eigen::MatrixXd* dg_dT);
  /// The values part of evaluate(): locates each row's peak (stored for peakJacobian()).
  bool peakValues(const TrajectoryBuilder& builder, Eigen::VectorXd& g);
  /// The Jacobian part of evaluate() at the peaks located by the last peakValues() call, which
  /// must have been made for the builder's current solve. Separate so that an optimiser's trial
  /// points (values only) do not pay for the sensitivities.
  bool peakJacobian(TrajectoryBuilder& builder, Eigen::MatrixXd& dg_dT);
  /// w^T dg/dT (N entries) at the peaks of the last peakValues() call, the same as
  /// peakJacobian()'s transpose times w, in reverse mode: O(N) (one adjoint solve of the banded
  /// system) where the Jacobian needs O(N^2); rows with w = 0 cost nothing (a penalty's gradient
  /// needs only the violated rows).
  bool peakJacobianTransposeTimes(TrajectoryBuilder& builder, const Eigen::VectorXd& w,
                                  Eigen::VectorXd& wT_dg_dT);
  /// The Jacobian in its banded sparse form: for each row in order, the entries of the columns
  /// jacobianColumns(row(i).segment) (jacobianNonZeros() in all). O(N) rows x O(band) entries.
  bool peakJacobianBand(TrajectoryBuilder& builder, std::vector<double>& values);
  /// First column and number of columns that rows of this segment keep in the Jacobian (every
  /// column unless jacobianIsBanded()).
  std::pair<int, int> jacobianColumns(int segment) const;
  int jacobianNonZeros() const;
  /// Closeness to its bound (rowCloseness) from which a row's grid peak is refined to the exact
  /// peak by Brent's method (kPeakRefineCloseness by default, in [0, 1]). Rows below it keep
  /// their grid peak: a smooth constraint needs every row that can be active refined, a penalty
  /// only the rows that can break their bound.
  void setPeakRefineCloseness(double closeness);
  double peakRefineCloseness() const { return refine_closeness_; }
  /// Band half-width (kJacobianBandSegments by default; >= N keeps the whole Jacobian).
  void setJacobianBand(int half_width_segments);
  int jacobianBand() const { return band_; }
  /// Whether the band leaves columns out (N > 2 band + 1): ipopt then takes the sparse form.
  bool jacobianIsBanded() const { return 2 * band_ + 1 < num_segments_; }

  /// All limits at one point (scaled) and optionally d/dT (kNumLimits x N; needs prepare()); only
  /// those up to `stage` (see LimitFunctions::evaluate).
  bool evaluatePoint(const TrajectoryBuilder& builder, const SamplePoint& p,
                     std::array<double, kNumLimits>& g, Eigen::MatrixXd* dg_dT,
                     LimitStage stage = LimitStage::kInput) const;
  /// One limit (scaled) at one point (see LimitFunctions::evaluateOne); false outside the domain.
  bool evaluatePointLimit(const TrajectoryBuilder& builder, const SamplePoint& p, LimitId limit,
                          double& g) const;
  /// The inputs at one point and their derivatives w.r.t. all N durations (after prepare()).
  void sampleInputs(const TrajectoryBuilder& builder, const SamplePoint& p, LimitInputs& x,
                    Eigen::Matrix<double, kLimitInputs, Eigen::Dynamic>* dx_dT) const;
  /// Computes the coefficient sensitivities dc_j/dT_l for |j - l| <= band (O(N band)).
  void prepare(TrajectoryBuilder& builder);

 private:
  /// sampleInputs with d/dT over jacobianColumns(p.segment) only.
  void sampleInputsBand(const TrajectoryBuilder& builder, const SamplePoint& p, LimitInputs& x,
                        Eigen::Matrix<double, kLimitInputs, Eigen::Dynamic>* dx_dT) const;
  /// evaluatePoint with d/dT over jacobianColumns(p.segment) only.
  bool evaluatePointBand(const TrajectoryBuilder& builder, const SamplePoint& p,
                         std::array<double, kNumLimits>& g,
                         Eigen::Matrix<double, kNumLimits, Eigen::Dynamic>& dg_dT, LimitStage stage) const;
  /// Sensitivity blocks stored per segment: min(N, 2 band + 1).
  int jacobianStride() const;
  /// The band actually applied: band_ on banded plans, N (every column) on the others, so that
  /// plans of up to 2 band + 1 segments get their whole Jacobian.
  int effectiveBand() const;

  /// Calls use(q, jacobian_row) for every row q with include(q), evaluating the dual flat map
  /// once per distinct peak location of a segment and only as far as those rows need.
  template <class Include, class Use>
  bool forEachPeakJacobianRow(TrajectoryBuilder& builder, Include include, Use use);

  LimitFunctions functions_;
  int grid_per_segment_;
  std::vector<PeakRow> all_rows_;
  std::vector<PeakRow> rows_;
  std::vector<double> peak_fraction_;
  int num_segments_ = 0;
  int band_ = kJacobianBandSegments;
  double refine_closeness_ = kPeakRefineCloseness;
  // dc/dT: for segment j and the durations of its band, Dim x 2k coefficients (position, yaw).
  std::vector<double> position_dc_;
  std::vector<double> yaw_dc_;
  Eigen::Matrix3Xd sens3_;
  Eigen::Matrix<double, 1, Eigen::Dynamic> sens1_;
};

}  // namespace flemc
