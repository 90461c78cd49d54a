#include <taskwrench/errors.hpp>

#include "common.hpp"

namespace taskwrench::bindings {

void bind_errors(py::module_& m) {
  // Registered base first: pybind11 tries the most recent translator first, so derived types win.
  static py::exception<Error> base(m, "TaskwrenchError", PyExc_RuntimeError);
  base.doc() = "Base class of the errors taskwrench raises on purpose.";
  static py::exception<QhullError> qhull(m, "QhullError", base.ptr());
  qhull.doc() = "Qhull failed; the message carries Qhull's own text.";
  static py::exception<Cancelled> cancelled(m, "Cancelled", base.ptr());
  cancelled.doc() = "Work stopped early at the caller's request.";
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
