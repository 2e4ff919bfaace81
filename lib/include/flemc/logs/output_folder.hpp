#pragma once
// All-or-nothing output folders. A command writes every file of its result into a staging
// folder beside the target (<parent>/.<name>.staging-<pid>) and publishes it with one atomic
// step: the staging folder and the target are exchanged (renameat2 RENAME_EXCHANGE; where the
// file system lacks it, two renames), then the previous result is removed. A failure or a kill
// at any moment leaves the target holding the complete previous result or the complete new
// one, never a mix; a killed run's staging folder is removed by the next run.
//
// One writer per folder: the target is locked through <parent>/.<name>.lock (flock, released
// by the kernel when the process ends, however it ends; the file holds the owner's process
// id for the message). A second flemc process asking for the same folder is refused.
//
// Safety: the whole target is replaced, so a non-empty folder that flemc did not write (no
// kOutputMarkerFile inside) is refused rather than emptied.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace flemc {

/// The output folder cannot be used: locked by another process, not a folder, not ours.
class OutputFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// File that marks a folder as a flemc result (written into every published folder).
inline constexpr const char* kOutputMarkerFile = ".flemc-output";

class OutputFolder {
 public:
  enum class Start {
    kEmpty,       ///< the staging folder starts empty (a fresh result)
    kFromTarget,  ///< ... as a copy of the target's files (a result continued, e.g. resumed)
  };

  /// Locks `target`, removes staging folders left by killed runs and opens a staging folder.
  /// `command` names the writer in the marker file. Throws OutputFolderError.
  OutputFolder(std::filesystem::path target, std::string command, Start start = Start::kEmpty);
  /// Removes an unpublished staging folder and releases the lock (never throws).
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Where the files of the result are written until publish().
  const std::filesystem::path& staging() const { return staging_; }
  /// The folder the result appears in (absolute), and as the caller gave it (for messages).
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& given() const { return given_; }

  /// Makes the staging folder's content the target's, atomically, and closes the staging.
  void publish();
  /// publish(), then reopens the staging folder (at the same path) as a copy of the new
  /// target, so a long run can publish complete intermediate results (checkpoints).
  void checkpoint();

 private:
  void openStaging(Start start);
  void release() noexcept;
  void exchangeIntoPlace();

  std::filesystem::path given_;
  std::filesystem::path target_;
  std::filesystem::path staging_;
  std::filesystem::path lock_path_;
  std::string command_;
  int lock_fd_ = -1;
  bool open_ = false;
};

}  // namespace flemc
