#pragma once
// Writing files the way every flemc command does: into a temporary file in the same folder,
// then renamed over the target, so a reader never sees a half-written file and a failed write
// leaves the old file in place.

#include <filesystem>
#include <string_view>

namespace flemc {

/// Writes `content` to `path` through a temporary file in the same folder and a rename.
/// Throws std::runtime_error naming the path when the folder is missing or a write fails;
/// the temporary file is removed on failure.
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace flemc
