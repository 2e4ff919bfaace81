#include "flemc/config/disturbance_model.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "flemc/config/controller.hpp"
#include "flemc/schema/error.hpp"
#include "flemc/schema/yaml_document.hpp"

namespace flemc {
namespace {

namespace fs = std::filesystem;

class SectionReader {
 public:
  SectionReader(std::string file, std::string named_by)
      : file_(std::move(file)), named_by_(std::move(named_by)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& reason) const {
    SourceLocation where{file_, 0, 0};
    if (node.IsDefined() && !node.Mark().is_null()) {
      where.line = node.Mark().line + 1;
      where.column = node.Mark().column + 1;
    }
    throw ConfigError(where, key, reason + " (the file named by " + named_by_ + ")");
  }

  YAML::Node member(const YAML::Node& map, const std::string& map_key,
                    const std::string& name) const {
    const YAML::Node value = map[name];
    if (!value.IsDefined() || value.IsNull()) {
      fail(map, map_key + "." + name, "missing '" + name + "'");
    }
    return value;
  }

  double number(const YAML::Node& map, const std::string& map_key, const std::string& name,
                double min_value) const {
    const YAML::Node value = member(map, map_key, name);
    const std::string key = map_key + "." + name;
    double x = 0.0;
    try {
      x = value.as<double>();
    } catch (const YAML::Exception&) {
      fail(value, key, "must be a number");
    }
    if (!std::isfinite(x)) fail(value, key, "must be finite");
    if (x < min_value) {
      fail(value, key, "must be at least " + std::to_string(min_value) + ", got " +
                           std::to_string(x));
    }
    return x;
  }

 private:
  std::string file_;
  std::string named_by_;
};

std::string readText(const fs::path& file, const std::string& named_by) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw ConfigError(SourceLocation{}, named_by,
                      "cannot open the disturbance model file '" + file.string() + "'");
  }
  std::string text;
  text.resize(kMaxConfigFileBytes + 1);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigFileBytes) {
    throw ConfigError(SourceLocation{file.string(), 0, 0}, named_by,
                      "the disturbance model file is larger than " +
                          std::to_string(kMaxConfigFileBytes) + " bytes");
  }
  return text;
}

}  // namespace

IdentifiedDisturbance loadIdentifiedDisturbance(const fs::path& file, const std::string& named_by) {
  const YAML::Node root = parseSingleYamlDocument(readText(file, named_by), file.string());
  const SectionReader reader(file.string(), named_by);
  if (!root.IsMap()) reader.fail(root, "", "must be an identification.yaml (a mapping)");
  const YAML::Node section = root["disturbance"];
  if (!section.IsDefined() || !section.IsMap()) {
    reader.fail(root, "disturbance",
                "missing the 'disturbance' section of `flemc identify`'s identification.yaml");
  }
  IdentifiedDisturbance out;
  for (std::size_t k = 0; k < kIdentifiedDisturbanceChannels.size(); ++k) {
    const std::string name(kIdentifiedDisturbanceChannels[k]);
    const std::string key = "disturbance." + name;
    const YAML::Node node = reader.member(section, "disturbance", name);
    if (!node.IsMap()) reader.fail(node, key, "must be a mapping");
    IdentifiedDisturbanceChannel& c = out.channels[k];
    const YAML::Node model = reader.member(node, key, "model");
    const auto kind = model.IsScalar() ? enumFromName<IdentifiedDisturbanceKind>(model.Scalar())
                                       : std::nullopt;
    if (!kind) {
      reader.fail(model, key + ".model",
                  "must be one of " + enumChoices<IdentifiedDisturbanceKind>());
    }
    c.kind = *kind;
    c.intensity = reader.number(node, key, "intensity", 0.0);
    c.correlation_time_s = reader.number(node, key, "correlation_time_s", 0.0);
    c.white_noise_sigma = reader.number(node, key, "white_noise_sigma", 0.0);
    const double order = reader.number(node, key, "emc_disturbance_order", 1.0);
    if (order != 1.0 && order != 2.0) {
      reader.fail(node["emc_disturbance_order"], key + ".emc_disturbance_order",
                  "must be 1 (random walk) or 2 (random drift)");
    }
    c.emc_disturbance_order = static_cast<int>(order);
    if (c.kind != IdentifiedDisturbanceKind::kWhite && !(c.intensity > 0.0)) {
      reader.fail(node["intensity"], key + ".intensity",
                  "must be positive for a " + std::string(enumName(c.kind)) + " model");
    }
  }
  out.source = file.string();
  return out;
}

void loadControllerDisturbanceModel(ControllerConfig& controller, const LocationMap& locations,
                                    const std::string& controller_path,
                                    const fs::path& fallback_dir) {
  DisturbanceModelOptions& model = controller.fl_emc.disturbance_model;
  model.identified = IdentifiedDisturbance{};
  if (!model.file) return;
  const std::string key = joinKeyPath(controller_path, "fl_emc.disturbance_model.file");
  const SourceLocation where = locateKey(&locations, key);
  const fs::path dir = where.file.empty() ? fallback_dir : fs::path(where.file).parent_path();
  const fs::path file = fs::path(*model.file).is_absolute() ? fs::path(*model.file)
                                                            : dir / *model.file;
  try {
    model.identified = loadIdentifiedDisturbance(file, key);
  } catch (const ConfigError& e) {
    if (e.where().known()) throw;
    throw ConfigError(where, e.keyPath(), e.reason());
  }
}

}  // namespace flemc
