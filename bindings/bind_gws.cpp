#include <algorithm>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <system_error>
#include <thread>
#include <taskwrench/coverage.hpp>
#include <taskwrench/grasp_wrench_space.hpp>
#include <taskwrench/task_metrics.hpp>

#include "../cpp/src/qhull_backend.hpp"
#include "common.hpp"

namespace taskwrench::bindings {

Norm parse_norm(const std::string& text) {
  std::string t;
  for (char c : text) if (c != '-' && c != '_') t += static_cast<char>(std::tolower(c));
  if (t == "l1") return Norm::L1;
  if (t == "linf" || t == "inf" || t == "linfinity") return Norm::LInf;
  throw py::value_error("norm: expected 'L1' or 'Linf', got '" + text + "'");
}

GwsOptions gws_options(const py::object& center, const py::object& torque_scale,
                       const py::object& cone_edges, const py::object& norm,
                       const py::object& max_minkowski_points, const py::object& max_hull_points) {
  GwsOptions o;
  o.center = vector_of(center, "center", 3, false);
  if (!torque_scale.is_none()) o.torque_scale = number_arg(torque_scale, "torque_scale");
  o.cone_edges = static_cast<int>(integer_arg(cone_edges, "cone_edges", 3, kMaxConeEdges));
  if (!py::isinstance<py::str>(norm))
    throw py::type_error("norm: expected 'L1' or 'Linf', got " +
                         std::string(py::str(py::type::of(norm).attr("__name__"))));
  o.norm = parse_norm(norm.cast<std::string>());
  o.max_minkowski_points = static_cast<std::size_t>(
      integer_arg(max_minkowski_points, "max_minkowski_points", 1, std::int64_t(1) << 40));
  o.max_hull_points = static_cast<std::size_t>(
      integer_arg(max_hull_points, "max_hull_points", 1, std::int64_t(1) << 40));
  return o;
}

namespace {

using GwsPtr = std::shared_ptr<GraspWrenchSpace>;

VectorX gauge_of(const GraspWrenchSpace& g, const Disturbances& d) {
  py::gil_scoped_release release;
  return gauge(g, d);
}

// Hulls this small finish in well under a second: built on the calling thread.
constexpr std::size_t kInlineHullPoints = 160;

// Builds the hull on a detached worker while the calling thread watches for Ctrl-C. Qhull has no
// callback to stop it, so an interrupt returns at once (KeyboardInterrupt) and the worker, which
// owns copies of its inputs, finishes its bounded hull (max_hull_points) in the background and
// frees it. Small hulls are built inline.
GwsPtr build_interruptibly(const ContactSet& contacts, const GwsOptions& options) {
  const std::size_t points =
      static_cast<std::size_t>(contacts.size()) * static_cast<std::size_t>(options.cone_edges);
  if (points <= kInlineHullPoints || points > options.max_hull_points) {
    py::gil_scoped_release release;
    return std::make_shared<GraspWrenchSpace>(contacts, options);
  }
  struct State {
    std::mutex mutex;
    std::condition_variable cv;
    bool done = false;
    GwsPtr result;
    std::exception_ptr error;
  };
  auto state = std::make_shared<State>();
  try {
    std::thread([state, contacts, options] {
      GwsPtr r;
      std::exception_ptr e;
      try {
        r = std::make_shared<GraspWrenchSpace>(contacts, options);
      } catch (...) {
        e = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(state->mutex);
      state->result = std::move(r);
      state->error = e;
      state->done = true;
      state->cv.notify_all();
    }).detach();
  } catch (const std::system_error&) {
    // No thread to be had (a process limit): build it here, uninterruptibly.
    py::gil_scoped_release release;
    return std::make_shared<GraspWrenchSpace>(contacts, options);
  }
  for (;;) {
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(state->mutex);
      if (state->cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return state->done; }))
        break;
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  if (state->error) std::rethrow_exception(state->error);
  return state->result;
}

}  // namespace

void bind_gws(py::module_& m) {
  py::class_<GraspWrenchSpace, GwsPtr>(m, "GraspWrenchSpace", R"doc(
The unit grasp wrench space (UGWS, paper eq. 4) of a contact set, built with Qhull.

Hulls live in the scaled space [f, tau / rho]. A degenerate set (rank < 6: one or two
contacts, collinear or coplanar contacts, mu = 0) is a normal result: it is not force closure,
epsilon and volume are 0, and gauges are finite only inside its span.

Parameters
----------
contacts : Contacts
center : (3,) float, metres, default (0, 0, 0)
    Reference point for torques; disturbance torques must be taken about the same point
    (by convention the object's centre of mass).
torque_scale : float, metres, optional
    rho > 0. Default: the largest distance from center to a contact.
cone_edges : int, default 8
    Edges m >= 3 of each linearised friction cone.
norm : {"L1", "Linf"}, default "L1"
    L1: normal forces sum to at most 1 (eq. 4). Linf: each normal force at most 1 (the
    Minkowski sum of per-contact sets; refused when (m + 1)^n > max_minkowski_points).
max_minkowski_points : int, default 200000
max_hull_points : int, default 512
    Contact sets with more primitive wrenches (contacts x cone_edges) are refused: a 6-D hull
    costs about the cube of its points and Qhull cannot be stopped part-way. Ctrl-C during a
    large hull returns at once (KeyboardInterrupt); the bounded hull finishes in the background.

Raises
------
ValueError
    Bad options. taskwrench.QhullError if Qhull fails (with Qhull's message).
)doc")
      .def(py::init([](const ContactSet& contacts, const py::object& center,
                       const py::object& torque_scale, const py::object& cone_edges,
                       const py::object& norm, const py::object& max_minkowski_points,
                       const py::object& max_hull_points) {
             const GwsOptions o = gws_options(center, torque_scale, cone_edges, norm,
                                              max_minkowski_points, max_hull_points);
             return build_interruptibly(contacts, o);
           }),
           py::arg("contacts"), py::arg("center") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("torque_scale") = py::none(), py::arg("cone_edges") = 8,
           py::arg("norm") = "L1", py::arg("max_minkowski_points") = 200000,
           py::arg("max_hull_points") = GwsOptions().max_hull_points)
      .def_property_readonly(
          "contacts", [](const GraspWrenchSpace& g) { return g.contacts(); },
          "Contacts: a copy of the contact set.")
      .def_property_readonly(
          "norm", [](const GraspWrenchSpace& g) { return g.norm() == Norm::L1 ? "L1" : "Linf"; },
          "str, \"L1\" or \"Linf\": the unit GWS's bound on the normal contact forces, their sum "
          "at most 1 (L1, eq. 4: the convex hull of the primitive wrenches) or each at most 1 "
          "(Linf: the Minkowski sum of the per-contact hulls).")
      .def_property_readonly("center", [](const GraspWrenchSpace& g) { return Vec3(g.center()); },
                             "(3,) float, metres: the torque reference point.")
      .def_property_readonly("torque_scale", &GraspWrenchSpace::torque_scale,
                             "rho in metres: hulls live in [f, tau / rho].")
      .def_property_readonly("cone_edges", &GraspWrenchSpace::cone_edges,
                             "int: m, the edges of each contact's friction pyramid, so the space "
                             "has contacts x m primitive wrenches (each with unit normal force).")
      .def_property_readonly(
          "primitive_wrenches",
          [](py::object self) {
            return view_of(self.cast<GraspWrenchSpace&>().primitive_wrenches(), self);
          },
          "(n * m, 6) float: scaled primitive wrenches (read-only view).")
      .def_property_readonly("rank", &GraspWrenchSpace::rank,
                             "Dimension of the span of the UGWS (6 when full).")
      .def_property_readonly(
          "span_basis",
          [](const GraspWrenchSpace& g) { return MatrixXr(g.span_basis()); },
          "(6, rank) float: orthonormal basis of the span, in the scaled space.")
      .def_property_readonly("force_closure", &GraspWrenchSpace::force_closure,
                             "Whether the origin is strictly inside a full-rank UGWS.")
      .def_property_readonly("epsilon", &GraspWrenchSpace::epsilon,
                             "Ferrari-Canny epsilon: the smallest facet offset if force closure, "
                             "else 0 (scaled space).")
      .def_property_readonly("volume", &GraspWrenchSpace::volume,
                             "Hull volume in the scaled space (0 when rank < 6).")
      .def_property_readonly(
          "facet_normals",
          [](py::object self) {
            return view_of(self.cast<GraspWrenchSpace&>().facet_normals(), self);
          },
          "(K, 6) float: unit outward facet normals a_j, scaled space (read-only view).")
      .def_property_readonly(
          "facet_offsets",
          [](py::object self) {
            return view_of(self.cast<GraspWrenchSpace&>().facet_offsets(), self);
          },
          "(K,) float: offsets b_j >= 0, UGWS = {y : a_j . y <= b_j} (read-only view).")
      .def(
          "gauge",
          [](const GraspWrenchSpace& g, const py::object& disturbances) {
            return gauge_of(g, *to_disturbances(disturbances, py::none()));
          },
          py::arg("disturbances"), R"doc(
gamma(w) = min {k >= 0 : -w in k * UGWS} for each disturbance (DESIGN.md).

Parameters
----------
disturbances : (L, 6) float or Disturbances
    Physical units (N, N*m) about `center`.

Returns
-------
(L,) float
    The smallest contact-force scale that resists each disturbance; inf where none does.
)doc")
      .def(
          "coverage",
          [](const GraspWrenchSpace& g, const py::object& disturbances, const py::object& k_arg,
             const py::object& weights) {
            const double k = number_arg(k_arg, "k");
            check_scale(k);
            auto d = to_disturbances(disturbances, weights);
            py::gil_scoped_release release;
            return coverage(g, *d, k);
          },
          py::arg("disturbances"), py::arg("k"), py::arg("weights") = py::none(), R"doc(
Task coverage Q(k) (paper eq. 9): the (weighted) fraction of disturbances with gamma <= k.

Parameters
----------
disturbances : (L, 6) float or Disturbances
k : float > 0
    Contact-force scale (N), e.g. from select_k (eq. 10).
weights : (L,) float, optional

Returns
-------
float in [0, 1]
)doc")
      .def(
          "coverage_curve",
          [](const GraspWrenchSpace& g, const py::object& disturbances, const py::object& ks,
             const py::object& weights) {
            VectorX kv = vector_of(ks, "ks", -1, false);
            for (Eigen::Index i = 0; i < kv.size(); ++i) check_scale(kv[i], "ks");
            auto d = to_disturbances(disturbances, weights);
            py::gil_scoped_release release;
            return CoverageCurve(g, *d).coverage(kv);
          },
          py::arg("disturbances"), py::arg("ks"), py::arg("weights") = py::none(), R"doc(
The Q-k curve: Q at every k in `ks` from one gauge pass.

Returns
-------
(len(ks),) float
)doc")
      .def(
          "k_m",
          [](const GraspWrenchSpace& g, const py::object& disturbances) {
            auto d = to_disturbances(disturbances, py::none());
            py::gil_scoped_release release;
            return gauge(g, *d).maxCoeff();
          },
          py::arg("disturbances"),
          "k_m = max gamma (eq. 6): the smallest k covering every disturbance (inf if none).")
      .def(
          "km_ball",
          [](const GraspWrenchSpace& g, const py::object& radius) {
            return km_ball(g, number_arg(radius, "radius"));
          },
          py::arg("radius"),
           "k_m of a ball of `radius` about the origin in the scaled space (eq. 6): "
           "radius / epsilon, inf without force closure.")
      .def(
          "km_ellipsoid",
          [](const GraspWrenchSpace& g, const py::object& center, const py::object& shape) {
            Wrench c = vector_of(center, "center", 6, false);
            DoubleArray s = as_array(shape, "shape");
            auto rows = rows_of<6>(s, "shape", "6");
            if (rows.rows() != 6)
              throw py::value_error("shape: expected shape (6, 6), got (" +
                                    std::to_string(rows.rows()) + ", 6)");
            return km_ellipsoid(g, c, Mat6(rows));
          },
          py::arg("center"), py::arg("shape"), R"doc(
k_m of the disturbance ellipsoid {w : (w - c)^T shape^+ (w - c) <= 1} (physical units).

Parameters
----------
center : (6,) float
shape : (6, 6) float, symmetric positive semi-definite
)doc")
      .def(
          "km_polytope",
          [](const GraspWrenchSpace& g, const py::object& vertices) {
            DoubleArray v = as_array(vertices, "vertices");
            return km_polytope(g, rows_of<6>(v, "vertices", "V"));
          },
          py::arg("vertices"),
          "k_m of the disturbance polytope conv(vertices), (V, 6) physical units.")
      .def("__repr__", [](const GraspWrenchSpace& g) {
        return "<taskwrench.GraspWrenchSpace n=" + std::to_string(g.contacts().size()) +
               " rank=" + std::to_string(g.rank()) + " facets=" +
               std::to_string(g.facet_count()) +
               (g.force_closure() ? " force-closure" : " not-force-closure") + ">";
      });

  m.def(
      "_convex_hull",
      [](const py::object& points) {
        DoubleArray a = as_array(points, "points");
        if (a.ndim() != 2 || a.shape(1) < 2 || a.shape(1) > 8 || a.shape(0) > 20000)
          throw py::value_error("points: expected a 2-D array of at most 20000 points in 2 to "
                                "8 dimensions");
        MatrixXr p = Eigen::Map<const MatrixXr>(a.data(), a.shape(0), a.shape(1));
        detail::Hull h;
        {
          py::gil_scoped_release release;
          h = detail::convex_hull(p, true);
        }
        return py::make_tuple(h.normals, h.offsets, h.volume);
      },
      py::arg("points"),
      "Testing hook: the raw Qhull backend, (normals, offsets, volume) of conv(points).");
}

}  // namespace taskwrench::bindings
