#pragma once
// What `flemc simulate` reports: metrics.yaml (per scenario and controller, SI units, no NaN)
// and a side-by-side table for the terminal.

#include <span>
#include <string>

#include "flemc/sim/closed_loop.hpp"

namespace flemc {

/// One run of one controller on one scenario.
struct SimulationRecord {
  std::string scenario;
  std::string controller;
  SimulationResult result;
};

/// metrics.yaml: scenarios -> <scenario> -> <controller> -> the SimulationMetrics fields
/// (diverged_at_s is null when the run did not diverge) and divergence_cause.
std::string simulationMetricsYaml(std::span<const SimulationRecord> records);

/// A fixed-width table, one row per record grouped by scenario, in readable units (mm, deg,
/// %, mN m, ms); with two or more controllers, each scenario ends with the RMS position error
/// of every controller relative to the first.
std::string simulationMetricsTable(std::span<const SimulationRecord> records);

}  // namespace flemc
