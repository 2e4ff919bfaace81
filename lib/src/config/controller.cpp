#include "flemc/config/controller.hpp"

#include "flemc/config/disturbance_model.hpp"
#include "flemc/schema/validator.hpp"
#include "flemc/schema/writer.hpp"

namespace flemc {

ControllerConfig loadControllerFile(const std::filesystem::path& file,
                                    const ConfigLoadOptions& options) {
  ControllerConfig config;
  ConfigReader reader(options);
  reader.readFile(file, config);
  loadControllerDisturbanceModel(config, reader.locations(), "", file.parent_path());
  return config;
}

std::string controllerToYaml(const ControllerConfig& config, std::string_view header) {
  return toConfigYaml(config, header);
}

void validateControllerConfig(const ControllerConfig& config) {
  validateConfigStruct(config, "controller");
}

}  // namespace flemc
