// All-or-nothing output folders: a published result replaces the previous one whole, an
// unpublished one leaves it untouched, leftovers of killed runs are cleaned, one writer at a
// time, and folders flemc did not write are never emptied.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "support/config_test_util.hpp"
#include "flemc/logs/atomic_file.hpp"
#include "flemc/logs/output_folder.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;
using testing::TempFolder;

std::string read(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Every entry of a folder (relative paths, recursively), the marker left out.
std::set<std::string> files(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel != kOutputMarkerFile) out.insert(rel);
  }
  return out;
}

/// Hidden siblings of the target (staging folders, lock files) left in `parent`.
std::set<std::string> leftovers(const fs::path& parent) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(parent))
    if (e.path().filename().string().starts_with(".")) out.insert(e.path().filename().string());
  return out;
}

void publishResult(const fs::path& target, const std::string& tag,
                   const std::set<std::string>& names) {
  OutputFolder out(target, "test");
  for (const std::string& n : names) writeFileAtomically(out.staging() / n, tag + " " + n);
  out.publish();
}

TEST(OutputFolder, APublishedResultReplacesThePreviousOneWhole) {
  TempFolder tmp;
  const fs::path target = tmp.path() / "out";
  publishResult(target, "old", {"a.txt", "b.txt", "sub/c.txt"});
  EXPECT_EQ(files(target), (std::set<std::string>{"a.txt", "b.txt", "sub", "sub/c.txt"}));
  EXPECT_TRUE(fs::exists(target / kOutputMarkerFile));
  publishResult(target, "new", {"a.txt", "d.txt"});
  // Nothing of the old result stays (b.txt and sub/ are gone), nothing is left beside it.
  EXPECT_EQ(files(target), (std::set<std::string>{"a.txt", "d.txt"}));
  EXPECT_EQ(read(target / "a.txt"), "new a.txt");
  EXPECT_TRUE(leftovers(tmp.path()).empty());
}

TEST(OutputFolder, AnUnpublishedResultLeavesThePreviousOneIntact) {
  TempFolder tmp;
  const fs::path target = tmp.path() / "out";
  publishResult(target, "old", {"a.txt", "b.txt"});
  {
    OutputFolder out(target, "test");
    writeFileAtomically(out.staging() / "a.txt", "half of a new result");
  }  // a failure: no publish
  EXPECT_EQ(files(target), (std::set<std::string>{"a.txt", "b.txt"}));
  EXPECT_EQ(read(target / "a.txt"), "old a.txt");
  EXPECT_TRUE(leftovers(tmp.path()).empty());
}

TEST(OutputFolder, AKilledRunsStagingIsRemovedByTheNextRun) {
  TempFolder tmp;
  const fs::path target = tmp.path() / "out";
  publishResult(target, "old", {"a.txt"});
  const pid_t child = ::fork();
  if (child == 0) {
    OutputFolder out(target, "test");
    writeFileAtomically(out.staging() / "a.txt", "never published");
    ::_exit(0);  // like a kill: no destructor runs
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_FALSE(leftovers(tmp.path()).empty());  // its staging folder and lock file
  EXPECT_EQ(read(target / "a.txt"), "old a.txt");
  publishResult(target, "new", {"a.txt"});
  EXPECT_EQ(read(target / "a.txt"), "new a.txt");
  EXPECT_TRUE(leftovers(tmp.path()).empty());
}

TEST(OutputFolder, AFolderInUseIsRefusedWithTheOwnersProcessId) {
  TempFolder tmp;
  const fs::path target = tmp.path() / "out";
  OutputFolder first(target, "test");
  try {
    OutputFolder second(target, "test");
    ADD_FAILURE() << "a second writer was let in";
  } catch (const OutputFolderError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("in use by another flemc process"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(::getpid())), std::string::npos) << what;
  }
  // The same folder given another way is the same folder.
  EXPECT_THROW(OutputFolder(tmp.path() / "." / "out/", "test"), OutputFolderError);
  // Another folder beside it is free.
  EXPECT_NO_THROW(OutputFolder(tmp.path() / "other", "test"));
}

TEST(OutputFolder, AFolderFlemcDidNotWriteIsNeverEmptied) {
  TempFolder tmp;
  const fs::path mine = tmp.path() / "documents";
  fs::create_directories(mine);
  writeFileAtomically(mine / "thesis.tex", "years of work");
  EXPECT_THROW(OutputFolder(mine, "test"), OutputFolderError);
  EXPECT_EQ(read(mine / "thesis.tex"), "years of work");
  // An empty folder, or a file in the way, are told apart.
  fs::create_directories(tmp.path() / "empty");
  EXPECT_NO_THROW(OutputFolder(tmp.path() / "empty", "test"));
  writeFileAtomically(tmp.path() / "plain", "x");
  EXPECT_THROW(OutputFolder(tmp.path() / "plain", "test"), OutputFolderError);
}

TEST(OutputFolder, CheckpointsPublishCompleteIntermediateResults) {
  TempFolder tmp;
  const fs::path target = tmp.path() / "out";
  OutputFolder out(target, "test");
  writeFileAtomically(out.staging() / "history.csv", "1\n");
  out.checkpoint();
  EXPECT_EQ(read(target / "history.csv"), "1\n");
  // The reopened staging folder holds the published files; changing one there leaves the
  // published copy alone until the next checkpoint.
  EXPECT_EQ(read(out.staging() / "history.csv"), "1\n");
  writeFileAtomically(out.staging() / "history.csv", "1\n2\n");
  writeFileAtomically(out.staging() / "gains.yaml", "g");
  EXPECT_EQ(read(target / "history.csv"), "1\n");
  EXPECT_FALSE(fs::exists(target / "gains.yaml"));
  out.publish();
  EXPECT_EQ(read(target / "history.csv"), "1\n2\n");
  EXPECT_EQ(read(target / "gains.yaml"), "g");
}

TEST(OutputFolder, ResumingStartsFromACopyOfTheTarget) {
  TempFolder tmp;
  const fs::path target = tmp.path() / "out";
  publishResult(target, "old", {"a.txt", "b.txt"});
  OutputFolder out(target, "test", OutputFolder::Start::kFromTarget);
  EXPECT_EQ(read(out.staging() / "b.txt"), "old b.txt");
  writeFileAtomically(out.staging() / "a.txt", "resumed");
  EXPECT_EQ(read(target / "a.txt"), "old a.txt");
  std::ofstream(out.staging() / "b.txt", std::ios::trunc) << "rewritten in place";
  EXPECT_EQ(read(target / "b.txt"), "old b.txt");  // copies, not hard links
  out.publish();
  EXPECT_EQ(read(target / "a.txt"), "resumed");
  EXPECT_EQ(read(target / "b.txt"), "rewritten in place");
}

}  // namespace
}  // namespace flemc
