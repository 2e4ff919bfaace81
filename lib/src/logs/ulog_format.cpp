#include "flemc/logs/ulog_format.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <utility>

namespace flemc {
namespace {

// Nested formats deeper than this are a definition error (real logs nest one or two levels;
// the limit stops a self-referencing format from recursing forever).
constexpr int kMaxNestingDepth = 8;

std::optional<ULogBasicType> basicTypeFromName(std::string_view n) {
  static const std::pair<std::string_view, ULogBasicType> table[] = {
      {"int8_t", ULogBasicType::kInt8},     {"uint8_t", ULogBasicType::kUInt8},
      {"int16_t", ULogBasicType::kInt16},   {"uint16_t", ULogBasicType::kUInt16},
      {"int32_t", ULogBasicType::kInt32},   {"uint32_t", ULogBasicType::kUInt32},
      {"int64_t", ULogBasicType::kInt64},   {"uint64_t", ULogBasicType::kUInt64},
      {"float", ULogBasicType::kFloat},     {"double", ULogBasicType::kDouble},
      {"bool", ULogBasicType::kBool},       {"char", ULogBasicType::kChar}};
  for (const auto& [name, type] : table)
    if (name == n) return type;
  return std::nullopt;
}

// Parses "type" or "type[N]" into the type part of a field.
bool parseTypeSpec(std::string_view spec, ULogField& field) {
  field.is_array = false;
  field.array_size = 0;
  if (auto open = spec.find('['); open != std::string_view::npos) {
    if (spec.back() != ']' || open + 2 >= spec.size()) return false;
    const std::string_view digits = spec.substr(open + 1, spec.size() - open - 2);
    std::size_t n = 0;
    auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (ec != std::errc() || ptr != digits.data() + digits.size() || n > kULogMaxMessageBytes)
      return false;
    field.is_array = true;
    field.array_size = n;
    spec = spec.substr(0, open);
  }
  if (!isULogIdentifier(spec)) return false;
  field.type_name = std::string(spec);
  field.type = basicTypeFromName(spec).value_or(ULogBasicType::kNested);
  return true;
}

// "base[i]", built by appending (GCC 12 warns falsely on `"[" + std::to_string(i) + "]"`).
std::string indexed(std::string base, std::size_t i) {
  base += '[';
  base += std::to_string(i);
  base += ']';
  return base;
}

std::string formatNumber(double v) {
  std::array<char, 64> buf{};
  auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  if (ec != std::errc()) return "?";
  return std::string(buf.data(), end);
}

// Flattens formats; sizes are memoised so nested definitions are sized once.
class LayoutBuilder {
 public:
  explicit LayoutBuilder(const std::map<std::string, ULogFormat>& formats) : formats_(formats) {}

  std::optional<ULogLayout> build(const std::string& name, std::string& error,
                                  ULogLayoutDetail detail) {
    auto size = sizeOf(name, 0, error);
    if (!size) return std::nullopt;
    ULogLayout layout;
    layout.size = *size;
    layout.min_size = *size;
    const ULogField& last = formats_.at(name).fields.back();
    if (last.is_padding) {
      // The logger does not write a trailing padding field, so messages may be shorter.
      auto elem = elementSize(last, 0, error);
      if (!elem) return std::nullopt;
      layout.min_size -= *elem * last.count();
    }
    if (detail == ULogLayoutDetail::kSizesOnly) {
      layout.timestamp_offset = timestampOffset(name);
      return layout;
    }
    if (!appendLeaves(name, 0, std::string(), 0, true, layout, error)) return std::nullopt;
    return layout;
  }

 private:
  // Size of a format [bytes], or nullopt (undefined nested type, too deep, too large).
  std::optional<std::size_t> sizeOf(const std::string& name, int depth, std::string& error) {
    if (auto known = sizes_.find(name); known != sizes_.end()) return known->second;
    if (depth > kMaxNestingDepth) {
      error = "nesting deeper than " + std::to_string(kMaxNestingDepth) + " levels at '" + name + "'";
      return std::nullopt;
    }
    auto it = formats_.find(name);
    if (it == formats_.end()) {
      error = "format '" + name + "' is not defined";
      return std::nullopt;
    }
    std::size_t total = 0;
    for (const ULogField& f : it->second.fields) {
      auto elem = elementSize(f, depth, error);
      if (!elem) return std::nullopt;
      total += *elem * f.count();
      if (total > kULogMaxMessageBytes) {
        error = "format '" + name + "' is larger than a message can be";
        return std::nullopt;
      }
    }
    sizes_.emplace(name, total);
    return total;
  }

  std::optional<std::size_t> elementSize(const ULogField& f, int depth, std::string& error) {
    if (f.type != ULogBasicType::kNested) return ulogBasicTypeSize(f.type);
    return sizeOf(f.type_name, depth + 1, error);
  }

  static bool isTimestamp(const ULogField& f) {
    return f.name == "timestamp" && f.type == ULogBasicType::kUInt64 && !f.is_array;
  }

  // Offset of the top-level `uint64_t timestamp` of a format whose size is known.
  std::optional<std::size_t> timestampOffset(const std::string& name) {
    std::size_t offset = 0;
    std::string unused;
    for (const ULogField& f : formats_.at(name).fields) {
      if (isTimestamp(f)) return offset;
      offset += *elementSize(f, 0, unused) * f.count();  // sizeOf() has sized every field
    }
    return std::nullopt;
  }

  // Appends the leaves of format `name` placed at byte `base`, paths prefixed by `prefix`.
  bool appendLeaves(const std::string& name, std::size_t base, const std::string& prefix,
                    int depth, bool top_level, ULogLayout& out, std::string& error) {
    std::size_t offset = base;
    for (const ULogField& f : formats_.at(name).fields) {  // sizeOf() has checked it exists
      auto elem = elementSize(f, depth, error);
      if (!elem) return false;
      const std::size_t count = f.count();
      // A zero-size element holds no leaf: walking its elements would be work without bound
      // (char[0] inside an array of 65535 inside another...).
      const bool skip = f.is_padding || f.type == ULogBasicType::kChar || *elem == 0;
      if (top_level && isTimestamp(f)) {
        out.timestamp_offset = offset;
      } else if (!skip) {
        for (std::size_t i = 0; i < count; ++i) {
          std::string path = prefix;
          path += f.name;
          if (f.is_array) path = indexed(std::move(path), i);
          const std::size_t at = offset + i * *elem;
          if (f.type == ULogBasicType::kNested) {
            path += '.';
            if (!appendLeaves(f.type_name, at, path, depth + 1, false, out, error))
              return false;
          } else {
            out.leaves.push_back({at, f.type});
            out.names.push_back(std::move(path));
          }
        }
      }
      offset += *elem * count;
    }
    return true;
  }

  const std::map<std::string, ULogFormat>& formats_;
  std::map<std::string, std::size_t> sizes_;
};

}  // namespace

std::size_t ulogBasicTypeSize(ULogBasicType type) {
  switch (type) {
    case ULogBasicType::kInt8: case ULogBasicType::kUInt8:
    case ULogBasicType::kBool: case ULogBasicType::kChar: return 1;
    case ULogBasicType::kInt16: case ULogBasicType::kUInt16: return 2;
    case ULogBasicType::kInt32: case ULogBasicType::kUInt32: case ULogBasicType::kFloat: return 4;
    case ULogBasicType::kInt64: case ULogBasicType::kUInt64: case ULogBasicType::kDouble: return 8;
    case ULogBasicType::kNested: return 0;
  }
  return 0;
}

bool isULogIdentifier(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_';
  });
}

std::optional<ULogField> parseULogTypedName(std::string_view text) {
  const auto space = text.find(' ');
  if (space == std::string_view::npos) return std::nullopt;
  ULogField field;
  if (!parseTypeSpec(text.substr(0, space), field)) return std::nullopt;
  const std::string_view name = text.substr(space + 1);
  if (name.empty()) return std::nullopt;
  field.name = std::string(name);
  field.is_padding = name.starts_with("_padding");
  return field;
}

std::optional<ULogFormat> parseULogFormat(std::string_view text) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0) return std::nullopt;
  ULogFormat format;
  format.name = std::string(text.substr(0, colon));
  if (!isULogIdentifier(format.name)) return std::nullopt;
  std::string_view rest = text.substr(colon + 1);
  while (!rest.empty()) {
    const auto semi = rest.find(';');
    const std::string_view item = rest.substr(0, semi);
    rest = semi == std::string_view::npos ? std::string_view{} : rest.substr(semi + 1);
    if (item.empty()) continue;
    auto field = parseULogTypedName(item);
    if (!field || !isULogIdentifier(field->name)) return std::nullopt;
    format.fields.push_back(std::move(*field));
  }
  if (format.fields.empty()) return std::nullopt;
  return format;
}

std::optional<ULogValue> decodeULogValue(const ULogField& key, std::span<const std::uint8_t> bytes) {
  ULogValue value;
  value.type_name = key.is_array ? indexed(key.type_name, key.array_size) : key.type_name;
  if (key.type == ULogBasicType::kChar) {
    value.is_text = true;
    value.text = ulogText(bytes);
    return value;
  }
  if (key.type == ULogBasicType::kNested) return std::nullopt;
  const std::size_t elem = ulogBasicTypeSize(key.type);
  const std::size_t count = key.count();
  if (bytes.size() != elem * count) return std::nullopt;
  for (std::size_t i = 0; i < count; ++i) {
    const double v = loadULogScalar(bytes.data() + i * elem, key.type);
    if (i == 0) value.number = v;
    if (i > 0) value.text += ",";
    value.text += formatNumber(v);
  }
  return value;
}

std::optional<ULogLayout> buildULogLayout(const std::map<std::string, ULogFormat>& formats,
                                          const std::string& name, std::string& error,
                                          ULogLayoutDetail detail) {
  return LayoutBuilder(formats).build(name, error, detail);
}

std::uint64_t loadULogUnsigned(const std::uint8_t* p, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

double loadULogScalar(const std::uint8_t* p, ULogBasicType type) {
  switch (type) {
    case ULogBasicType::kInt8: return static_cast<std::int8_t>(p[0]);
    case ULogBasicType::kUInt8: case ULogBasicType::kChar: return p[0];
    case ULogBasicType::kBool: return p[0] != 0 ? 1.0 : 0.0;
    case ULogBasicType::kInt16: return static_cast<std::int16_t>(loadULogUnsigned(p, 2));
    case ULogBasicType::kUInt16: return static_cast<double>(loadULogUnsigned(p, 2));
    case ULogBasicType::kInt32: return static_cast<std::int32_t>(loadULogUnsigned(p, 4));
    case ULogBasicType::kUInt32: return static_cast<double>(loadULogUnsigned(p, 4));
    case ULogBasicType::kInt64:
      return static_cast<double>(static_cast<std::int64_t>(loadULogUnsigned(p, 8)));
    case ULogBasicType::kUInt64: return static_cast<double>(loadULogUnsigned(p, 8));
    case ULogBasicType::kFloat:
      return std::bit_cast<float>(static_cast<std::uint32_t>(loadULogUnsigned(p, 4)));
    case ULogBasicType::kDouble: return std::bit_cast<double>(loadULogUnsigned(p, 8));
    case ULogBasicType::kNested: break;
  }
  return 0.0;
}

std::string ulogText(std::span<const std::uint8_t> bytes) {
  std::string s(bytes.begin(), bytes.end());
  if (auto nul = s.find('\0'); nul != std::string::npos) s.resize(nul);
  return s;
}

}  // namespace flemc
