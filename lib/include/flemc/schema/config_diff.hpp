#pragma once
// The first difference between two resolved configs (as `flemc config --check` prints them):
// what `flemc tune --resume` uses to refuse a config that changed since the stored run.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flemc {

struct ConfigDifference {
  std::string key;      ///< dotted key path, e.g. "tune.cost.position"
  std::string stored;   ///< the value in the first text ("absent" when it has no such key)
  std::string current;  ///< the value in the second text
};

/// Walks both YAML texts depth first, in the order of `stored` (then keys only `current` has),
/// and returns the first key whose value differs; nullopt when they agree. Scalars compare as
/// text (configs are printed with round-trip exact numbers). Keys at or under an `ignored` path
/// are skipped. Throws ConfigError when a text is not YAML.
std::optional<ConfigDifference> firstConfigDifference(std::string_view stored,
                                                      std::string_view current,
                                                      const std::vector<std::string>& ignored);

}  // namespace flemc
