#pragma once
// Reading a command's output files for its figures; every problem becomes a FigureError
// naming the file.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "flemc/logs/csv_table.hpp"

namespace flemc::figures {

/// The listed columns of a CSV file (all of them when `columns` is empty).
/// Rows with a missing value are an error unless `nan_rows` says to drop them.
CsvTable readFigureCsv(const std::filesystem::path& file, const std::vector<std::string>& columns,
                       NanRowPolicy nan_rows = NanRowPolicy::kReject);
/// A YAML file's root node.
YAML::Node readFigureYaml(const std::filesystem::path& file);
/// `node[key]` as a number, or NaN when absent or not a number.
double yamlNumber(const YAML::Node& node, const std::string& key);
/// Every `n`-th value of `v` (n >= 1), the last one always kept: thins a long series for a
/// figure whose resolution cannot show more.
std::vector<double> everyNth(const std::vector<double>& v, std::size_t n);

}  // namespace flemc::figures
