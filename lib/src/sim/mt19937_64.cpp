#include "flemc/sim/mt19937_64.hpp"

namespace flemc {
namespace {

// The mt19937_64 parameters of [rand.predef] (word size 64, n = 312).
constexpr int kMiddle = 156;                              ///< m
constexpr int kSeparation = 31;                           ///< r: low bits taken from x_{i+1}
constexpr std::uint64_t kTwistXor = 0xb5026f5aa96619e9ULL;  ///< a
constexpr std::uint64_t kSeedMultiplier = 6364136223846793005ULL;  ///< f
constexpr int kSeedShift = 62;                            ///< w - 2
constexpr std::uint64_t kLowerMask = (std::uint64_t{1} << kSeparation) - 1;
constexpr std::uint64_t kUpperMask = ~kLowerMask;

/// x_{i+n} = x_{i+m} xor ((upper(x_i) | lower(x_{i+1})) A), A the companion matrix of a:
/// y A = (y >> 1) xor (a if y is odd). Branch-free, so the loops vectorise.
std::uint64_t nextWord(std::uint64_t x_i, std::uint64_t x_next, std::uint64_t x_middle) {
  const std::uint64_t y = (x_i & kUpperMask) | (x_next & kLowerMask);
  return x_middle ^ (y >> 1) ^ ((std::uint64_t{0} - (y & 1U)) & kTwistXor);
}

}  // namespace

void Mt19937_64::seed(std::uint64_t seed) {
  state_[0] = seed;
  for (int i = 1; i < kStateSize; ++i) {
    const std::uint64_t previous = state_[i - 1];
    state_[i] = kSeedMultiplier * (previous ^ (previous >> kSeedShift)) +
                static_cast<std::uint64_t>(i);
  }
  next_ = kStateSize;  // the first draw twists, as the standard's engine does
}

void Mt19937_64::twist() {
  std::uint64_t* x = state_.data();
  constexpr int n = kStateSize;
  // In place: x_{i+m} is still the old word for i < n - m, already the new one after.
  for (int i = 0; i < n - kMiddle; ++i) x[i] = nextWord(x[i], x[i + 1], x[i + kMiddle]);
  for (int i = n - kMiddle; i < n - 1; ++i) x[i] = nextWord(x[i], x[i + 1], x[i + kMiddle - n]);
  x[n - 1] = nextWord(x[n - 1], x[0], x[kMiddle - 1]);
  next_ = 0;
}

}  // namespace flemc
