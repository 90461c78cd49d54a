// The grasp planner: planning objects, candidates, auto-grasp and the threaded search.
#include <taskwrench/errors.hpp>
#include <taskwrench/grasp_planner.hpp>

#include "common.hpp"
#include "request_fields.hpp"
#include "watch.hpp"

namespace taskwrench::bindings {

namespace {

std::vector<GraspCandidate> candidates_from(const py::object& obj) {
  std::vector<GraspCandidate> out;
  std::size_t i = 0;
  for (auto item : obj) {
    if (!py::isinstance<GraspCandidate>(item))
      throw py::value_error("candidates[" + std::to_string(i) + "]: expected a GraspCandidate, got " +
                            fields::repr_of(item));
    out.push_back(item.cast<GraspCandidate>());
    ++i;
  }
  return out;
}

std::vector<VectorX> preshapes_from(const py::handle& value) {
  std::vector<VectorX> out;
  if (value.is_none()) return out;
  DoubleArray a = as_array(value, "preshapes");
  if (a.ndim() == 1) a = a.reshape({py::ssize_t(1), a.shape(0)});
  if (a.ndim() != 2 || a.shape(0) == 0)
    throw py::value_error("preshapes: expected None or a (P >= 1, n_dofs) array, got shape " +
                          fields::repr_of(py::getattr(a, "shape")));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    out.push_back(Eigen::Map<const VectorX>(a.data() + i * a.shape(1), a.shape(1)));
  return out;
}

py::object preshapes_to(const std::vector<VectorX>& preshapes) {
  if (preshapes.empty()) return py::none();
  const auto n = preshapes.front().size();
  MatrixXr out(static_cast<Eigen::Index>(preshapes.size()), n);
  for (std::size_t i = 0; i < preshapes.size(); ++i) {
    if (preshapes[i].size() != n) return py::cast(preshapes);  // ragged: validate() refuses it
    out.row(static_cast<Eigen::Index>(i)) = preshapes[i].transpose();
  }
  return py::cast(out);
}

// The signature of rank_key and objective_score: an objective and a grasp's metrics.
template <class R>
using RankingFunction = R (*)(Objective, double, double, double, double, double, double, double,
                              double);

// Binds a ranking function under `name` with the objective by name (parse_objective's error for
// a bad one) and the robust scores defaulting to 0.
template <class R>
void def_ranking(py::module_& m, const char* name, RankingFunction<R> f, const char* doc) {
  m.def(
      name,
      [f](const std::string& objective, double q, double k_m, double epsilon, double volume,
          double robust_q, double robust_q_p10, double robust_fc, double robust_epsilon) {
        return f(parse_objective(objective), q, k_m, epsilon, volume, robust_q, robust_q_p10,
                 robust_fc, robust_epsilon);
      },
      py::arg("objective"), py::arg("q"), py::arg("k_m"), py::arg("epsilon"), py::arg("volume"),
      py::arg("robust_q") = 0.0, py::arg("robust_q_p10") = 0.0, py::arg("robust_fc") = 0.0,
      py::arg("robust_epsilon") = 0.0, doc);
}

}  // namespace

void bind_planner(py::module_& m) {
  py::class_<PlanningObject, std::shared_ptr<PlanningObject>>(m, "PlanningObject", R"doc(
An object ready for planning: mesh, mass properties (COM, torque scale), thumb regions,
vertex normals and the Bullet collision mesh.

Parameters
----------
mesh : TriangleMesh
regions : ThumbRegions
density : float, kg/m^3, default DEFAULT_DENSITY (1000)
)doc")
      .def(py::init([](const TriangleMesh& mesh, const ThumbRegions& regions, double density) {
             py::gil_scoped_release release;
             return std::make_shared<PlanningObject>(make_planning_object(mesh, regions, density));
           }),
           py::arg("mesh"), py::arg("regions"), py::arg("density") = kDefaultDensity)
      .def_readonly("mesh", &PlanningObject::mesh, "TriangleMesh: the object's surface, metres.")
      .def_readonly("mass", &PlanningObject::mass,
                    "MassProperties: volume, mass, COM, inertia at the object's density.")
      .def_readonly("regions", &PlanningObject::regions, "ThumbRegions: where the thumb may go.")
      .def_property_readonly(
          "vertex_normals", [](const PlanningObject& o) { return Points(o.vertex_normals); },
          "(V, 3) float: unit outward normals per vertex (area-weighted face normals).")
      .def_property_readonly("center", [](const PlanningObject& o) { return o.center(); },
                             "(3,) m: the COM, the torque reference point")
      .def_property_readonly("torque_scale", &PlanningObject::torque_scale, "rho, m");

  py::tuple objectives(std::size(kObjectives));
  int i = 0;
  for (Objective o : kObjectives) objectives[static_cast<std::size_t>(i++)] = objective_name(o);
  m.attr("OBJECTIVES") = objectives;

  py::class_<PlanRequest>(m, "PlanRequest", R"doc(
What the planner searches and how it ranks the grasps (the C++ ``taskwrench::PlanRequest``).

Every default is the C++ default; :meth:`validate` is the one check (it raises ValueError naming
the field, what was expected and what came). Setting a field checks its type only.
``taskwrench.planning.PlanRequest`` is the keyword face on this class.
)doc")
      .def(py::init<>())
      .def(py::init<const PlanRequest&>(), py::arg("other"), "A copy.")
      .def("__copy__", [](const PlanRequest& r) { return PlanRequest(r); })
      .def("__deepcopy__", [](const PlanRequest& r, const py::dict&) { return PlanRequest(r); },
           py::arg("memo"))
      .def("validate", &PlanRequest::validate,
           "Check every field that does not depend on the hand; ValueError naming the field.")
      .def_property(
          "objective", [](const PlanRequest& r) { return std::string(objective_name(r.objective)); },
          [](PlanRequest& r, const py::object& v) {
            r.objective = parse_objective(fields::text(v, "objective"));
          },
          "str, default 'coverage': rank by task coverage Q at k (eq. 9), 'epsilon' (Ferrari-Canny, "
          "L1), 'volume' (UGWS volume, scaled space), 'km' (k_m of eq. 6, smaller is better), or "
          "with robust_samples > 0 'robust_q' (mean Q(k) over perturbed object poses), "
          "'robust_q_p10' (its robust_quantile), 'robust_fc' (share in force closure) or "
          "'robust_epsilon' (mean epsilon over them, re-ranking the best by epsilon).")
      .def_property(
          "objectives",
          [](const PlanRequest& r) {
            std::vector<std::string> out;
            for (Objective o : r.objectives) out.push_back(objective_name(o));
            return out;
          },
          [](PlanRequest& r, const py::object& v) {
            std::vector<Objective> out;
            for (const std::string& name : fields::texts(v, "objectives")) {
              try {
                out.push_back(parse_objective(name));
              } catch (const InvalidArgument&) {
                throw py::value_error("objectives: expected names among " +
                                      objective_names() + ", got '" + name + "'");
              }
            }
            r.objectives = std::move(out);
          },
          "list of str, default []: further objectives whose top lists the same search keeps "
          "(PlanResult.tops), distinct; 'objective' is always the first list. The screen keeps "
          "a grasp while it could still enter any of them.")
      .def_property(
          "k", [](const PlanRequest& r) { return r.k; },
          [](PlanRequest& r, const py::object& v) {
            if (v.is_none()) r.k.reset();
            else r.k = fields::real(v, "k");
          },
          "float > 0 or None, N: contact-force scale of Q and of the objective; None (default): "
          "k0 = min(max_i ||f_i||, f_max) of the task (eq. 10).")
      .def_property(
          "f_max", [](const PlanRequest& r) { return r.f_max; },
          [](PlanRequest& r, const py::object& v) { r.f_max = fields::real(v, "f_max"); },
          "float > 0, N, default 20: the hand's largest contact force for eq. 10 (Barrett BH8-280).")
      .def_property(
          "ks", [](const PlanRequest& r) { return r.ks; },
          [](PlanRequest& r, const py::object& v) {
            r.ks = v.is_none() ? std::vector<double>() : fields::reals(v, "ks");
          },
          "list of float > 0, N: scales of each grasp's Q-k curve (used ascending); empty "
          "(default): 40 evenly spaced scales from k/20 to 3 k.")
      .def_property(
          "grasp_type", [](const PlanRequest& r) { return r.grasp_type; },
          [](PlanRequest& r, const py::object& v) {
            r.grasp_type = v.is_none() ? std::string() : fields::text(v, "grasp_type");
          },
          "str, default '' (any): a grasp type of the hand's sidecar ('power': palm contact, "
          "'precision': fingertips only for the bundled hands).")
      .def_property(
          "site_spacing", [](const PlanRequest& r) { return r.site_spacing; },
          [](PlanRequest& r, const py::object& v) { r.site_spacing = fields::real(v, "site_spacing"); },
          "float > 0, m, default 0.01: thumb sites are the painted vertices thinned to one per grid "
          "cell of this size.")
      .def_property(
          "pitches", [](const PlanRequest& r) { return r.pitches; },
          [](PlanRequest& r, const py::object& v) { r.pitches = fields::reals(v, "pitches"); },
          "list of float, rad, default -30, -15, 0, 15, 30 degrees: pitches of the hand about the "
          "thumb contact.")
      .def_property(
          "preshapes", [](const PlanRequest& r) { return preshapes_to(r.preshapes); },
          [](PlanRequest& r, const py::object& v) { r.preshapes = preshapes_from(v); },
          "(P, n_dofs) float or None, rad or m: the remaining hand DOFs tried at every site, "
          "direction and pitch; None (default): the hand's default_preshapes with the request's seed "
          "(resolve_preshapes).")
      .def_property(
          "max_candidates", [](const PlanRequest& r) { return r.max_candidates; },
          [](PlanRequest& r, const py::object& v) {
            r.max_candidates = static_cast<std::size_t>(fields::count(v, "max_candidates"));
          },
          "int >= 0, default 0: if > 0 and the grid is larger, a seeded random subset of this many.")
      .def_property(
          "seed", [](const PlanRequest& r) { return r.seed; },
          [](PlanRequest& r, const py::object& v) { r.seed = fields::count(v, "seed"); },
          "int >= 0, default 0: seed of every random choice; recorded in results.")
      .def_property(
          "friction", [](const PlanRequest& r) { return r.friction; },
          [](PlanRequest& r, const py::object& v) { r.friction = fields::real(v, "friction"); },
          "float > 0, default 1: Coulomb coefficient of the contacts (the paper's mu = 1).")
      .def_property(
          "cone_edges", [](const PlanRequest& r) { return r.cone_edges; },
          [](PlanRequest& r, const py::object& v) { r.cone_edges = fields::integer(v, "cone_edges"); },
          "int >= 3, default 8: edges of each linearised friction cone.")
      .def_property(
          "max_penetration", [](const PlanRequest& r) { return r.max_penetration; },
          [](PlanRequest& r, const py::object& v) {
            r.max_penetration = fields::real(v, "max_penetration");
          },
          "float > 0, m, default 1e-3: a link deeper than this in the object before closing rejects "
          "the candidate.")
      .def_property(
          "contact_distance", [](const PlanRequest& r) { return r.contact_distance; },
          [](PlanRequest& r, const py::object& v) {
            r.contact_distance = fields::real(v, "contact_distance");
          },
          "float > 0, m, default 4e-4: links within this distance of the object after closing count "
          "as touching (twice the closing tolerance).")
      .def_property(
          "closing_tolerance", [](const PlanRequest& r) { return r.closing_tolerance; },
          [](PlanRequest& r, const py::object& v) {
            r.closing_tolerance = fields::real(v, "closing_tolerance");
          },
          "float > 0, m, default 2e-4: how close a closing finger comes before it stops.")
      .def_property(
          "top", [](const PlanRequest& r) { return r.top; },
          [](PlanRequest& r, const py::object& v) { r.top = static_cast<std::size_t>(fields::count(v, "top")); },
          "int >= 0, default 10: grasps kept, best first (0 keeps every valid grasp).")
      .def_property(
          "screen", [](const PlanRequest& r) { return r.screen; },
          [](PlanRequest& r, const py::object& v) { r.screen = fields::flag(v, "screen"); },
          "bool, default True: with top > 0 (objectives other than 'volume'), skip the hull of "
          "grasps whose certified bounds cannot reach the top (the same top grasps).")
      .def_property(
          "threads", [](const PlanRequest& r) { return r.threads; },
          [](PlanRequest& r, const py::object& v) { r.threads = fields::integer(v, "threads"); },
          "int >= 0, default 0 (one per hardware thread): worker threads; results do not depend "
          "on it.")
      .def_property(
          "robust_samples", [](const PlanRequest& r) { return r.robust_samples; },
          [](PlanRequest& r, const py::object& v) {
            r.robust_samples = fields::integer(v, "robust_samples");
          },
          "int >= 0, default 0 (off): re-close each kept grasp on this many seeded perturbations "
          "of the object pose (the same ones for every grasp) and score it by robust_q, "
          "robust_q_p10 and robust_fc.")
      .def_property(
          "robust_position", [](const PlanRequest& r) { return r.robust_position; },
          [](PlanRequest& r, const py::object& v) {
            r.robust_position = fields::real(v, "robust_position");
          },
          "float >= 0, m, default 0.002: largest translation of a perturbation (uniform in a "
          "ball).")
      .def_property(
          "robust_angle", [](const PlanRequest& r) { return r.robust_angle; },
          [](PlanRequest& r, const py::object& v) { r.robust_angle = fields::real(v, "robust_angle"); },
          "float in [0, pi], rad, default 3 degrees: largest rotation of a perturbation about the "
          "object's COM (angle uniform up to it, uniform axis).")
      .def_property(
          "robust_quantile", [](const PlanRequest& r) { return r.robust_quantile; },
          [](PlanRequest& r, const py::object& v) {
            r.robust_quantile = fields::real(v, "robust_quantile");
          },
          "float in [0, 1], default 0.1: the quantile of the perturbations' Q(k) reported as "
          "robust_q_p10 (linear interpolation, numpy's default).")
      .def_property(
          "robust_pool", [](const PlanRequest& r) { return r.robust_pool; },
          [](PlanRequest& r, const py::object& v) {
            r.robust_pool = static_cast<std::size_t>(fields::count(v, "robust_pool"));
          },
          "int >= 1, default 20: with a robust objective, the best max(top, robust_pool) grasps "
          "by coverage are re-closed and ranked by it (top = 0: every valid grasp).")
      .def_property_readonly_static(
          "default_pitches", [](const py::object&) { return PlanRequest::default_pitches(); },
          "The default pitches (rad).")
      .def("__repr__", [](const PlanRequest& r) {
        return "<taskwrench.PlanRequest objective=" + std::string(objective_name(r.objective)) +
               " top=" + std::to_string(r.top) + ">";
      });

  py::class_<GraspCandidate>(m, "GraspCandidate", R"doc(
One point of the search space: a thumb site, a direction, a pitch and a preshape.
)doc")
      .def(py::init([](int vertex, const py::object& direction, double pitch, int preshape) {
             GraspCandidate c;
             c.vertex = vertex;
             c.direction = vector_of(direction, "direction", 3, false);
             c.pitch = pitch;
             c.preshape = preshape;
             return c;
           }),
           py::arg("vertex"), py::arg("direction"), py::arg("pitch") = 0.0, py::arg("preshape") = 0)
      .def_readwrite("vertex", &GraspCandidate::vertex, "int: object vertex the thumb contact sits on")
      .def_property(
          "direction", [](const GraspCandidate& c) { return Vec3(c.direction); },
          [](GraspCandidate& c, const py::object& v) { c.direction = vector_of(v, "direction", 3, false); },
          "(3,) float: thumb direction before pitching (unit, object frame)")
      .def_readwrite("pitch", &GraspCandidate::pitch, "float, rad")
      .def_readwrite("preshape", &GraspCandidate::preshape, "int: index into the request's preshapes")
      .def("__repr__", [](const GraspCandidate& c) {
        return "<taskwrench.GraspCandidate vertex=" + std::to_string(c.vertex) +
               " pitch=" + std::to_string(c.pitch) + " preshape=" + std::to_string(c.preshape) + ">";
      });

  py::class_<GraspResult>(m, "GraspResult", R"doc(
A planned grasp with every metric (the C++ ``taskwrench::GraspResult``); taskwrench.planning
wraps it with names, the thumb site and JSON I/O.
)doc")
      .def_readwrite("candidate_index", &GraspResult::candidate_index,
                     "int: index of the candidate in the search's list")
      .def_readwrite("candidate", &GraspResult::candidate, "GraspCandidate")
      .def_property_readonly("wrist", [](const GraspResult& g) { return Eigen::Matrix4d(g.wrist.matrix()); },
                             "(4, 4) float: pose of the hand's root link in the object frame, m")
      .def_readwrite("dofs", &GraspResult::dofs, "(n_dofs,) float: actuated values after closing")
      .def_readwrite("joints", &GraspResult::joints,
                     "(n_joints,) float: every joint after closing (the clutch may break mimics)")
      .def_readwrite("contacts", &GraspResult::contacts, "Contacts on the object, inward normals")
      .def_readwrite("contact_links", &GraspResult::contact_links, "list of int: hand link of each contact")
      .def_readwrite("contact_depths", &GraspResult::contact_depths, "(n,) float, m: > 0 penetrating")
      .def_readwrite("contact_margin", &GraspResult::contact_margin,
                     "float, m: clearance of the least engaged touching link (each link's nearest "
                     "contact's signed distance, negative = penetrating; the largest over links)")
      .def_readwrite("q", &GraspResult::q, "float: Q at the result's k (eq. 9)")
      .def_readwrite("coverage", &GraspResult::coverage, "(m,) float: Q at each of the result's ks")
      .def_readwrite("epsilon", &GraspResult::epsilon, "float: Ferrari-Canny epsilon (L1, scaled space)")
      .def_readwrite("volume", &GraspResult::volume, "float: UGWS volume, scaled space")
      .def_readwrite("k_m", &GraspResult::k_m, "float, N: eq. 6; inf if some disturbance is never covered")
      .def_readwrite("force_closure", &GraspResult::force_closure, "bool")
      .def_readwrite("rank", &GraspResult::rank, "int: rank of the UGWS (6 unless degenerate)")
      .def_readwrite("robust_samples", &GraspResult::robust_samples,
                     "int: perturbations the grasp was re-closed on (0: not re-closed)")
      .def_readwrite("robust_q", &GraspResult::robust_q, "float: mean Q(k) over the perturbations")
      .def_readwrite("robust_q_p10", &GraspResult::robust_q_p10,
                     "float: the request's robust_quantile of Q(k) over the perturbations")
      .def_readwrite("robust_fc", &GraspResult::robust_fc,
                     "float in [0, 1]: share of the perturbations in force closure")
      .def_readwrite("robust_epsilon", &GraspResult::robust_epsilon,
                     "float: mean epsilon over the perturbations (0 where not force closure)")
      .def_readwrite("robust_qs", &GraspResult::robust_qs,
                     "(robust_samples,) float: Q(k) of each perturbation (0: no valid grasp)")
      .def_readwrite("score", &GraspResult::score,
                     "float: the objective's value (higher is better; -k_m for 'km')");

  py::class_<PlanResult>(m, "PlanResult", R"doc(
The outcome of a native search (the C++ ``taskwrench::PlanResult``).
)doc")
      .def_readwrite("grasps", &PlanResult::grasps, "list of GraspResult, best first")
      .def_property_readonly("objectives", [](const PlanResult& r) {
        std::vector<std::string> out;
        for (Objective o : r.objectives) out.push_back(objective_name(o));
        return out;
      }, "list of str: the objective of each list of tops (the request's objective first)")
      .def_readwrite("tops", &PlanResult::tops,
                     "list of list of GraspResult: per objective of objectives, its grasps best "
                     "first, scored by that objective; tops[0] is grasps")
      .def_readwrite("candidates", &PlanResult::candidates, "int: candidates in the search space")
      .def_readwrite("evaluated", &PlanResult::evaluated,
                     "int: candidates processed (fewer than candidates if cancelled)")
      .def_readwrite("valid", &PlanResult::valid, "int: candidates that gave a grasp (scored or screened)")
      .def_readwrite("screened", &PlanResult::screened,
                     "int: valid grasps ranked out by their bounds, never hulled")
      .def_property_readonly("rejected", [](const PlanResult& r) {
        py::dict d;
        for (std::size_t i = 1; i < r.rejected.size(); ++i)
          d[rejection_name(static_cast<Rejection>(i))] = r.rejected[i];
        return d;
      }, "dict of str -> int: rejected candidates per reason")
      .def_readwrite("contact_seconds", &PlanResult::contact_seconds,
                     "float, s (summed over workers): placing and closing the hand, reading contacts")
      .def_readwrite("screen_seconds", &PlanResult::screen_seconds, "float, s: screening bounds")
      .def_readwrite("hull_seconds", &PlanResult::hull_seconds, "float, s: building hulls")
      .def_readwrite("coverage_seconds", &PlanResult::coverage_seconds, "float, s: gauge and Q")
      .def_property_readonly("robust_rejected", [](const PlanResult& r) {
        py::dict d;
        for (std::size_t i = 0; i < r.robust_rejected.size(); ++i)
          d[i == 0 ? "valid" : rejection_name(static_cast<Rejection>(i))] = r.robust_rejected[i];
        return d;
      }, "dict of str -> int: robust re-closings per outcome ('valid', or the rejection reason; "
         "empty when robust ranking is off)")
      .def_readwrite("robust_grasps", &PlanResult::robust_grasps,
                     "int: grasps re-closed for robust ranking")
      .def_readwrite("robust_seconds", &PlanResult::robust_seconds,
                     "float, s: robust re-closing (closing, contacts, hulls, Q), over workers")
      .def_readwrite("torque_scale", &PlanResult::torque_scale, "float, m: rho of every hull")
      .def_readwrite("k", &PlanResult::k, "float, N: the k of each grasp's q")
      .def_readwrite("ks", &PlanResult::ks, "list of float, N: the scales of each grasp's coverage")
      .def_readwrite("threads", &PlanResult::threads, "int: worker threads used")
      .def_readwrite("cancelled", &PlanResult::cancelled, "bool: stopped early (best so far kept)")
      .def_readwrite("seed", &PlanResult::seed, "int");

  // rank_key and objective_score take the same arguments: a grasp's metrics by name.
  def_ranking<RankKey>(m, "rank_key", &rank_key, R"doc(
The planner's ranking key of a grasp: three numbers compared lexicographically, larger is better
(ties then go to the lower candidate index). The other metrics break ties on the objective; an
infinite k_m ranks last.

Parameters
----------
objective : str
    One of OBJECTIVES.
q : float
    Q at k.
k_m : float, N
epsilon, volume : float
robust_q, robust_q_p10, robust_fc, robust_epsilon : float, default 0
    The robust scores (GraspResult.robust_*), used by the robust objectives only.

robust_q and robust_q_p10 rank first by whether any perturbation stays force closure
(robust_fc > 0): Q needs no closure, and without the gate a grasp that never closes ranked first.
)doc");

  def_ranking<double>(m, "objective_score", &objective_score, R"doc(
The objective's value of a grasp (GraspResult.score, larger is better; -k_m for "km"): the
component of :func:`rank_key` that is the objective's own score (the first; the second for
robust_q and robust_q_p10, whose first is the closure gate). Arguments as :func:`rank_key`.
)doc");

  m.def(
      "plan_scales",
      [](const PlanRequest& request, const py::object& disturbances) {
        auto d = to_disturbances(disturbances, py::none());
        const PlanScales s = resolve_scales(request, *d);
        return py::make_tuple(s.k, s.ks);
      },
      py::arg("request"), py::arg("disturbances"),
      "(k, ks) of a request on a task: k0 by eq. 10 unless request.k is set, and the Q-k curve's "
      "scales (the default curve when request.ks is empty).");

  m.def(
      "_enumerate_candidates",
      [](const PlanningObject& object, const PlanRequest& request) {
        return enumerate_candidates(object, request);
      },
      py::arg("object"), py::arg("request"), "Candidates of a request, in search order.");

  m.def(
      "_plan",
      [](const HandModel& hand, const PlanningObject& object, const py::object& disturbances,
         const PlanRequest& request, const py::object& candidates, const py::object& on_progress) {
        auto d = to_disturbances(disturbances, py::none());
        std::optional<std::vector<GraspCandidate>> given;
        if (!candidates.is_none()) given = candidates_from(candidates);
        Progress progress;
        py::object report = py::none();
        if (!on_progress.is_none())
          report = py::cpp_function([&progress, on_progress](std::size_t done) {
            on_progress(done, progress.total.load());
          });
        return run_watched(
            [&] {
              return given ? evaluate_candidates(hand, object, *d, request, *given, &progress)
                           : plan_grasps(hand, object, *d, request, &progress);
            },
            progress, report, /*keep_partial=*/true);
      },
      py::arg("hand"), py::arg("object"), py::arg("disturbances"), py::arg("request"),
      py::arg("candidates") = py::none(), py::arg("on_progress") = py::none(),
      "Native search behind taskwrench.planning.plan (see there); on_progress(done, total).");

  m.def(
      "_auto_grasp",
      [](const HandModel& hand, const PlanningObject& object, const PlanRequest& request,
         const GraspCandidate& candidate) {
        AutoGrasp g;
        {
          py::gil_scoped_release release;
          g = auto_grasp(hand, object, request, candidate);
        }
        py::dict out;
        out["wrist"] = Eigen::Matrix4d(g.wrist.matrix());
        out["dofs"] = g.dofs;
        out["joints"] = g.joints;
        out["rejection"] = rejection_name(g.rejection);
        py::list contacts;
        for (std::size_t link = 0; link < g.contacts.size(); ++link) {
          const ShapeContacts& lc = g.contacts[link];
          if (!lc.empty())
            contacts.append(py::make_tuple(static_cast<int>(link), Points(lc.points), Points(lc.normals),
                                           VectorX(lc.depths)));
        }
        out["contacts"] = contacts;
        return out;
      },
      py::arg("hand"), py::arg("object"), py::arg("request"), py::arg("candidate"),
      "Auto-grasp one candidate: wrist, joints, per-link contacts (link, points, normals, depths).");
}

}  // namespace taskwrench::bindings
