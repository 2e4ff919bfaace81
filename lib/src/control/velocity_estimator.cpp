#include "flemc/control/velocity_estimator.hpp"

#include "flemc/control/pole_placement.hpp"

namespace flemc {
namespace {

constexpr int kChainOrder = 2;  ///< p, v
/// The predictor's control law is not used; its poles are placed anyway (any stable set).
constexpr double kUnusedControlEigenvalue = 0.5;

EmcChannelDesign design(double bandwidth_hz, double step_s, int position_delay_steps) {
  EmbeddedModelSpec spec;
  spec.chain_order = kChainOrder;
  spec.disturbance_order = DisturbanceOrder::kRandomWalk;
  spec.measured = MeasuredDerivatives::of(std::array{0});
  spec.step_s = step_s;
  spec.delay_steps[0] = position_delay_steps;
  const std::array<double, kChainOrder> control{kUnusedControlEigenvalue,
                                                kUnusedControlEigenvalue};
  const double lambda = eigenvalueFromBandwidth(bandwidth_hz, step_s);
  const std::array<double, kChainOrder + 1> predictor{lambda, lambda, lambda};
  return EmcChannelDesign(spec, control, predictor);
}

}  // namespace

VelocityEstimator::VelocityEstimator(double bandwidth_hz, double step_s,
                                     int position_delay_steps)
    : design_(design(bandwidth_hz, step_s, position_delay_steps)) {}

void VelocityEstimator::reset(const Vec3& p_W, const Vec3& v_W) {
  for (int axis = 0; axis < 3; ++axis) {
    EmcVector x0(kChainOrder + 1);
    x0 << p_W[axis], v_W[axis], 0.0;
    axes_[axis].reset(design_, x0);
  }
}

void VelocityEstimator::predict(const Vec3& a_W, const Vec3& p_W, bool fresh_position) {
  EmcOutputVector y(1);
  FreshSamples fresh{};
  fresh[0] = fresh_position;
  for (int axis = 0; axis < 3; ++axis) {
    y(0) = p_W[axis];
    axes_[axis].predict(design_, a_W[axis], y, fresh);
  }
}

Vec3 VelocityEstimator::position() const {
  return Vec3(axes_[0].state()(0), axes_[1].state()(0), axes_[2].state()(0));
}

Vec3 VelocityEstimator::velocity() const {
  return Vec3(axes_[0].state()(1), axes_[1].state()(1), axes_[2].state()(1));
}

}  // namespace flemc
