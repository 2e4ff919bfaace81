#pragma once
// The one exception type for bad user configuration: it names the key path, the file and the
// line (and column) of the offending YAML node, so a message reads like a compiler error:
//   data/configs/demo.yaml:12:5: vehicle.inertia[1][1]: must be finite, got .nan

#include <stdexcept>
#include <string>

namespace flemc {

/// Where a configuration value came from. line/column are 1-based; 0 means unknown (a value
/// set in code, or a default).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  bool known() const { return !file.empty() || line > 0; }
  /// "file:line:column", "file", or "" when unknown.
  std::string str() const;
};

class ConfigError : public std::runtime_error {
 public:
  /// key_path is the dotted path of the offending key ("vehicle.rotors[2].spin"); it may be empty
  /// for errors about a whole document (unreadable file, YAML syntax).
  ConfigError(SourceLocation where, std::string key_path, std::string reason);

  const SourceLocation& where() const { return where_; }
  const std::string& keyPath() const { return key_path_; }
  /// The message without location and key.
  const std::string& reason() const { return reason_; }

 private:
  SourceLocation where_;
  std::string key_path_;
  std::string reason_;
};

}  // namespace flemc
