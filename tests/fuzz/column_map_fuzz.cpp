// Fuzz target: the column mapper of foreign CSV logs. The first byte picks the column map of
// data/configs/identify-crazyflie.yaml or identify-iris.yaml; the rest is the CSV text, read as
// `flemc identify` reads a mapped log (only the mapped columns, NaN rows dropped) and mapped
// into identification data. Bad input must end as a CsvError or std::invalid_argument.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_target.hpp"
#include "flemc/config/config.hpp"
#include "flemc/identify/column_map.hpp"
#include "flemc/identify/identification.hpp"

namespace {

std::vector<flemc::ColumnMap> exampleMaps() {
  std::vector<flemc::ColumnMap> maps;
  for (const char* name : {"identify-crazyflie.yaml", "identify-iris.yaml"}) {
    const auto file = std::filesystem::path(FLEMC_SOURCE_DIR) / "data/configs" / name;
    maps.push_back(flemc::columnMapFrom(*flemc::loadConfigFile(file).identify.columns));
  }
  return maps;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<flemc::ColumnMap> maps = exampleMaps();
  if (size == 0) return 0;
  const flemc::ColumnMap& map = maps[data[0] % maps.size()];
  flemc::CsvReadOptions options;
  options.columns = map.sourceColumns();
  std::sort(options.columns.begin(), options.columns.end());
  options.columns.erase(std::unique(options.columns.begin(), options.columns.end()),
                        options.columns.end());
  options.nan_rows = flemc::NanRowPolicy::kDrop;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    const flemc::CsvTable table = flemc::parseCsvTable(in, "fuzz.csv", options);
    flemc::IdentificationData mapped = flemc::identificationDataFromTable(table, map);
    (void)flemc::sanitize(mapped);
  } catch (const flemc::CsvError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
