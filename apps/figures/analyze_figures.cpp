// Figure of `flemc analyze`: the stability map (worst spectral radius over two uncertainty
// axes; the colour turns from blue to red at radius 1, the stability boundary).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "figures/figure_inputs.hpp"
#include "figures/figure_style.hpp"
#include "figures/figures.hpp"

namespace flemc::figures {

namespace fs = std::filesystem;

namespace {

/// The map's first two column names (its axes), from the header line.
std::pair<std::string, std::string> axisNames(const fs::path& file) {
  std::ifstream in(file);
  std::string header;
  if (!in || !std::getline(in, header)) throw FigureError(file.string() + ": cannot be read");
  std::stringstream fields(header);
  std::string x, y;
  if (!std::getline(fields, x, ',') || !std::getline(fields, y, ',')) {
    throw FigureError(file.string() + ": expected the two axes' columns first");
  }
  return {x, y};
}

}  // namespace

std::vector<Figure> analyzeFigures(const fs::path& dir) {
  const fs::path file_path = dir / "stability_map.csv";
  const auto [x_name, y_name] = axisNames(file_path);
  const CsvTable map = readFigureCsv(file_path, {x_name, y_name, "worst_spectral_radius"});
  Figure f;
  f.file_name = "stability_map.png";
  f.width_px = 1000;
  f.height_px = 800;
  FigureTable table{"map.csv",
                    {x_name, y_name, "worst_spectral_radius"},
                    {map.column(x_name), map.column(y_name), map.column("worst_spectral_radius")}};
  const std::string file = gnuplotString(table.file_name);
  f.script =
      "set title " +
      gnuplotText("Worst per-step spectral radius of the FL-EMC loops (blue: stable, red: "
                  "unstable; the colour turns at radius 1)") +
      "\nset xlabel " + gnuplotText(x_name) + "\nset ylabel " + gnuplotText(y_name) +
      "\nset datafile separator ','\n"
      "set palette defined (0.98 '#08306b', 0.999 '#c6dbef', 1.0 '#fcbba1', 1.02 '#67000d')\n"
      "set cbrange [0.98:1.02]\nset cblabel 'spectral radius per control step'\nunset key\n"
      "set autoscale xfix\nset autoscale yfix\n"
      "plot " + file + " using 1:2:3 with image\n";
  f.tables.push_back(std::move(table));
  return {f};
}

std::vector<fs::path> writeAnalyzeFigures(const fs::path& dir) {
  return renderFigures(analyzeFigures(dir), dir);
}

}  // namespace flemc::figures
