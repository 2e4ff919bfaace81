#include "flemc/logs/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <vector>

#include "flemc/logs/atomic_file.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;

std::string errnoText() { return std::strerror(errno); }

/// The target as an absolute path without a trailing separator.
fs::path normalTarget(const fs::path& given) {
  fs::path p = fs::absolute(given).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();
  if (!p.has_filename() || p.filename() == "..")
    throw OutputFolderError("output folder " + given.string() + ": give a named folder");
  return p;
}

/// Hidden sibling of the target: <parent>/.<name><suffix>.
fs::path sibling(const fs::path& target, const std::string& suffix) {
  std::string name = target.filename().string();
  name.insert(name.begin(), '.');  // not "." + name: g++ 12 warns falsely (-Wrestrict) there
  name += suffix;
  return target.parent_path() / name;
}

bool emptyFolder(const fs::path& dir) {
  std::error_code ec;
  return fs::directory_iterator(dir, ec) == fs::directory_iterator();
}

/// Fills `to` with copies of the files of `from`. Copies, not hard links: a writer that
/// rewrites a file in place (truncating it) must not change the published result.
void copyTree(const fs::path& from, const fs::path& to) {
  for (const auto& entry : fs::recursive_directory_iterator(from)) {
    const fs::path dest = to / fs::relative(entry.path(), from);
    if (entry.is_directory()) {
      fs::create_directories(dest);
    } else {
      fs::copy_file(entry.path(), dest, fs::copy_options::overwrite_existing);
    }
  }
}

}  // namespace

OutputFolder::OutputFolder(fs::path target, std::string command, Start start)
    : given_(target), target_(normalTarget(target)), command_(std::move(command)) {
  const fs::path parent = target_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw OutputFolderError("cannot create folder " + parent.string() + ": " + ec.message());

  // The lock first: everything below inspects or changes files another run may own.
  lock_path_ = sibling(target_, ".lock");
  for (;;) {
    lock_fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0)
      throw OutputFolderError("cannot create the lock file " + lock_path_.string() + ": " +
                              errnoText());
    if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      char owner[32] = {};
      const ssize_t n = ::pread(lock_fd_, owner, sizeof(owner) - 1, 0);
      ::close(lock_fd_);
      lock_fd_ = -1;
      if (error == EWOULDBLOCK)
        throw OutputFolderError("output folder " + target_.string() +
                                " is in use by another flemc process" +
                                (n > 0 ? " (process id " + std::string(owner, static_cast<std::size_t>(n)) + ")"
                                       : std::string()) +
                                "; wait for it to finish or choose another folder");
      throw OutputFolderError("cannot lock " + lock_path_.string() + ": " + std::strerror(error));
    }
    // The lock holds only if the file is still the one at the path (a releasing owner unlinks
    // it before unlocking; a run that opened it just before then must try again).
    struct stat held {}, named {};
    if (::fstat(lock_fd_, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev)
      break;
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(lock_fd_, 0) != 0 ||
      ::pwrite(lock_fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The id is only for the message of a refused run; the lock itself holds.
  }

  try {
    // What killed runs left: a result moved aside by an interrupted fallback publish goes back;
    // staging folders are removed.
    const std::string prefix = sibling(target_, ".").filename().string();
    std::vector<fs::path> leftovers;
    for (const auto& entry : fs::directory_iterator(parent)) {
      const std::string name = entry.path().filename().string();
      if (name.starts_with(prefix + "staging-") || name.starts_with(prefix + "previous-"))
        leftovers.push_back(entry.path());
    }
    for (const fs::path& p : leftovers) {
      const bool previous = p.filename().string().starts_with(prefix + "previous-");
      if (previous && !fs::exists(target_)) {
        fs::rename(p, target_);
      } else {
        fs::remove_all(p);
      }
    }
    if (fs::exists(target_)) {
      if (!fs::is_directory(target_))
        throw OutputFolderError("output " + target_.string() + " exists and is not a folder");
      if (!emptyFolder(target_) && !fs::exists(target_ / kOutputMarkerFile))
        throw OutputFolderError("output folder " + target_.string() +
                                " holds files flemc did not write; flemc replaces its output "
                                "folder whole, so choose a new or empty folder");
    }
    staging_ = sibling(target_, ".staging-" + pid);
    openStaging(start);
  } catch (const fs::filesystem_error& e) {
    release();
    throw OutputFolderError("output folder " + target_.string() + ": " + e.what());
  } catch (...) {
    release();
    throw;
  }
}

OutputFolder::~OutputFolder() { release(); }

void OutputFolder::release() noexcept {
  std::error_code ec;
  if (open_) fs::remove_all(staging_, ec);
  open_ = false;
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());  // before unlocking: see the inode check above
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
}

void OutputFolder::openStaging(Start start) {
  fs::remove_all(staging_);
  fs::create_directory(staging_);
  open_ = true;
  if (start == Start::kFromTarget && fs::is_directory(target_)) copyTree(target_, staging_);
}

void OutputFolder::exchangeIntoPlace() {
  if (!fs::exists(target_)) {
    fs::rename(staging_, target_);
    return;
  }
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(staging_);  // now the previous result
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw OutputFolderError("cannot move " + staging_.string() + " into place at " +
                            target_.string() + ": " + errnoText());
  // No atomic exchange on this file system: move the previous result aside first. A kill
  // between the two renames leaves it aside; the next run on this folder moves it back.
  const fs::path previous = sibling(target_, ".previous-" + std::to_string(::getpid()));
  fs::rename(target_, previous);
  fs::rename(staging_, target_);
  fs::remove_all(previous);
}

void OutputFolder::publish() {
  if (!open_) throw std::logic_error("OutputFolder::publish: nothing staged");
  try {
    writeFileAtomically(staging_ / kOutputMarkerFile,
                        "flemc " + command_ + " result (written whole: see the flemc README)\n");
    exchangeIntoPlace();
  } catch (const fs::filesystem_error& e) {
    throw OutputFolderError("cannot publish " + target_.string() + ": " + e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const OutputFolderError*>(&e) != nullptr) throw;
    throw OutputFolderError("cannot publish " + target_.string() + ": " + e.what());
  }
  open_ = false;
}

void OutputFolder::checkpoint() {
  publish();
  try {
    openStaging(Start::kFromTarget);
  } catch (const fs::filesystem_error& e) {
    throw OutputFolderError("cannot reopen " + staging_.string() + ": " + e.what());
  }
}

}  // namespace flemc
