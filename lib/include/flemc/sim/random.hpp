#pragma once
// Seeded random numbers with bit-identical output on every platform: the mt19937_64 engine (its
// output sequence is fixed by the C++ standard; mt19937_64.hpp is our faster implementation of
// it) and our own uniform and normal transforms (std::normal_distribution and
// std::uniform_real_distribution are implementation-defined).

#include <bit>
#include <cstdint>

#include "flemc/model/types.hpp"
#include "flemc/sim/mt19937_64.hpp"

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
  kRotorSpeedSensor = 6,
};
std::uint64_t deriveSeed(std::uint64_t seed, RandomStream stream);

/// Uniform and standard-normal samples from one mt19937_64 stream.
class RandomSource {
 public:
  explicit RandomSource(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed);
  /// Uniform on [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> kMantissaShift) * kTwoToMinus53; }
  /// Standard normal N(0, 1): the ziggurat method of Marsaglia and Tsang (J. Stat. Softw. 5(8),
  /// 2000) with 256 layers; ~99 % of the samples cost one 64-bit draw and a multiply. That box
  /// test is inline, the rest (random.cpp) is not.
  double normal() {
    const BoxTry t = boxTry();
    return t.inside ? t.value : normalOutsideBox(t.layer, t.negative, t.x);
  }
  /// Three independent standard normals.
  Vec3 normal3() { const double a = normal(), b = normal(), c = normal(); return {a, b, c}; }

 private:
  // One draw: bits 0..7 pick the layer, bit 8 the sign, the top 53 bits form the uniform.
  static constexpr std::uint64_t kLayerMask = 255;
  static constexpr int kSignBit = 8;
  static constexpr std::uint64_t kSignMask = std::uint64_t{1} << kSignBit;
  static constexpr int kSignToFloatSign = 63 - kSignBit;  ///< moves bit 8 to the IEEE sign bit
  static constexpr int kMantissaShift = 11;
  static constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;

  /// One try of the ziggurat: x = u x_layer, accepted at once when inside the layer's box.
  struct BoxTry {
    int layer;
    bool negative;
    double x;
    bool inside;
    double value;  ///< +-x, when inside
  };
  BoxTry boxTry() {
    const std::uint64_t bits = engine_();
    BoxTry t;
    t.layer = static_cast<int>(bits & kLayerMask);
    t.negative = ((bits >> kSignBit) & 1U) != 0;
    const double u = static_cast<double>(bits >> kMantissaShift) * kTwoToMinus53;
    t.x = u * layer_edge_[t.layer];
    t.inside = t.x < layer_edge_[t.layer + 1];
    // -x by flipping the sign bit (x >= 0): the same value as t.negative ? -x : x, without a
    // branch on a random bit (the compiler emitted one, mispredicted half the time).
    t.value = std::bit_cast<double>(std::bit_cast<std::uint64_t>(t.x) ^
                                    ((bits & kSignMask) << kSignToFloatSign));
    return t;
  }
  /// The rest of normal() after a try (layer, sign, x) that missed its box: the wedge or the
  /// tail, then new tries. Scalars, not the BoxTry: passed in registers, nothing is spilled on
  /// the hot path to prepare this rare call.
  double normalOutsideBox(int layer, bool negative, double x);
  double normalTail(bool negative);

  Mt19937_64 engine_;
  const double* layer_edge_;  ///< the ziggurat's x_0 > x_1 > ... > x_256 = 0 (random.cpp)
};

}  // namespace flemc
