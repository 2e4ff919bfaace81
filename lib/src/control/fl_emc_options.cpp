#include "flemc/control/fl_emc_options.hpp"

#include <cassert>
#include <cmath>
#include <string>

#include "flemc/control/pole_placement.hpp"
#include "flemc/schema/validator.hpp"

namespace flemc {

MeasuredDerivatives measuredDerivatives(PositionMeasurementSet set) {
  switch (set) {
    case PositionMeasurementSet::kPosition:
      return MeasuredDerivatives::of(std::array{0});
    case PositionMeasurementSet::kPositionAcceleration:
      return MeasuredDerivatives::of(std::array{0, 2});
    case PositionMeasurementSet::kPositionAccelerationJerk:
      return MeasuredDerivatives::of(std::array{0, 2, 3});
  }
  return MeasuredDerivatives::of(std::array{0});
}

MeasuredDerivatives measuredDerivatives(YawMeasurementSet set) {
  return set == YawMeasurementSet::kAngleRate ? MeasuredDerivatives::of(std::array{0, 1})
                                              : MeasuredDerivatives::of(std::array{0});
}

std::array<double, kMaxEmcStates> PoleSet::eigenvalues(int count, double step_s) const {
  assert(count >= 1 && count <= kMaxEmcStates);
  std::array<double, kMaxEmcStates> lambda{};
  for (int k = 0; k < count; ++k) {
    if (!complementary_eigenvalues.empty()) {
      lambda[k] = 1.0 - complementary_eigenvalues[k];
    } else {
      assert(bandwidth_hz.has_value());
      const double f_k = *bandwidth_hz * std::pow(spread, k - 0.5 * (count - 1));
      lambda[k] = eigenvalueFromBandwidth(f_k, step_s);
    }
  }
  return lambda;
}

void FlEmcOptions::check(const CheckContext& c) const {
  const int m = disturbance_order;
  struct Loop {
    const PoleSet& poles;
    const char* key;
    int count;
  };
  const Loop loops[] = {
      {horizontal.control, "horizontal.control.complementary_eigenvalues", kMaxChainOrder},
      {horizontal.predictor, "horizontal.predictor.complementary_eigenvalues", kMaxChainOrder + m},
      {vertical.control, "vertical.control.complementary_eigenvalues", kMaxChainOrder},
      {vertical.predictor, "vertical.predictor.complementary_eigenvalues", kMaxChainOrder + m},
      {yaw.control, "yaw.control.complementary_eigenvalues", 2},
      {yaw.predictor, "yaw.predictor.complementary_eigenvalues", 2 + m},
  };
  checkDisturbanceModel(c);
  for (const Loop& loop : loops) {
    const auto size = static_cast<int>(loop.poles.complementary_eigenvalues.size());
    c.require(size == 0 || size == loop.count, loop.key,
              "must have " + std::to_string(loop.count) + " entries (one per pole), got " +
                  std::to_string(size));
  }
}

void FlEmcOptions::checkDisturbanceModel(const CheckContext& c) const {
  const DisturbanceModelOptions& d = disturbance_model;
  c.require(d.min_bandwidth_hz < d.max_bandwidth_hz, "disturbance_model.max_bandwidth",
            "must be above disturbance_model.min_bandwidth (" +
                std::to_string(d.min_bandwidth_hz) + " Hz)");
  if (!d.file) return;
  const std::pair<const PoleSet&, const char*> predictors[] = {
      {horizontal.predictor, "horizontal.predictor.complementary_eigenvalues"},
      {vertical.predictor, "vertical.predictor.complementary_eigenvalues"},
      {yaw.predictor, "yaw.predictor.complementary_eigenvalues"}};
  for (const auto& [poles, key] : predictors) {
    c.require(poles.complementary_eigenvalues.empty(), key,
              "cannot be given with disturbance_model.file (the identified model sets the "
              "disturbance order, so the number of predictor poles); give bandwidths");
  }
}

void FlEmcOptions::validate(const std::string& path) const { validateConfigStruct(*this, path); }

}  // namespace flemc
