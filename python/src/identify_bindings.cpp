// flemc.identify: the identify: section's fit of a flight log, as `flemc identify` runs it
// (flemc::runIdentification), with the summary as a dict and vehicle.yaml as text.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "bindings.hpp"
#include "flemc/identify/identification.hpp"

namespace flemc::python {
namespace {

namespace fs = std::filesystem;

void addParameters(py::dict& out, const UncertaintySummary& u) {
  for (const ParameterEstimate& p : u.parameters) {
    if (p.fixed) continue;
    py::dict d;
    d["value"] = p.value;
    d["std_dev"] = valueOrNone(p.identifiable, p.std_dev);
    d["identifiable"] = p.identifiable;
    d["note"] = p.note;
    out[py::str(p.name)] = d;
  }
}

py::dict channelDict(const ChannelMetrics& c) {
  py::dict d;
  d["r2"] = c.r2;
  d["rmse"] = c.rmse;
  d["samples"] = c.samples;
  return d;
}

py::dict validationDict(const IdentificationSummary& s) {
  const ValidationMetrics& v = s.validation;
  py::dict model, baseline;
  constexpr std::array<const char*, 3> kAxes{"x", "y", "z"};
  for (std::size_t a = 0; a < kAxes.size(); ++a) {
    if (!s.translational.axes[a]) continue;
    model[kAxes[a]] = channelDict(v.specific_force[a]);
    baseline[kAxes[a]] = channelDict(v.specific_force_baseline[a]);
  }
  py::dict d;
  d["specific_force"] = model;
  d["specific_force_baseline"] = baseline;
  d["open_loop_horizon_s"] = v.open_loop_horizon_s;
  d["open_loop_runs"] = v.open_loop_runs;
  d["open_loop_velocity_rmse_mps"] = v.open_loop_velocity_rmse_mps;
  d["open_loop_velocity_rmse_baseline_mps"] = v.open_loop_velocity_rmse_baseline_mps;
  return d;
}

py::dict identify(const PyConfig& c, const std::optional<fs::path>& log,
                  const py::object& progress) {
  Config config = c.config;
  // Absolute, so that runIdentification does not resolve it against the config's folder.
  if (log) {
    config.identify.log = fs::absolute(*log).string();
    config.identify.logs.reset();  // one log given, as `flemc identify --log` does
  }
  if (config.identify.logs) {
    throw std::invalid_argument(
        "identify: identify.logs (a joint fit of several flights) runs in `flemc identify`, not "
        "from Python yet: pass one of them as log=PATH");
  }
  if (config.identify.log.empty()) {
    throw std::invalid_argument(
        "identify: no flight log: set identify.log in the config or pass log=PATH");
  }
  IdentificationProgress on_stage;
  if (!progress.is_none()) {
    on_stage = [&](std::string_view stage, std::size_t index) {
      py::gil_scoped_acquire gil;
      progress(std::string(stage), index + 1, kIdentificationStages.size());
    };
  }
  IdentificationSummary s = withoutGil(
      [&] { return runIdentification(config.identify, config.vehicle, c.base_dir, on_stage); });
  py::dict parameters;
  addParameters(parameters, s.translational.uncertainty);
  if (s.has_rotational) addParameters(parameters, s.rotational.uncertainty);
  py::dict residuals;
  py::capsule owner = ownerCapsule(std::move(s.residual_columns));
  const auto& columns = *static_cast<const std::vector<std::vector<double>>*>(owner.get_pointer());
  for (std::size_t i = 0; i < s.residual_names.size(); ++i) {
    const auto& column = columns[i];
    residuals[py::str(s.residual_names[i])] = columnView(column.data(), column.size(), 1, owner);
  }
  py::dict out;
  out["source"] = s.log.source;
  out["rows"] = s.log.quality.rows_in;
  out["rows_used"] = s.log.quality.rows_out;
  out["airborne_samples"] = s.airborne_samples;
  out["fit_samples"] = s.fit_samples;
  out["validation_samples"] = s.validation_samples;
  out["parameters"] = parameters;
  out["validation"] = validationDict(s);
  out["warnings"] = s.warnings;
  out["accepted"] = s.accepted();  // false: vehicle_yaml is not a result to use (see refusals)
  out["refusals"] = s.refusals;
  out["from_prior"] = s.from_prior;
  out["wall_time_s"] = s.wall_time_s;
  out["residuals"] = residuals;
  out["vehicle"] = s.vehicle;
  out["vehicle_yaml"] = identifiedVehicleYaml(s);
  out["identification_yaml"] = identificationYaml(s);
  return out;
}

}  // namespace

void bindIdentify(py::module_& m) {
  m.def("identify", &identify, py::arg("config"), py::arg("log") = py::none(),
        py::arg("progress") = py::none(),
        "identify(config, log=None, progress=None) -> dict\n\n"
        "Fits the vehicle (thrust map, drag, inertia, motor lag, biases, wind) to a flight log "
        "with Ceres, as `flemc identify` does. log: a canonical CSV or PX4 .ulg path, "
        "replacing the config's identify.log. progress: called as progress(stage, done, total) "
        "as each stage starts (read log, motor lag, translational fit, validation, rotational "
        "fit, disturbance; done counts from 1), an exception raised there stops the fit. "
        "Releases the GIL.\n\n"
        "Returns {source, rows, rows_used, airborne_samples, fit_samples, validation_samples, "
        "parameters: {name: {value, std_dev (None when not identifiable), identifiable, "
        "note}} in SI units, validation: held-out specific-force R^2 and RMSE [m/s^2] per "
        "axis (model and hover baseline) and the open-loop velocity error [m/s], warnings, "
        "accepted (false: identify would write no vehicle.yaml), refusals (why), from_prior "
        "(vehicle keys holding the prior's value), wall_time_s [s], residuals: arrays per column of residuals.csv, vehicle (a "
        "flemc.Vehicle), vehicle_yaml (vehicle.yaml's text, usable as a vehicle: section), "
        "identification_yaml}. flemc.LogError for a log that cannot be read.");
}

}  // namespace flemc::python
