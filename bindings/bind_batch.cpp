#include <taskwrench/batch.hpp>

#include "common.hpp"
#include "watch.hpp"

namespace taskwrench::bindings {

GwsOptions gws_options(const py::object& center, const py::object& torque_scale, int cone_edges,
                       const std::string& norm, std::size_t max_minkowski_points);

void bind_batch(py::module_& m) {
  m.def(
      "_evaluate_grasps",
      [](const std::vector<ContactSet>& contact_sets, const py::object& disturbances,
         const py::object& ks, int threads, const py::object& center,
         const py::object& torque_scale, int cone_edges, const std::string& norm,
         std::size_t max_minkowski_points, const py::object& on_progress) {
        BatchOptions options;
        options.gws = gws_options(center, torque_scale, cone_edges, norm, max_minkowski_points);
        VectorX kv = vector_of(ks, "k", -1, true);
        options.ks.assign(kv.data(), kv.data() + kv.size());
        options.threads = threads;
        auto d = to_disturbances(disturbances, py::none());
        Progress progress;
        BatchResult r = run_watched(
            [&] { return evaluate_grasps(contact_sets, *d, options, &progress); }, progress,
            on_progress);
        py::dict out;
        out["Q"] = r.coverage;
        out["epsilon"] = r.epsilon;
        out["volume"] = r.volume;
        out["k_m"] = r.k_m;
        py::array_t<bool> fc(static_cast<py::ssize_t>(r.force_closure.size()));
        for (std::size_t i = 0; i < r.force_closure.size(); ++i)
          fc.mutable_at(static_cast<py::ssize_t>(i)) = r.force_closure[i] != 0;
        out["force_closure"] = fc;
        out["rank"] = r.rank;
        out["facets"] = r.facets;
        out["torque_scale"] = r.torque_scale;
        out["threads"] = r.threads;
        return out;
      },
      py::arg("contact_sets"), py::arg("disturbances"), py::arg("ks"), py::arg("threads") = 0,
      py::arg("center") = py::make_tuple(0.0, 0.0, 0.0), py::arg("torque_scale") = py::none(),
      py::arg("cone_edges") = 8, py::arg("norm") = "L1",
      py::arg("max_minkowski_points") = 200000, py::arg("on_progress") = py::none(),
      "Native batch evaluation behind taskwrench.evaluate_grasps (see its docstring).");
  m.def("resolve_threads", &resolve_threads, py::arg("threads") = 0,
        "Workers a request for `threads` gets (0 = one per hardware thread).");
}

}  // namespace taskwrench::bindings
