#pragma once
// Text pieces shared by identify's reports (private to optim/src/identify): numbers in the YAML
// files, figures in messages, and the messages themselves as YAML strings.

#include <cmath>
#include <cstdio>
#include <string>

#include "flemc/schema/rules.hpp"
#include "flemc/schema/writer.hpp"

namespace flemc::identify_text {

/// A number for a YAML file: its shortest exact form, `.nan` (YAML's NaN) when not finite.
inline std::string yamlNumber(double value) {
  return std::isfinite(value) ? formatConfigNumber(value) : std::string(".nan");
}

/// An exact number inside a message: its shortest exact form, `nan` when not finite.
inline std::string exactNumber(double value) {
  return std::isfinite(value) ? formatConfigNumber(value) : std::string("nan");
}

/// A measured figure for a message: 3 significant digits.
inline std::string figure(double value) {
  constexpr int kFigureTextSize = 32;
  char text[kFigureTextSize];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

/// A message as a double-quoted YAML string.
inline std::string quoted(const std::string& text) { return ConfigWriter::quote(text); }

}  // namespace flemc::identify_text
