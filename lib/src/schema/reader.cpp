#include "flemc/schema/reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <unordered_map>
#include <limits>
#include <sstream>

#include "flemc/schema/suggest.hpp"
#include "flemc/schema/yaml_document.hpp"

#ifndef FLEMC_DEFAULT_DATA_DIR
#define FLEMC_DEFAULT_DATA_DIR ""
#endif
#ifndef FLEMC_INSTALLED_DATA_DIR
#define FLEMC_INSTALLED_DATA_DIR ""
#endif

namespace flemc {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kPlainScalarTag = "?";   // yaml-cpp's tag of an unquoted scalar
constexpr std::string_view kQuotedScalarTag = "!";  // ... and of a quoted one
constexpr std::string_view kStandardTagPrefix = "tag:yaml.org,2002:";  // what `!!` stands for

bool isPlain(const YAML::Node& node) { return node.Tag() == kPlainScalarTag; }

/// A scalar readable as the standard type `kind` ("float", "int", "bool"): untagged, or
/// explicitly tagged with it (`!!float 0.7`).
bool plainOrTagged(const YAML::Node& node, std::initializer_list<std::string_view> kinds) {
  if (isPlain(node)) return true;
  const std::string& tag = node.Tag();
  if (!tag.starts_with(kStandardTagPrefix)) return false;
  const std::string_view kind = std::string_view(tag).substr(kStandardTagPrefix.size());
  return std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
}

/// The tag as written: `!!float` for the standard ones.
std::string shownTag(const std::string& tag) {
  if (tag.starts_with(kStandardTagPrefix)) return "!!" + tag.substr(kStandardTagPrefix.size());
  return tag;
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Sequence:
      return node.size() == 1 ? std::string("a list of 1 entry")
                              : "a list of " + std::to_string(node.size()) + " entries";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar:
      if (isPlain(node)) return "'" + node.Scalar() + "'";
      if (node.Tag() == kQuotedScalarTag) return "the quoted string \"" + node.Scalar() + "\"";
      return "'" + node.Scalar() + "' tagged " + shownTag(node.Tag());
    default: return "an undefined node";
  }
}

/// YAML 1.2 spellings of the non-finite floats.
bool isYamlNonFinite(std::string_view s) {
  static constexpr std::array<std::string_view, 12> kSpellings{
      ".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF", "-.inf", "-.Inf",
      "-.INF"};
  return std::find(kSpellings.begin(), kSpellings.end(), s) != kSpellings.end();
}

std::string didYouMean(std::string_view given, const std::vector<std::string_view>& candidates) {
  const auto best = closestName(given, candidates);
  return best ? "; did you mean '" + std::string(*best) + "'?" : std::string();
}

std::string joinNames(const std::vector<std::string_view>& names, std::string_view sep) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += sep;
    out += n;
  }
  return out;
}

}  // namespace

std::vector<fs::path> defaultConfigDataDirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("FLEMC_DATA_DIR"); env != nullptr) {
    std::stringstream list(env);
    std::string dir;
    while (std::getline(list, dir, ':'))
      if (!dir.empty()) dirs.emplace_back(dir);
  }
  // The source tree first (a developer's build), then the installed copy (cmake --install).
  for (const std::string_view dir : {std::string_view(FLEMC_DEFAULT_DATA_DIR),
                                     std::string_view(FLEMC_INSTALLED_DATA_DIR)}) {
    if (!dir.empty()) dirs.emplace_back(dir);
  }
  return dirs;
}

ConfigReader::ConfigReader(ConfigLoadOptions options) : options_(std::move(options)) {}

SourceLocation ConfigReader::locate(const YAML::Node& node) const {
  SourceLocation where;
  if (!frames_.empty()) where.file = frames_.back().name;
  const YAML::Mark mark = node.Mark();
  if (!mark.is_null()) {
    where.line = mark.line + 1;
    where.column = mark.column + 1;
  }
  return where;
}

void ConfigReader::fail(const YAML::Node& node, const std::string& path,
                        const std::string& reason) const {
  throw ConfigError(locate(node), path, reason);
}

void ConfigReader::record(const std::string& path, const YAML::Node& node) {
  locations_[path] = locate(node);
}

std::string ConfigReader::readText(const fs::path& file, const std::string& shown_name) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw ConfigError({shown_name}, "", "no such file");
  if (fs::is_directory(file, ec)) throw ConfigError({shown_name}, "", "is a directory, not a file");
  if (!fs::is_regular_file(file, ec))
    throw ConfigError({shown_name}, "", "is not a regular file (a device or a pipe?)");
  const auto size = fs::file_size(file, ec);
  if (!ec && size > kMaxConfigFileBytes)
    throw ConfigError({shown_name}, "",
                      "the file has " + std::to_string(size) + " bytes, more than the " +
                          std::to_string(kMaxConfigFileBytes) + " a config file may have");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError({shown_name}, "", "cannot open the file for reading");
  // Read at most one byte past the limit: a file that grows while it is read is refused too.
  std::string text(kMaxConfigFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ConfigError({shown_name}, "", "error while reading the file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigFileBytes)
    throw ConfigError({shown_name}, "",
                      "the file has more than the " + std::to_string(kMaxConfigFileBytes) +
                          " bytes a config file may have");
  return text;
}

YAML::Node ConfigReader::parseDocument(const std::string& text) const {
  return parseSingleYamlDocument(text, frames_.empty() ? std::string() : frames_.back().name);
}

detail::ConfigMapIndex ConfigReader::indexMapping(const YAML::Node& node,
                                                  const std::string& path) const {
  detail::ConfigMapIndex index;
  std::unordered_map<std::string, std::size_t> seen;  // key -> its entry (linear in the keys)
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) fail(key, path, "keys must be plain names, got " + describe(key));
    const std::string name = key.Scalar();
    if (const auto first = seen.find(name); first != seen.end()) {
      fail(key, joinKeyPath(path, name),
           "duplicate key (first given at line " +
               std::to_string(locate(index[first->second].key_node).line) + ")");
    }
    seen.emplace(name, index.size());
    index.push_back({name, key, it->second});
  }
  return index;
}

void ConfigReader::rejectUnknownKeys(const detail::ConfigMapIndex& index, const std::string& path,
                                     const std::vector<std::string>& known) const {
  const std::vector<std::string_view> names(known.begin(), known.end());
  for (const auto& e : index) {
    if (std::find(known.begin(), known.end(), e.key) != known.end()) continue;
    const std::string hint = didYouMean(e.key, names);
    fail(e.key_node, joinKeyPath(path, e.key),
         "unknown key" + (hint.empty() ? "; known keys here: " + joinNames(names, ", ") : hint));
  }
}

void ConfigReader::expectMapping(const YAML::Node& node, const std::string& path,
                                 bool accepts_preset) const {
  if (node.IsMap()) return;
  fail(node, path,
       std::string("expected a mapping of keys") + (accepts_preset ? " or the name of a preset" : "") +
           ", got " + describe(node));
}

void ConfigReader::expectSequence(const YAML::Node& node, const std::string& path,
                                  std::string_view expected) const {
  if (node.IsSequence()) return;
  fail(node, path, "expected " + std::string(expected) + ", got " + describe(node));
}

double ConfigReader::parseNumber(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar() || !plainOrTagged(node, {"float", "int"}))
    fail(node, path, "expected a number, got " + describe(node));
  std::string text = node.Scalar();
  if (isYamlNonFinite(text)) fail(node, path, "must be finite, got " + text);
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);  // YAML allows "+1.5"
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) fail(node, path, "number out of range: " + text);
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty())
    fail(node, path, "expected a number, got " + describe(node));
  if (!std::isfinite(value)) fail(node, path, "must be finite, got " + text);
  return value;
}

long long ConfigReader::parseInteger(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar() || !plainOrTagged(node, {"int"}))
    fail(node, path, "expected an integer, got " + describe(node));
  const std::string text = node.Scalar();
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  long long value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) fail(node, path, "integer out of range: " + text);
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty())
    fail(node, path, "expected an integer, got " + describe(node));
  return value;
}

bool ConfigReader::parseBool(const YAML::Node& node, const std::string& path) const {
  if (node.IsScalar() && plainOrTagged(node, {"bool"})) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail(node, path, "expected true or false, got " + describe(node));
}

std::string ConfigReader::parseString(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(node, path, "expected a string, got " + describe(node));
  return node.Scalar();
}

std::size_t ConfigReader::parseChoice(const YAML::Node& node, const std::string& path,
                                      const std::vector<std::string_view>& names) const {
  const std::string choices = joinNames(names, " | ");
  if (!node.IsScalar()) fail(node, path, "expected one of " + choices + ", got " + describe(node));
  const std::string& s = node.Scalar();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == s) return i;
  fail(node, path, "unknown value '" + s + "', expected one of " + choices + didYouMean(s, names));
}

Vec3 ConfigReader::parseVec3(const YAML::Node& node, const std::string& path) {
  constexpr std::string_view kExpected = "a list of 3 numbers [x, y, z]";
  expectSequence(node, path, kExpected);
  if (node.size() != 3) fail(node, path, "expected " + std::string(kExpected) + ", got " + describe(node));
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    const std::string p = elementKeyPath(path, i);
    record(p, node[i]);
    v[i] = parseNumber(node[i], p);
  }
  return v;
}

Mat3 ConfigReader::parseMat3(const YAML::Node& node, const std::string& path) {
  const std::string expected =
      "a 3x3 matrix: [a, b, c] for diag(a, b, c), or [[a, b, c], [d, e, f], [g, h, i]]";
  expectSequence(node, path, expected);
  if (node.size() != 3) fail(node, path, "expected " + expected + ", got " + describe(node));
  auto element = [&](int i, int j) { return elementKeyPath(path, i, j); };
  Mat3 m = Mat3::Zero();
  const bool full = node[0].IsSequence() || node[1].IsSequence() || node[2].IsSequence();
  for (int i = 0; i < 3; ++i) {
    const YAML::Node row = node[i];
    if (!full) {  // diagonal form
      for (int j = 0; j < 3; ++j) record(element(i, j), node);
      record(element(i, i), row);
      m(i, i) = parseNumber(row, element(i, i));
      continue;
    }
    const std::string row_path = elementKeyPath(path, i);
    if (!row.IsSequence() || row.size() != 3)
      fail(row, row_path, "expected a row of 3 numbers (" + expected + "), got " + describe(row));
    record(row_path, row);
    for (int j = 0; j < 3; ++j) {
      record(element(i, j), row[j]);
      m(i, j) = parseNumber(row[j], element(i, j));
    }
  }
  return m;
}

fs::path ConfigReader::resolvePreset(const std::string& name, std::string_view folder,
                                     const YAML::Node& node, const std::string& path) const {
  if (name.empty()) fail(node, path, "empty preset name");
  const fs::path given(name);
  const fs::path here = frames_.empty() ? fs::path() : frames_.back().dir;
  std::vector<fs::path> candidates;
  auto add = [&](const fs::path& p) {
    candidates.push_back(p.lexically_normal());
    if (p.extension() != ".yaml" && p.extension() != ".yml")
      candidates.push_back(fs::path(p.string() + ".yaml").lexically_normal());
  };
  add(given.is_absolute() ? given : here / given);
  const bool bare = !given.has_parent_path() && !given.is_absolute();
  if (bare) {
    for (const auto& dir : options_.data_dirs) add(dir / folder / given);
  }
  std::error_code ec;
  // A bare name that is the name of the file naming it ("vehicle: iris" in iris.yaml) means
  // the data folder's preset, not the file itself (a longer cycle is still one).
  const auto namesItself = [&](const fs::path& c) {
    if (!bare || frames_.empty() || frames_.back().canonical.empty()) return false;
    std::error_code canonical_ec;
    const fs::path canonical = fs::weakly_canonical(c, canonical_ec);
    return !canonical_ec && canonical == frames_.back().canonical;
  };
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec) && !namesItself(c)) return c;

  // Not found: say where we looked and what exists.
  std::vector<std::string> available;
  for (const auto& dir : options_.data_dirs) {
    for (const auto& entry : fs::directory_iterator(dir / folder, ec)) {
      if (entry.path().extension() == ".yaml") available.push_back(entry.path().stem().string());
    }
  }
  std::sort(available.begin(), available.end());
  available.erase(std::unique(available.begin(), available.end()), available.end());
  std::string looked;
  for (const auto& c : candidates) looked += (looked.empty() ? "" : ", ") + c.string();
  const std::vector<std::string_view> names(available.begin(), available.end());
  std::string message = "no preset '" + name + "' (looked for " + looked + ")";
  if (!available.empty()) message += "; available presets: " + joinNames(names, ", ");
  message += didYouMean(name, names);
  fail(node, path, message);
}

ConfigReader::Frame ConfigReader::presetFrame(const fs::path& file, const YAML::Node& name_node,
                                              const std::string& name_path) const {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(file, ec);
  if (ec) canonical = file;
  for (const auto& f : frames_) {
    if (!f.canonical.empty() && f.canonical == canonical) {
      std::string chain;
      for (const auto& g : frames_) chain += g.name + " -> ";
      fail(name_node, name_path, "preset cycle: " + chain + file.string());
    }
  }
  return Frame{file.string(), file.parent_path(), canonical};
}

}  // namespace flemc
