#pragma once
// Config struct -> YAML text, every key followed by its documentation (units, rules) as a
// comment; optional keys that are unset appear commented out. The output reads back with
// ConfigReader to the same structs (numbers are written in their shortest exact form).

#include <string>
#include <string_view>
#include <algorithm>
#include <vector>

#include "flemc/schema/fields.hpp"
#include "flemc/schema/rules.hpp"

namespace flemc {

class ConfigWriter {
 public:
  /// Writes every field of the config struct `obj` as keys at `indent` spaces.
  template <class T>
  void writeFields(const T& obj, int indent);
  /// Writes one key; `comment` is the documentation shown after it.
  template <class T>
  void writeField(std::string_view key, const T& value, const std::string& comment, int indent);
  /// A whole-line comment.
  void addComment(const std::string& text, int indent) { lines_.push_back({indent, "", text}); }
  void addBlankLine() { lines_.push_back({-1, "", ""}); }
  /// The text, with the comments of neighbouring keys aligned.
  std::string str() const;

  /// Inline (flow) YAML for a value that is not a struct.
  template <class T>
  static std::string flow(const T& value);
  /// A double-quoted YAML string.
  static std::string quote(std::string_view text);

 private:
  struct Line {
    int indent;            ///< -1: blank line
    std::string text;      ///< "key: value"; empty for a whole-line comment
    std::string comment;   ///< without the leading '#'
  };
  std::vector<Line> lines_;
};

/// The YAML text of a config struct, after `header` (each of its lines becomes a comment).
template <class T>
std::string toConfigYaml(const T& root, std::string_view header = {});

// ---- implementation -----------------------------------------------------------------------------

namespace detail {

template <class T>
constexpr bool writesAsBlock() {
  if constexpr (HasConfigCodec<T> || ConfigStruct<T>) {
    return true;
  } else if constexpr (kIsStdOptional<T> || kIsStdVector<T>) {
    return writesAsBlock<typename T::value_type>();
  } else {
    return false;
  }
}

template <class T>
constexpr bool isListOfBlocks() {
  if constexpr (kIsStdVector<T>) {
    return writesAsBlock<typename T::value_type>();
  } else {
    return false;
  }
}

template <class... Rules>
std::string describeRules(std::string_view doc, const Rules&... rules) {
  std::string out(doc);
  auto add = [&](const auto& rule) {
    if constexpr (DescribedRule<std::decay_t<decltype(rule)>>) {
      out += (out.empty() ? "" : "; ") + std::string(rule.describe());
    }
  };
  (add(rules), ...);
  (void)add;  // unused when a field has no rules
  return out;
}

class ConfigFieldWriter {
 public:
  ConfigFieldWriter(ConfigWriter& writer, int indent) : writer_(writer), indent_(indent) {}
  template <class F, class... Rules>
  void field(std::string_view key, F& value, std::string_view doc, const Rules&... rules) {
    writer_.writeField(key, value, describeRules(doc, rules...), indent_);
  }

 private:
  ConfigWriter& writer_;
  int indent_;
};

}  // namespace detail

template <class T>
void ConfigWriter::writeFields(const T& obj, int indent) {
  if constexpr (HasConfigCodec<T>) {
    writeFields(ConfigCodec<T>::toSchema(obj), indent);
  } else {
    static_assert(ConfigStruct<T>);
    detail::ConfigFieldWriter fields(*this, indent);
    // visit() takes its fields by reference; the field writer only reads them.
    const_cast<T&>(obj).visit(fields);
  }
}

template <class T>
void ConfigWriter::writeField(std::string_view key, const T& value, const std::string& comment,
                              int indent) {
  const std::string k(key);
  if constexpr (kIsStdOptional<T>) {
    if (value) {
      writeField(key, *value, comment, indent);
    } else {
      lines_.push_back({indent, "# " + k + ":", "(unset) " + comment});
    }
  } else if constexpr (HasConfigCodec<T> || ConfigStruct<T>) {
    if (indent == 0 && !lines_.empty()) addBlankLine();
    if (!comment.empty()) addComment(comment, indent);
    lines_.push_back({indent, k + ":", ""});
    writeFields(value, indent + 2);
  } else if constexpr (detail::isListOfBlocks<T>()) {
    using Element = typename T::value_type;
    static_assert(HasConfigCodec<Element> || ConfigStruct<Element>,
                  "lists of lists of structs are not supported");
    if (value.empty()) {
      lines_.push_back({indent, k + ": []", comment});
      return;
    }
    lines_.push_back({indent, k + ":", comment});
    for (std::size_t n = 0; n < value.size(); ++n) {
      ConfigWriter item;
      item.writeFields(value[n], indent + 4);
      if (n > 0) {  // the first entry documents the keys; the others repeat no comments
        std::erase_if(item.lines_, [](const Line& l) { return l.text.empty(); });
        for (auto& l : item.lines_)
          if (l.text.front() != '#') l.comment.clear();
      }
      auto& first = item.lines_.front();
      if (!first.text.empty() && first.text.front() != '#') {
        first.indent = indent + 2;
        first.text = "- " + first.text;
      } else {
        lines_.push_back({indent + 2, "-", ""});
      }
      lines_.insert(lines_.end(), item.lines_.begin(), item.lines_.end());
    }
  } else {
    std::string note = comment;
    if constexpr (NamedEnum<T>) note += (note.empty() ? "" : "; ") + enumChoices<T>();
    lines_.push_back({indent, k + ": " + flow(value), note});
  }
}

template <class T>
std::string ConfigWriter::flow(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    return formatConfigNumber(static_cast<double>(value));
  } else if constexpr (std::is_same_v<T, std::string>) {
    return quote(value);
  } else if constexpr (NamedEnum<T>) {
    return std::string(enumName(value));
  } else if constexpr (std::is_same_v<T, Vec3>) {
    return "[" + flow(value[0]) + ", " + flow(value[1]) + ", " + flow(value[2]) + "]";
  } else if constexpr (std::is_same_v<T, Mat3>) {
    const bool diagonal = (value - Mat3(value.diagonal().asDiagonal())).isZero(0.0);
    if (diagonal) return flow(Vec3(value.diagonal()));
    return "[" + flow(Vec3(value.row(0).transpose())) + ", " + flow(Vec3(value.row(1).transpose())) +
           ", " + flow(Vec3(value.row(2).transpose())) + "]";
  } else if constexpr (kIsStdVector<T>) {
    std::string out = "[";
    for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + flow(value[i]);
    return out + "]";
  } else {
    static_assert(detail::kAlwaysFalse<T>, "type not supported by the config writer");
  }
}

template <class T>
std::string toConfigYaml(const T& root, std::string_view header) {
  ConfigWriter writer;
  std::size_t start = 0;
  while (start < header.size()) {
    const std::size_t end = std::min(header.find('\n', start), header.size());
    writer.addComment(std::string(header.substr(start, end - start)), 0);
    start = end + 1;
  }
  writer.writeFields(root, 0);
  return writer.str();
}

}  // namespace flemc
