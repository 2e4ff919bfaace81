#include "flemc/schema/config_diff.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "flemc/schema/rules.hpp"
#include "flemc/schema/yaml_document.hpp"

namespace flemc {
namespace {

std::string shown(const YAML::Node& node) {
  if (!node.IsDefined()) return "absent";
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return node.Scalar();
    case YAML::NodeType::Sequence: return "a list of " + std::to_string(node.size()) + " entries";
    case YAML::NodeType::Map: return "a mapping";
    default: return "null";
  }
}

class Walker {
 public:
  explicit Walker(const std::vector<std::string>& ignored) : ignored_(ignored) {}

  std::optional<ConfigDifference> compare(const YAML::Node& a, const YAML::Node& b,
                                          const std::string& path) const {
    if (isIgnored(path)) return std::nullopt;
    const auto differ = [&] { return ConfigDifference{path, shown(a), shown(b)}; };
    if (a.IsDefined() != b.IsDefined() || a.Type() != b.Type()) return differ();
    if (a.IsScalar()) {
      if (a.Scalar() != b.Scalar()) return differ();
      return std::nullopt;
    }
    if (a.IsSequence()) {
      if (a.size() != b.size()) return differ();
      for (std::size_t i = 0; i < a.size(); ++i)
        if (auto d = compare(a[i], b[i], elementKeyPath(path, i))) return d;
      return std::nullopt;
    }
    if (a.IsMap()) {
      for (const auto& entry : a) {
        const std::string key = entry.first.Scalar();
        if (auto d = compare(entry.second, b[key], joinKeyPath(path, key))) return d;
      }
      for (const auto& entry : b) {
        const std::string key = entry.first.Scalar();
        if (!a[key].IsDefined())
          if (auto d = compare(a[key], entry.second, joinKeyPath(path, key))) return d;
      }
    }
    return std::nullopt;
  }

 private:
  bool isIgnored(const std::string& path) const {
    return std::any_of(ignored_.begin(), ignored_.end(), [&](const std::string& p) {
      return path == p || (path.starts_with(p) && (path[p.size()] == '.' || path[p.size()] == '['));
    });
  }

  const std::vector<std::string>& ignored_;
};

}  // namespace

std::optional<ConfigDifference> firstConfigDifference(std::string_view stored,
                                                      std::string_view current,
                                                      const std::vector<std::string>& ignored) {
  const YAML::Node a = parseSingleYamlDocument(stored, "stored config");
  const YAML::Node b = parseSingleYamlDocument(current, "current config");
  return Walker(ignored).compare(a, b, "");
}

}  // namespace flemc
