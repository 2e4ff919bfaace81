#pragma once
// Several logs of one vehicle identified together: the translational fit shares the vehicle's
// parameters across the flights and gives each flight its own wind, accelerometer bias,
// battery gain and thrust scale (fitTranslationalJoint); each flight's held-out part is
// checked against its own hover baseline, and the vehicle is assembled from the joint fit by
// the usual acceptance.

#include <array>
#include <string>
#include <vector>

#include "flemc/config/identify.hpp"
#include "flemc/identify/acceptance.hpp"
#include "flemc/identify/identification.hpp"
#include "flemc/identify/translational_fit.hpp"
#include "flemc/identify/validation.hpp"
#include "flemc/model/vehicle.hpp"

namespace flemc {

/// One flight's held-out specific force under the joint fit (with its own terms).
struct JointFlightValidation {
  std::string source;
  std::array<ChannelMetrics, 3> model{};
  std::array<ChannelMetrics, 3> baseline{};  ///< the flight's hover baseline
};

struct JointIdentification {
  JointTranslationalFitResult fit;
  std::vector<JointFlightValidation> validation;
  Vehicle vehicle;
  std::vector<ParameterVerdict> verdicts;
  std::vector<std::string> from_prior;
  /// Why no joint vehicle.yaml is written (a flight's held-out part no better than its hover
  /// baseline, no held-out samples, the vehicle rules); empty when accepted.
  std::vector<std::string> refusals;
  bool accepted() const { return refusals.empty(); }
  std::vector<std::string> sources;
};

/// The joint fit of the flights' fit parts (each summary as runIdentification returned it, with
/// the same config). The rotational values and the rotor lag from commanded vs measured speeds
/// are not fitted jointly: the vehicle takes them from flight 1.
JointIdentification identifyJointly(const IdentifyConfig& config, const Vehicle& prior,
                                    const std::vector<IdentificationSummary>& flights);

/// identification.yaml of the joint fit: shared parameters, per-flight terms, per-flight
/// validation, verdicts and refusals.
std::string jointIdentificationYaml(const JointIdentification& joint);
/// vehicle.yaml of the joint fit.
std::string jointVehicleYaml(const JointIdentification& joint);

}  // namespace flemc
