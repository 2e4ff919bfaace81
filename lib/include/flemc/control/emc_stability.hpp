#pragma once
// Linear stability check of one EMC channel: the designed controller and predictor closed around
// a linear plant that may differ from the embedded model in ways the tuner cares about. Cheap
// (a product of small dense matrices and one eigenvalue solve), so a tuner can reject a
// candidate design before simulating it.
//
// Plant: the same integrator chain, driven by plant_gain e^(i plant_phase) x (the command through
// a first-order actuator lag); output j measured with a pure delay of delay_steps[j] (+
// extra_delay_steps, fractional: linear interpolation between samples) and sampled at
// sample_rate_hz[j]: a control step uses a sample when one was taken since the previous step
// (as the simulator's sensors deliver them), so a 200 Hz sensor at 500 Hz gives gaps of 3, 2,
// 3, 2, ... steps. Controller: exactly EmcChannel (prediction form, gains scheduled on the
// gap, running in the past by its own design delays and predicting forward over the commands).
// The loop is periodic over the common sample period; the check takes the eigenvalues of its
// monodromy matrix. A complex gain (plant_phase != 0) makes the loop complex: stability for every
// phase up to phi is the periodic loop's phase margin (robustness_margins.hpp). With gain 1, no lag, no delay and samples every step the closed-loop
// eigenvalues are the placed ones (separation principle) -- the test of the whole assembly.

#include <Eigen/Core>
#include <array>
#include <limits>

#include "flemc/control/emc_channel.hpp"

namespace flemc {

/// A sample rate at or above the controller rate: a fresh sample every control step.
inline constexpr double kSampleEveryStep = std::numeric_limits<double>::infinity();

struct ChannelLoopConditions {
  /// Sample rate of output j [Hz]; kSampleEveryStep (default) or >= the controller rate: every
  /// step; 0: output j is never sampled.
  std::array<double, kMaxEmcOutputs> sample_rate_hz{kSampleEveryStep, kSampleEveryStep,
                                                    kSampleEveryStep, kSampleEveryStep};
  /// Output j's samples are this many control steps old when they arrive (>= 0).
  std::array<int, kMaxEmcOutputs> delay_steps{};
  double actuator_time_constant_s = 0.0;  ///< first-order lag of the command (0: none) [s]
  double plant_gain = 1.0;                ///< true command effectiveness / modelled (> 0)
  double plant_phase_rad = 0.0;           ///< phase of the loop gain (margin analysis)
  double extra_delay_steps = 0.0;         ///< added to every output's delay, fractional (>= 0)

  /// nullptr when consistent, else the violated rule.
  const char* violatedRule() const;
};

/// Longest common sample period the check accepts [control steps] (bounds its cost); rates
/// whose pattern does not repeat within it are rejected.
inline constexpr int kMaxCommonSamplePeriod = 1000;

struct ChannelStability {
  /// Per-control-step spectral radius: rho(monodromy)^(1 / period). < 1 means stable.
  double spectral_radius = 0.0;
  int period_steps = 1;  ///< the common sample period the monodromy spans
  /// Eigenvalues of the monodromy matrix over one common period (plant, lag, delay, predictor).
  Eigen::VectorXcd monodromy_eigenvalues;
};

/// Throws std::invalid_argument, naming the rule, for inconsistent conditions or sample rates
/// with no common period within kMaxCommonSamplePeriod steps.
ChannelStability checkChannelStability(const EmcChannelDesign& design,
                                       const ChannelLoopConditions& conditions);

}  // namespace flemc
