#pragma once
// The --plot flag of plan, simulate, tune and identify, and the last step of every such
// command: figures rendered into the command's staging folder, then the folder published.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <vector>

#include "flemc/logs/output_folder.hpp"

namespace flemc::figures {

/// Adds `--plot` (write PNG figures beside the outputs) to a command.
CLI::Option* addPlotFlag(CLI::App& command, bool& plot);

/// Renders a command's figures from the files in a folder (one of the write*Figures
/// functions) and returns the files written.
using FigureWriter = std::function<std::vector<std::filesystem::path>(const std::filesystem::path&)>;

/// When `plot`, renders the figures into out.staging() with `write` and lists them at their
/// published place; then publishes `out`. A FigureError still publishes the other outputs,
/// then ends the command with exit code 1 and its message.
void plotAndPublish(OutputFolder& out, bool plot, const FigureWriter& write);

}  // namespace flemc::figures
