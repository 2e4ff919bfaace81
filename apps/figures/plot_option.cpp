#include "figures/plot_option.hpp"

#include <iostream>
#include <optional>
#include <string>

#include "cli.hpp"
#include "figures/gnuplot_runner.hpp"

namespace flemc::figures {

CLI::Option* addPlotFlag(CLI::App& command, bool& plot) {
  return command.add_flag("--plot", plot,
                          "Also write PNG figures beside the outputs (needs gnuplot)");
}

void plotAndPublish(OutputFolder& out, bool plot, const FigureWriter& write) {
  std::optional<std::string> figure_error;
  if (plot) {
    try {
      const std::vector<std::filesystem::path> files = write(out.staging());
      std::cout << "figures:";
      for (const auto& f : files)
        std::cout << "\n  " << (out.given() / std::filesystem::relative(f, out.staging())).string();
      std::cout << "\n";
    } catch (const FigureError& e) {
      figure_error = e.what();
    }
  }
  out.publish();
  if (figure_error) throw cli::CommandError(cli::kExitRuntimeFailure, *figure_error);
}

}  // namespace flemc::figures
