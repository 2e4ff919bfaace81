#pragma once
// Reading back trajectory.yaml (written by `flemc plan`, trajectory_export.hpp): the segment
// durations and polynomial coefficients become a PlannedTrajectory again, a FlatReference the
// simulator and the controllers sample (the flat map turns its flat outputs into states).
//
// Yaw: in the constant and waypoints modes the file's yaw polynomials are psi itself and the
// trajectory read back equals the planned one (to the file's 17 significant digits). In
// follow_velocity mode the file holds a polynomial fit of psi (its largest deviation is the
// file's yaw_fit_max_error_rad); the trajectory read back flies that fit as psi.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "flemc/planners/trajectory.hpp"

namespace flemc {

/// A trajectory file that cannot be read; the message names the file, the line and the key.
class TrajectoryFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Relative difference allowed between a file's total_time_s and the sum of its segment
/// durations: both are written with 17 significant digits, so only round-off separates them.
inline constexpr double kTrajectoryTotalTimeTolerance = 1e-9;

/// Reads a trajectory.yaml. Throws TrajectoryFileError naming the file (and line and key).
PlannedTrajectory readTrajectoryYaml(const std::filesystem::path& file);
/// The same for text in memory; `name` stands for the file name in messages.
PlannedTrajectory parseTrajectoryYaml(std::string_view text, const std::string& name);

}  // namespace flemc
