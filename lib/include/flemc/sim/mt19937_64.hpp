#pragma once
// MT19937-64, the 64-bit Mersenne Twister of Nishimura (ACM TOMACS 10(4), 2000) with the
// parameters the C++ standard fixes for std::mt19937_64 ([rand.predef]): the same seeding and the
// same output sequence, so every seeded result is that of the standard engine. Ours twists the
// whole state in straight, branch-free loops the compiler vectorises, and a draw (an array read
// and the tempering) is inline: measured about 3.5 times cheaper per draw than libstdc++'s
// engine (the simulator draws ~10^5 numbers per simulated 10 s).

#include <array>
#include <cstdint>

namespace flemc {

class Mt19937_64 {
 public:
  static constexpr int kStateSize = 312;  ///< n
  static constexpr std::uint64_t kDefaultSeed = 5489;

  explicit Mt19937_64(std::uint64_t seed = kDefaultSeed) { this->seed(seed); }
  /// The standard's seeding: x_0 = seed, x_i = f (x_{i-1} xor (x_{i-1} >> 62)) + i.
  void seed(std::uint64_t seed);
  std::uint64_t operator()() {
    if (next_ == kStateSize) twist();
    return temper(state_[next_++]);
  }

 private:
  /// The standard's tempering (u, d, s, b, t, c, l of [rand.predef]).
  static std::uint64_t temper(std::uint64_t z) {
    z ^= (z >> 29) & 0x5555555555555555ULL;
    z ^= (z << 17) & 0x71d67fffeda60000ULL;
    z ^= (z << 37) & 0xfff7eee000000000ULL;
    return z ^ (z >> 43);
  }
  /// Advances the state by n words.
  void twist();

  std::array<std::uint64_t, kStateSize> state_{};
  int next_ = kStateSize;
};

}  // namespace flemc
