#pragma once
// What `flemc simulate` reports: metrics.yaml and metrics.csv (per scenario and controller, SI
// units, no NaN) and a side-by-side table for the terminal.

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

/// metrics.csv: the same metrics, one row per record (scenario, controller, then the fields of
/// metrics.yaml in its order); a field that does not apply (diverged_at_s and divergence_cause
/// of a run that held) is empty. Reads directly into pandas, MATLAB or gnuplot.
std::string simulationMetricsCsv(std::span<const SimulationRecord> records);

/// A fixed-width table, one row per record grouped by scenario, in readable units (mm, deg,
/// %, mN m, ms); with two or more controllers, each scenario ends with the RMS position error
/// of every controller relative to the first.
std::string simulationMetricsTable(std::span<const SimulationRecord> records);

}  // namespace flemc
