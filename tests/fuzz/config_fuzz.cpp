// Fuzz target: the config reader. Text -> loadConfigString; a config that loads must print
// (configToYaml) to text that loads back to a config printing the same text.
#include <string>
#include <string_view>

#include "fuzz_target.hpp"
#include "flemc/config/config.hpp"
#include "flemc/schema/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  flemc::Config config;
  try {
    config = flemc::loadConfigString(text, "fuzz.yaml");
  } catch (const flemc::ConfigError&) {
    return 0;  // refused with file:line:column: key: reason
  }
  const std::string printed = flemc::configToYaml(config);
  flemc::Config reloaded;
  try {
    reloaded = flemc::loadConfigString(printed, "printed.yaml");
  } catch (const flemc::ConfigError& e) {
    std::fprintf(stderr, "%s\n--- printed config ---\n%s\n", e.what(), printed.c_str());
    flemc::fuzz::require(false, "a printed config does not load back");
  }
  flemc::fuzz::require(flemc::configToYaml(reloaded) == printed,
                       "a printed config reloads to a different config");
  return 0;
}
