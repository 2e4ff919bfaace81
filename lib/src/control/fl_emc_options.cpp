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
  for (const Loop& loop : loops) {
    const auto size = static_cast<int>(loop.poles.complementary_eigenvalues.size());
    c.require(size == 0 || size == loop.count, loop.key,
              "must have " + std::to_string(loop.count) + " entries (one per pole), got " +
                  std::to_string(size));
  }
}

void FlEmcOptions::validate(const std::string& path) const { validateConfigStruct(*this, path); }

}  // namespace flemc
