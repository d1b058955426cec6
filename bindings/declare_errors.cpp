#include <exception>

#include "declare.hpp"
#include "rovis/core/error.hpp"

namespace py = pybind11;

namespace rovis::bindings {
namespace {
// Owned by the module (as attributes), so plain handles stay valid while it is loaded.
py::handle g_error, g_input_error, g_data_error;

py::handle new_exception(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  const std::string qualified = std::string("rovis.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return py::handle(type);
}

void raise(py::handle type, const std::exception& e, py::dict attributes) {
  py::object instance = type(e.what());
  for (auto item : attributes) instance.attr(item.first) = item.second;
  PyErr_SetObject(type.ptr(), instance.ptr());
}
}  // namespace

void declare_errors(py::module_& m) {
  g_error = new_exception(m, "Error", py::make_tuple(py::handle(PyExc_RuntimeError)),
                          "Base class of every RoVis error.");
  g_input_error = new_exception(m, "InputError", py::make_tuple(g_error, py::handle(PyExc_ValueError)),
                                "The text cannot be read; .line, .column, .byte and .snippet say where.");
  g_data_error = new_exception(m, "DataError", py::make_tuple(g_error),
                               "A data file is malformed; .file and .line say where.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::dict a;
      a["line"] = e.where().line;
      a["column"] = e.where().column;
      a["byte"] = e.where().byte;
      a["reason"] = e.reason();
      a["snippet"] = e.snippet();
      raise(g_input_error, e, a);
    } catch (const DataError& e) {
      py::dict a;
      a["file"] = e.file();
      a["line"] = e.line();
      raise(g_data_error, e, a);
    } catch (const Error& e) {
      raise(g_error, e, py::dict());
    }
  });
}

}  // namespace rovis::bindings
