#include "flemc/schema/yaml_document.hpp"

#include <yaml-cpp/eventhandler.h>

#include <sstream>

#include "flemc/schema/error.hpp"

namespace flemc {
namespace {

SourceLocation at(const std::string& name, const YAML::Mark& mark) {
  SourceLocation where{name};
  if (!mark.is_null()) {
    where.line = mark.line + 1;
    where.column = mark.column + 1;
  }
  return where;
}

/// Thrown from the structure pass to stop yaml-cpp at once.
struct StructureStop {
  YAML::Mark mark;
  std::string reason;
};

/// Watches the event stream of the structure pass: counts documents, tracks the nesting.
class StructureCheck : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      throw StructureStop{mark, "a config file holds one YAML document, and a second one starts "
                                "here (a '---' or '...' separator, or text after the end of "
                                "the first, such as a stray ',')"};
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    enter(mark);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    enter(mark);
  }
  void OnMapEnd() override { --depth_; }

 private:
  void enter(const YAML::Mark& mark) {
    if (++depth_ > kMaxYamlNestingDepth)
      throw StructureStop{mark, "mappings and lists nest deeper than " +
                                    std::to_string(kMaxYamlNestingDepth) +
                                    " levels (a config nests a few)"};
  }

  int documents_ = 0;
  int depth_ = 0;
};

/// Line and column (1-based) of byte `offset` of `text`.
SourceLocation locateByte(const std::string& name, std::string_view text, std::size_t offset) {
  SourceLocation where{name, 1, 1};
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++where.line;
      where.column = 1;
    } else {
      ++where.column;
    }
  }
  return where;
}

}  // namespace

YAML::Node parseSingleYamlDocument(std::string_view text, const std::string& name) {
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw ConfigError(locateByte(name, text, nul), "",
                      "byte " + std::to_string(nul) + " is a NUL byte: a config file is text");
  const std::string owned(text);
  try {
    // Structure pass (events only, no nodes): at most two document starts are ever parsed.
    std::istringstream stream(owned);
    YAML::Parser parser(stream);
    StructureCheck check;
    while (parser.HandleNextDocument(check)) {
    }
    return YAML::Load(owned);  // the first (and only) document
  } catch (const StructureStop& stop) {
    throw ConfigError(at(name, stop.mark), "", stop.reason);
  } catch (const YAML::Exception& e) {
    throw ConfigError(at(name, e.mark), "", "YAML syntax error: " + e.msg);
  }
}

}  // namespace flemc
