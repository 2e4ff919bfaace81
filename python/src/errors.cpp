// C++ exceptions as Python exceptions: flemc.ConfigError (a ValueError) carries the file, line,
// column and key of a bad config value; flemc.LogError (a ValueError) a log that cannot be read;
// the commands' usage errors are ValueError, their runtime failures RuntimeError; pybind11 maps
// std::invalid_argument to ValueError and the other std::exception types to RuntimeError.
#include <Python.h>

#include "bindings.hpp"
#include "cli.hpp"
#include "flemc/logs/csv_table.hpp"
#include "flemc/logs/ulog_reader.hpp"
#include "flemc/planners/trajectory_file.hpp"
#include "flemc/schema/error.hpp"

namespace flemc::python {
namespace {

PyObject* g_config_error = nullptr;
PyObject* g_log_error = nullptr;

PyObject* newException(py::module_& m, const char* name, const char* doc) {
  const std::string qualified = std::string("flemc.") + name;
  PyObject* type =
      PyErr_NewExceptionWithDoc(qualified.c_str(), doc, PyExc_ValueError, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

void raiseConfigError(const ConfigError& e) {
  py::object error = py::reinterpret_borrow<py::object>(g_config_error)(e.what());
  const SourceLocation& where = e.where();
  error.attr("file") = valueOrNone(!where.file.empty(), where.file);
  error.attr("line") = valueOrNone(where.line > 0, where.line);
  error.attr("column") = valueOrNone(where.column > 0, where.column);
  error.attr("key") = e.keyPath();
  error.attr("reason") = e.reason();
  PyErr_SetObject(g_config_error, error.ptr());
}

}  // namespace

void bindErrors(py::module_& m) {
  g_config_error = newException(
      m, "ConfigError",
      "A config value the strict reader rejects. Attributes: file (str or None), line and "
      "column (1-based int or None), key (the dotted key path, e.g. 'vehicle.mass'; '' for a "
      "whole-document error) and reason (the message without location and key).");
  g_log_error = newException(
      m, "LogError",
      "A flight log (CSV or PX4 ULog) that cannot be read: the message names the file and the "
      "column, row or byte offset.");
  // Translators run newest first: the generic CommandError mapping is registered first.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cli::CommandError& e) {
      PyErr_SetString(e.code() == cli::kExitUsageError ? PyExc_ValueError : PyExc_RuntimeError,
                      e.what());
    } catch (const TrajectoryFileError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const CsvError& e) {
      PyErr_SetString(g_log_error, e.what());
    } catch (const ULogError& e) {
      PyErr_SetString(g_log_error, e.what());
    } catch (const ConfigError& e) {
      raiseConfigError(e);
    }
  });
}

}  // namespace flemc::python
