#pragma once
// Small text-file helpers for the files the tuner writes: exact number formatting and
// all-or-nothing writes (a temporary file in the same folder, then a rename), so a reader
// never sees a half-written file even if the process is killed mid-write.

#include <filesystem>
#include <string>
#include <string_view>

namespace flemc {

/// Shortest text that parses back to exactly the same double ("0.1", "1e-07", "inf" never
/// occurs for the finite values the tuner writes; non-finite values print as "nan"/"inf").
std::string formatExact(double value);
/// Parses a whole field as a double; throws std::invalid_argument naming `what` if it is not one.
double parseExact(std::string_view text, std::string_view what);

/// Writes `content` to `path` atomically (temporary sibling + rename). Creates no folders.
/// Throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);
/// Reads a whole file; throws std::runtime_error naming the path if it cannot be read.
std::string readWholeFile(const std::filesystem::path& path);

}  // namespace flemc
