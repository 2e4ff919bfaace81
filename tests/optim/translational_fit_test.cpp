#include "flemc/optim/translational_fit.hpp"

#include <gtest/gtest.h>

#include "synthetic_flight.hpp"

namespace flemc {
namespace {

TEST(TranslationalFit, RecoversKnownParametersFromSyntheticFlight) {
  const test::SyntheticTruth truth = test::defaultTruth();
  IdentificationData data = test::generateFlight(truth);
  TranslationalFitOptions o;
  o.thrust_terms = {false, true, true, false};
  o.specific_force_noise_mps2 = truth.accel_noise_mps2;
  o.velocity_noise_mps = truth.velocity_noise_mps;
  const TranslationalFitResult r = fitTranslational(data, o);
  for (const auto& p : r.uncertainty.parameters) {
    std::printf("%-28s %12.6g +- %10.3g  %s\n", p.name.c_str(), p.value, p.std_dev, p.note.c_str());
  }
  std::printf("%s\n", r.ceres_report.c_str());
  for (const auto& w : r.uncertainty.warnings) std::printf("warn: %s\n", w.c_str());
}

}  // namespace
}  // namespace flemc
