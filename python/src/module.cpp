// The extension module flemc._flemc (re-exported by the package flemc): see docs/python.md.
#include "bindings.hpp"

namespace flemc::python {

py::array_t<double> arrayView(const double* data, std::vector<py::ssize_t> shape,
                              std::vector<py::ssize_t> strides_in_doubles, py::handle owner) {
  for (auto& s : strides_in_doubles) s *= static_cast<py::ssize_t>(sizeof(double));
  py::array_t<double> view(std::move(shape), std::move(strides_in_doubles), data, owner);
  view.attr("setflags")(py::arg("write") = false);
  return view;
}

py::array_t<double> columnView(const double* data, std::size_t count, std::size_t stride,
                               py::handle owner) {
  return arrayView(data, {static_cast<py::ssize_t>(count)}, {static_cast<py::ssize_t>(stride)},
                   owner);
}

}  // namespace flemc::python

PYBIND11_MODULE(_flemc, m) {
  using namespace flemc::python;
  // Each docstring starts with its own signature line (with the defaults and return type as
  // Python users write them); pybind11's generated one would repeat it with C++ type names.
  py::options options;
  options.disable_function_signatures();
  m.doc() =
      "flemc: minimum-snap planning, the flat map, closed-loop simulation of FL-EMC and SE(3), "
      "gain tuning and identification of quadrotors. SI units everywhere (m, s, rad, kg, N); "
      "angles are the report's XYZ Euler angles R_WB = Rx(phi) Ry(theta) Rz(psi); world frame "
      "z up. Arrays in and out are numpy float64.";
  bindErrors(m);
  bindConfig(m);
  bindPlanning(m);
  bindFlatMap(m);
  bindSimulation(m);
  bindTune(m);
  bindIdentify(m);
  bindLogs(m);
}
