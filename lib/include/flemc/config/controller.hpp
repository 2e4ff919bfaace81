#pragma once
// The `controller:` configuration section: the gains and options of every controller. A gains
// file (gains.yaml, what `flemc tune` writes) holds the same keys at top level, so a config may
// name one instead of writing the section out:
//   controller: out/tune/gains.yaml              # relative to the config's folder
//   controller: {preset: gains.yaml, fl_emc: {cancel_known_terms: false}}   # with overrides
// Bare names are also looked up in <data dir>/gains/.

#include <filesystem>
#include <string>
#include <string_view>

#include "flemc/control/fl_emc_options.hpp"
#include "flemc/control/indi_controller.hpp"
#include "flemc/control/se3_controller.hpp"
#include "flemc/schema/reader.hpp"

namespace flemc {

struct ControllerConfig {
  static constexpr std::string_view kPresetFolder = "gains";

  FlEmcOptions fl_emc;
  Se3Options se3;
  IndiOptions indi;

  template <class V>
  void visit(V& v) {
    v.field("fl_emc", fl_emc,
            "FL-EMC: eigenvalues per channel group, disturbance model, measurements "
            "(docs/controllers.md)");
    v.field("se3", se3, "geometric SE(3) baseline (Lee, Leok, McClamroch 2010)");
    v.field("indi", indi,
            "incremental nonlinear dynamic inversion with flatness feed-forward (Smeur et al. "
            "2018, Tal and Karaman 2021)");
  }

  bool operator==(const ControllerConfig&) const = default;
};

/// Reads a gains file (the keys of a controller section at top level; may use `preset:`).
/// Throws ConfigError naming key, file and line.
ControllerConfig loadControllerFile(const std::filesystem::path& file,
                                    const ConfigLoadOptions& options = {});
/// The YAML of a gains file for `config` (readable by loadControllerFile and as a section).
std::string controllerToYaml(const ControllerConfig& config, std::string_view header = {});
/// Checks a ControllerConfig built in code with the reader's rules (ConfigError under
/// "controller").
void validateControllerConfig(const ControllerConfig& config);

}  // namespace flemc
