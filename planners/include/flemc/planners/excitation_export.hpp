#pragma once
// excitation.yaml, written by `flemc plan` mode excitation beside the usual plan files: the
// designed multisines (frequencies, amplitudes, phases per channel), the scale the limits allowed
// and the limit that bound it, the information gain of the first and the final design, and per
// identify parameter the prior and the predicted standard deviation.

#include <string>

#include "flemc/planners/excitation_design.hpp"

namespace flemc {

std::string renderExcitationYaml(const ExcitationDesign& design);

}  // namespace flemc
