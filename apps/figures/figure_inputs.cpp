#include "figures/figure_inputs.hpp"

#include <limits>

#include "figures/gnuplot_runner.hpp"

namespace flemc::figures {

CsvTable readFigureCsv(const std::filesystem::path& file, const std::vector<std::string>& columns,
                       NanRowPolicy nan_rows) {
  if (!std::filesystem::exists(file)) throw FigureError("figures: " + file.string() + " not found");
  CsvReadOptions options;
  options.columns = columns;
  options.min_rows = 1;
  options.nan_rows = nan_rows;
  try {
    return readCsvTable(file, options);
  } catch (const InputError& e) {
    throw FigureError(std::string("figures: ") + e.what());
  }
}

YAML::Node readFigureYaml(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw FigureError("figures: " + file.string() + " not found");
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw FigureError("figures: " + file.string() + ": " + e.what());
  }
}

double yamlNumber(const YAML::Node& node, const std::string& key) {
  if (!node || !node.IsMap()) return std::numeric_limits<double>::quiet_NaN();
  const YAML::Node value = node[key];
  if (!value || !value.IsScalar()) return std::numeric_limits<double>::quiet_NaN();
  try {
    return value.as<double>();
  } catch (const YAML::Exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

std::vector<double> everyNth(const std::vector<double>& v, std::size_t n) {
  std::vector<double> out;
  if (v.empty()) return out;
  for (std::size_t i = 0; i < v.size(); i += n) out.push_back(v[i]);
  if ((v.size() - 1) % n != 0) out.push_back(v.back());
  return out;
}

}  // namespace flemc::figures
