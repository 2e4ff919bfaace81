#include "flemc/schema/writer.hpp"

#include <algorithm>
#include <cstdio>

namespace flemc {

namespace {
// Comments of neighbouring keys start in one column unless a key line is longer than this.
constexpr std::size_t kMaxAlignedColumn = 48;
}  // namespace

std::string ConfigWriter::quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\x%02x", static_cast<unsigned>(c));
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string ConfigWriter::str() const {
  std::string out;
  std::size_t i = 0;
  while (i < lines_.size()) {
    // A run: consecutive key lines (at any indent); their comments share a column.
    std::size_t end = i;
    std::size_t column = 0;
    while (end < lines_.size() && lines_[end].indent >= 0 && !lines_[end].text.empty()) {
      const std::size_t width = lines_[end].indent + lines_[end].text.size();
      if (!lines_[end].comment.empty() && width <= kMaxAlignedColumn) column = std::max(column, width);
      ++end;
    }
    if (end == i) {  // a blank line or a whole-line comment
      const Line& line = lines_[i];
      if (line.indent >= 0) out += std::string(line.indent, ' ') + "# " + line.comment;
      out += "\n";
      ++i;
      continue;
    }
    for (; i < end; ++i) {
      const Line& line = lines_[i];
      std::string text = std::string(line.indent, ' ') + line.text;
      if (!line.comment.empty()) {
        if (text.size() < column) text.append(column - text.size(), ' ');
        text += "  # " + line.comment;
      }
      out += text + "\n";
    }
  }
  return out;
}

}  // namespace flemc
