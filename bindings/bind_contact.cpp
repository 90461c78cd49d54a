#include <taskwrench/contact.hpp>

#include "common.hpp"

namespace taskwrench::bindings {

void bind_contact(py::module_& m) {
  py::class_<ContactSet>(m, "Contacts", R"doc(
A set of n point contacts with friction (hard finger model, paper eq. 1).

Parameters
----------
points : (n, 3) float, metres
    Contact points in the object frame.
normals : (n, 3) float
    Normals pointing INTO the object (the way a finger pushes); normalised here.
friction : float or (n,) float, default 1.0
    Coulomb friction coefficient mu >= 0 (mu = 0 gives a degenerate, frictionless set).
tangents : (n, 3) float, optional
    First tangent t1 of each contact, fixing the rotation of the linearised cone about its
    normal (projected onto the contact plane). Default: a deterministic choice per normal.

Raises
------
ValueError
    Wrong shapes, non-finite values, a zero-length normal, mu < 0.
)doc")
      .def(py::init([](const py::object& points, const py::object& normals,
                       const py::object& friction, const py::object& tangents) {
             DoubleArray p = as_array(points, "points");
             DoubleArray n = as_array(normals, "normals");
             auto pm = rows_of<3>(p, "points", "n");
             auto nm = rows_of<3>(n, "normals", "n");
             VectorX mu = vector_of(friction, "friction", pm.rows(), true);
             if (tangents.is_none()) return ContactSet::make(pm, nm, mu);
             DoubleArray t = as_array(tangents, "tangents");
             return ContactSet::make(pm, nm, mu, rows_of<3>(t, "tangents", "n"));
           }),
           py::arg("points"), py::arg("normals"), py::arg("friction") = 1.0,
           py::arg("tangents") = py::none())
      .def("__len__", &ContactSet::size)
      .def_property_readonly(
          "points", [](py::object self) { return view_of(self.cast<ContactSet&>().points, self); },
          "(n, 3) float, metres: contact points (read-only view).")
      .def_property_readonly(
          "normals", [](py::object self) { return view_of(self.cast<ContactSet&>().normals, self); },
          "(n, 3) float: unit inward normals (read-only view).")
      .def_property_readonly(
          "friction",
          [](py::object self) { return view_of(self.cast<ContactSet&>().friction, self); },
          "(n,) float: friction coefficients (read-only view).")
      .def_property_readonly(
          "tangents",
          [](py::object self) { return view_of(self.cast<ContactSet&>().tangents, self); },
          "(n, 3) float: unit first tangents t1 of the cones (read-only view).")
      .def(
          "cone_edges",
          [](const ContactSet& c, const py::object& index, const py::object& edges) {
            const auto i = static_cast<Eigen::Index>(
                integer_arg(index, "index", 0, static_cast<long long>(c.size()) - 1));
            const int m = static_cast<int>(integer_arg(edges, "cone_edges", 3, kMaxConeEdges));
            return friction_cone_edges(c, i, m);
          },
          py::arg("index"), py::arg("cone_edges") = 8,
          "Edges f_j = n + mu (cos a_j t1 + sin a_j t2) of contact `index`'s cone, (m, 3).")
      .def("__repr__", [](const ContactSet& c) {
        return "<taskwrench.Contacts n=" + std::to_string(c.size()) + ">";
      });

  m.def(
      "primitive_wrenches",
      [](const ContactSet& c, const py::object& center, const py::object& torque_scale,
         const py::object& cone_edges) {
        VectorX cc = vector_of(center, "center", 3, false);
        const double rho = number_arg(torque_scale, "torque_scale");
        const int m = static_cast<int>(integer_arg(cone_edges, "cone_edges", 3, kMaxConeEdges));
        if (static_cast<double>(c.size()) * m > 5e7)
          throw py::value_error("cone_edges: expected contacts x cone_edges <= 5e7 wrenches, got " +
                                std::to_string(c.size()) + " x " + std::to_string(m));
        return primitive_wrenches(c, cc, rho, m);
      },
      py::arg("contacts"), py::arg("center"), py::arg("torque_scale"), py::arg("cone_edges") = 8,
      R"doc(
Primitive wrenches [f_ij, ((p_i - c) x f_ij) / rho] in the scaled space.

Returns
-------
(n * m, 6) float
)doc");
  m.def(
      "default_torque_scale",
      [](const ContactSet& c, const py::object& center) {
        return default_torque_scale(c, vector_of(center, "center", 3, false));
      },
      py::arg("contacts"), py::arg("center") = py::make_tuple(0.0, 0.0, 0.0),
      "Largest distance from center to a contact, metres (1 if all sit at the center).");
}

}  // namespace taskwrench::bindings
