#pragma once
// The files of `flemc plan`: trajectory.csv (samples with the full feed-forward),
// trajectory.yaml (durations and polynomial coefficients), crazyswarm.csv (the uav_trajectory
// format, when every polynomial has degree <= 7) and summary.yaml. Rendered in memory first,
// then written atomically.
//
// Conventions: SI units; roll, pitch, yaw are the report's XYZ Euler angles (R_WB = Rx(roll)
// Ry(pitch) Rz(yaw)); body rates in the body frame; u = J^-1 tau. Polynomial coefficients are in
// ascending powers of the segment's local time. The yaw polynomials are psi itself in the
// constant and waypoints modes; in follow_velocity mode psi is not a polynomial and the files
// carry a per-segment fit (degree 7, exact psi, psi', psi'' at the segment ends, least squares
// between), whose largest deviation trajectory.yaml states.

#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "flemc/model/vehicle.hpp"
#include "flemc/planners/plan_request.hpp"

namespace flemc {

/// Column names of trajectory.csv, in order.
extern const char* const kTrajectoryCsvColumns;
inline constexpr int kTrajectoryCsvColumnCount = 34;

/// The values of one trajectory.csv row, in kTrajectoryCsvColumns order.
std::array<double, kTrajectoryCsvColumnCount> trajectoryCsvRow(const TrajectorySample& sample);

/// Degree of the follow_velocity yaw fit (what Crazyswarm's format holds).
inline constexpr int kYawFitDegree = 7;

struct YawExport {
  PiecewisePolynomial<1> polynomial;
  double max_fit_error_rad = 0.0;  ///< 0 when yaw is a polynomial already
};
/// The yaw polynomial written to the files (see the header comment).
YawExport exportYawPolynomial(const PlannedTrajectory& trajectory);

struct PlanFiles {
  std::vector<std::pair<std::string, std::string>> files;  ///< (name, contents)
};

/// Renders every output file. Throws std::runtime_error when a sample leaves the FL domain
/// (the feed-forward does not exist there), naming the time and the violated condition.
PlanFiles renderPlanFiles(const PlanResult& result, const PlanRequest& request, const Vehicle& vehicle);

/// Writes the files into `dir` (created if missing): each to a temporary file in `dir`, then all
/// renamed into place. On failure every temporary file is removed, and `dir` too if this call
/// created it; the error is rethrown.
void writeFilesAtomically(const std::filesystem::path& dir, const PlanFiles& files);

}  // namespace flemc
