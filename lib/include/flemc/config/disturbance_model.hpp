#pragma once
// Reading the `disturbance:` section of an identification.yaml (written by `flemc identify`) for
// controller.fl_emc.disturbance_model.file. Only that section is read; the rest of the file is
// the identification's business. Every problem is a ConfigError naming the file, the line and
// the field, and the config key that named the file.

#include <filesystem>
#include <string>

#include "flemc/control/identified_disturbance.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

struct ControllerConfig;

/// The six channels of the file's disturbance section; `named_by` is the config key that named
/// the file (shown in messages).
IdentifiedDisturbance loadIdentifiedDisturbance(const std::filesystem::path& file,
                                                const std::string& named_by);

/// Loads controller.fl_emc.disturbance_model.file into its `identified` member, the path taken
/// relative to the folder of the file that wrote the key (`locations`, as the reader recorded
/// them under `controller_path`), else relative to `fallback_dir`.
void loadControllerDisturbanceModel(ControllerConfig& controller, const LocationMap& locations,
                                    const std::string& controller_path,
                                    const std::filesystem::path& fallback_dir);

}  // namespace flemc
