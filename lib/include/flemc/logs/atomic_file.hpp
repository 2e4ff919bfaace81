#pragma once
// Files written by flemc appear whole or not at all: the content goes to a temporary file in
// the same folder, which is then renamed over the target (rename is atomic on POSIX).

#include <filesystem>
#include <string_view>

namespace flemc {

/// Writes `content` to `path` atomically, creating missing parent folders. Throws
/// std::runtime_error naming the path when the folder cannot be created or written.
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace flemc
