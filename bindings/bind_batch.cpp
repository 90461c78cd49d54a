#include <new>
#include <thread>
#include <taskwrench/batch.hpp>
#include <taskwrench/mesh.hpp>

#include "common.hpp"
#include "watch.hpp"

namespace taskwrench::bindings {

GwsOptions gws_options(const py::object& center, const py::object& torque_scale,
                       const py::object& cone_edges, const py::object& norm,
                       const py::object& max_minkowski_points, const py::object& max_hull_points);

void bind_batch(py::module_& m) {
  // Out of memory is reported as taskwrench.OutOfMemoryError, a ValueError (the request was too
  // large for this machine: the message says what to make smaller) and a MemoryError.
  // The type lives as long as the interpreter: a leaked reference, never a static py::object
  // (destroyed after the interpreter at exit).
  static PyObject* out_of_memory = PyErr_NewExceptionWithDoc(
      "taskwrench._core.OutOfMemoryError",
      "A request needed more memory than the process could get (a ValueError and a MemoryError).",
      py::make_tuple(py::handle(PyExc_ValueError), py::handle(PyExc_MemoryError)).ptr(), nullptr);
  if (!out_of_memory) throw py::error_already_set();
  m.attr("OutOfMemoryError") = py::handle(out_of_memory);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::bad_alloc&) {
      PyErr_SetString(out_of_memory, "expected a request that fits in memory, got one whose "
                                     "arrays could not be allocated: use fewer or smaller inputs");
    }
  });
  // Ctrl-C reaches mesh imports running in a child process (load_mesh, hand meshes): checked
  // on the thread that owns Python's signal handling only.
  static const std::thread::id python_main = std::this_thread::get_id();
  set_mesh_interrupt_check([] {
    if (std::this_thread::get_id() != python_main) return;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  });
  m.def(
      "_evaluate_grasps",
      [](const std::vector<ContactSet>& contact_sets, const py::object& disturbances,
         const py::object& ks, const py::object& threads, const py::object& center,
         const py::object& torque_scale, const py::object& cone_edges, const py::object& norm,
         const py::object& max_minkowski_points, const py::object& max_hull_points,
         const py::object& on_progress) {
        BatchOptions options;
        options.gws = gws_options(center, torque_scale, cone_edges, norm, max_minkowski_points,
                                  max_hull_points);
        VectorX kv = vector_of(ks, "k", -1, true);
        options.ks.assign(kv.data(), kv.data() + kv.size());
        options.threads = static_cast<int>(integer_arg(threads, "threads", 0, kIntMax));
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
      py::arg("max_minkowski_points") = 200000,
      py::arg("max_hull_points") = GwsOptions().max_hull_points,
      py::arg("on_progress") = py::none(),
      "Native batch evaluation behind taskwrench.evaluate_grasps (see its docstring).");
  m.def(
      "resolve_threads",
      [](const py::object& threads) {
        return resolve_threads(static_cast<int>(integer_arg(threads, "threads", 0, kIntMax)));
      },
      py::arg("threads") = 0,
        "Workers a request for `threads` gets (0 = one per hardware thread).");
}

}  // namespace taskwrench::bindings
