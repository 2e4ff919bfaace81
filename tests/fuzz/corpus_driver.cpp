// Runs a fuzz target's entry point once per input file, without libFuzzer: the corpus as a
// regression test in the ordinary suite (built by g++ like every test). Arguments: files or
// folders (every regular file inside, sorted), then optional --max-seconds S (per input; a
// slower input fails) and --max-memory-mb M (address-space cap, not under AddressSanitizer,
// which reserves far more). Prints one line per input and "N passed, 0 failed".
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_target.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> inputs;
  double max_seconds = 10.0;
  long max_memory_mb = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--max-seconds" && i + 1 < argc) {
      max_seconds = std::stod(argv[++i]);
    } else if (arg == "--max-memory-mb" && i + 1 < argc) {
      max_memory_mb = std::stol(argv[++i]);
    } else if (fs::is_directory(arg)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(arg))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      inputs.insert(inputs.end(), files.begin(), files.end());
    } else if (fs::is_regular_file(arg)) {
      inputs.emplace_back(arg);
    } else {
      std::fprintf(stderr, "corpus driver: %s: no such file or folder\n", arg.c_str());
      return 2;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "corpus driver: no inputs\n");
    return 2;
  }
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer reserves terabytes of address space: an address-space cap would stop it.
  (void)max_memory_mb;
#else
  if (max_memory_mb > 0) {
    const rlim_t bytes = static_cast<rlim_t>(max_memory_mb) << 20;
    const rlimit cap{bytes, bytes};
    setrlimit(RLIMIT_AS, &cap);
  }
#endif
  std::size_t passed = 0, failed = 0;
  for (const fs::path& input : inputs) {
    const std::vector<std::uint8_t> bytes = readBytes(input);
    const auto start = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(bytes.data(), bytes.size());  // aborts on a broken invariant
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool ok = seconds <= max_seconds;
    std::printf("%s %s (%zu bytes, %.3f s)\n", ok ? "ok  " : "SLOW", input.string().c_str(),
                bytes.size(), seconds);
    (ok ? passed : failed) += 1;
  }
  std::printf("%zu passed, %zu failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
