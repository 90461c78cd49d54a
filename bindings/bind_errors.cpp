#include <taskwrench/errors.hpp>

#include "common.hpp"

namespace taskwrench::bindings {

void bind_errors(py::module_& m) {
  // Registered base first: pybind11 tries the most recent translator first, so derived types win.
  auto& base = py::register_exception<Error>(m, "TaskwrenchError", PyExc_RuntimeError);
  base.attr("__doc__") = "Base class of the errors taskwrench raises on purpose.";
  auto& qhull = py::register_exception<QhullError>(m, "QhullError", base.ptr());
  qhull.attr("__doc__") = "Qhull failed; the message carries Qhull's own text.";
  auto& cancelled = py::register_exception<Cancelled>(m, "Cancelled", base.ptr());
  cancelled.attr("__doc__") = "Work stopped early at the caller's request.";
  // InvalidArgument is a plain ValueError for Python users.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidArgument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace taskwrench::bindings
