#pragma once
// The identify pipeline: read a log (canonical CSV, PX4 ULog, or a foreign CSV through the
// column map), clean it, select airborne data, split fit/validation, fit the translational and
// rotational models, estimate the residual disturbance, validate against the hover baseline,
// and write vehicle.yaml, identification.yaml and residuals.csv.

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/config/identify.hpp"
#include "flemc/identify/acceptance.hpp"
#include "flemc/identify/column_map.hpp"
#include "flemc/identify/disturbance_model.hpp"
#include "flemc/identify/identification_data.hpp"
#include "flemc/identify/motor_lag_fit.hpp"
#include "flemc/identify/rotor_speed_smoother.hpp"
#include "flemc/identify/rotational_fit.hpp"
#include "flemc/identify/translational_fit.hpp"
#include "flemc/identify/validation.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc {

/// Fit options of the translational stage from the config section.
TranslationalFitOptions translationalOptionsFrom(const IdentifyConfig& config);
/// Column map from the config section (throws std::invalid_argument naming the key).
ColumnMap columnMapFrom(const ColumnMapConfig& config);

/// Loaded, cleaned data with what was done to it.
struct LoadedLog {
  IdentificationData data;
  DataQualityReport quality;
  std::string source;
  std::vector<std::string> warnings;
};

/// Reads and sanitises a log as the config says; fills the airborne mask (land detector or
/// thresholds) and cuts it at gaps. Throws with a clear message on unreadable input.
LoadedLog loadIdentificationLog(const IdentifyConfig& config, const std::filesystem::path& log);

struct IdentificationSummary {
  LoadedLog log;
  std::size_t airborne_samples = 0;
  std::size_t fit_samples = 0;
  std::size_t validation_samples = 0;
  /// The log as split: the part the fits used and the held-out part (a joint fit of several
  /// logs fits and validates on them).
  IdentificationData fit_data;
  IdentificationData validation_data;
  double mass_kg = 0.0;
  TranslationalFitResult translational;
  bool has_motor_lag = false;   ///< commanded and measured rotor speeds gave tau up/down
  MotorLagFitResult motor_lag;
  /// Rotor-speed measurement noise and the lag model's one-step error, from the fit log's
  /// one-step prediction errors: what the torque regressors' smoother weighs.
  RotorSpeedNoise rotor_speed_noise;
  bool has_rotational = false;
  RotationalFitResult rotational;
  ValidationMetrics validation;
  std::vector<DisturbanceChannelModel> disturbance;
  LogRates rates;   ///< airborne time, log and rotor-input rates of the fit log
  Vehicle vehicle;  ///< the prior with every accepted identified value replaced
  std::vector<ParameterVerdict> verdicts;  ///< every identified vehicle value, accepted or not
  std::vector<std::string> from_prior;     ///< vehicle keys that hold the prior's value
  /// Why no vehicle.yaml is written (held-out fit worse than the hover baseline, no held-out
  /// samples, a vehicle the vehicle rules reject); empty when the result is accepted.
  std::vector<std::string> refusals;
  bool accepted() const { return refusals.empty(); }
  std::vector<std::string> warnings;
  double wall_time_s = 0.0;
  std::vector<std::string> residual_names;
  std::vector<std::vector<double>> residual_columns;
};

/// The pipeline's stages, in order, as runIdentification reports them.
inline constexpr std::array<std::string_view, 6> kIdentificationStages{
    "read log", "motor lag", "translational fit", "validation", "rotational fit", "disturbance"};

/// Called as each stage starts, with its name (one of kIdentificationStages) and its index; every
/// stage is reported, including those the log or the config skips.
using IdentificationProgress = std::function<void(std::string_view stage, std::size_t index)>;

/// Runs the pipeline. `base_dir` resolves relative log paths (the config file's folder).
/// Throws IdentificationRefused up front for a log short of identify.min_airborne or
/// identify.min_input_rate; a fit whose result is refused returns with `refusals` filled.
IdentificationSummary runIdentification(const IdentifyConfig& config, const Vehicle& prior,
                                        const std::filesystem::path& base_dir,
                                        const IdentificationProgress& progress = {});

/// identification.yaml text: parameters, standard deviations, warnings, metrics, Ceres summary.
std::string identificationYaml(const IdentificationSummary& summary);
/// vehicle.yaml text (the vehicle schema) with the standard deviations, the rejected values
/// and the keys taken from the prior in a comment block.
std::string identifiedVehicleYaml(const IdentificationSummary& summary);
/// Writes identification.yaml and residuals.csv into `dir` (created if missing), and
/// vehicle.yaml when the result is accepted, each through a temporary file.
void writeIdentificationOutputs(const IdentificationSummary& summary,
                                const std::filesystem::path& dir);

}  // namespace flemc
