// The grasp planner: planning objects, candidates, auto-grasp and the threaded search.
#include <taskwrench/grasp_planner.hpp>

#include "common.hpp"
#include "watch.hpp"

namespace taskwrench::bindings {

Eigen::Isometry3d pose_from_python(const py::object& obj, const char* name);

namespace {

Objective parse_objective(const std::string& s) {
  if (s == "coverage") return Objective::Coverage;
  if (s == "epsilon") return Objective::Epsilon;
  if (s == "volume") return Objective::Volume;
  if (s == "km" || s == "k_m") return Objective::Km;
  throw py::value_error("objective: expected 'coverage', 'epsilon', 'volume' or 'km', got '" + s + "'");
}

PlanRequest make_request(const HandModel& hand, const py::dict& kw) {
  PlanRequest r;
  auto get = [&](const char* key) -> py::object {
    return kw.contains(key) ? py::reinterpret_borrow<py::object>(kw[key]) : py::none();
  };
  static const char* known[] = {"objective", "ks", "grasp_type", "site_spacing", "pitches",
                                "preshapes", "max_candidates", "seed", "friction", "cone_edges",
                                "max_penetration", "contact_distance", "closing_tolerance", "top",
                                "threads", "screen"};
  for (auto item : kw) {
    const std::string key = py::str(item.first);
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key == k; }) ==
        std::end(known))
      throw py::value_error("request: unknown field '" + key + "'");
  }
  if (!get("objective").is_none()) r.objective = parse_objective(get("objective").cast<std::string>());
  if (!get("ks").is_none()) {
    VectorX ks = vector_of(get("ks"), "k", -1, true);
    r.ks.assign(ks.data(), ks.data() + ks.size());
  }
  if (!get("grasp_type").is_none()) r.grasp_type = get("grasp_type").cast<std::string>();
  if (!get("site_spacing").is_none()) r.site_spacing = get("site_spacing").cast<double>();
  if (!get("pitches").is_none()) {
    VectorX p = vector_of(get("pitches"), "pitches", -1, true);
    r.pitches.assign(p.data(), p.data() + p.size());
  }
  if (!get("preshapes").is_none()) {
    DoubleArray a = as_array(get("preshapes"), "preshapes");
    if (a.ndim() != 2 || a.shape(1) != hand.n_dofs())
      throw py::value_error("preshapes: expected shape (P, " + std::to_string(hand.n_dofs()) +
                            ") for the hand's DOFs");
    for (py::ssize_t i = 0; i < a.shape(0); ++i)
      r.preshapes.push_back(Eigen::Map<const VectorX>(a.data() + i * a.shape(1), a.shape(1)));
  }
  auto size_field = [&](const char* key, std::size_t& into) {
    if (get(key).is_none()) return;
    const long long v = get(key).cast<long long>();
    if (v < 0) throw py::value_error(std::string(key) + ": expected an integer >= 0, got " + std::to_string(v));
    into = static_cast<std::size_t>(v);
  };
  size_field("max_candidates", r.max_candidates);
  size_field("top", r.top);
  if (!get("seed").is_none()) r.seed = get("seed").cast<std::uint64_t>();
  if (!get("friction").is_none()) r.friction = get("friction").cast<double>();
  if (!get("cone_edges").is_none()) r.cone_edges = get("cone_edges").cast<int>();
  if (!get("max_penetration").is_none()) r.max_penetration = get("max_penetration").cast<double>();
  if (!get("contact_distance").is_none()) r.contact_distance = get("contact_distance").cast<double>();
  if (!get("closing_tolerance").is_none()) r.closing_tolerance = get("closing_tolerance").cast<double>();
  if (!get("threads").is_none()) r.threads = get("threads").cast<int>();
  if (!get("screen").is_none()) r.screen = get("screen").cast<bool>();
  return r;
}

std::vector<GraspCandidate> candidates_from(const py::object& obj) {
  std::vector<GraspCandidate> out;
  for (auto item : obj) {
    auto t = py::reinterpret_borrow<py::sequence>(item);
    if (t.size() != 4)
      throw py::value_error("candidates: expected (vertex, direction (3,), pitch, preshape) tuples");
    GraspCandidate c;
    c.vertex = t[0].cast<int>();
    c.direction = vector_of(t[1], "candidates direction", 3, false);
    c.pitch = t[2].cast<double>();
    c.preshape = t[3].cast<int>();
    out.push_back(c);
  }
  return out;
}

py::tuple candidate_tuple(const GraspCandidate& c) {
  return py::make_tuple(c.vertex, Vec3(c.direction), c.pitch, c.preshape);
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
density : float, kg/m^3, default 1000
)doc")
      .def(py::init([](const TriangleMesh& mesh, const ThumbRegions& regions, double density) {
             py::gil_scoped_release release;
             return std::make_shared<PlanningObject>(make_planning_object(mesh, regions, density));
           }),
           py::arg("mesh"), py::arg("regions"), py::arg("density") = 1000.0)
      .def_readonly("mesh", &PlanningObject::mesh)
      .def_readonly("mass", &PlanningObject::mass)
      .def_readonly("regions", &PlanningObject::regions)
      .def_property_readonly("vertex_normals", [](const PlanningObject& o) { return Points(o.vertex_normals); })
      .def_property_readonly("center", [](const PlanningObject& o) { return o.center(); },
                             "(3,) m: the COM, the torque reference point")
      .def_property_readonly("torque_scale", &PlanningObject::torque_scale, "rho, m");

  py::class_<GraspResult>(m, "_GraspResult")
      .def_readonly("candidate_index", &GraspResult::candidate_index)
      .def_property_readonly("candidate", [](const GraspResult& g) { return candidate_tuple(g.candidate); })
      .def_property_readonly("wrist", [](const GraspResult& g) { return Eigen::Matrix4d(g.wrist.matrix()); })
      .def_readonly("dofs", &GraspResult::dofs)
      .def_readonly("joints", &GraspResult::joints)
      .def_readonly("contacts", &GraspResult::contacts)
      .def_readonly("contact_links", &GraspResult::contact_links)
      .def_readonly("contact_depths", &GraspResult::contact_depths)
      .def_readonly("coverage", &GraspResult::coverage)
      .def_readonly("epsilon", &GraspResult::epsilon)
      .def_readonly("volume", &GraspResult::volume)
      .def_readonly("k_m", &GraspResult::k_m)
      .def_readonly("force_closure", &GraspResult::force_closure)
      .def_readonly("rank", &GraspResult::rank)
      .def_readonly("score", &GraspResult::score);

  py::class_<PlanResult>(m, "_PlanResult")
      .def_readonly("grasps", &PlanResult::grasps)
      .def_readonly("candidates", &PlanResult::candidates)
      .def_readonly("evaluated", &PlanResult::evaluated)
      .def_readonly("valid", &PlanResult::valid)
      .def_readonly("screened", &PlanResult::screened)
      .def_property_readonly("rejected", [](const PlanResult& r) {
        py::dict d;
        for (std::size_t i = 1; i < r.rejected.size(); ++i)
          d[rejection_name(static_cast<Rejection>(i))] = r.rejected[i];
        return d;
      })
      .def_readonly("contact_seconds", &PlanResult::contact_seconds)
      .def_readonly("screen_seconds", &PlanResult::screen_seconds)
      .def_readonly("hull_seconds", &PlanResult::hull_seconds)
      .def_readonly("coverage_seconds", &PlanResult::coverage_seconds)
      .def_readonly("torque_scale", &PlanResult::torque_scale)
      .def_readonly("threads", &PlanResult::threads)
      .def_readonly("cancelled", &PlanResult::cancelled)
      .def_readonly("seed", &PlanResult::seed);

  m.def(
      "_enumerate_candidates",
      [](const HandModel& hand, const PlanningObject& object, const py::dict& request) {
        const PlanRequest r = make_request(hand, request);
        py::list out;
        for (const GraspCandidate& c : enumerate_candidates(object, r)) out.append(candidate_tuple(c));
        return out;
      },
      py::arg("hand"), py::arg("object"), py::arg("request"),
      "Candidates (vertex, direction, pitch, preshape) of a request, in search order.");

  m.def(
      "_plan",
      [](const HandModel& hand, const PlanningObject& object, const py::object& disturbances,
         const py::dict& request, const py::object& candidates, const py::object& on_progress) {
        const PlanRequest r = make_request(hand, request);
        auto d = to_disturbances(disturbances, py::none());
        std::optional<std::vector<GraspCandidate>> given;
        if (!candidates.is_none()) given = candidates_from(candidates);
        Progress progress;
        return run_watched(
            [&] {
              return given ? evaluate_candidates(hand, object, *d, r, *given, &progress)
                           : plan_grasps(hand, object, *d, r, &progress);
            },
            progress, on_progress, /*keep_partial=*/true);
      },
      py::arg("hand"), py::arg("object"), py::arg("disturbances"), py::arg("request"),
      py::arg("candidates") = py::none(), py::arg("on_progress") = py::none(),
      "Native search behind taskwrench.planning.plan (see there).");

  m.def(
      "_auto_grasp",
      [](const HandModel& hand, const PlanningObject& object, const py::dict& request,
         const py::object& candidate) {
        const PlanRequest r = make_request(hand, request);
        py::list one;
        one.append(candidate);
        const GraspCandidate c = candidates_from(one)[0];
        AutoGrasp g;
        {
          py::gil_scoped_release release;
          g = auto_grasp(hand, object, r, c);
        }
        py::dict out;
        out["wrist"] = Eigen::Matrix4d(g.wrist.matrix());
        out["dofs"] = g.dofs;
        out["joints"] = g.joints;
        out["rejection"] = rejection_name(g.rejection);
        py::list contacts;
        for (const LinkContacts& lc : g.contacts)
          if (!lc.empty()) contacts.append(py::make_tuple(lc.link, Points(lc.points), Points(lc.normals), VectorX(lc.depths)));
        out["contacts"] = contacts;
        return out;
      },
      py::arg("hand"), py::arg("object"), py::arg("request"), py::arg("candidate"),
      "Auto-grasp one candidate: wrist, joints, per-link contacts (link, points, normals, depths).");
}

}  // namespace taskwrench::bindings
