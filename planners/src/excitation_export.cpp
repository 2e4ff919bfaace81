#include "flemc/planners/excitation_export.hpp"

#include <yaml-cpp/yaml.h>

namespace flemc {

std::string renderExcitationYaml(const ExcitationDesign& d) {
  static constexpr const char* kChannelNames[kExcitationChannels] = {"x_m", "y_m", "z_m", "psi_rad"};
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "scale" << YAML::Value << d.scale;
  out << YAML::Key << "limiting" << YAML::Value << d.limiting;
  out << YAML::Key << "information_gain_initial" << YAML::Value << d.initial_gain;
  out << YAML::Key << "information_gain" << YAML::Value << d.gain;
  out << YAML::Key << "designs_scored" << YAML::Value << d.evaluations;
  out << YAML::Key << "design_time_ms" << YAML::Value << d.solve_time_ms;
  out << YAML::Key << "channels" << YAML::Value << YAML::BeginMap;
  for (int c = 0; c < kExcitationChannels; ++c) {
    const Multisine& m = d.channels[static_cast<std::size_t>(c)];
    out << YAML::Key << kChannelNames[c] << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "log_weight" << YAML::Value << d.log_weights[static_cast<std::size_t>(c)];
    out << YAML::Key << "slope" << YAML::Value << d.slopes[static_cast<std::size_t>(c)];
    out << YAML::Key << "frequencies_hz" << YAML::Value << YAML::Flow << m.frequencies_hz;
    out << YAML::Key << "amplitudes" << YAML::Value << YAML::Flow << m.amplitudes;
    out << YAML::Key << "phases_rad" << YAML::Value << YAML::Flow << m.phases_rad;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (int i = 0; i < kNumIdentificationParameters; ++i) {
    out << YAML::Key << std::string(identificationParameterName(i)) << YAML::Value << YAML::Flow
        << YAML::BeginMap << YAML::Key << "prior_sigma" << YAML::Value << d.prior_sigma[i]
        << YAML::Key << "predicted_sigma" << YAML::Value << d.posterior_sigma[i] << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace flemc
