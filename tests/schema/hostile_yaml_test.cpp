// Hostile or careless config text: what yaml-cpp alone loops on, fails on with a vague message
// or reads without bound, each refused with file, line and reason; standard tags and large
// mappings read as they should.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/config_test_util.hpp"
#include "flemc/config/config.hpp"
#include "flemc/schema/config_diff.hpp"
#include "flemc/schema/yaml_document.hpp"

namespace flemc {
namespace {

using testing::expectConfigError;
using testing::TempFolder;

ConfigLoadOptions sourceTreeOptions() {
  ConfigLoadOptions options;
  options.data_dirs = {std::filesystem::path(FLEMC_SOURCE_DIR) / "data"};
  return options;
}

Config load(const std::string& text) { return loadConfigString(text, "test.yaml", sourceTreeOptions()); }

std::string messageOf(const std::string& text) {
  try {
    load(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// yaml-cpp 0.7 makes an endless stream of empty documents of a top-level ','.
TEST(HostileYaml, AStrayCommaIsASecondDocumentNotAnEndlessStream) {
  for (const std::string text : {",", "{vehicle: iris},", "vehicle: iris\n---\nplan: {}\n"}) {
    SCOPED_TRACE(text);
    const std::string what = messageOf(text);
    EXPECT_NE(what.find("test.yaml:"), std::string::npos) << what;
    EXPECT_NE(what.find("one YAML document"), std::string::npos) << what;
  }
}

TEST(HostileYaml, DeepNestingIsRefusedWithItsDepthNotBadFile) {
  const std::string deep = "vehicle: " + std::string(600, '[') + std::string(600, ']') + "\n";
  const std::string what = messageOf(deep);
  EXPECT_NE(what.find("nest deeper than " + std::to_string(kMaxYamlNestingDepth)), std::string::npos)
      << what;
  EXPECT_EQ(what.find("bad file"), std::string::npos) << what;
  // Just inside the limit the text parses (and then fails on its meaning, not its shape).
  const int ok_depth = kMaxYamlNestingDepth - 1;  // the root mapping is one level
  const std::string fine =
      "vehicle: " + std::string(ok_depth, '[') + std::string(ok_depth, ']') + "\n";
  EXPECT_EQ(messageOf(fine).find("nest deeper"), std::string::npos);
}

TEST(HostileYaml, ANulByteIsNamedWithItsLineAndColumn) {
  const std::string text = std::string("vehicle: iris\nplan: {sample_rate_hz: 1") + '\0' + "0}\n";
  expectConfigError([&] { load(text); }, "", 2, "test.yaml", "NUL byte");
}

TEST(HostileYaml, StandardTagsReadAsTheirTypeAndOthersAreNamed) {
  EXPECT_DOUBLE_EQ(load("vehicle: {preset: iris, mass: !!float 1.6}\n").vehicle.mass_kg, 1.6);
  EXPECT_DOUBLE_EQ(load("vehicle: {preset: iris, mass: !!int 2}\n").vehicle.mass_kg, 2.0);
  expectConfigError([] { load("vehicle: {preset: iris, mass: !!str 1.6}\n"); }, "vehicle.mass", 1,
                    "test.yaml", "'1.6' tagged !!str");
  expectConfigError([] { load("vehicle: {preset: iris, mass: \"1.6\"}\n"); }, "vehicle.mass", 1,
                    "test.yaml", "the quoted string \"1.6\"");
  expectConfigError([] { load("tune: {seed: !!float 2}\nvehicle: iris\n"); }, "tune.seed", 1,
                    "test.yaml", "expected an integer");
}

TEST(HostileYaml, DevicesAndOversizedFilesAreNotRead) {
  expectConfigError([] { loadConfigFile("/dev/zero"); }, "", 0, "/dev/zero", "not a regular file");
  TempFolder folder;
  const auto big = folder.write("big.yaml", "# " + std::string(kMaxConfigFileBytes, 'x') + "\n");
  expectConfigError([&] { loadConfigFile(big); }, "", 0, "big.yaml", "bytes");
}

TEST(HostileYaml, ListsLongerThanTheLimitAreRefusedBeforeTheirEntriesAreRead) {
  std::string text = "vehicle: iris\nplan:\n  waypoints: [";
  for (std::size_t i = 0; i <= kMaxConfigListEntries; ++i) text += "[0, 0, " + std::to_string(i) + "],";
  text += "]\n";
  expectConfigError([&] { load(text); }, "plan.waypoints", 3, "test.yaml",
                    "more than the " + std::to_string(kMaxConfigListEntries));
}

TEST(HostileYaml, ADuplicateKeyAmongManyIsFoundWithItsFirstLine) {
  // 50 000 keys: the duplicate check is linear (a quadratic one takes minutes here).
  std::string text = "vehicle:\n";
  constexpr int kKeys = 50000;
  for (int i = 0; i < kKeys; ++i) text += "  k" + std::to_string(i) + ": 1\n";
  text += "  k7: 2\n";
  expectConfigError([&] { load(text); }, "vehicle.k7", kKeys + 2, "test.yaml",
                    "duplicate key (first given at line 9)");
}

TEST(ConfigDiff, NamesTheFirstDifferingKeyAndSkipsIgnoredOnes) {
  const std::string a = "tune:\n  seed: 1\n  threads: 2\n  cost: {position: 10, yaw: 1}\n";
  EXPECT_FALSE(firstConfigDifference(a, a, {}));
  const std::string b = "tune:\n  seed: 1\n  threads: 4\n  cost: {position: 20, yaw: 1}\n";
  auto d = firstConfigDifference(a, b, {"tune.threads"});
  ASSERT_TRUE(d);
  EXPECT_EQ(d->key, "tune.cost.position");
  EXPECT_EQ(d->stored, "10");
  EXPECT_EQ(d->current, "20");
  d = firstConfigDifference(a, b, {});
  ASSERT_TRUE(d);
  EXPECT_EQ(d->key, "tune.threads");
  // A key only one side has, and lists of different length.
  d = firstConfigDifference("a: 1\n", "a: 1\nb: [1]\n", {});
  ASSERT_TRUE(d);
  EXPECT_EQ(d->key, "b");
  EXPECT_EQ(d->stored, "absent");
  d = firstConfigDifference("b: [1, 2]\n", "b: [1]\n", {});
  ASSERT_TRUE(d);
  EXPECT_EQ(d->key, "b");
  // "tune.thread" does not ignore "tune.threads".
  EXPECT_TRUE(firstConfigDifference(a, b, {"tune.thread", "tune.cost"}));
}

}  // namespace
}  // namespace flemc
