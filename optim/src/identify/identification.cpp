#include "flemc/identify/identification.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "flemc/config/vehicle.hpp"
#include "flemc/identify/rotor_speed_smoother.hpp"
#include "flemc/logs/atomic_file.hpp"
#include "flemc/logs/csv_table.hpp"
#include "flemc/logs/flight_log_csv.hpp"
#include "flemc/logs/ulog_flight_log.hpp"
#include "flemc/schema/rules.hpp"
#include "report_text.hpp"

namespace flemc {
namespace {

using identify_text::yamlNumber;
using identify_text::figure;
using identify_text::quoted;

/// Sample step assumed for the open-loop horizon when the log has no median step [s].
constexpr double kFallbackStepS = 0.01;
/// Width of a line of the key list in the vehicle.yaml comment [characters].
constexpr std::size_t kCommentWidth = 80;

std::array<bool, 3> axesFrom(const std::string& s) {
  return {s.find('x') != std::string::npos, s.find('y') != std::string::npos,
          s.find('z') != std::string::npos};
}

SignalMap signalFrom(const std::optional<SignalColumnsConfig>& c, const std::string& key) {
  SignalMap s;
  if (!c) return s;
  for (const std::string& name : c->columns) {
    ColumnRef ref;
    char* end = nullptr;
    const double value = std::strtod(name.c_str(), &end);
    if (!name.empty() && end != nullptr && *end == '\0') {
      ref.constant = value;
    } else {
      ref.name = name;
    }
    s.columns.push_back(ref);
  }
  s.scale = c->scale;
  s.offset = c->offset;
  s.frame = c->frame;
  if (!c->unit.empty()) {
    try {
      applyUnit(c->unit, s);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("identify.columns." + key + ".unit: " + e.what());
    }
  }
  return s;
}

/// The least rotor input over the airborne samples, normalised by `input_scale` (0 without any).
double lowestAirborneInput(const IdentificationData& d, double input_scale) {
  if (!d.has.rotor_input) return 0.0;
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.airborne[i]) lowest = std::min(lowest, d.rotor_input[i].minCoeff() / input_scale);
  }
  return std::isfinite(lowest) ? lowest : 0.0;
}

/// One log's rows of residuals.csv: its data, flags and per-sample columns.
struct ResidualRows {
  const IdentificationData* data;
  const std::vector<char>* fit;         ///< 1 where the sample was fitted
  const std::vector<char>* validation;  ///< 1 where the sample was held out
  const std::vector<Vec3>* f_pred;
  const std::vector<Vec3>* f_meas;
  const std::vector<Vec3>* dw_pred;     ///< null without the rotational model
  const std::vector<Vec3>* dw_meas;
};

/// Residual and model columns for residuals.csv: the fit log's rows, then (second_log) the
/// validation log's, told apart by the `log` column (0 fit log, 1 validation log).
void buildResiduals(IdentificationSummary& s, const std::vector<ResidualRows>& logs) {
  const bool rotational = logs.front().dw_pred != nullptr;
  s.residual_names = {"t", "fit", "validation"};
  const char* ax = "xyz";
  for (int a = 0; a < 3; ++a) s.residual_names.push_back(std::string("f_meas_") + ax[a]);
  for (int a = 0; a < 3; ++a) s.residual_names.push_back(std::string("f_model_") + ax[a]);
  for (int a = 0; a < 3; ++a) s.residual_names.push_back(std::string("f_residual_") + ax[a]);
  if (rotational) {
    for (int a = 0; a < 3; ++a) s.residual_names.push_back(std::string("dw_meas_") + ax[a]);
    for (int a = 0; a < 3; ++a) s.residual_names.push_back(std::string("dw_model_") + ax[a]);
  }
  s.residual_names.push_back("log");
  std::size_t total = 0;
  for (const auto& l : logs) total += l.data->size();
  s.residual_columns.assign(s.residual_names.size(), {});
  for (auto& column : s.residual_columns) column.reserve(total);
  for (std::size_t li = 0; li < logs.size(); ++li) {
    const ResidualRows& l = logs[li];
    const std::size_t n = l.data->size();
    // Every per-sample array belongs to this log (the flags of another log do not fit it).
    assert(l.fit->size() == n && l.validation->size() == n && l.f_pred->size() == n && l.f_meas->size() == n);
    assert(!rotational || (l.dw_pred->size() == n && l.dw_meas->size() == n));
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t c = 0;
      s.residual_columns[c++].push_back(l.data->t_s[i]);
      s.residual_columns[c++].push_back((*l.fit)[i]);
      s.residual_columns[c++].push_back((*l.validation)[i]);
      for (int a = 0; a < 3; ++a) s.residual_columns[c++].push_back((*l.f_meas)[i][a]);
      for (int a = 0; a < 3; ++a) s.residual_columns[c++].push_back((*l.f_pred)[i][a]);
      for (int a = 0; a < 3; ++a) s.residual_columns[c++].push_back((*l.f_meas)[i][a] - (*l.f_pred)[i][a]);
      if (rotational) {
        for (int a = 0; a < 3; ++a) s.residual_columns[c++].push_back((*l.dw_meas)[i][a]);
        for (int a = 0; a < 3; ++a) s.residual_columns[c++].push_back((*l.dw_pred)[i][a]);
      }
      s.residual_columns[c++].push_back(static_cast<double>(li));
    }
  }
}

void writeParameters(std::ostringstream& y, const UncertaintySummary& u, const std::string& indent) {
  for (const auto& p : u.parameters) {
    y << indent << p.name << ": {value: " << yamlNumber(p.value);
    if (p.fixed) {
      y << ", fitted: false}\n";
      continue;
    }
    y << ", std_dev: " << (p.identifiable ? yamlNumber(p.std_dev) : std::string("null"));
    if (std::isfinite(p.std_dev_hac)) y << ", std_dev_correlated: " << yamlNumber(p.std_dev_hac);
    if (!p.identifiable) y << ", identifiable: false";
    y << "}\n";
  }
}

}  // namespace

TranslationalFitOptions translationalOptionsFrom(const IdentifyConfig& c) {
  TranslationalFitOptions o;
  o.thrust_terms.fill(false);
  for (int p : c.thrust_terms) {
    if (p < 0 || p > 3) throw std::invalid_argument("identify.thrust_terms: powers must be 0..3");
    o.thrust_terms[static_cast<std::size_t>(p)] = true;
  }
  o.battery_scaling = c.battery_scaling;
  o.axial_inflow_loss = c.axial_inflow_loss;
  o.drag = axesFrom(c.drag_axes);
  o.accel_bias = c.accel_bias;
  o.wind = c.wind;
  o.motor_lag = c.motor_lag;
  o.motor_tau_min_s = c.motor_time_constant_range_s.at(0);
  o.motor_tau_max_s = c.motor_time_constant_range_s.at(1);
  o.specific_force_axes = axesFrom(c.residual_axes);
  o.output_error = c.output_error;
  o.window_s = c.window_s;
  o.velocity_noise_mps = c.velocity_noise_mps;
  o.specific_force_noise_mps2 = c.specific_force_noise_mps2;
  o.loss = c.loss == LossKind::kHuber ? RobustLoss::kHuber
           : c.loss == LossKind::kCauchy ? RobustLoss::kCauchy
                                         : RobustLoss::kNone;
  o.loss_scale = c.loss_scale;
  o.max_iterations = c.max_iterations;
  return o;
}

ColumnMap columnMapFrom(const ColumnMapConfig& c) {
  ColumnMap m;
  m.time = signalFrom(c.time, "time");
  m.position = signalFrom(c.position, "position");
  m.velocity = signalFrom(c.velocity, "velocity");
  m.attitude = signalFrom(c.attitude, "attitude");
  m.body_rate = signalFrom(c.body_rate, "body_rate");
  m.specific_force = signalFrom(c.specific_force, "specific_force");
  m.acceleration_world = signalFrom(c.acceleration_world, "acceleration_world");
  m.angular_acceleration = signalFrom(c.angular_acceleration, "angular_acceleration");
  m.rotor_input = signalFrom(c.rotor_input, "rotor_input");
  m.battery_voltage = signalFrom(c.battery_voltage, "battery_voltage");
  m.landed = signalFrom(c.landed, "landed");
  m.attitude_form = c.attitude_form == AttitudeColumns::kEulerZyx        ? AttitudeForm::kEulerZyx
                    : c.attitude_form == AttitudeColumns::kQuaternionXyzw ? AttitudeForm::kQuaternionXyzw
                                                                          : AttitudeForm::kQuaternionWxyz;
  m.rotor_input_kind = c.rotor_input_kind == RotorColumns::kRotorSpeed
                           ? RotorInputKind::kRotorSpeed
                           : RotorInputKind::kNormalisedCommand;
  m.validate();
  return m;
}

LoadedLog loadIdentificationLog(const IdentifyConfig& c, const std::filesystem::path& path) {
  LoadedLog out;
  out.source = path.string();
  LogFormat format = c.format;
  if (format == LogFormat::kAuto) {
    format = path.extension() == ".ulg" ? LogFormat::kUlog
             : c.columns                 ? LogFormat::kColumnMap
                                         : LogFormat::kCanonical;
  }
  if (format == LogFormat::kColumnMap) {
    if (!c.columns) throw std::invalid_argument("identify.format is `columns` but identify.columns is missing");
    const ColumnMap map = columnMapFrom(*c.columns);
    CsvReadOptions ro;
    ro.columns = map.sourceColumns();
    std::sort(ro.columns.begin(), ro.columns.end());
    ro.columns.erase(std::unique(ro.columns.begin(), ro.columns.end()), ro.columns.end());
    ro.nan_rows = NanRowPolicy::kDrop;
    const CsvTable table = readCsvTable(path, ro);
    if (table.dropped_nan_rows > 0) {
      out.warnings.push_back("dropped " + std::to_string(table.dropped_nan_rows) +
                             " CSV rows with missing values");
    }
    out.data = identificationDataFromTable(table, map);
  } else {
    FlightLog log;
    if (format == LogFormat::kUlog) {
      log = readULogFlightLog(path.string());
    } else {
      FlightLogCsvOptions fo;
      fo.nan_rows = NanRowPolicy::kDrop;
      log = readFlightLogCsv(path, fo);
    }
    for (const auto& w : log.warnings) out.warnings.push_back(w);
    out.data = identificationDataFromFlightLog(log);
  }
  SanitizeOptions so;
  out.quality = sanitize(out.data, so);
  for (const auto& w : out.quality.warnings) out.warnings.push_back(w);
  AirborneOptions ao;
  ao.use_land_detector = c.airborne.use_land_detector;
  ao.min_altitude_m = c.airborne.min_altitude_m;
  ao.min_thrust_fraction = c.airborne.min_thrust_fraction;
  ao.margin_s = c.airborne.margin_s;
  detectAirborne(out.data, ao);
  for (std::size_t g : findGaps(out.data.t_s, so.gap_factor)) out.data.airborne[g] = 0;
  if (out.data.airborneCount() == 0) {
    throw std::invalid_argument(out.source + ": no airborne data (" + std::to_string(out.data.size()) +
                                " samples, none airborne by the " +
                                (out.data.has.airborne_flag ? "land detector" : "airborne thresholds") +
                                "); nothing to identify");
  }
  return out;
}

IdentificationSummary runIdentification(const IdentifyConfig& c, const Vehicle& prior,
                                        const std::filesystem::path& base_dir,
                                        const IdentificationProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t next_stage = 0;
  auto stage = [&](std::string_view name) {
    if (next_stage >= kIdentificationStages.size() || kIdentificationStages[next_stage] != name) {
      throw std::logic_error("runIdentification: stage '" + std::string(name) + "' out of order");
    }
    if (progress) progress(name, next_stage);
    ++next_stage;
  };
  IdentificationSummary s;
  stage("read log");
  auto resolve = [&](const std::string& p) {
    const std::filesystem::path path(p);
    return path.is_absolute() ? path : base_dir / path;
  };
  s.log = loadIdentificationLog(c, resolve(c.log));
  s.warnings = s.log.warnings;
  s.mass_kg = prior.mass_kg;
  s.airborne_samples = s.log.data.airborneCount();

  s.rates = measureLogRates(s.log.data);
  LogRequirements requirements;
  requirements.min_airborne_s = c.min_airborne_s;
  requirements.min_input_rate_hz = c.min_input_rate_hz;
  requireAdequateLog(s.log.data, requirements, s.log.source);

  SplitData split;
  const bool second_log = c.validation.mode == ValidationMode::kSecondLog;
  if (second_log) {
    if (c.validation.log.empty()) throw std::invalid_argument("identify.validation.log: required for mode second_log");
    split.fit = s.log.data;
    split.validation = loadIdentificationLog(c, resolve(c.validation.log)).data;
  } else {
    SplitOptions so;
    so.mode = c.validation.mode == ValidationMode::kBlocks       ? SplitMode::kBlocks
              : c.validation.mode == ValidationMode::kTimeRanges ? SplitMode::kTimeRanges
                                                                 : SplitMode::kFraction;
    so.fit_fraction = c.validation.fit_fraction;
    so.block_s = c.validation.block_s;
    so.validate_every = c.validation.validate_every;
    for (const auto& r : c.validation.ranges_s) {
      if (r.size() != 2) throw std::invalid_argument("identify.validation.ranges: each range is [start, end]");
      so.validation_ranges_s.push_back({r[0], r[1]});
    }
    split = splitForValidation(s.log.data, so);
  }
  s.fit_samples = split.fit.airborneCount();
  s.fit_data = split.fit;
  s.validation_data = split.validation;
  s.validation_samples = split.validation.airborneCount();
  if (s.validation_samples == 0) s.warnings.push_back("no airborne validation samples: validation metrics are empty");

  // Motor lag first: the translational and rotational fits follow the rotor speeds between
  // samples with it.
  stage("motor lag");
  const MotorLagFitOptions lag_options;
  if (s.log.data.has.rotor_command && s.log.data.rotor_input_kind == RotorInputKind::kRotorSpeed && c.motor_lag) {
    try {
      s.motor_lag = fitMotorLag(split.fit, lag_options);
      s.has_motor_lag = true;
      for (const auto& w : s.motor_lag.uncertainty.warnings) s.warnings.push_back(w);
    } catch (const std::invalid_argument& e) {
      s.warnings.push_back(std::string("motor-lag fit skipped: ") + e.what());
    }
  }

  stage("translational fit");
  TranslationalFitOptions to = translationalOptionsFrom(c);
  if (s.has_motor_lag) to.rotor_lag = s.motor_lag;
  s.translational = fitTranslational(split.fit, to);
  for (const auto& w : s.translational.warnings) s.warnings.push_back(w);
  for (const auto& w : s.translational.uncertainty.warnings) s.warnings.push_back(w);

  stage("validation");
  const auto f_val_pred = predictSpecificForce(split.validation, s.translational);
  const auto f_val_meas = measuredSpecificForce(split.validation, s.translational);
  const TranslationalFitResult base = hoverBaseline(split.fit, s.translational.source);
  const auto f_val_base = predictSpecificForce(split.validation, base);
  for (int a = 0; a < 3; ++a) {
    s.validation.specific_force[static_cast<std::size_t>(a)] = channelMetrics(f_val_pred, f_val_meas, split.validation.airborne, a);
    s.validation.specific_force_baseline[static_cast<std::size_t>(a)] = channelMetrics(f_val_base, f_val_meas, split.validation.airborne, a);
  }
  const double step = s.log.quality.median_step_s > 0 ? s.log.quality.median_step_s : kFallbackStepS;
  s.validation.open_loop_steps = std::max(1, static_cast<int>(std::lround(c.validation.open_loop_horizon_s / step)));
  s.validation.open_loop_horizon_s = s.validation.open_loop_steps * step;
  auto rms = [](const std::vector<Vec3>& e, const std::array<bool, 3>& axes) {
    double sum = 0.0;
    for (const Vec3& v : e) {
      for (int a = 0; a < 3; ++a) sum += axes[static_cast<std::size_t>(a)] ? v[a] * v[a] : 0.0;
    }
    return e.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(e.size()));
  };
  const auto ol = openLoopVelocityErrors(split.validation, s.translational, s.validation.open_loop_steps);
  const auto ol_base = openLoopVelocityErrors(split.validation, base, s.validation.open_loop_steps);
  s.validation.open_loop_runs = ol.size();
  s.validation.open_loop_velocity_rmse_mps = rms(ol, to.specific_force_axes);
  s.validation.open_loop_velocity_rmse_baseline_mps = rms(ol_base, to.specific_force_axes);

  const std::vector<Vec3> f_all_pred = predictSpecificForce(s.log.data, s.translational);
  const std::vector<Vec3> f_all_meas = measuredSpecificForce(s.log.data, s.translational);
  std::vector<Vec3> dw_pred, dw_meas, dw_val_pred, dw_val_meas;
  stage("rotational fit");
  if (c.rotational && s.log.data.has.body_rate) {
    RotationalFitOptions ro;
    ro.fit_moment_constant = c.fit_drag_torque;
    ro.prior_moment_constant_m = momentConstantOf(prior);
    ro.gyro_bias = c.gyro_bias;
    ro.angular_acceleration_noise_radps2 = c.angular_acceleration_noise_radps2;
    ro.max_iterations = c.max_iterations;
    if (s.has_motor_lag) ro.rotor_lag = s.motor_lag;
    try {
      // Rotor speeds as torque regressors: the measured ones smoothed with the fitted lag and
      // the logged commands (rotor_speed_smoother.hpp), where a lag was fitted.
      if (s.has_motor_lag) s.rotor_speed_noise = estimateRotorSpeedNoise(split.fit, s.motor_lag);
      auto regressors = [&](const IdentificationData& d) {
        IdentificationData out = d;
        if (s.has_motor_lag) out.rotor_input = smoothRotorSpeeds(d, s.motor_lag, s.rotor_speed_noise);
        return out;
      };
      s.rotational = fitRotational(regressors(split.fit), s.translational, prior, s.mass_kg, ro);
      s.has_rotational = true;
      for (const auto& w : s.rotational.warnings) s.warnings.push_back(w);
      for (const auto& w : s.rotational.uncertainty.warnings) s.warnings.push_back(w);
      dw_pred = predictAngularAcceleration(regressors(s.log.data), s.translational, prior, s.rotational);
      dw_meas = angularAcceleration(s.log.data);
      if (second_log) {
        dw_val_pred = predictAngularAcceleration(regressors(split.validation), s.translational, prior, s.rotational);
        dw_val_meas = angularAcceleration(split.validation);
      }
      // The validation samples are rows of the fit log unless they come from a second log.
      const std::vector<Vec3>& vp = second_log ? dw_val_pred : dw_pred;
      const std::vector<Vec3>& vm = second_log ? dw_val_meas : dw_meas;
      s.validation.has_angular_acceleration = true;
      for (int a = 0; a < 3; ++a) {
        s.validation.angular_acceleration[static_cast<std::size_t>(a)] = channelMetrics(vp, vm, split.validation.airborne, a);
      }
    } catch (const std::invalid_argument& e) {
      s.warnings.push_back(std::string("rotational fit skipped: ") + e.what());
    }
  } else if (c.rotational) {
    s.warnings.push_back("rotational fit skipped: the log has no body rates");
  }

  // Every value on its own: accepted ones replace the prior's.
  IdentifiedParameters ip;
  ip.prior = &prior;
  ip.mass_kg = s.mass_kg;
  ip.rotor_speed_input = s.log.data.rotor_input_kind == RotorInputKind::kRotorSpeed;
  ip.lowest_airborne_command = lowestAirborneInput(s.log.data, s.translational.constants.input_scale);
  ip.translational = &s.translational;
  ip.motor_tau_min_s = to.motor_tau_min_s;
  ip.motor_tau_max_s = to.motor_tau_max_s;
  ip.motor_lag = s.has_motor_lag ? &s.motor_lag : nullptr;
  ip.motor_lag_min_s = lag_options.tau_min_s;
  ip.motor_lag_max_s = lag_options.tau_max_s;
  ip.rotational = s.has_rotational ? &s.rotational : nullptr;
  ip.input_rate_hz = s.rates.input_rate_hz;
  ip.prior_moment_constant_m = momentConstantOf(prior);
  AssembledVehicle assembled = assembleVehicle(ip);
  s.vehicle = assembled.vehicle;
  s.verdicts = std::move(assembled.verdicts);
  s.from_prior = std::move(assembled.from_prior);
  for (const auto& v : s.verdicts) {
    if (!v.accepted) s.warnings.push_back(v.key + " not used (the prior's value is kept): " + v.reason);
  }

  // The result as a whole: it must predict held-out data better than hovering does, and the
  // vehicle must pass the vehicle rules of every other command.
  const char* axes = "xyz";
  if (s.validation_samples == 0) {
    s.refusals.push_back("no held-out samples: the fit cannot be checked against the hover baseline "
                         "(identify.validation selects none of the " +
                         std::to_string(s.airborne_samples) + " airborne samples)");
  } else {
    for (int a = 0; a < 3; ++a) {
      const auto ia = static_cast<std::size_t>(a);
      if (!s.translational.axes[ia]) continue;
      const ChannelMetrics& m = s.validation.specific_force[ia];
      const ChannelMetrics& b = s.validation.specific_force_baseline[ia];
      if (!(m.rmse < b.rmse)) {
        s.refusals.push_back(std::string("held-out specific force ") + axes[a] + ": the model (rmse " + figure(m.rmse) +
                             " m/s^2, R2 " + figure(m.r2) + ") is no better than the hover baseline (rmse " +
                             figure(b.rmse) + " m/s^2, R2 " + figure(b.r2) +
                             "): the log does not excite what the model explains");
      }
    }
  }
  try {
    readVehicleText(identifiedVehicleYaml(s), "vehicle.yaml");
  } catch (const std::exception& e) {
    s.refusals.push_back(std::string("the identified vehicle fails the vehicle rules of flemc config --check: ") +
                         e.what());
  }

  // Disturbance per channel from the fit part's residual.
  stage("disturbance");
  std::vector<double> res(s.log.data.size());
  for (int a = 0; a < 3; ++a) {
    if (!to.specific_force_axes[static_cast<std::size_t>(a)]) continue;
    for (std::size_t i = 0; i < res.size(); ++i) res[i] = f_all_meas[i][a] - f_all_pred[i][a];
    s.disturbance.push_back(fitDisturbanceChannel(res, s.log.data.t_s, split.fit.airborne,
                                                  std::string("specific_force_") + axes[a], "m/s^2"));
  }
  if (s.has_rotational) {
    for (int a = 0; a < 3; ++a) {
      for (std::size_t i = 0; i < res.size(); ++i) res[i] = dw_meas[i][a] - dw_pred[i][a];
      s.disturbance.push_back(fitDisturbanceChannel(res, s.log.data.t_s, split.fit.airborne,
                                                    std::string("angular_acceleration_") + axes[a], "rad/s^2"));
    }
  }
  std::vector<ResidualRows> rows;
  const std::vector<char> none(s.log.data.size(), 0);
  rows.push_back({&s.log.data, &split.fit.airborne, second_log ? &none : &split.validation.airborne, &f_all_pred,
                  &f_all_meas, s.has_rotational ? &dw_pred : nullptr, s.has_rotational ? &dw_meas : nullptr});
  const std::vector<char> none_val(second_log ? split.validation.size() : 0, 0);
  if (second_log) {
    rows.push_back({&split.validation, &none_val, &split.validation.airborne, &f_val_pred, &f_val_meas,
                    s.has_rotational ? &dw_val_pred : nullptr, s.has_rotational ? &dw_val_meas : nullptr});
  }
  buildResiduals(s, rows);
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

std::string identificationYaml(const IdentificationSummary& s) {
  std::ostringstream y;
  y << "# flemc identify: parameters, standard deviations, warnings, metrics.\n";
  y << "# A parameter the log does not determine has std_dev: null and identifiable: false.\n";
  y << "log:\n  source: " << quoted(s.log.source) << "\n";
  y << "  rows_in: " << s.log.quality.rows_in << "\n  rows_used: " << s.log.quality.rows_out << "\n";
  y << "  dropped_non_finite: " << s.log.quality.dropped_non_finite << "\n";
  y << "  dropped_duplicate_time: " << s.log.quality.dropped_duplicate_time << "\n";
  y << "  dropped_non_monotonic: " << s.log.quality.dropped_non_monotonic << "\n";
  y << "  gaps: " << s.log.quality.gaps << "\n  median_step_s: " << yamlNumber(s.log.quality.median_step_s) << "\n";
  y << "  airborne_samples: " << s.airborne_samples << "\n  fit_samples: " << s.fit_samples
    << "\n  validation_samples: " << s.validation_samples << "\n";
  y << "  rotor_input: " << (s.log.data.rotor_input_kind == RotorInputKind::kRotorSpeed ? "rotor_speed" : "command") << "\n";
  y << "  airborne_s: " << yamlNumber(s.rates.airborne_s) << "\n  sample_rate_hz: " << yamlNumber(s.rates.sample_rate_hz)
    << "\n  input_rate_hz: " << yamlNumber(s.rates.input_rate_hz) << "  # rotor-input updates per airborne second\n";
  y << "result:\n  accepted: " << (s.accepted() ? "true" : "false")
    << "  # false: no vehicle.yaml was written, for the reasons below\n  refusals:";
  if (s.refusals.empty()) y << " []";
  y << "\n";
  for (const auto& r : s.refusals) y << "    - " << quoted(r) << "\n";
  y << "  vehicle:  # every identified vehicle value: used, or rejected (the prior's kept) and why\n";
  for (const auto& v : s.verdicts) {
    y << "    " << v.key << ": {value: " << yamlNumber(v.value) << ", std_dev: "
      << (std::isfinite(v.std_dev) ? yamlNumber(v.std_dev) : std::string("null")) << ", std_dev_naive: "
      << (std::isfinite(v.std_dev_naive) ? yamlNumber(v.std_dev_naive) : std::string("null")) << ", accepted: "
      << (v.accepted ? "true" : "false");
    if (!v.accepted) y << ", reason: " << quoted(v.reason);
    y << "}\n";
  }
  y << "  from_prior: [";
  for (std::size_t i = 0; i < s.from_prior.size(); ++i) y << (i ? ", " : "") << s.from_prior[i];
  y << "]\n";
  const auto& t = s.translational;
  y << "translational:\n  specific_force_frame: " << (t.source == SpecificForceSource::kWorld ? "world" : "body") << "\n";
  y << "  input_scale: " << yamlNumber(t.constants.input_scale) << "  # rotor input normaliser x = input / input_scale\n";
  y << "  battery_reference_V: " << yamlNumber(t.constants.battery_ref_V) << "\n";
  y << "  mass_kg: " << yamlNumber(s.mass_kg) << "  # from the prior vehicle\n";
  if (s.log.data.rotor_input_kind == RotorInputKind::kRotorSpeed) {
    y << "  thrust_coefficient_per_mass: " << yamlNumber(t.thrustCoefficientPerMass()) << "  # k_f/m [N/(kg (rad/s)^2)]\n";
  }
  y << "  parameters:\n";
  writeParameters(y, t.uncertainty, "    ");
  if (t.motor_tau_searched) {
    y << "  motor_time_constant_search_s: " << yamlNumber(t.theta[kMotorTau])
      << "  # 1-D search of the equation error (no std_dev without output error)\n";
  }
  y << "  residual_variance_factor: " << yamlNumber(t.uncertainty.residual_variance_factor) << "\n";
  y << "  correlated_residuals_bandwidth_blocks: " << t.uncertainty.hac_bandwidth_blocks
    << "  # Newey-West lag window of std_dev_correlated\n";
  y << "  windows: " << t.windows << "\n  output_error: " << (t.output_error_used ? "true" : "false") << "\n";
  y << "  converged: " << (t.converged ? "true" : "false") << "\n";
  y << "  ceres: " << quoted(t.ceres_report) << "\n";
  if (s.has_rotational) {
    const auto& r = s.rotational;
    y << "rotational:\n  parameters:\n";
    writeParameters(y, r.uncertainty, "    ");
    y << "  gyro_bias_radps: [" << yamlNumber(r.gyro_bias_radps.x()) << ", " << yamlNumber(r.gyro_bias_radps.y()) << ", "
      << yamlNumber(r.gyro_bias_radps.z()) << "]\n";
    y << "  gyro_bias_std_radps: [" << yamlNumber(r.gyro_bias_std_radps.x()) << ", " << yamlNumber(r.gyro_bias_std_radps.y())
      << ", " << yamlNumber(r.gyro_bias_std_radps.z()) << "]\n";
    y << "  ceres: " << quoted(r.ceres_report) << "\n";
  }
  if (s.has_motor_lag) {
    y << "motor_lag:\n  parameters:\n";
    writeParameters(y, s.motor_lag.uncertainty, "    ");
    y << "  # the command between two logged samples, as the fit found it: held in this many\n"
      << "  # pieces per sample step (1: a controller at the log rate), 0: linear\n"
      << "  command_holds_per_step: " << s.motor_lag.command_holds_per_step << "\n";
    y << "  # one-step prediction errors of the lag: the speed sensor's noise, and what the lag\n"
      << "  # model misses per log step (the command between samples); the torque regressors\n"
      << "  # are the speeds smoothed with these\n"
      << "  rotor_speed_noise_rad_s: " << yamlNumber(std::sqrt(s.rotor_speed_noise.measurement_var)) << "\n"
      << "  lag_model_error_rad_s: " << yamlNumber(std::sqrt(s.rotor_speed_noise.process_var)) << "\n";
    y << "  ceres: " << quoted(s.motor_lag.ceres_report) << "\n";
  }
  const char* ax = "xyz";
  y << "validation:\n  specific_force:\n";
  for (int a = 0; a < 3; ++a) {
    if (!s.translational.axes[static_cast<std::size_t>(a)]) continue;
    const auto& m = s.validation.specific_force[static_cast<std::size_t>(a)];
    const auto& b = s.validation.specific_force_baseline[static_cast<std::size_t>(a)];
    y << "    " << ax[a] << ": {rmse: " << yamlNumber(m.rmse) << ", r2: " << yamlNumber(m.r2)
      << ", baseline_rmse: " << yamlNumber(b.rmse) << ", baseline_r2: " << yamlNumber(b.r2) << ", samples: " << m.samples << "}\n";
  }
  if (s.validation.has_angular_acceleration) {
    y << "  angular_acceleration:\n";
    for (int a = 0; a < 3; ++a) {
      const auto& m = s.validation.angular_acceleration[static_cast<std::size_t>(a)];
      y << "    " << ax[a] << ": {rmse: " << yamlNumber(m.rmse) << ", r2: " << yamlNumber(m.r2) << ", samples: " << m.samples << "}\n";
    }
  }
  y << "  open_loop_velocity:\n    horizon_s: " << yamlNumber(s.validation.open_loop_horizon_s)
    << "\n    steps: " << s.validation.open_loop_steps << "\n    runs: " << s.validation.open_loop_runs
    << "\n    rmse_mps: " << yamlNumber(s.validation.open_loop_velocity_rmse_mps)
    << "\n    baseline_rmse_mps: " << yamlNumber(s.validation.open_loop_velocity_rmse_baseline_mps) << "\n";
  y << "disturbance:  # residual the model leaves, per channel (EMC embedded-model form)\n";
  for (const auto& d : s.disturbance) {
    y << "  " << d.channel << ": {model: " << disturbanceKindName(d.kind) << ", unit: " << quoted(d.unit)
      << ", sigma: " << yamlNumber(d.sigma) << ", correlation_time_s: " << yamlNumber(d.correlation_time_s)
      << ", intensity: " << yamlNumber(d.intensity) << ", white_noise_sigma: " << yamlNumber(d.white_noise_sigma)
      << ", step_s: " << yamlNumber(d.step_s) << ", discrete_pole: " << yamlNumber(d.discrete_pole)
      << ", discrete_noise_variance: " << yamlNumber(d.discrete_noise_variance)
      << ", increment_correlation: " << yamlNumber(d.increment_correlation)
      << ", emc_disturbance_order: " << d.emc_disturbance_order << "}\n";
  }
  y << "warnings:\n";
  if (s.warnings.empty()) y << "  []\n";
  for (const auto& w : s.warnings) y << "  - " << quoted(w) << "\n";
  y << "wall_time_s: " << yamlNumber(s.wall_time_s) << "\n";
  return y.str();
}

std::string identifiedVehicleYaml(const IdentificationSummary& s) {
  std::ostringstream h;
  h << "Identified by flemc identify from " << s.log.source << ".\n";
  h << "Identified and used (1 sigma, robust to correlated residuals; naive sigma in brackets):\n";
  for (const auto& v : s.verdicts) {
    if (!v.accepted) continue;
    h << "  " << v.key << " = " << yamlNumber(v.value)
      << (std::isfinite(v.std_dev) ? " +- " + figure(v.std_dev) + " (" + figure(v.std_dev_naive) + ")"
                                   : std::string(" (no standard deviation: 1-D search)"))
      << "\n";
  }
  bool rejected = false;
  for (const auto& v : s.verdicts) rejected = rejected || !v.accepted;
  if (rejected) {
    h << "Identified but not used:\n";
    for (const auto& v : s.verdicts) {
      if (!v.accepted) h << "  " << v.key << " = " << yamlNumber(v.value) << ": " << v.reason << "\n";
    }
  }
  static constexpr std::string_view kFromPrior = "From the prior vehicle (not identified from this log):";
  h << kFromPrior;
  std::size_t column = kFromPrior.size();
  for (const auto& k : s.from_prior) {
    if (column > 0 && column + k.size() > kCommentWidth) {
      h << "\n ";
      column = 0;
    }
    h << " " << k;
    column += k.size() + 1;
  }
  h << "\n";
  if (s.log.data.rotor_input_kind != RotorInputKind::kRotorSpeed && s.vehicle.thrust_curve) {
    h << "The log has motor commands, not rotor speeds: the rotor thrust is the identified\n"
         "thrust_curve of the normalised command";
    if (s.translational.fitted[kBatteryGain])
      h << " at the log's reference battery voltage " << figure(s.translational.constants.battery_ref_V) << " V";
    h << ",\nfitted on commands from "
      << figure(lowestAirborneInput(s.log.data, s.translational.constants.input_scale))
      << " up (below and above that it is the fitted polynomial extended);\n"
         "flemc works in the equivalent rotor speeds it defines (rotor_speed_max at full command).\n";
  } else if (s.log.data.rotor_input_kind != RotorInputKind::kRotorSpeed) {
    h << "The log has motor commands, not rotor speeds: thrust_coefficient is the prior's; the\n"
         "identified command -> thrust map is in identification.yaml.\n";
  }
  return vehicleToYaml(s.vehicle, h.str());
}

void writeIdentificationOutputs(const IdentificationSummary& s, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  if (s.accepted()) writeFileAtomically(dir / "vehicle.yaml", identifiedVehicleYaml(s));
  writeFileAtomically(dir / "identification.yaml", identificationYaml(s));
  writeCsvTable(dir / "residuals.csv", s.residual_names, s.residual_columns);
}

}  // namespace flemc
