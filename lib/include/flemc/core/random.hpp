#pragma once
// Seeded random numbers with bit-identical output on every platform: the mt19937_64 engine (its
// output sequence is fixed by the C++ standard; mt19937_64.hpp is our faster implementation of
// it) and our own uniform and normal transforms (std::normal_distribution and
// std::uniform_real_distribution are implementation-defined).

#include <cstdint>

#include "flemc/core/mt19937_64.hpp"
#include "flemc/core/types.hpp"

namespace flemc {

/// Seed of an independent stream `stream` derived from one run seed (SplitMix64 finaliser).
/// Every noise source of a run draws from its own stream, so enabling or re-rating one sensor
/// never changes the noise another one sees.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

/// Streams of one simulation run (arguments of deriveSeed).
enum class RandomStream : std::uint64_t {
  kPositionSensor = 1,
  kAttitudeSensor = 2,
  kGyro = 3,
  kAccelerometer = 4,
  kTurbulence = 5,
};
std::uint64_t deriveSeed(std::uint64_t seed, RandomStream stream);

/// Uniform and standard-normal samples from one mt19937_64 stream.
class RandomSource {
 public:
  explicit RandomSource(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed);
  /// Uniform on [0, 1) with 53 random bits.
  double uniform();
  /// Standard normal N(0, 1): the ziggurat method of Marsaglia and Tsang (J. Stat. Softw. 5(8),
  /// 2000) with 256 layers; ~99 % of the samples cost one 64-bit draw and a multiply.
  double normal();
  /// Three independent standard normals.
  Vec3 normal3() { const double a = normal(), b = normal(), c = normal(); return {a, b, c}; }

 private:
  double normalTail(bool negative);
  Mt19937_64 engine_;
};

}  // namespace flemc
