#pragma once
// Figures of flemc's commands, made from the files each command wrote (never from its
// internals), so `flemc demo` and `--plot` make the same pictures. Each write* function
// renders PNGs beside the outputs (see README.md, "Figures"), returns the files written and
// throws FigureError (gnuplot_runner.hpp) when an input is missing or gnuplot fails; the
// matching *Figures function returns the figure descriptions without running gnuplot (tests).
#include <filesystem>
#include <string>
#include <vector>

#include "figures/gnuplot_runner.hpp"
#include "flemc/logs/csv_table.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc::figures {

/// From DIR/trajectory.csv and DIR/summary.yaml (flemc plan): DIR/plan_path.png (top and
/// side views with the waypoints) and DIR/plan_limits.png (speed, acceleration, thrust per
/// mass, tilt and body rates over time against the limits).
std::vector<Figure> planFigures(const std::filesystem::path& plan_dir);
std::vector<std::filesystem::path> writePlanFigures(const std::filesystem::path& plan_dir);

/// From DIR/<scenario>/<controller>/log.csv and DIR/metrics.yaml (flemc simulate):
/// DIR/position_error.png (error norm over time, one panel per scenario, one line per
/// controller) and per scenario DIR/<scenario>/paths.png (reference and flown paths) and
/// DIR/<scenario>/rotors.png (rotor speeds and collective thrust). The vehicle, when given,
/// adds its rotor speed and thrust limits.
/// The plot table of one log.csv (thinned to a few thousand rows): t, px, py, pz, px_ref,
/// py_ref, pz_ref, position_error_m = |p - p_ref|, rpm1..rpm4 [rad/s] and thrust_N =
/// k_f sum(rpm_i^2) (NaN without a vehicle).
FigureTable simulationLogTable(const CsvTable& log, const std::string& file_name,
                               const Vehicle* vehicle);
std::vector<Figure> simulationFigures(const std::filesystem::path& dir,
                                      const Vehicle* vehicle = nullptr);
std::vector<std::filesystem::path> writeSimulationFigures(const std::filesystem::path& dir,
                                                          const Vehicle* vehicle = nullptr);

/// From DIR/history.csv or DIR/history_<controller>.csv and DIR/summary.yaml (flemc tune):
/// DIR/tune_convergence.png (best cost against evaluations per controller).
std::vector<Figure> tuneFigures(const std::filesystem::path& dir);
std::vector<std::filesystem::path> writeTuneFigures(const std::filesystem::path& dir);

/// From DIR/residuals.csv and DIR/identification.yaml (flemc identify): DIR/identify_fit.png
/// (specific force per fitted axis, model against measured, over time and as a scatter) and
/// DIR/identify_residuals.png (residuals over time and their histogram), plus
/// DIR/identify_rotational.png when the rotational model was fitted.
std::vector<Figure> identifyFigures(const std::filesystem::path& dir);
std::vector<std::filesystem::path> writeIdentifyFigures(const std::filesystem::path& dir);

/// From DIR/stability_map.csv (flemc analyze): DIR/stability_map.png (the worst spectral
/// radius over the map's two uncertainty axes).
std::vector<Figure> analyzeFigures(const std::filesystem::path& dir);
std::vector<std::filesystem::path> writeAnalyzeFigures(const std::filesystem::path& dir);

/// `flemc campaign`: campaign_rms_histogram.png (each controller's RMS over the runs that held)
/// and campaign_sensitivity.png (the RMS against every drawn quantity that varied), from
/// dir/runs.csv.
std::vector<Figure> campaignFigures(const std::filesystem::path& dir);
std::vector<std::filesystem::path> writeCampaignFigures(const std::filesystem::path& dir);
}  // namespace flemc::figures
