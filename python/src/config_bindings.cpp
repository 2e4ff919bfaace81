// flemc.load_config, flemc.load_config_string, flemc.default_config and the Config and Vehicle
// objects.
#include "bindings.hpp"
#include "flemc/config/vehicle.hpp"

namespace flemc::python {
namespace {

namespace fs = std::filesystem;

PyConfig loadFile(const fs::path& file) {
  PyConfig out;
  out.config = loadConfigFile(file);
  out.base_dir = fs::absolute(file).parent_path();
  out.file = file;
  return out;
}

PyConfig loadString(const std::string& text, const std::string& name,
                    const std::optional<fs::path>& base_dir) {
  PyConfig out;
  out.base_dir = fs::absolute(base_dir.value_or(fs::current_path()));
  ConfigLoadOptions options;
  options.base_dir = out.base_dir;
  out.config = loadConfigString(text, name, options);
  return out;
}

py::array_t<double> matrix3(const Mat3& m) {
  py::array_t<double> out({3, 3});
  auto a = out.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a(i, j) = m(i, j);
  }
  return out;
}

}  // namespace

void bindConfig(py::module_& m) {
  py::class_<Vehicle>(m, "Vehicle",
                      "A vehicle's parameters (the vehicle: section of a config), read-only.")
      .def_property_readonly("name", [](const Vehicle& v) { return v.name; },
                             "The preset or file name the vehicle came from.")
      .def_property_readonly("mass_kg", [](const Vehicle& v) { return v.mass_kg; },
                             "Mass [kg].")
      .def_property_readonly("inertia_kgm2", [](const Vehicle& v) { return matrix3(v.inertia_kgm2); },
                             "Inertia J about the centre of mass in the body frame [kg m^2], "
                             "3 x 3.")
      .def_property_readonly("hover_rotor_speed_rad_s", &Vehicle::hoverRotorSpeed,
                             "Rotor speed at which the four rotors carry the weight [rad/s].")
      .def_property_readonly("zeta_min_m_s2", &Vehicle::zetaMin,
                             "Collective thrust / mass with the rotors at their minimum speed "
                             "[m/s^2].")
      .def_property_readonly("zeta_max_m_s2", &Vehicle::zetaMax,
                             "Collective thrust / mass with the rotors at their maximum speed "
                             "[m/s^2].")
      .def("to_yaml", [](const Vehicle& v) { return vehicleToYaml(v); },
           "to_yaml() -> str\n\nThe vehicle as YAML (the schema of vehicle.yaml and of a vehicle: section).")
      .def("__repr__", [](const Vehicle& v) {
        return "<flemc.Vehicle " + v.name + ", " + std::to_string(v.mass_kg) + " kg>";
      });

  py::class_<PyConfig>(m, "Config",
                       "A flemc configuration, read and validated by the strict reader "
                       "(load_config, load_config_string). Every command takes one.")
      .def_property_readonly("vehicle", [](const PyConfig& c) { return c.config.vehicle; },
                             "The vehicle (presets expanded), a flemc.Vehicle.")
      .def_property_readonly("file", [](const PyConfig& c) { return c.file; },
                             "The file it was read from, or None for a string.")
      .def_property_readonly("base_dir", [](const PyConfig& c) { return c.base_dir; },
                             "The folder relative paths in the config resolve against.")
      .def("to_yaml", [](const PyConfig& c) { return configToYaml(c.config); },
           "to_yaml() -> str\n\nThe resolved config as YAML, every key documented; it loads back to the same config.")
      .def("__repr__", [](const PyConfig& c) {
        return "<flemc.Config " + (c.file ? c.file->string() : std::string("(string)")) + ">";
      });

  m.def("load_config", &loadFile, py::arg("path"),
        "load_config(path) -> Config\n\n"
        "Reads and validates a YAML config file (the file every flemc command takes). Reading "
        "is strict: an unknown key, a wrong type or a value outside its rule raises "
        "flemc.ConfigError with .file, .line, .column and .key. Relative paths inside resolve "
        "against the file's folder.");
  m.def("load_config_string", &loadString, py::arg("text"), py::arg("name") = "<string>",
        py::arg("base_dir") = py::none(),
        "load_config_string(text, name='<string>', base_dir=None) -> Config\n\n"
        "The same strict reader on YAML text; `name` stands for the file name in error "
        "messages, `base_dir` (default: the working directory) is where relative paths in the "
        "text resolve.");
  m.def("default_config", [] { return defaultConfigYaml(); },
        "default_config() -> str\n\nEvery key with its default and documentation, as YAML "
        "(what `flemc config --defaults` prints).");
}

}  // namespace flemc::python
