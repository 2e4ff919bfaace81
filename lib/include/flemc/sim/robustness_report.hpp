#pragma once
// The outputs of `flemc analyze` (robustness_analysis.hpp): a YAML summary, CSV tables that
// pandas, MATLAB and gnuplot read directly, the text table it prints, and the one line of
// margins `flemc config --check` prints. Margins beyond their search range are written as
// .inf (YAML) and inf (CSV).

#include <span>
#include <string>

#include "flemc/sim/robustness_analysis.hpp"

namespace flemc {

struct RobustnessReport {
  FlEmcMargins margins;
  UncertaintyResult uncertainty;
  UncertaintySet set;
  double rotor_time_constant_s = 0.0;  ///< the design's lag state [s] (0: none)
  double control_rate_hz = 0.0;
};

std::string robustnessYaml(const RobustnessReport& report);
/// group, spectral_radius, gain_margin_lower, gain_margin_upper, phase_margin_deg,
/// delay_margin_ms: one row per channel group.
std::string marginsCsv(const FlEmcMargins& margins);
/// x, y, worst_spectral_radius, worst_group with the axes' names in the header.
std::string stabilityMapCsv(std::span<const StabilityMapCell> cells,
                            const StabilityMapOptions& map);
/// The printed table: margins per group, then the uncertainty set's verdict.
std::string robustnessTable(const RobustnessReport& report);
/// "margins: delay 23.1 ms (vertical), phase 41 deg, gain x0.31..x2.9; stable over the
/// uncertainty set (worst radius 0.9991)" -- without the uncertainty part when `uncertainty`
/// is null.
std::string marginsLine(const FlEmcMargins& margins, const UncertaintyResult* uncertainty);

}  // namespace flemc
