#pragma once
// The flemc Python module: one bind function per area (a file each), the Python-side config
// object they all take, and the numpy helpers that hand C++ buffers to Python without copying.

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flemc/config/config.hpp"
#include "flemc/sim/closed_loop.hpp"

namespace flemc::python {

namespace py = pybind11;

void bindErrors(py::module_& m);
void bindConfig(py::module_& m);
void bindPlanning(py::module_& m);
void bindFlatMap(py::module_& m);
void bindSimulation(py::module_& m);
void bindTune(py::module_& m);
void bindIdentify(py::module_& m);
void bindLogs(py::module_& m);

/// flemc.Config: a loaded, validated config and the folder its relative paths resolve against
/// (the config file's folder, or the working directory for a string).
struct PyConfig {
  Config config;
  std::filesystem::path base_dir;
  std::optional<std::filesystem::path> file;  ///< the file it was read from, if any
};

/// Moves `value` to the heap and returns a capsule that deletes it: the base object of numpy
/// arrays viewing its buffers (freed with the last of them).
template <class T>
py::capsule ownerCapsule(T&& value) {
  auto* owned = new T(std::forward<T>(value));
  return py::capsule(owned, [](void* p) { delete static_cast<T*>(p); });
}

/// A read-only view of `count` doubles starting at `data`, `stride` doubles apart, kept alive
/// by `owner`.
py::array_t<double> columnView(const double* data, std::size_t count, std::size_t stride,
                               py::handle owner);

/// A view with any shape and strides (in doubles), read-only, kept alive by `owner`.
py::array_t<double> arrayView(const double* data, std::vector<py::ssize_t> shape,
                              std::vector<py::ssize_t> strides_in_doubles, py::handle owner);

/// A 1-D float64 array of the argument (copied only when it is not float64 already).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// `value` as a Python object, or None when it is not present.
template <class T>
py::object valueOrNone(bool present, const T& value) {
  if (!present) return py::none();
  return py::cast(value);
}

/// The SimulationMetrics fields (SI units) with divergence_cause, as a dict.
py::dict metricsDict(const SimulationResult& result);

/// Runs `f` with the GIL released (for the long C++ calls).
template <class F>
auto withoutGil(F&& f) {
  py::gil_scoped_release release;
  return f();
}

}  // namespace flemc::python
