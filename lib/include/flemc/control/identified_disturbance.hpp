#pragma once
// The disturbance model `flemc identify` writes (identification.yaml, `disturbance:` section),
// as the FL-EMC design takes it: per channel the kind of process, its driving intensity and the
// embedded-model disturbance order it suggests. Read by config/disturbance_model.hpp.

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "flemc/schema/fields.hpp"

namespace flemc {

enum class IdentifiedDisturbanceKind { kWhite, kGaussMarkov, kRandomWalk };

template <>
struct EnumNames<IdentifiedDisturbanceKind> {
  static constexpr std::array<std::pair<IdentifiedDisturbanceKind, std::string_view>, 3> kNames{
      {{IdentifiedDisturbanceKind::kWhite, "white"},
       {IdentifiedDisturbanceKind::kGaussMarkov, "gauss_markov"},
       {IdentifiedDisturbanceKind::kRandomWalk, "random_walk"}}};
};

/// One channel: continuous form dd/dt = -d / tau + w (random walk: no decay), E[w w] = q delta.
struct IdentifiedDisturbanceChannel {
  IdentifiedDisturbanceKind kind = IdentifiedDisturbanceKind::kWhite;
  double intensity = 0.0;           ///< q, PSD of the driving noise [unit^2 / s]
  double correlation_time_s = 0.0;  ///< tau (Gauss-Markov; 0 otherwise) [s]
  double white_noise_sigma = 0.0;   ///< white part seen on top (informative) [unit]
  int emc_disturbance_order = 1;    ///< 1 random walk, 2 random drift

  /// White (or no driving noise): nothing for a Kalman design to use.
  bool white() const { return kind == IdentifiedDisturbanceKind::kWhite || !(intensity > 0.0); }
  bool operator==(const IdentifiedDisturbanceChannel&) const = default;
};

/// The channels in the file's names, in this order.
inline constexpr std::array<std::string_view, 6> kIdentifiedDisturbanceChannels{
    "specific_force_x",       "specific_force_y",       "specific_force_z",
    "angular_acceleration_x", "angular_acceleration_y", "angular_acceleration_z"};

struct IdentifiedDisturbance {
  std::string source;  ///< the file it was read from (empty: none)
  std::array<IdentifiedDisturbanceChannel, kIdentifiedDisturbanceChannels.size()> channels{};

  bool loaded() const { return !source.empty(); }
  const IdentifiedDisturbanceChannel& channel(int index) const { return channels[index]; }
  bool operator==(const IdentifiedDisturbance&) const = default;
};

}  // namespace flemc
