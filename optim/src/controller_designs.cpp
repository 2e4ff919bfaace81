#include "flemc/optim/controller_designs.hpp"

#include <stdexcept>

namespace flemc {

std::unique_ptr<TunableController> makeTunableController(ControllerKind kind,
                                                         const Config& /*config*/) {
  throw std::runtime_error("controller " + std::string(enumName(kind)) +
                           " is not available yet (issue 4, control)");
}

std::string tunedControllerYaml(const Config& /*config*/, const std::vector<DesignValues>& /*designs*/) {
  throw std::runtime_error("the controller section is not available yet (issue 4, control)");
}

}  // namespace flemc
