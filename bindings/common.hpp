// Shared by the binding files: numpy <-> Eigen at the boundary, checked while the GIL is held.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <taskwrench/types.hpp>

namespace taskwrench::bindings {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Converts obj to a C-contiguous float64 array (no copy when it already is one), or raises
/// ValueError naming the argument.
DoubleArray as_array(const py::handle& obj, const char* name);

/// A (rows, cols) float64 array as a row-major Eigen map (no copy). cols = 3 or 6 here.
/// Raises ValueError with the expected and the actual shape. Finite values are checked by the core.
template <int Cols>
Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::RowMajor>> rows_of(
    const DoubleArray& array, const char* name, const char* what) {
  if (array.ndim() != 2 || array.shape(1) != Cols) {
    std::string got = "(";
    for (py::ssize_t d = 0; d < array.ndim(); ++d)
      got += (d ? ", " : "") + std::to_string(array.shape(d));
    got += array.ndim() == 1 ? ",)" : ")";
    throw py::value_error(std::string(name) + ": expected shape (" + what + ", " +
                          std::to_string(Cols) + "), got " + got);
  }
  return {array.data(), array.shape(0), Cols};
}

/// A Python real number (int, float or a numpy scalar; not str, bytes or bool) as a double.
/// Raises TypeError naming the argument and the type that came, ValueError when it does not fit
/// a double (an int of 400 digits).
inline double number_arg(const py::handle& obj, const char* name) {
  PyObject* o = obj.ptr();
  const bool numeric = o && !PyBool_Check(o) && !PyUnicode_Check(o) && !PyBytes_Check(o) &&
                       (PyFloat_Check(o) || PyLong_Check(o) || PyNumber_Check(o));
  if (!numeric)
    throw py::type_error(std::string(name) + ": expected a real number, got " +
                         std::string(py::str(py::type::of(obj).attr("__name__"))) +
                         (o && (PyUnicode_Check(o) || PyBytes_Check(o))
                              ? " " + std::string(py::repr(obj)).substr(0, 40)
                              : std::string()));
  const double v = PyFloat_AsDouble(o);
  if (v == -1.0 && PyErr_Occurred()) {
    const bool overflow = PyErr_ExceptionMatches(PyExc_OverflowError);
    PyErr_Clear();
    if (overflow)
      throw py::value_error(std::string(name) + ": expected a number that fits a double, got an "
                            "integer too large for one");
    throw py::type_error(std::string(name) + ": expected a real number, got " +
                         std::string(py::str(py::type::of(obj).attr("__name__"))));
  }
  return v;
}

/// A Python integer (int or a numpy integer; not bool, float or str) in [lo, hi]. Raises
/// TypeError naming the argument for another type and ValueError, with the range, outside it
/// (integers beyond 64 bits included).
inline long long integer_arg(const py::handle& obj, const char* name, long long lo, long long hi) {
  PyObject* o = obj.ptr();
  const std::string range =
      "an integer >= " + std::to_string(lo) + " and <= " + std::to_string(hi);
  if (!o || PyBool_Check(o) || PyFloat_Check(o) || !PyIndex_Check(o))
    throw py::type_error(std::string(name) + ": expected " + range + ", got " +
                         std::string(py::str(py::type::of(obj).attr("__name__"))) +
                         (o && PyFloat_Check(o) ? " " + std::string(py::repr(obj)) : std::string()));
  PyObject* index = PyNumber_Index(o);
  if (!index) {
    PyErr_Clear();
    throw py::type_error(std::string(name) + ": expected " + range);
  }
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(index, &overflow);
  const std::string text = std::string(py::str(py::handle(index)));
  Py_DECREF(index);
  if (overflow != 0 || v < lo || v > hi)
    throw py::value_error(std::string(name) + ": expected " + range + ", got " +
                          (text.size() > 40 ? text.substr(0, 20) + "... (" +
                                                  std::to_string(text.size()) + " digits)"
                                            : text));
  return v;
}

/// The largest value an `int` argument (thread counts) may take.
inline constexpr long long kIntMax = 2147483647;
/// The most friction cone edges any call accepts (a hull refuses far fewer: max_hull_points).
inline constexpr long long kMaxConeEdges = 1 << 20;

/// A 1-D float64 array of `size` values (size < 0: any), or a scalar broadcast when allowed.
VectorX vector_of(const py::handle& obj, const char* name, py::ssize_t size, bool scalar_ok);

/// A read-only numpy view of an Eigen row-major matrix owned by `owner` (kept alive by the view).
template <typename Matrix>
py::array_t<double> view_of(const Matrix& m, const py::handle& owner) {
  std::vector<py::ssize_t> shape, strides;
  if constexpr (Matrix::ColsAtCompileTime == 1) {
    shape = {m.rows()};
    strides = {static_cast<py::ssize_t>(sizeof(double))};
  } else {
    static_assert(Matrix::IsRowMajor, "views are made of row-major matrices");
    shape = {m.rows(), m.cols()};
    strides = {static_cast<py::ssize_t>(sizeof(double) * m.cols()),
               static_cast<py::ssize_t>(sizeof(double))};
  }
  py::array_t<double> out(shape, strides, m.data(), owner);
  py::detail::array_proxy(out.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return out;
}

void bind_errors(py::module_& m);
void bind_contact(py::module_& m);
void bind_coverage(py::module_& m);
void bind_gws(py::module_& m);
void bind_batch(py::module_& m);
void bind_model(py::module_& m);
void bind_planner(py::module_& m);
void bind_preshapes(py::module_& m);
void bind_sim(py::module_& m);
void bind_execution(py::module_& m);
void bind_protocol(py::module_& m);
void bind_coverage_protocol(py::module_& m);
void bind_tolerances(py::module_& m);

}  // namespace taskwrench::bindings

#include <memory>
#include <taskwrench/coverage.hpp>

namespace taskwrench::bindings {
/// A Disturbances object as given, or one built from an (L, 6) array (and optional weights).
std::shared_ptr<const Disturbances> to_disturbances(const py::object& obj,
                                                    const py::object& weights);
}  // namespace taskwrench::bindings
