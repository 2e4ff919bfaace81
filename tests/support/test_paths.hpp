#pragma once
// Where tests find data that is not in the repository.

#include <cstdlib>
#include <string>

namespace flemc::test {

/// The shared data folder: $FLEMC_SHARED_DIR when set (worktrees keep it elsewhere), else the
/// folder CMake names (../shared next to the repository).
inline std::string sharedDir() {
  if (const char* env = std::getenv("FLEMC_SHARED_DIR"); env != nullptr && *env != '\0') return env;
  return FLEMC_SHARED_DIR;
}

}  // namespace flemc::test
