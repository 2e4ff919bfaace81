#pragma once
// Input files a user hands to flemc (flight logs, trajectories): the one exception type for
// their bad content, and a bounded reader. The command line maps InputError to exit code 2,
// like a bad config: the input is at fault, not flemc.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace flemc {

/// A problem with an input file's content or kind; the message names the file.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Why `path` cannot be read as an input file of at most `max_bytes` bytes (not there, a
/// folder, a device such as /dev/zero or a pipe, too large); nullopt when it can. The reason
/// does not repeat the path.
std::optional<std::string> inputFileProblem(const std::filesystem::path& path, std::size_t max_bytes,
                                            std::string_view what);

/// Throws InputError unless `path` is a regular file of at most `max_bytes` bytes (a device
/// such as /dev/zero, a pipe or a folder is refused before anything is read). `what` names the
/// kind of file in the message, e.g. "ULog file".
void checkInputFile(const std::filesystem::path& path, std::size_t max_bytes, std::string_view what);

/// The whole content of a file that passes checkInputFile (and still fits when read).
std::string readInputFile(const std::filesystem::path& path, std::size_t max_bytes,
                          std::string_view what);

}  // namespace flemc
