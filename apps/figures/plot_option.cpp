#include "figures/plot_option.hpp"

#include <iostream>

#include "cli.hpp"
#include "figures/gnuplot_runner.hpp"

namespace flemc::figures {

CLI::Option* addPlotFlag(CLI::App& command, bool& plot) {
  return command.add_flag("--plot", plot,
                          "Also write PNG figures beside the outputs (needs gnuplot)");
}

void plotOrFail(const std::function<std::vector<std::filesystem::path>()>& write) {
  try {
    const std::vector<std::filesystem::path> files = write();
    std::cout << "figures:";
    for (const auto& f : files) std::cout << "\n  " << f.string();
    std::cout << "\n";
  } catch (const FigureError& e) {
    throw cli::CommandError(cli::kExitRuntimeFailure, e.what());
  }
}

}  // namespace flemc::figures
