#pragma once
// Linear stability check of one EMC channel: the designed controller and predictor closed around
// a linear plant that may differ from the embedded model in ways the tuner cares about. Cheap
// (a product of small dense matrices and one eigenvalue solve), so a tuner can reject a
// candidate design before simulating it.
//
// Plant: the same integrator chain, driven by plant_gain x (the command through a first-order
// actuator lag); outputs measured with a pure delay and sampled every sample_period_steps[j]
// control steps (all sensors sample at step 0 of the common period). Controller: exactly
// EmcChannel (prediction form, gap-scheduled gains). With gain 1, no lag, no delay and samples
// every step the closed-loop eigenvalues are the placed ones (separation principle) -- the test
// of the whole assembly.

#include <array>

#include <Eigen/Core>

#include "flemc/core/emc_channel.hpp"

namespace flemc {

struct ChannelLoopConditions {
  /// Control steps between two samples of output j (>= 1); 0 = output j is never sampled.
  std::array<int, kMaxEmcOutputs> sample_period_steps{1, 1, 1, 1};
  int measurement_delay_steps = 0;     ///< all outputs are this many control steps old (>= 0)
  double actuator_time_constant_s = 0.0;  ///< first-order lag of the command (0: none) [s]
  double plant_gain = 1.0;             ///< true command effectiveness / modelled (> 0)

  /// nullptr when consistent, else the violated rule.
  const char* violatedRule() const;
};

/// Longest common sample period the check accepts [control steps] (bounds its cost).
inline constexpr int kMaxCommonSamplePeriod = 720;

struct ChannelStability {
  /// Per-control-step spectral radius: rho(monodromy)^(1 / period). < 1 means stable.
  double spectral_radius = 0.0;
  int period_steps = 1;  ///< the common sample period the monodromy spans
  /// Eigenvalues of the monodromy matrix over one common period (plant, lag, delay, predictor).
  Eigen::VectorXcd monodromy_eigenvalues;
};

/// conditions must be consistent (std::invalid_argument otherwise, naming the rule).
ChannelStability checkChannelStability(const EmcChannelDesign& design,
                                       const ChannelLoopConditions& conditions);

}  // namespace flemc
