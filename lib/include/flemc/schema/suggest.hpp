#pragma once
// "Did you mean ...?" for misspelt keys, enum values and preset names.

#include <optional>
#include <string_view>
#include <vector>

namespace flemc {

/// Edit distance: insertions, deletions, substitutions and adjacent transpositions count 1 each;
/// case-insensitive.
std::size_t editDistance(std::string_view a, std::string_view b);

/// The candidate closest to `given`, if it is close enough to be a plausible typo: an edit
/// distance of at most max(1, |given| / 3), or one name a prefix of the other (>= 3 letters).
std::optional<std::string_view> closestName(std::string_view given,
                                            const std::vector<std::string_view>& candidates);

}  // namespace flemc
