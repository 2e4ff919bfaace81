#pragma once
// Strict YAML -> config struct reader. Every error is a ConfigError naming the key path, the
// file and the 1-based line and column: an unknown key (with the closest known key suggested),
// a duplicate key, a wrong type, a NaN or infinity, a value outside its rule, a missing required
// key, a cross-field rule of the struct's check(). See schema/fields.hpp for what a struct needs.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

/// Folders holding presets (<dir>/vehicles/<name>.yaml): the ':'-separated folders of the
/// FLEMC_DATA_DIR environment variable, then the source tree's data/ folder, then the installed
/// one (<prefix>/share/flemc/data).
std::vector<std::filesystem::path> defaultConfigDataDirs();

/// Longest list a config may hold [entries] (waypoints, scenarios, gusts): far above any
/// hand-made config, and it bounds what a file can make the reader build.
inline constexpr std::size_t kMaxConfigListEntries = 10000;

struct ConfigLoadOptions {
  /// Where bare preset names are looked up, in order (<dir>/<preset folder>/<name>.yaml).
  std::vector<std::filesystem::path> data_dirs = defaultConfigDataDirs();
  /// Folder against which a string config resolves relative preset paths; empty: the folder of
  /// its pseudo file name (the working directory when that has none). Files use their folder.
  std::filesystem::path base_dir;
};

namespace detail {
struct ConfigMapEntry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};
using ConfigMapIndex = std::vector<ConfigMapEntry>;
}  // namespace detail

class ConfigReader {
 public:
  explicit ConfigReader(ConfigLoadOptions options = {});

  /// Reads a whole document into the root struct `out` (whose defaults stay where keys are absent).
  template <class T>
  void readFile(const std::filesystem::path& file, T& out);
  /// Same for text held in memory; `name` stands for the file name in messages.
  template <class T>
  void readString(std::string_view text, const std::string& name, T& out);

  /// Reads any supported type at key `path` from `node`.
  template <class T>
  void readValue(const YAML::Node& node, const std::string& path, T& out);
  template <class T>
  void readStruct(const YAML::Node& node, const std::string& path, T& out);

  double parseNumber(const YAML::Node& node, const std::string& path) const;
  long long parseInteger(const YAML::Node& node, const std::string& path) const;
  bool parseBool(const YAML::Node& node, const std::string& path) const;
  std::string parseString(const YAML::Node& node, const std::string& path) const;
  /// Index of the scalar's text in `names`, or an error listing them (and the closest one).
  std::size_t parseChoice(const YAML::Node& node, const std::string& path,
                          const std::vector<std::string_view>& names) const;
  Vec3 parseVec3(const YAML::Node& node, const std::string& path);
  Mat3 parseMat3(const YAML::Node& node, const std::string& path);
  void expectSequence(const YAML::Node& node, const std::string& path,
                      std::string_view expected) const;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& reason) const;
  /// The current file and the node's 1-based line and column.
  SourceLocation locate(const YAML::Node& node) const;
  const LocationMap& locations() const { return locations_; }

 private:
  struct Frame {
    std::string name;           ///< as shown in messages
    std::filesystem::path dir;  ///< against which relative preset paths resolve
    std::filesystem::path canonical;  ///< for preset cycle detection (empty for strings)
  };
  class FrameGuard {
   public:
    FrameGuard(ConfigReader& r, Frame f) : r_(r) { r_.frames_.push_back(std::move(f)); }
    ~FrameGuard() { r_.frames_.pop_back(); }
    FrameGuard(const FrameGuard&) = delete;
    FrameGuard& operator=(const FrameGuard&) = delete;

   private:
    ConfigReader& r_;
  };

  template <class T>
  void readRoot(const YAML::Node& root, T& out);
  template <class T>
  void readPreset(const YAML::Node& name_node, const std::string& name_path,
                  const std::string& struct_path, T& out);

  YAML::Node parseDocument(const std::string& text) const;
  static std::string readText(const std::filesystem::path& file, const std::string& shown_name);
  Frame presetFrame(const std::filesystem::path& file, const YAML::Node& name_node,
                    const std::string& name_path) const;
  std::filesystem::path resolvePreset(const std::string& name, std::string_view folder,
                                      const YAML::Node& node, const std::string& path) const;
  detail::ConfigMapIndex indexMapping(const YAML::Node& node, const std::string& path) const;
  void rejectUnknownKeys(const detail::ConfigMapIndex& index, const std::string& path,
                         const std::vector<std::string>& known) const;
  void expectMapping(const YAML::Node& node, const std::string& path, bool accepts_preset) const;
  void record(const std::string& path, const YAML::Node& node);

  ConfigLoadOptions options_;
  std::vector<Frame> frames_;
  LocationMap locations_;
};

// ---- implementation -----------------------------------------------------------------------------

namespace detail {

struct ConfigKeyCollector {
  std::vector<std::string> keys;
  template <class F, class... Rules>
  void field(std::string_view key, F&, std::string_view, const Rules&...) {
    keys.emplace_back(key);
  }
};

/// Reads the fields of one mapping; remembers the first missing required key.
class ConfigFieldReader {
 public:
  ConfigFieldReader(ConfigReader& reader, const ConfigMapIndex& index, const std::string& path)
      : reader_(reader), index_(index), path_(path) {}

  template <class F, class... Rules>
  void field(std::string_view key, F& value, std::string_view doc, const Rules&... rules) {
    const ConfigMapEntry* entry = find(key);
    if (entry == nullptr) {
      if ((std::is_same_v<Rules, Required> || ...) && missing_key_.empty()) {
        missing_key_ = std::string(key);
        missing_doc_ = std::string(doc);
      }
      return;
    }
    const std::string path = joinKeyPath(path_, key);
    // "key:" with nothing after it: report at the key (yaml-cpp marks the null at the next line).
    if constexpr (!kIsStdOptional<F>) {
      if (entry->value.IsNull())
        reader_.fail(entry->key_node, path, "has no value after the colon");
    }
    reader_.readValue(entry->value, path, value);
    checkRules(value, path, &reader_.locations(), rules...);
    given_.emplace(key);
  }

  void throwIfMissingRequired(const YAML::Node& mapping) const {
    if (missing_key_.empty()) return;
    reader_.fail(mapping, joinKeyPath(path_, missing_key_),
                 "missing required key '" + missing_key_ + "' (" + missing_doc_ + ")");
  }
  const ConfigKeySet& given() const { return given_; }

 private:
  const ConfigMapEntry* find(std::string_view key) const {
    for (const auto& e : index_)
      if (e.key == key) return &e;
    return nullptr;
  }

  ConfigReader& reader_;
  const ConfigMapIndex& index_;
  const std::string& path_;
  std::string missing_key_;
  std::string missing_doc_;
  ConfigKeySet given_;
};

}  // namespace detail

template <class T>
void ConfigReader::readFile(const std::filesystem::path& file, T& out) {
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(file, ec);
  FrameGuard frame(*this, Frame{file.string(), file.parent_path(), ec ? file : canonical});
  readRoot(parseDocument(readText(file, file.string())), out);
}

template <class T>
void ConfigReader::readString(std::string_view text, const std::string& name, T& out) {
  const std::filesystem::path dir =
      options_.base_dir.empty() ? std::filesystem::path(name).parent_path() : options_.base_dir;
  FrameGuard frame(*this, Frame{name, dir, {}});
  readRoot(parseDocument(std::string(text)), out);
}

template <class T>
void ConfigReader::readRoot(const YAML::Node& root, T& out) {
  static_assert(ConfigStruct<T>, "the root of a config must be a config struct");
  // An empty document is an empty mapping (then its required keys are reported missing).
  if (root.IsNull()) {
    readStruct(YAML::Node(YAML::NodeType::Map), "", out);
  } else {
    readStruct(root, "", out);
  }
}

template <class T>
void ConfigReader::readStruct(const YAML::Node& node, const std::string& path, T& out) {
  static_assert(ConfigStruct<T>);
  constexpr bool kPreset = PresetConfigStruct<T>;
  if constexpr (kPreset) {
    if (node.IsScalar()) {
      out = T{};
      readPreset(node, path, path, out);
      return;
    }
  }
  expectMapping(node, path, kPreset);
  const detail::ConfigMapIndex index = indexMapping(node, path);
  detail::ConfigKeyCollector known;
  out.visit(known);
  if constexpr (kPreset) known.keys.emplace_back(kPresetKey);
  rejectUnknownKeys(index, path, known.keys);

  bool over_preset = false;
  if constexpr (kPreset) {
    for (const auto& e : index) {
      if (e.key == kPresetKey) {
        out = T{};
        readPreset(e.value, joinKeyPath(path, kPresetKey), path, out);
        over_preset = true;
      }
    }
  }
  record(path, node);
  detail::ConfigFieldReader fields(*this, index, path);
  out.visit(fields);
  if (!over_preset) fields.throwIfMissingRequired(node);
  if constexpr (HasAfterOverride<T>) {
    if (over_preset) out.afterOverride(fields.given());
  }
  if constexpr (HasConfigCheck<T>) {
    CheckContext context(path, &locations_);
    out.check(context);
  }
}

template <class T>
void ConfigReader::readPreset(const YAML::Node& name_node, const std::string& name_path,
                              const std::string& struct_path, T& out) {
  const std::string name = parseString(name_node, name_path);
  const auto file = resolvePreset(name, T::kPresetFolder, name_node, name_path);
  FrameGuard frame(*this, presetFrame(file, name_node, name_path));
  const YAML::Node root = parseDocument(readText(file, frames_.back().name));
  readStruct(root, struct_path, out);
}

template <class T>
void ConfigReader::readValue(const YAML::Node& node, const std::string& path, T& out) {
  record(path, node);
  if constexpr (HasConfigCodec<T>) {
    typename ConfigCodec<T>::Schema schema{};
    readValue(node, path, schema);
    out = ConfigCodec<T>::fromSchema(schema);
  } else if constexpr (ConfigStruct<T>) {
    readStruct(node, path, out);
  } else if constexpr (kIsStdOptional<T>) {
    if (node.IsNull()) {
      out.reset();
    } else {
      typename T::value_type value{};
      readValue(node, path, value);
      out = std::move(value);
    }
  } else if constexpr (kIsStdVector<T>) {
    expectSequence(node, path, "a list");
    if (node.size() > kMaxConfigListEntries)
      fail(node, path, "a list of " + std::to_string(node.size()) + " entries, more than the " +
                           std::to_string(kMaxConfigListEntries) + " a config list may hold");
    T values;
    values.reserve(node.size());
    std::size_t i = 0;
    for (const auto& element : node) {
      typename T::value_type value{};
      readValue(element, elementKeyPath(path, i++), value);
      values.push_back(std::move(value));
    }
    out = std::move(values);
  } else if constexpr (std::is_same_v<T, Vec3>) {
    out = parseVec3(node, path);
  } else if constexpr (std::is_same_v<T, Mat3>) {
    out = parseMat3(node, path);
  } else if constexpr (std::is_same_v<T, bool>) {
    out = parseBool(node, path);
  } else if constexpr (std::is_integral_v<T>) {
    const long long v = parseInteger(node, path);
    if (v < static_cast<long long>(std::numeric_limits<T>::min()) ||
        (v > 0 && static_cast<unsigned long long>(v) > std::numeric_limits<T>::max())) {
      fail(node, path,
           "integer out of range [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
               std::to_string(std::numeric_limits<T>::max()) + "]: " + std::to_string(v));
    }
    out = static_cast<T>(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    out = static_cast<T>(parseNumber(node, path));
  } else if constexpr (std::is_same_v<T, std::string>) {
    out = parseString(node, path);
  } else if constexpr (NamedEnum<T>) {
    std::vector<std::string_view> names;
    for (const auto& entry : EnumNames<T>::kNames) names.push_back(entry.second);
    out = EnumNames<T>::kNames[parseChoice(node, path, names)].first;
  } else {
    static_assert(detail::kAlwaysFalse<T>, "type not supported by the config reader");
  }
}

}  // namespace flemc
