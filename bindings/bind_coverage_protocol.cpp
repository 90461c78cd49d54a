// The coverage protocol (coverage_protocol.hpp): its request and result as classes, the Bullet
// entry point and the run on a Python backend (MuJoCo). taskwrench.validation.coverage is the
// keyword face on them.
#include <taskwrench/coverage_protocol.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "common.hpp"
#include "request_fields.hpp"
#include "watch.hpp"

namespace taskwrench::bindings {

Wrenches wrenches_of(const py::object& obj);
ExecutionGrasp grasp_of(const HandModel& hand, const py::object& wrist, const py::object& joints,
                        const char* name);

namespace {

// JSON has no NaN or infinity: a non-finite number is None (a bracket's None upper end of an
// executed grasp is infinity: held at max_scale).
py::object finite_or_none(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::none(); }

py::dict coverage_to_dict(const CoverageResult& r) {
  py::dict d;
  d["executed_as_planned"] = r.executed_as_planned;
  d["close_slip_distance"] = r.close_slip_distance;
  d["close_slip_angle"] = r.close_slip_angle;
  d["close_duration"] = r.close_duration;
  py::list scales, brackets, holds, limits, links;
  for (Eigen::Index i = 0; i < r.breaking_scales.size(); ++i) {
    scales.append(finite_or_none(r.breaking_scales[i]));
    brackets.append(py::make_tuple(finite_or_none(r.brackets(i, 0)), finite_or_none(r.brackets(i, 1))));
    holds.append(r.holds[i]);
  }
  for (Eigen::Index j = 0; j < r.torque_limits.size(); ++j) limits.append(r.torque_limits[j]);
  for (const LinkContact& c : r.pressing_links) {
    py::dict l;
    l["link"] = c.link;
    l["force"] = c.force;
    l["points"] = c.points;
    links.append(l);
  }
  d["breaking_scales"] = scales;
  d["brackets"] = brackets;
  d["holds"] = holds;
  d["pressing_links"] = links;
  d["torque_limits"] = limits;
  d["fingertip_force"] = r.fingertip_force;
  d["friction"] = r.friction;
  d["object_mass"] = r.object_mass;
  d["internal_step"] = r.internal_step;
  return d;
}

CoverageResult coverage_from_dict(const py::dict& d) {
  auto need = [&](const char* key) -> py::handle {
    if (!d.contains(key))
      throw py::value_error(std::string("coverage result: expected a field '") + key + "', got none");
    return d[key];
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto real_or_nan = [&](const py::handle& v, const std::string& name) {
    return v.is_none() ? nan : fields::real(v, name.c_str());
  };
  CoverageResult r;
  r.executed_as_planned = fields::flag(need("executed_as_planned"), "executed_as_planned");
  r.close_slip_distance = fields::real(need("close_slip_distance"), "close_slip_distance");
  r.close_slip_angle = fields::real(need("close_slip_angle"), "close_slip_angle");
  r.close_duration = fields::real(need("close_duration"), "close_duration");
  const py::list scales = need("breaking_scales").cast<py::list>();
  const py::list brackets = need("brackets").cast<py::list>();
  const py::list holds = need("holds").cast<py::list>();
  const auto n = static_cast<Eigen::Index>(scales.size());
  if (static_cast<Eigen::Index>(brackets.size()) != n || static_cast<Eigen::Index>(holds.size()) != n)
    throw py::value_error("coverage result: breaking_scales, brackets and holds differ in length");
  r.breaking_scales.resize(n);
  r.brackets.resize(n, 2);
  r.holds.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    r.breaking_scales[i] = real_or_nan(scales[static_cast<std::size_t>(i)], "breaking_scales" + at);
    const py::sequence b = brackets[static_cast<std::size_t>(i)].cast<py::sequence>();
    if (b.size() != 2) throw py::value_error("brackets" + at + ": expected [lo, hi]");
    r.brackets(i, 0) = real_or_nan(b[0], "brackets" + at);
    const double hi = real_or_nan(b[1], "brackets" + at);
    r.brackets(i, 1) = std::isnan(hi) && r.executed_as_planned ? std::numeric_limits<double>::infinity() : hi;
    r.holds[i] = fields::integer(holds[static_cast<std::size_t>(i)], ("holds" + at).c_str());
  }
  for (const py::handle l : need("pressing_links").cast<py::list>()) {
    const py::dict e = l.cast<py::dict>();
    r.pressing_links.push_back({fields::text(e["link"], "pressing_links.link"),
                                fields::real(e["force"], "pressing_links.force"),
                                fields::integer(e["points"], "pressing_links.points")});
  }
  r.torque_limits = vector_of(need("torque_limits"), "torque_limits", -1, false);
  r.fingertip_force = fields::real(need("fingertip_force"), "fingertip_force");
  r.friction = fields::real(need("friction"), "friction");
  r.object_mass = fields::real(need("object_mass"), "object_mass");
  r.internal_step = fields::real(need("internal_step"), "internal_step");
  return r;
}

}  // namespace

void bind_coverage_protocol(py::module_& m) {
  using fields::integer;
  using fields::real;

  py::class_<CoverageRequest> req(m, "CoverageRequest", R"doc(
The coverage protocol's own knobs (C++ taskwrench::CoverageRequest; the protocol is told in
cpp/include/taskwrench/coverage_protocol.hpp). Every default is the C++ default; :meth:`validate`
is the one check (ValueError naming the field).
)doc");
  req.def(py::init<>())
      .def(py::init<const CoverageRequest&>(), py::arg("other"), "A copy.")
      .def("validate", &CoverageRequest::validate, "ValueError naming the first bad field.");
  fields::property(req, "ramp_time", &CoverageRequest::ramp_time, real,
                   "float > 0, s, default 0.1: s x w ramps linearly from 0 over this.");
  fields::property(req, "hold_time", &CoverageRequest::hold_time, real,
                   "float > 0, s, default 0.3: then is held this long.");
  fields::property(req, "halvings", &CoverageRequest::halvings, integer,
                   "int >= 1, default 6: bisections of the bracket.");
  fields::property(req, "initial_scale", &CoverageRequest::initial_scale, real,
                   "float > 0, default 1: the first scale tried.");
  fields::property(req, "max_scale", &CoverageRequest::max_scale, real,
                   "float > initial_scale, default 1024: the bracket doubles up to this at most.");
  fields::property(req, "min_scale", &CoverageRequest::min_scale, real,
                   "float in (0, initial_scale], default 1/1024: the bracket halves down to this "
                   "at most.");

  py::class_<CoverageResult>(m, "CoverageResult",
                             "The coverage protocol's outcome on one grasp (C++ taskwrench::CoverageResult).")
      .def_readonly("executed_as_planned", &CoverageResult::executed_as_planned,
                    "bool: within the closing thresholds of the planned pose after release and settling")
      .def_readonly("close_slip_distance", &CoverageResult::close_slip_distance,
                    "float, m: largest drift from the planned pose (release and settling)")
      .def_readonly("close_slip_angle", &CoverageResult::close_slip_angle,
                    "float, rad: largest turn from the planned pose (release and settling)")
      .def_readonly("close_duration", &CoverageResult::close_duration, "float, s")
      .def_readonly("breaking_scales", &CoverageResult::breaking_scales,
                    "(N,) float: s_i*, the largest scale held; nan when not executed")
      .def_readonly("brackets", &CoverageResult::brackets,
                    "(N, 2) float: [lo, hi] (hi inf: held at max_scale); nan when not executed")
      .def_readonly("holds", &CoverageResult::holds, "(N,) int: holds run per wrench")
      .def_readonly("pressing_links", &CoverageResult::pressing_links,
                    "list of LinkContact: the links pressing in the settled snapshot")
      .def_readonly("torque_limits", &CoverageResult::torque_limits, "(n_joints,) float, N m (N)")
      .def_readonly("fingertip_force", &CoverageResult::fingertip_force, "float, N")
      .def_readonly("friction", &CoverageResult::friction, "float: mu as used")
      .def_readonly("object_mass", &CoverageResult::object_mass, "float, kg")
      .def_readonly("internal_step", &CoverageResult::internal_step, "float, s")
      .def("to_dict", &coverage_to_dict,
           "JSON-ready dict of every field (non-finite numbers as None).")
      .def_static("from_dict", &coverage_from_dict, py::arg("doc"),
                  "From :meth:`to_dict`'s dict (ValueError naming a missing or bad field).")
      .def(py::pickle([](const CoverageResult& r) { return coverage_to_dict(r); },
                      [](const py::dict& d) { return coverage_from_dict(d); }));

  m.def("_coverage_execution_request", &coverage_execution_request, py::arg("request"),
        "The request the coverage protocol runs with (backdrivable, closing on the held object).");
  // The GIL stays held: every step calls back into the Python backend.
  m.def(
      "_run_coverage",
      [](ExecutionBackend& backend, const HandModel& hand, const ExecutionSetup& setup,
         const py::object& wrenches, const ExecutionRequest& request,
         const CoverageRequest& coverage) {
        DoubleArray a = as_array(wrenches, "wrenches");
        const Wrenches w(rows_of<6>(a, "wrenches", "N"));
        return run_coverage(backend, hand, setup, w, request, coverage);
      },
      py::arg("backend"), py::arg("hand"), py::arg("setup"), py::arg("wrenches"),
      py::arg("request"), py::arg("coverage"),
      "The coverage protocol on a backend (its setup made from _coverage_execution_request): "
      "CoverageResult.");
  m.def(
      "_measure_coverage",
      [](const HandModel& hand, const PlanningObject& object, const py::object& wrist,
         const py::object& joints, const py::object& wrenches, const ExecutionRequest& request,
         const CoverageRequest& coverage, const py::object& on_progress) {
        const ExecutionGrasp g = grasp_of(hand, wrist, joints, "wrist");
        DoubleArray a = as_array(wrenches, "wrenches");
        const Wrenches w(rows_of<6>(a, "wrenches", "N"));
        Progress progress;
        return run_watched(
            [&] { return measure_coverage(hand, object, g, w, request, coverage, &progress); },
            progress, on_progress);
      },
      py::arg("hand"), py::arg("object"), py::arg("wrist"), py::arg("joints"), py::arg("wrenches"),
      py::arg("request"), py::arg("coverage"), py::arg("on_progress") = py::none(),
      "The coverage protocol in Bullet on one grasp: CoverageResult (on_progress(wrenches done)).");
}

}  // namespace taskwrench::bindings
