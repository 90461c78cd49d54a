#include <taskwrench/coverage.hpp>

#include "../cpp/src/gauge_kernel.hpp"
#include "common.hpp"

namespace taskwrench::bindings {

std::shared_ptr<const Disturbances> to_disturbances(const py::object& obj,
                                                    const py::object& weights) {
  if (py::isinstance<Disturbances>(obj)) {
    auto given = obj.cast<std::shared_ptr<Disturbances>>();
    if (weights.is_none()) return given;
    VectorX w = vector_of(weights, "weights", given->size(), false);
    return std::make_shared<Disturbances>(given->wrenches(), w);
  }
  DoubleArray a = as_array(obj, "disturbances");
  auto rows = rows_of<6>(a, "disturbances", "L");
  if (weights.is_none()) return std::make_shared<Disturbances>(rows);
  return std::make_shared<Disturbances>(rows, vector_of(weights, "weights", rows.rows(), false));
}

void bind_coverage(py::module_& m) {
  py::class_<Disturbances, std::shared_ptr<Disturbances>>(m, "Disturbances", R"doc(
A task's disturbance wrenches, laid out once for the coverage kernel and reused for every grasp.

A disturbance is the wrench the environment applies to the object (DESIGN.md), so a grasp
covers w at scale k when -w lies in k * UGWS. Passing a Disturbances object instead of an array
to GraspWrenchSpace.gauge / coverage or evaluate_grasps skips the per-call layout.

Parameters
----------
wrenches : (L, 6) float
    [fx, fy, fz, tx, ty, tz] in N and N*m, torques about the task's reference point.
weights : (L,) float, optional
    Sample weights >= 0 with a positive sum (default: every sample counts 1).
)doc")
      .def(py::init([](const py::object& wrenches, const py::object& weights) {
             auto d = to_disturbances(wrenches, weights);
             return std::const_pointer_cast<Disturbances>(d);
           }),
           py::arg("wrenches"), py::arg("weights") = py::none())
      .def("__len__", &Disturbances::size)
      .def_property_readonly(
          "wrenches",
          [](py::object self) { return view_of(self.cast<Disturbances&>().wrenches(), self); },
          "(L, 6) float: the wrenches as given (read-only view).")
      .def_property_readonly(
          "weights",
          [](py::object self) -> py::object {
            const auto& d = self.cast<Disturbances&>();
            if (d.weights().size() == 0) return py::none();
            return view_of(d.weights(), self);
          },
          "(L,) float or None: sample weights (read-only view).")
      .def_property_readonly("max_force_norm", &Disturbances::max_force_norm,
                             "max_i ||f_i|| in N, the task side of eq. 10.")
      .def("__repr__", [](const Disturbances& d) {
        return "<taskwrench.Disturbances L=" + std::to_string(d.size()) +
               (d.weights().size() ? " weighted>" : ">");
      });

  m.def(
      "select_k",
      [](const py::object& disturbances, const py::object& f_max) {
        const double f = number_arg(f_max, "f_max");
        return select_k(*to_disturbances(disturbances, py::none()), f);
      },
      py::arg("disturbances"), py::arg("f_max"), R"doc(
The scale k0 = min(max_i ||f_i||, f_max) of the paper's eq. 10.

Parameters
----------
disturbances : (L, 6) float or Disturbances
f_max : float, N
    The hand's largest contact force (20 N for the Barrett BH8-280).

Returns
-------
float, N
)doc");
  m.def("gauge_kernel_variant", &detail::gauge_kernel_variant,
        "Which compiled variant of the coverage kernel this CPU runs.");
}

}  // namespace taskwrench::bindings
