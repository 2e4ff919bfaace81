#include "flemc/identify/joint_identification.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "flemc/config/vehicle.hpp"
#include "flemc/schema/rules.hpp"
#include "report_text.hpp"

namespace flemc {
namespace {

using identify_text::yamlNumber;
using identify_text::figure;
using identify_text::quoted;

void writeEstimates(std::ostringstream& y, const UncertaintySummary& u, const std::string& indent) {
  for (const auto& p : u.parameters) {
    if (p.fixed) continue;
    y << indent << p.name << ": {value: " << yamlNumber(p.value)
      << ", std_dev: " << (p.identifiable ? yamlNumber(p.std_dev) : std::string("null"));
    if (std::isfinite(p.std_dev_hac)) y << ", std_dev_correlated: " << yamlNumber(p.std_dev_hac);
    if (!p.identifiable) y << ", identifiable: false";
    y << "}\n";
  }
}

}  // namespace

JointIdentification identifyJointly(const IdentifyConfig& c, const Vehicle& prior,
                                    const std::vector<IdentificationSummary>& flights) {
  if (flights.empty()) throw std::invalid_argument("identify.logs: must name at least one log");
  JointIdentification j;
  TranslationalFitOptions to = translationalOptionsFrom(c);
  const IdentificationSummary& first = flights.front();
  if (first.has_motor_lag) to.rotor_lag = first.motor_lag;
  std::vector<const IdentificationData*> logs;
  std::vector<TranslationalFitResult> single;
  double input_rate_hz = first.rates.input_rate_hz;
  for (const auto& f : flights) {
    logs.push_back(&f.fit_data);
    single.push_back(f.translational);
    j.sources.push_back(f.log.source);
    input_rate_hz = std::min(input_rate_hz, f.rates.input_rate_hz);
  }
  j.fit = fitTranslationalJoint(logs, to, &single);

  // Each flight's held-out part, with its own terms, against its own hover baseline.
  const char* axes = "xyz";
  for (std::size_t l = 0; l < flights.size(); ++l) {
    const IdentificationSummary& f = flights[l];
    JointFlightValidation v;
    v.source = f.log.source;
    const TranslationalFitResult& fit = j.fit.flights[l];
    const auto pred = predictSpecificForce(f.validation_data, fit);
    const auto meas = measuredSpecificForce(f.validation_data, fit);
    const TranslationalFitResult base = hoverBaseline(f.fit_data, fit.source);
    const auto base_pred = predictSpecificForce(f.validation_data, base);
    const std::string name = "flight " + std::to_string(l + 1) + " (" + f.log.source + ")";
    if (f.validation_data.airborneCount() == 0) {
      j.refusals.push_back(name + ": no held-out samples: the joint fit cannot be checked against its hover baseline");
    }
    for (int a = 0; a < 3; ++a) {
      const auto ia = static_cast<std::size_t>(a);
      v.model[ia] = channelMetrics(pred, meas, f.validation_data.airborne, a);
      v.baseline[ia] = channelMetrics(base_pred, meas, f.validation_data.airborne, a);
      if (!fit.axes[ia] || f.validation_data.airborneCount() == 0) continue;
      if (!(v.model[ia].rmse < v.baseline[ia].rmse)) {
        j.refusals.push_back(name + ": held-out specific force " + axes[a] + ": the joint model (rmse " +
                             figure(v.model[ia].rmse) + " m/s^2) is no better than the flight's hover baseline (rmse " +
                             figure(v.baseline[ia].rmse) + " m/s^2)");
      }
    }
    j.validation.push_back(v);
  }

  IdentifiedParameters ip;
  ip.prior = &prior;
  ip.mass_kg = prior.mass_kg;
  ip.rotor_speed_input = first.log.data.rotor_input_kind == RotorInputKind::kRotorSpeed;
  ip.translational = &j.fit.shared;
  ip.motor_tau_min_s = to.motor_tau_min_s;
  ip.motor_tau_max_s = to.motor_tau_max_s;
  const MotorLagFitOptions lag_options;
  ip.motor_lag = first.has_motor_lag ? &first.motor_lag : nullptr;
  ip.motor_lag_min_s = lag_options.tau_min_s;
  ip.motor_lag_max_s = lag_options.tau_max_s;
  ip.rotational = first.has_rotational ? &first.rotational : nullptr;
  ip.input_rate_hz = input_rate_hz;
  ip.prior_moment_constant_m = momentConstantOf(prior);
  AssembledVehicle assembled = assembleVehicle(ip);
  j.vehicle = assembled.vehicle;
  j.verdicts = std::move(assembled.verdicts);
  j.from_prior = std::move(assembled.from_prior);
  try {
    readVehicleText(jointVehicleYaml(j), "vehicle.yaml");
  } catch (const std::exception& e) {
    j.refusals.push_back(std::string("the identified vehicle fails the vehicle rules of flemc config --check: ") +
                         e.what());
  }
  return j;
}

std::string jointIdentificationYaml(const JointIdentification& j) {
  std::ostringstream y;
  y << "# flemc identify, joint fit of several logs of one vehicle: the vehicle's parameters are\n"
    << "# shared, each flight has its own wind, accelerometer bias, battery gain and thrust scale.\n"
    << "# Each flight fitted on its own is in its folder; flights.yaml holds the spread.\n";
  y << "result:\n  accepted: " << (j.accepted() ? "true" : "false") << "\n  refusals:";
  if (j.refusals.empty()) y << " []";
  y << "\n";
  for (const auto& r : j.refusals) y << "    - " << quoted(r) << "\n";
  y << "  vehicle:\n";
  for (const auto& v : j.verdicts) {
    auto sigma = [](double x) { return std::isfinite(x) ? yamlNumber(x) : std::string("null"); };
    y << "    " << v.key << ": {value: " << yamlNumber(v.value) << ", std_dev: " << sigma(v.std_dev)
      << ", std_dev_naive: " << sigma(v.std_dev_naive) << ", accepted: " << (v.accepted ? "true" : "false");
    if (!v.accepted) y << ", reason: " << quoted(v.reason);
    y << "}\n";
  }
  y << "  from_prior: [";
  for (std::size_t i = 0; i < j.from_prior.size(); ++i) y << (i ? ", " : "") << j.from_prior[i];
  y << "]\n";
  const TranslationalFitResult& s = j.fit.shared;
  y << "shared:\n  input_scale: " << yamlNumber(s.constants.input_scale) << "\n  battery_reference_V: "
    << yamlNumber(s.constants.battery_ref_V) << "\n  parameters:\n";
  writeEstimates(y, s.uncertainty, "    ");
  if (s.motor_tau_searched) {
    y << "  motor_time_constant_s: " << yamlNumber(s.theta[kMotorTau])
      << "  # mean of the flights' 1-D searches (held in the joint fit)\n";
  }
  y << "  residual_variance_factor: " << yamlNumber(s.uncertainty.residual_variance_factor) << "\n";
  y << "  converged: " << (s.converged ? "true" : "false") << "\n  ceres: " << quoted(s.ceres_report) << "\n";
  y << "flights:\n";
  const char* ax = "xyz";
  for (std::size_t l = 0; l < j.fit.flights.size(); ++l) {
    y << "  - source: " << quoted(j.sources[l]) << "\n    own:\n";
    writeEstimates(y, j.fit.flights[l].uncertainty, "      ");
    y << "    held_out_specific_force:\n";
    for (int a = 0; a < 3; ++a) {
      const auto ia = static_cast<std::size_t>(a);
      if (!j.fit.flights[l].axes[ia]) continue;
      y << "      " << ax[a] << ": {rmse: " << yamlNumber(j.validation[l].model[ia].rmse)
        << ", r2: " << yamlNumber(j.validation[l].model[ia].r2) << ", baseline_rmse: " << yamlNumber(j.validation[l].baseline[ia].rmse)
        << ", samples: " << j.validation[l].model[ia].samples << "}\n";
    }
  }
  y << "warnings:\n";
  std::vector<std::string> warnings = s.warnings;
  for (const auto& w : s.uncertainty.warnings) warnings.push_back(w);
  if (warnings.empty()) y << "  []\n";
  for (const auto& w : warnings) y << "  - " << quoted(w) << "\n";
  return y.str();
}

std::string jointVehicleYaml(const JointIdentification& j) {
  std::ostringstream h;
  h << "Identified by flemc identify from " << j.sources.size() << " logs fitted jointly:\n";
  for (const auto& s : j.sources) h << "  " << s << "\n";
  h << "Identified and used (1 sigma of the joint fit, robust; naive in brackets):\n";
  for (const auto& v : j.verdicts) {
    if (!v.accepted) continue;
    h << "  " << v.key << " = " << yamlNumber(v.value)
      << (std::isfinite(v.std_dev) ? " +- " + figure(v.std_dev) + " (" + figure(v.std_dev_naive) + ")"
                                   : std::string(" (no standard deviation: 1-D search)"))
      << "\n";
  }
  h << "Inertia and the rotor lag from commanded speeds come from flight 1 alone (not fitted\n"
       "jointly); the flight-to-flight spread is in flights.yaml.\n";
  h << "From the prior vehicle:";
  for (const auto& k : j.from_prior) h << " " << k;
  h << "\n";
  return vehicleToYaml(j.vehicle, h.str());
}

}  // namespace flemc
