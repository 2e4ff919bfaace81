#include "flemc/config/campaign.hpp"

#include <stdexcept>
#include <string>

namespace flemc {

void CampaignConfig::check(const CheckContext& c) const {
  for (std::size_t i = 0; i < controllers.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      c.require(controllers[i] != controllers[j], elementKeyPath("controllers", i),
                "lists " + std::string(enumName(controllers[i])) + " twice");
}

const Scenario& campaignBaseScenario(const CampaignConfig& campaign,
                                     const SimulationConfig& simulation) {
  if (campaign.scenario.empty() && !simulation.scenarios.empty())
    return simulation.scenarios.front();
  for (const Scenario& s : simulation.scenarios)
    if (s.name == campaign.scenario) return s;
  throw std::out_of_range("campaign.scenario: no simulation scenario named \"" +
                          campaign.scenario + "\"");
}

const std::vector<ControllerKind>& campaignControllers(const CampaignConfig& campaign,
                                                       const SimulationConfig& simulation) {
  return campaign.controllers.empty() ? simulation.controllers : campaign.controllers;
}

}  // namespace flemc
