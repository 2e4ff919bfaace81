// flemc demo [CONFIG] [-o DIR]: the whole pipeline on one config (default data/configs/demo.yaml).
// Each capability adds a stage here; the demo prints one summary table at the end.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "commands.hpp"
#include "flemc/core/config.hpp"

namespace flemc::cli {

namespace {

struct DemoOptions {
  std::string config_file = std::string(FLEMC_SOURCE_DIR) + "/data/configs/demo.yaml";
  std::string output_dir = "out/demo";
};

/// One row of the closing summary: stage, quantity, value.
struct SummaryRow {
  std::string stage;
  std::string quantity;
  std::string value;
};

std::string formatNumber(double x, int digits = 6) {
  std::ostringstream out;
  out << std::setprecision(digits) << x;
  return out.str();
}

void vehicleStage(const Vehicle& v, std::vector<SummaryRow>& rows) {
  const Vec3 tau = v.torqueLimits();
  rows.push_back({"vehicle", "name", v.name});
  rows.push_back({"vehicle", "mass [kg]", formatNumber(v.mass_kg)});
  rows.push_back({"vehicle", "hover rotor speed [rad/s]", formatNumber(v.hoverRotorSpeed())});
  rows.push_back({"vehicle", "zeta range [m/s^2]",
                  formatNumber(v.zetaMin()) + " .. " + formatNumber(v.zetaMax())});
  rows.push_back({"vehicle", "torque limits [N m]", formatNumber(tau.x()) + ", " +
                                                        formatNumber(tau.y()) + ", " +
                                                        formatNumber(tau.z())});
}

void printSummary(const std::vector<SummaryRow>& rows) {
  std::size_t stage_width = 5;
  std::size_t quantity_width = 8;
  for (const SummaryRow& r : rows) {
    stage_width = std::max(stage_width, r.stage.size());
    quantity_width = std::max(quantity_width, r.quantity.size());
  }
  const auto line = [&](const std::string& a, const std::string& b, const std::string& c) {
    std::cout << std::left << std::setw(static_cast<int>(stage_width) + 2) << a
              << std::setw(static_cast<int>(quantity_width) + 2) << b << c << "\n";
  };
  line("stage", "quantity", "value");
  line(std::string(stage_width, '-'), std::string(quantity_width, '-'), "-----");
  for (const SummaryRow& r : rows) line(r.stage, r.quantity, r.value);
}

void runDemo(const DemoOptions& options) {
  const Config config = loadConfigFile(options.config_file);
  std::filesystem::create_directories(options.output_dir);
  std::cout << "flemc demo: config " << options.config_file << ", outputs under "
            << options.output_dir << "\n\n";
  std::vector<SummaryRow> rows;
  vehicleStage(config.vehicle, rows);
  printSummary(rows);
}

}  // namespace

void registerDemoCommand(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* sub = app.add_subcommand(
      "demo", "Run the whole pipeline on a config and print one summary table");
  sub->add_option("CONFIG", options->config_file, "Config file")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", options->output_dir, "Folder for every output of the demo")
      ->capture_default_str();
  sub->callback([options] { runDemo(*options); });
}

}  // namespace flemc::cli
