#pragma once
// One YAML document from untrusted text, with bounds yaml-cpp alone does not give: the text
// must be text (no NUL byte), hold at most one document (yaml-cpp 0.7 turns a stray ',' at the
// top level into an endless stream of empty documents) and nest at most kMaxYamlNestingDepth
// levels (yaml-cpp stops at 500 with the message "bad file"). Every problem is a ConfigError
// naming the file, the line and the column.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace flemc {

/// Deepest nesting of mappings and lists accepted in a config [levels]. The deepest real
/// config key (simulation.scenarios[i].wind.gusts[j].direction) sits 6 levels down.
inline constexpr int kMaxYamlNestingDepth = 64;

/// Largest config file read [bytes]: configs are hand-written text of a few kB; 4 MiB holds
/// well over 100 000 waypoints and stops a device such as /dev/zero from being read forever.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{4} << 20;

/// Parses `text` (shown as `name` in messages) into its single document; an empty text is a
/// null node. Throws ConfigError.
YAML::Node parseSingleYamlDocument(std::string_view text, const std::string& name);

}  // namespace flemc
