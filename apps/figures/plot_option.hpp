#pragma once
// The --plot flag of plan, simulate, tune and identify, and the one call that makes a
// command's figures after its outputs are written.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <vector>

namespace flemc::figures {

/// Adds `--plot` (write PNG figures beside the outputs) to a command.
CLI::Option* addPlotFlag(CLI::App& command, bool& plot);

/// Runs `write` (one of the write*Figures functions) and lists the files it wrote on stdout.
/// A FigureError ends the command with exit code 1 and its message; the command's other
/// outputs, written before, stay.
void plotOrFail(const std::function<std::vector<std::filesystem::path>()>& write);

}  // namespace flemc::figures
