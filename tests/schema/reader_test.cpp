// The generic config machinery on a test struct holding every supported field type: strict
// reading, error messages (key path, file, line), the YAML writer's round trip, the validator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "support/config_test_util.hpp"
#include "flemc/schema/reader.hpp"
#include "flemc/schema/suggest.hpp"
#include "flemc/schema/validator.hpp"
#include "flemc/schema/writer.hpp"

namespace flemc {

enum class Colour { kRed, kGreen };
template <>
struct EnumNames<Colour> {
  static constexpr std::array<std::pair<Colour, std::string_view>, 2> kNames{
      {{Colour::kRed, "red"}, {Colour::kGreen, "green"}}};
};

namespace {

using testing::expectConfigError;

struct Inner {
  double gain = 1.0;
  std::string label = "a";
  template <class V>
  void visit(V& v) {
    v.field("gain", gain, "a gain [1]", Positive{});
    v.field("label", label, "a label");
  }
  bool operator==(const Inner&) const = default;
};

struct Item {
  std::string name = "item";
  double weight_kg = 1.0;
  std::optional<Vec3> offset_m;
  template <class V>
  void visit(V& v) {
    v.field("name", name, "item name", Required{});
    v.field("weight", weight_kg, "weight [kg]", Positive{});
    v.field("offset", offset_m, "optional offset [m]");
  }
  bool operator==(const Item&) const = default;
};

struct Sample {
  double needed = 0.0;
  double x = 0.5;
  int count = 3;
  std::uint32_t seed = 7;
  bool flag = false;
  std::string title = "t";
  Colour colour = Colour::kRed;
  Vec3 offset = Vec3(1.0, 2.0, 3.0);
  Mat3 matrix = Mat3::Identity();
  std::vector<double> times = {1.0, 2.0};
  std::vector<Vec3> points = {Vec3::Zero(), Vec3::Ones()};
  std::vector<Colour> colours = {Colour::kGreen};
  Inner inner;
  std::vector<Item> items = {Item{}};
  std::optional<double> limit;
  std::optional<Inner> extra;
  double lo = 0.0;
  double hi = 1.0;

  template <class V>
  void visit(V& v) {
    v.field("needed", needed, "a required number", Required{});
    v.field("x", x, "a number", InRange{0.0, 1.0});
    v.field("count", count, "a count", AtLeast{1});
    v.field("seed", seed, "a seed");
    v.field("flag", flag, "a flag");
    v.field("title", title, "a title", NonEmpty{});
    v.field("colour", colour, "a colour");
    v.field("offset", offset, "an offset [m]");
    v.field("matrix", matrix, "an SPD matrix", SymmetricPositiveDefinite{});
    v.field("times", times, "durations [s]", Positive{}, MinSize{1});
    v.field("points", points, "waypoints [m]");
    v.field("colours", colours, "a list of colours");
    v.field("inner", inner, "a nested struct");
    v.field("items", items, "a list of structs");
    v.field("limit", limit, "an optional limit", Positive{});
    v.field("extra", extra, "an optional struct");
    v.field("lo", lo, "lower bound");
    v.field("hi", hi, "upper bound");
  }
  template <class C>
  void check(C& c) const {
    c.require(lo < hi, {"hi", "lo"}, "hi must be greater than lo");
  }
  bool operator==(const Sample&) const = default;
};

Sample read(const std::string& text, const std::string& name = "sample.yaml") {
  Sample s;
  ConfigReader reader;
  reader.readString(text, name, s);
  return s;
}

void expectError(const std::string& text, const std::string& key, int line,
                 const std::string& fragment = "") {
  expectConfigError([&] { read(text); }, key, line, "sample.yaml", fragment);
}

TEST(ConfigReader, ReadsEveryFieldType) {
  const Sample s = read(R"(needed: 4
x: 0.25
count: 5
seed: 4000000000
flag: true
title: "hello: world"
colour: green
offset: [0.5, -1, +2e-3]
matrix: [[2, 0.5, 0], [0.5, 3, 0], [0, 0, 4]]
times: [0.5, 1.5, 2.5]
points: [[1, 2, 3], [4, 5, 6]]
colours: [red, green, red]
inner: {gain: 3.5, label: b}
items:
  - name: first
    weight: 2
  - {name: second, offset: [1, 0, 0]}
limit: 7
extra:
  gain: 9
lo: -1
hi: 1
)");
  EXPECT_EQ(s.needed, 4.0);
  EXPECT_EQ(s.x, 0.25);
  EXPECT_EQ(s.count, 5);
  EXPECT_EQ(s.seed, 4000000000u);
  EXPECT_TRUE(s.flag);
  EXPECT_EQ(s.title, "hello: world");
  EXPECT_EQ(s.colour, Colour::kGreen);
  EXPECT_EQ(s.offset, Vec3(0.5, -1.0, 0.002));
  Mat3 m;
  m << 2, 0.5, 0, 0.5, 3, 0, 0, 0, 4;
  EXPECT_EQ(s.matrix, m);
  EXPECT_EQ(s.times, (std::vector<double>{0.5, 1.5, 2.5}));
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.points[1], Vec3(4, 5, 6));
  EXPECT_EQ(s.colours, (std::vector<Colour>{Colour::kRed, Colour::kGreen, Colour::kRed}));
  EXPECT_EQ(s.inner, (Inner{3.5, "b"}));
  ASSERT_EQ(s.items.size(), 2u);
  EXPECT_EQ(s.items[0], (Item{"first", 2.0, std::nullopt}));
  EXPECT_EQ(s.items[1], (Item{"second", 1.0, Vec3(1, 0, 0)}));
  EXPECT_EQ(s.limit, 7.0);
  ASSERT_TRUE(s.extra.has_value());
  EXPECT_EQ(s.extra->gain, 9.0);
  EXPECT_EQ(s.extra->label, "a");  // default inside an optional struct
}

TEST(ConfigReader, AbsentKeysKeepDefaultsAndDiagonalMatrixForm) {
  const Sample s = read("needed: 1\nmatrix: [1, 2, 3]\nlimit: null\n");
  Sample expected;
  expected.needed = 1.0;
  expected.matrix = Vec3(1, 2, 3).asDiagonal();
  EXPECT_EQ(s, expected);
}

TEST(ConfigReader, UnknownKeySuggestsClosest) {
  expectError("needed: 1\ncolor: red\n", "color", 2, "did you mean 'colour'");
  expectError("needed: 1\ninner:\n  gian: 2\n", "inner.gian", 3, "did you mean 'gain'");
  expectError("needed: 1\nzzzzzz: 2\n", "zzzzzz", 2, "known keys here: needed, x, count");
  expectError("needed: 1\nitems:\n  - name: a\n    wieght: 3\n", "items[0].wieght", 4,
              "did you mean 'weight'");
}

TEST(ConfigReader, WrongTypes) {
  expectError("needed: 1\nx: abc\n", "x", 2, "expected a number, got 'abc'");
  expectError("needed: 1\nx: \"0.5\"\n", "x", 2, "quoted string");
  expectError("needed: 1\nx: [1]\n", "x", 2, "expected a number, got a list of 1 entry");
  expectError("needed: 1\ncount: 1.5\n", "count", 2, "expected an integer");
  expectError("needed: 1\nseed: -1\n", "seed", 2, "out of range");
  expectError("needed: 1\nflag: yes\n", "flag", 2, "expected true or false");
  expectError("needed: 1\ntitle: [a]\n", "title", 2, "expected a string");
  expectError("needed: 1\ncolour: gren\n", "colour", 2, "did you mean 'green'");
  expectError("needed: 1\noffset: [1, 2]\n", "offset", 2, "3 numbers");
  expectError("needed: 1\noffset: [1, 2, x]\n", "offset[2]", 2, "expected a number");
  expectError("needed: 1\nmatrix: [[1, 0, 0], [0, 1], [0, 0, 1]]\n", "matrix[1]", 2, "row of 3");
  expectError("needed: 1\ntimes: 3\n", "times", 2, "expected a list");
  expectError("needed: 1\ninner: 3\n", "inner", 2, "expected a mapping");
  expectError("needed: 1\nitems: {name: a}\n", "items", 2, "expected a list");
  expectError("needed: 1\ntimes:\n", "times", 2, "has no value");
  expectError("needed: 1\ntimes: [1, ~]\n", "times[1]", 2, "got nothing");
}

TEST(ConfigReader, ErrorPointsAtTheElement) {
  expectError("needed: 1\nmatrix:\n  - [1, 0, 0]\n  - [0, .nan, 0]\n  - [0, 0, 1]\n", "matrix[1][1]",
              4, "must be finite");
  expectError("needed: 1\npoints: [[0, 0, 0], [1, 1, inf]]\n", "points[1][2]", 2,
              "must be finite");
  expectError("needed: 1\ntimes: [1, 2,\n  -3]\n", "times[2]", 3, "must be > 0, got -3.0");
}

TEST(ConfigReader, RejectsNanAndInfinityInEverySpelling) {
  for (const std::string v : {".nan", ".NaN", "nan", "NaN", ".inf", "-.inf", "+.inf", "inf",
                              "-Infinity", "1e999"}) {
    SCOPED_TRACE(v);
    expectError("needed: 1\nx: " + v + "\n", "x", 2);
  }
}

TEST(ConfigReader, RulesAndMissingKeys) {
  expectError("x: 0.5\n", "needed", 1, "missing required key 'needed'");
  expectError("needed: 1\nitems:\n  - weight: 2\n", "items[0].name", 3, "missing required key");
  expectError("needed: 1\nx: 1.5\n", "x", 2, "must be in [0.0, 1.0], got 1.5");
  expectError("needed: 1\ncount: 0\n", "count", 2, "must be >= 1.0");
  expectError("needed: 1\ntitle: \"\"\n", "title", 2, "must not be empty");
  expectError("needed: 1\ntimes: []\n", "times", 2, "at least 1");
  expectError("needed: 1\nlimit: -2\n", "limit", 2, "must be > 0");
  expectError("needed: 1\nmatrix: [1, -1, 1]\n", "matrix", 2, "positive definite");
  expectError("needed: 1\nmatrix: [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]\n", "matrix[1][0]", 2,
              "must be symmetric");
  expectError("needed: 1\nitems:\n  - name: a\n    weight: -1\n", "items[0].weight", 4, "> 0");
}

TEST(ConfigReader, CrossFieldCheckNamesTheKey) {
  expectError("needed: 1\nlo: 2\nhi: 1\n", "hi", 3, "hi must be greater than lo");
  // Only lo given in the file: the rule blames lo, where the user wrote it.
  expectError("needed: 1\nlo: 5\n", "lo", 2, "hi must be greater than lo");
}

TEST(ConfigReader, DocumentLevelErrors) {
  expectError("needed: 1\nx: 0.5\nx: 0.6\n", "x", 3, "duplicate key (first given at line 2)");
  expectError("needed: 1\nx: [0.5\n", "", 3, "YAML syntax error");
  expectError("needed: 1\n---\nneeded: 2\n", "", 2, "one YAML document");  // at the '---'
  expectError("- 1\n- 2\n", "", 1, "expected a mapping");
  expectConfigError([] { read(""); }, "needed", 0, "sample.yaml", "missing required key");
}

TEST(ConfigReader, StringConfigsUseTheirPseudoFileName) {
  expectConfigError([] { read("needed: 1\nx: 2\n", "<embedded demo>"); }, "x", 2,
                    "<embedded demo>", "must be in");
}

TEST(ConfigReader, FileConfigsNameTheFile) {
  testing::TempFolder dir;
  const auto file = dir.write("bad.yaml", "needed: 1\n\ncount: -4\n");
  expectConfigError(
      [&] {
        Sample s;
        ConfigReader().readFile(file, s);
      },
      "count", 3, "bad.yaml", "must be >= 1.0");
  expectConfigError(
      [&] {
        Sample s;
        ConfigReader().readFile(dir.path() / "missing.yaml", s);
      },
      "", 0, "missing.yaml", "no such file");
}

TEST(ConfigWriter, RoundTripsEveryFieldType) {
  Sample s;
  s.needed = 0.1 + 0.2;  // not a short decimal: the writer must keep every bit
  s.x = 1.0 / 3.0;
  s.count = 42;
  s.seed = 4294967295u;
  s.flag = true;
  s.title = "quote \" and backslash \\ and colon: # not a comment\n";
  s.colour = Colour::kGreen;
  s.offset = Vec3(-1e-300, 6.02214076e23, -0.0);
  s.matrix << 2, 0.5, 0, 0.5, 3, 1e-3, 0, 1e-3, 4;
  s.times = {};
  s.times = {1e-9, 2.5};
  s.points = {};
  s.colours = {};
  s.inner = {7.25, ""};
  s.items = {Item{"a", 2.0, Vec3(1, 2, 3)}, Item{"b", 3.0, std::nullopt}};
  s.limit = 3.0;
  s.extra = Inner{0.5, "x"};
  s.lo = -2.0;
  const std::string yaml = toConfigYaml(s, "a header\nof two lines");
  SCOPED_TRACE(yaml);
  EXPECT_EQ(read(yaml), s);
  EXPECT_EQ(yaml.rfind("# a header\n# of two lines\n", 0), 0u);
  EXPECT_NE(yaml.find("# a required number; required"), std::string::npos);
  EXPECT_NE(yaml.find("colour: green"), std::string::npos);
  EXPECT_NE(yaml.find("red | green"), std::string::npos);
}

TEST(ConfigWriter, DefaultsRoundTripAndUnsetOptionalsAreCommentedOut) {
  const Sample defaults;
  const std::string yaml = toConfigYaml(defaults);
  SCOPED_TRACE(yaml);
  EXPECT_EQ(read(yaml), defaults);
  EXPECT_NE(yaml.find("# limit:"), std::string::npos);
  EXPECT_NE(yaml.find("# extra:"), std::string::npos);
}

TEST(ConfigWriter, NumbersAreShortestExact) {
  EXPECT_EQ(formatConfigNumber(0.68), "0.68");
  EXPECT_EQ(formatConfigNumber(2.0), "2.0");
  EXPECT_EQ(formatConfigNumber(1.4e-5), "1.4e-05");
  EXPECT_EQ(formatConfigNumber(-3.0), "-3.0");
  EXPECT_EQ(formatConfigNumber(std::nan("")), ".nan");
  for (const double v : {0.1 + 0.2, 1.0 / 3.0, 6.02214076e23, 5e-324, -1.7976931348623157e308}) {
    EXPECT_EQ(std::strtod(formatConfigNumber(v).c_str(), nullptr), v);
  }
}

TEST(ConfigValidator, ChecksInMemoryStructs) {
  Sample s;
  s.needed = 1.0;
  EXPECT_NO_THROW(validateConfigStruct(s));
  s.inner.gain = -1.0;
  expectConfigError([&] { validateConfigStruct(s); }, "inner.gain", 0, "", "> 0");
  s.inner.gain = 1.0;
  s.points[1].y() = std::nan("");
  expectConfigError([&] { validateConfigStruct(s); }, "points[1][1]", 0, "", "finite");
  s.points[1].y() = 0.0;
  s.items.push_back(Item{"c", 0.0, std::nullopt});
  expectConfigError([&] { validateConfigStruct(s); }, "items[1].weight", 0, "", "> 0");
  s.items.pop_back();
  s.hi = -1.0;
  expectConfigError([&] { validateConfigStruct(s, "sample"); }, "sample.hi", 0, "", "greater");
}

TEST(ConfigSuggest, ClosestNameIsAPlausibleTypo) {
  const std::vector<std::string_view> keys{"mass", "inertia", "thrust_coefficient", "layout"};
  EXPECT_EQ(closestName("mas", keys), "mass");
  EXPECT_EQ(closestName("Inertia", keys), "inertia");
  EXPECT_EQ(closestName("thrust_coef", keys), "thrust_coefficient");
  EXPECT_EQ(closestName("laoyut", keys), "layout");
  EXPECT_EQ(closestName("colour", keys), std::nullopt);
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(editDistance("gian", "gain"), 1u);  // one transposition
  EXPECT_EQ(editDistance("", "abc"), 3u);
}

}  // namespace
}  // namespace flemc
