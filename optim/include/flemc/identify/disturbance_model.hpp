#pragma once
// Disturbance model from the residual the fitted model does not explain, per channel: a
// first-order Gauss-Markov process (correlation time, standard deviation, driving intensity) or
// a random walk, plus the white measurement noise on top. Estimated from the residual's
// autocovariances at lags L and 2L (an AR(1) process plus white noise has c(L) = s^2 rho^L), so
// sensor noise does not masquerade as a fast disturbance.
//
// Continuous form: dd/dt = -d / tau + w, E[w w] = q delta (q = 2 s^2 / tau); random walk q only.
// Discrete form at step T, as the EMC embedded model uses it (DESIGN.md: x_d(i+1) = A_d x_d + w_d):
//   a = exp(-T / tau), var(w_d) = s^2 (1 - a^2);  random walk: a = 1, var(w_d) = q T.

#include <string>
#include <vector>

namespace flemc {

/// Lag-1 correlation of the increments above which a residual looks like a random drift.
inline constexpr double kDriftIncrementCorrelation = 0.3;

enum class DisturbanceKind { kWhite, kGaussMarkov, kRandomWalk };

struct DisturbanceOptions {
  /// A correlation time longer than this fraction of the fitted data's duration cannot be told
  /// from a random walk (a mean-removed random walk over a record of length L shows an apparent
  /// correlation time of about L / 10).
  double random_walk_fraction = 0.05;
  void validate() const;
};

struct DisturbanceChannelModel {
  std::string channel;                ///< e.g. "specific_force_x"
  std::string unit;                   ///< unit of the disturbance (e.g. m/s^2)
  DisturbanceKind kind = DisturbanceKind::kWhite;
  double sigma = 0.0;                 ///< stationary standard deviation (Gauss-Markov) [unit]
  double correlation_time_s = 0.0;    ///< [s] (Gauss-Markov)
  double intensity = 0.0;             ///< q: PSD of the driving white noise [unit^2 / s]
  double white_noise_sigma = 0.0;     ///< white part (measurement noise) [unit]
  double step_s = 0.0;                ///< T of the discrete form (median sample step) [s]
  double discrete_pole = 0.0;         ///< a
  double discrete_noise_variance = 0.0;  ///< var(w_d) [unit^2]
  /// Order of the EMC embedded disturbance model this channel suggests (DESIGN.md; the FL-EMC
  /// option disturbance_order): 2 (random drift) when the residual's increments are themselves
  /// persistent (lag-1 correlation above kDriftIncrementCorrelation), else 1 (random walk).
  int emc_disturbance_order = 1;
  double increment_correlation = 0.0;  ///< lag-1 correlation of the residual's increments
  std::size_t samples = 0;
};

/// Fits one channel from residual samples at times t_s over the samples where mask is 1
/// (contiguous runs; pairs never cross a masked-out sample).
DisturbanceChannelModel fitDisturbanceChannel(const std::vector<double>& residual,
                                              const std::vector<double>& t_s,
                                              const std::vector<char>& mask,
                                              const std::string& channel, const std::string& unit,
                                              const DisturbanceOptions& options = {});

const char* disturbanceKindName(DisturbanceKind kind);

}  // namespace flemc
