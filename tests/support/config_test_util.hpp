#pragma once
// Helpers for the config tests: expect a ConfigError at a key path and line, temp folders.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <unistd.h>

#include "flemc/schema/error.hpp"

namespace flemc::testing {

/// Runs `load`, expects a ConfigError whose key path is `key`, whose line is `line` (1-based;
/// 0: no line) in a file whose name ends with `file_suffix`, and whose message contains
/// `fragment`. The full message must also show "file:line" so a user sees it.
inline void expectConfigError(const std::function<void()>& load, const std::string& key, int line,
                              const std::string& file_suffix, const std::string& fragment = "") {
  try {
    load();
    ADD_FAILURE() << "expected a ConfigError at " << key;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.keyPath(), key) << what;
    EXPECT_EQ(e.where().line, line) << what;
    const std::string& file = e.where().file;
    EXPECT_TRUE(file.size() >= file_suffix.size() &&
                file.compare(file.size() - file_suffix.size(), file_suffix.size(), file_suffix) == 0)
        << "file '" << file << "' does not end with '" << file_suffix << "': " << what;
    if (line > 0) {
      EXPECT_NE(what.find(file + ":" + std::to_string(line) + ":"), std::string::npos) << what;
    }
    EXPECT_NE(what.find(key), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << "missing '" << fragment << "' in: " << what;
  }
}

/// A fresh folder for one test, removed at the end.
class TempFolder {
 public:
  TempFolder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("flemc_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << text;
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace flemc::testing
