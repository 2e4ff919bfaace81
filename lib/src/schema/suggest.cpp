#include "flemc/schema/suggest.hpp"

#include <algorithm>
#include <cctype>
#include <numeric>

namespace flemc {

namespace {
// Shortest fragment accepted as an abbreviation ("thr" for "thrust_coefficient").
constexpr std::size_t kMinPrefixLength = 3;

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

bool isPrefixOf(std::string_view prefix, std::string_view word) {
  if (prefix.size() < kMinPrefixLength || prefix.size() > word.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (lower(prefix[i]) != lower(word[i])) return false;
  return true;
}
}  // namespace

std::size_t editDistance(std::string_view a, std::string_view b) {
  // Optimal string alignment: Levenshtein plus adjacent transpositions ("gian" -> "gain" = 1).
  const std::size_t n = b.size();
  std::vector<std::size_t> before(n + 1), previous(n + 1), current(n + 1);
  std::iota(previous.begin(), previous.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= n; ++j) {
      const bool same = lower(a[i - 1]) == lower(b[j - 1]);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        current[j] = std::min(current[j], before[j - 2] + 1);
    }
    before.swap(previous);
    previous.swap(current);
  }
  return previous[n];
}

std::optional<std::string_view> closestName(std::string_view given,
                                            const std::vector<std::string_view>& candidates) {
  std::optional<std::string_view> best;
  std::size_t best_distance = 0;
  const std::size_t max_distance = std::max<std::size_t>(1, given.size() / 3);
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(given, c);
    const bool plausible = d <= max_distance || isPrefixOf(given, c) || isPrefixOf(c, given);
    if (plausible && (!best || d < best_distance)) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace flemc
