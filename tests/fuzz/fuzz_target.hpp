#pragma once
// The entry point every fuzz target defines (libFuzzer's), and what a target asserts: an input
// is either refused with flemc's error type or accepted and then consistent (round trips,
// bounds); anything else (a crash, another exception, a broken invariant) aborts, which both
// libFuzzer and the corpus driver report with the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace flemc::fuzz {

/// Aborts with `what` when `ok` is false (kept in release builds, unlike assert).
inline void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
  std::abort();
}

}  // namespace flemc::fuzz
