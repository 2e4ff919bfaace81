// INDI's attitude loop on the Crazyflie's slow rotors, linearised (indi_attitude_loop.hpp):
// why a lighter truth limit-cycled (campaign run 429) while the thrust-axis residual stayed in
// the W-frame disturbance, and that with it measured as a thrust effectiveness the loop no
// longer depends on the truth's thrust per mass.
#include "control/indi_attitude_loop.hpp"

#include <gtest/gtest.h>

namespace flemc {
namespace {

/// The Crazyflie preset's rotor time constant [s] (data/vehicles/crazyflie.yaml).
constexpr double kCrazyflieLag_s = 0.072;

/// Campaign run 429 (experiments/campaign): truth thrust per mass 1.52x the model's, torque
/// effectiveness 1.075 / 0.963, rotors 0.846x the preset's lag, 6 ms of unstated attitude latency.
testing::IndiAttitudeLoop run429(double tilt_feedback) {
  testing::IndiAttitudeLoop loop;
  loop.model_lag_s = kCrazyflieLag_s;
  loop.truth_lag_s = 0.846 * kCrazyflieLag_s;
  loop.torque_effectiveness = 1.075 / 0.963;
  loop.attitude_latency_s = 0.006;
  loop.tilt_feedback = tilt_feedback;
  return loop;
}

constexpr double kRun429ThrustEffectiveness = 1.075 / 0.706;

TEST(IndiAttitudeLoop, TheCrazyfliesNominalLoopIsLightlyDamped) {
  // Default gains (20 rad/s, kOmega 80) against 72 ms rotors: stable, but the least-damped mode
  // (about 32 rad/s) has a damping of only 0.12 (0.35 with the hummingbird's 18.75 ms).
  testing::IndiAttitudeLoop loop;
  loop.model_lag_s = loop.truth_lag_s = kCrazyflieLag_s;
  EXPECT_LT(loop.spectralRadius(), 1.0);
  EXPECT_NEAR(loop.leastDamping(), 0.12, 0.01);
  loop.model_lag_s = loop.truth_lag_s = 0.01875;
  EXPECT_NEAR(loop.leastDamping(), 0.35, 0.01);
}

TEST(IndiAttitudeLoop, ALighterTruthInTheDisturbanceDestabilisesItAndAMeasuredEffectivenessDoesNot) {
  // The W-frame disturbance of the old design: the residual (1.52 - 1) t_f along the thrust axis
  // fed back from the measured tilt. Unstable (the 5 Hz limit cycle of run 429); without the
  // feed-forward path only barely stable. With kappa measured the path is gone: stable, and the
  // loop is the same for any thrust effectiveness.
  const testing::IndiAttitudeLoop old_design = run429(kRun429ThrustEffectiveness - 1.0);
  EXPECT_GT(old_design.spectralRadius(), 1.0);
  testing::IndiAttitudeLoop without_feed_forward = old_design;
  without_feed_forward.disturbance_feed_forward_hz = 0.0;
  EXPECT_LT(without_feed_forward.spectralRadius(), 1.0);
  const testing::IndiAttitudeLoop measured = run429(0.0);
  EXPECT_LT(measured.spectralRadius(), 1.0);
  EXPECT_GT(measured.leastDamping(), 0.15);
  // A thrust effectiveness of 1.5 with up to 10 ms of attitude latency: unstable for the old
  // design at every latency, stable for the measured one.
  for (const double latency_s : {0.0, 0.005, 0.01}) {
    testing::IndiAttitudeLoop old_loop = run429(0.5);
    old_loop.truth_lag_s = kCrazyflieLag_s;
    old_loop.attitude_latency_s = latency_s;
    EXPECT_GT(old_loop.spectralRadius(), 1.0) << latency_s;
    testing::IndiAttitudeLoop new_loop = old_loop;
    new_loop.tilt_feedback = 0.0;
    EXPECT_LT(new_loop.spectralRadius(), 1.0) << latency_s;
  }
}

}  // namespace
}  // namespace flemc
