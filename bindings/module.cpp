#include "common.hpp"

#include <taskwrench/version.hpp>

namespace taskwrench::bindings {

DoubleArray as_array(const py::handle& obj, const char* name) {
  if (obj.is_none()) throw py::value_error(std::string(name) + ": expected an array, got None");
  DoubleArray array = DoubleArray::ensure(obj);  // empty (and error cleared) if not numeric
  if (!array)
    throw py::value_error(std::string(name) + ": expected an array of real numbers, got " +
                          std::string(py::str(py::type::of(obj).attr("__name__"))));
  return array;
}

VectorX vector_of(const py::handle& obj, const char* name, py::ssize_t size, bool scalar_ok) {
  DoubleArray a = as_array(obj, name);
  if (a.ndim() == 0 && scalar_ok) return VectorX::Constant(1, *a.data());
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size)) {
    std::string got = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) got += (d ? ", " : "") + std::to_string(a.shape(d));
    got += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error(std::string(name) + ": expected " + (scalar_ok ? "a scalar or " : "") +
                          "shape (" + (size >= 0 ? std::to_string(size) : std::string("n")) +
                          ",), got " + got);
  }
  return Eigen::Map<const VectorX>(a.data(), a.shape(0));
}

}  // namespace taskwrench::bindings

PYBIND11_MODULE(_core, m) {
  using namespace taskwrench::bindings;
  m.doc() = "taskwrench native core: grasp wrench spaces, task coverage and batch evaluation.";
  m.attr("__version__") = taskwrench::kVersion;
  bind_errors(m);
  bind_contact(m);
  bind_coverage(m);
  bind_gws(m);
  bind_batch(m);
  bind_model(m);
  bind_planner(m);
  bind_preshapes(m);
  bind_sim(m);
  bind_execution(m);
  bind_protocol(m);
  bind_coverage_protocol(m);
  bind_tolerances(m);
}
