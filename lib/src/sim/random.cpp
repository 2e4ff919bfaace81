#include "flemc/sim/random.hpp"

#include <array>
#include <cmath>

namespace flemc {

std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  // SplitMix64 (Steele, Lea, Flood 2014) applied to seed + stream * golden-ratio increment.
  std::uint64_t z = seed + (stream + 1) * 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t deriveSeed(std::uint64_t seed, RandomStream stream) {
  return deriveSeed(seed, static_cast<std::uint64_t>(stream));
}

namespace {

/// Ziggurat for the unnormalised density f(x) = exp(-x^2 / 2), x >= 0, in kLayers layers of equal
/// area kLayerArea. Layer i >= 1 is the box [0, x_i] x [f(x_i), f(x_{i+1})]; layer 0 is the box
/// [0, r] x [0, f(r)] plus the tail beyond r, drawn as a box of pseudo-width x_0 = v / f(r).
/// r and v for 256 layers are Marsaglia and Tsang's (2000).
constexpr int kLayers = 256;
constexpr double kTailStart = 3.6541528853610088;   ///< r
constexpr double kLayerArea = 0.00492867323399;     ///< v

double density(double x) { return std::exp(-0.5 * x * x); }

struct ZigguratTables {
  std::array<double, kLayers + 1> x{};  ///< layer edges, x_0 > x_1 = r > ... > x_256 = 0
  std::array<double, kLayers + 1> f{};  ///< f(x_i)
  ZigguratTables() {
    x[0] = kLayerArea / density(kTailStart);
    x[1] = kTailStart;
    for (int i = 1; i < kLayers - 1; ++i)
      x[i + 1] = std::sqrt(-2.0 * std::log(kLayerArea / x[i] + density(x[i])));
    x[kLayers] = 0.0;
    for (int i = 0; i <= kLayers; ++i) f[i] = density(x[i]);
  }
};

const ZigguratTables& zigguratTables() {
  static const ZigguratTables tables;
  return tables;
}

}  // namespace

void RandomSource::reseed(std::uint64_t seed) {
  static_assert(kLayerMask == kLayers - 1);
  engine_.seed(seed);
  layer_edge_ = zigguratTables().x.data();  // built here, outside any hot loop
}

double RandomSource::normalOutsideBox(int layer, bool negative, double x) {
  const ZigguratTables& z = zigguratTables();
  for (;;) {
    if (layer == 0) return normalTail(negative);
    // The wedge between the curve and the box: accept under the curve.
    const double y = z.f[layer] + uniform() * (z.f[layer + 1] - z.f[layer]);
    if (y < density(x)) return negative ? -x : x;
    const BoxTry t = boxTry();
    if (t.inside) return t.value;  // inside the box under the curve
    layer = t.layer;
    negative = t.negative;
    x = t.x;
  }
}

double RandomSource::normalTail(bool negative) {
  // Marsaglia's tail method: x = r + a with a ~ Exp(r), accepted with probability exp(-a^2/2).
  for (;;) {
    const double a = -std::log(1.0 - uniform()) / kTailStart;
    const double b = -std::log(1.0 - uniform());
    if (2.0 * b > a * a) return negative ? -(kTailStart + a) : kTailStart + a;
  }
}

}  // namespace flemc
