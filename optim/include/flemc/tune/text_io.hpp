#pragma once
// Small text helpers for the files the tuner writes: parsing exactly formatted numbers back and
// whole-file reads. Numbers are written with formatConfigNumber (flemc/schema/rules.hpp,
// shortest exact form) and files with writeFileAtomically (flemc/logs/atomic_file.hpp).

#include <filesystem>
#include <string>
#include <string_view>

namespace flemc {

/// Parses a whole field as a double; throws std::invalid_argument naming `what` if it is not one.
double parseExact(std::string_view text, std::string_view what);

/// Reads a whole file; throws std::runtime_error naming the path if it cannot be read.
std::string readWholeFile(const std::filesystem::path& path);

}  // namespace flemc
