#include "flemc/tune/controller_designs.hpp"

#include <stdexcept>

#include "flemc/schema/writer.hpp"
#include "flemc/tune/fl_emc_tunable.hpp"
#include "flemc/tune/indi_tunable.hpp"
#include "flemc/tune/se3_tunable.hpp"

namespace flemc {

namespace {

// The configured designs: the config's controller: section. The tuner searches some of its
// numbers and keeps every other option (measurement sets, disturbance order, latency) as given.
const FlEmcOptions& configuredFlEmc(const Config& config) { return config.controller.fl_emc; }
const Se3Options& configuredSe3(const Config& config) { return config.controller.se3; }
const IndiOptions& configuredIndi(const Config& config) { return config.controller.indi; }

}  // namespace

std::unique_ptr<TunableController> makeTunableController(ControllerKind kind,
                                                         const Config& config) {
  switch (kind) {
    case ControllerKind::kFlEmc:
      return std::make_unique<FlEmcTunable>(configuredFlEmc(config), config.vehicle);
    case ControllerKind::kSe3:
      return std::make_unique<Se3Tunable>(configuredSe3(config), config.vehicle);
    case ControllerKind::kIndi:
      return std::make_unique<IndiTunable>(configuredIndi(config), config.vehicle);
  }
  throw std::logic_error("makeTunableController: unknown controller kind");
}

std::string tunedControllerYaml(const Config& config, const std::vector<DesignValues>& designs) {
  FlEmcOptions fl_emc = configuredFlEmc(config);
  Se3Options se3 = configuredSe3(config);
  IndiOptions indi = configuredIndi(config);
  for (const auto& d : designs) {
    switch (d.kind) {
      case ControllerKind::kFlEmc:
        fl_emc = FlEmcTunable(fl_emc, config.vehicle).optionsWith(d.values);
        break;
      case ControllerKind::kSe3:
        se3 = Se3Tunable(se3, config.vehicle).optionsWith(d.values);
        break;
      case ControllerKind::kIndi:
        indi = IndiTunable(indi, config.vehicle).optionsWith(d.values);
        break;
    }
  }
  ConfigWriter writer;
  writer.addComment("flemc tune: the controller: section with the tuned values", 0);
  writer.writeField("fl_emc", fl_emc, "FL-EMC design (controller.fl_emc)", 0);
  writer.writeField("se3", se3, "SE(3) baseline gains (controller.se3)", 0);
  writer.writeField("indi", indi, "INDI gains (controller.indi)", 0);
  return writer.str();
}

}  // namespace flemc
