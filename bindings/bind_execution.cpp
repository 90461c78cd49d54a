// Simulated grasp execution (the Table 1 analogue): one run, and seeded trials over threads.
// The requests and results are the C++ structs, bound as classes; taskwrench.validation is the
// keyword face on them.
#include <taskwrench/execution.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "common.hpp"
#include "request_fields.hpp"
#include "watch.hpp"

namespace taskwrench::bindings {

Eigen::Isometry3d pose_from_python(const py::object& obj, const char* name);

// The disturbance sequence and the grasp of an execution from Python (bind_protocol.cpp uses
// them too).
Wrenches wrenches_of(const py::object& obj) {
  DoubleArray a = as_array(obj, "disturbances");
  return Wrenches(rows_of<6>(a, "disturbances", "K"));
}

ExecutionGrasp grasp_of(const HandModel& hand, const py::object& wrist, const py::object& joints,
                        const char* name) {
  ExecutionGrasp g;
  g.wrist = pose_from_python(wrist, name);
  g.joints = vector_of(joints, "joints", static_cast<py::ssize_t>(hand.joints.size()), false);
  return g;
}

namespace {

py::list list_of(const VectorX& v) {
  py::list out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out.append(v[i]);
  return out;
}

// The one serializer of an execution's outcome: the JSON-ready dict every writer uses (the
// validation documents, the sweeps' unit files) and the reader of those documents.
py::dict perturbation_to_dict(const Perturbation& p) {
  py::dict d;
  d["translation"] = list_of(p.translation);
  d["rotation"] = list_of(p.rotation);
  d["friction_scale"] = p.friction_scale;
  return d;
}

Perturbation perturbation_from_dict(const py::dict& d, const char* name) {
  Perturbation p;
  for (const auto& item : d) {
    const std::string key = py::str(item.first);
    const std::string field = std::string(name) + "." + key;
    if (key == "translation") p.translation = vector_of(item.second, field.c_str(), 3, false);
    else if (key == "rotation") p.rotation = vector_of(item.second, field.c_str(), 3, false);
    else if (key == "friction_scale") p.friction_scale = fields::real(item.second, field.c_str());
    else
      throw py::value_error(std::string(name) + ": unknown field '" + key +
                            "' (translation, rotation, friction_scale)");
  }
  p.validate();
  return p;
}

py::dict result_to_dict(const ExecutionResult& r, bool trace) {
  py::dict d;
  d["success"] = r.success;
  d["failure"] = r.failure;
  d["failure_time"] = std::isfinite(r.failure_time) ? py::object(py::float_(r.failure_time)) : py::none();
  d["max_slip_distance"] = r.max_slip_distance;
  d["max_slip_angle"] = r.max_slip_angle;
  d["settle_slip_distance"] = r.settle_slip_distance;
  d["settle_slip_angle"] = r.settle_slip_angle;
  d["close_slip_distance"] = r.close_slip_distance;
  d["close_slip_angle"] = r.close_slip_angle;
  d["close_duration"] = r.close_duration;
  d["slip_distance_threshold"] = r.slip_distance_threshold;
  d["slip_angle_threshold"] = r.slip_angle_threshold;
  // inf (closing drift not judged) is null: JSON has no infinity.
  auto or_null = [](double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::none(); };
  d["close_slip_distance_threshold"] = or_null(r.close_slip_distance_threshold);
  d["close_slip_angle_threshold"] = or_null(r.close_slip_angle_threshold);
  if (trace) {
    py::list rows;
    for (Eigen::Index i = 0; i < r.slip_trace.rows(); ++i)
      rows.append(py::make_tuple(r.slip_trace(i, 0), r.slip_trace(i, 1)));
    d["slip_trace"] = rows;
  }
  d["perturbation"] = perturbation_to_dict(r.perturbation);
  d["friction"] = r.friction;
  d["seed"] = r.seed;
  d["torque_limits"] = list_of(r.torque_limits);
  d["fingertip_force"] = r.fingertip_force;
  d["object_mass"] = r.object_mass;
  d["internal_step"] = r.internal_step;
  d["sequence_duration"] = r.sequence_duration;
  return d;
}

ExecutionResult result_from_dict(const py::dict& d) {
  ExecutionResult r;
  auto need = [&](const char* key) -> py::handle {
    if (!d.contains(key))
      throw py::value_error(std::string("execution result: expected a field '") + key + "', got none");
    return d[key];
  };
  auto real = [&](const char* key) { return fields::real(need(key), key); };
  r.success = fields::flag(need("success"), "success");
  r.failure = fields::text(need("failure"), "failure");
  const py::handle ft = need("failure_time");
  r.failure_time = ft.is_none() ? std::numeric_limits<double>::quiet_NaN() : fields::real(ft, "failure_time");
  r.max_slip_distance = real("max_slip_distance");
  r.max_slip_angle = real("max_slip_angle");
  r.settle_slip_distance = real("settle_slip_distance");
  r.settle_slip_angle = real("settle_slip_angle");
  r.close_slip_distance = real("close_slip_distance");
  r.close_slip_angle = real("close_slip_angle");
  r.close_duration = real("close_duration");
  r.slip_distance_threshold = real("slip_distance_threshold");
  r.slip_angle_threshold = real("slip_angle_threshold");
  // Absent (a result recorded before closing drift was judged) or null: not judged (inf).
  for (auto [key, field] : {std::pair{"close_slip_distance_threshold", &r.close_slip_distance_threshold},
                            std::pair{"close_slip_angle_threshold", &r.close_slip_angle_threshold}}) {
    const bool given = d.contains(key) && !d[key].is_none();
    *field = given ? fields::real(d[key], key) : std::numeric_limits<double>::infinity();
  }
  r.slip_trace.setZero(0, 2);
  if (d.contains("slip_trace")) {
    DoubleArray a = as_array(d["slip_trace"], "slip_trace");
    if (a.size() > 0) r.slip_trace = rows_of<2>(a, "slip_trace", "K");
  }
  const py::handle p = need("perturbation");
  if (!py::isinstance<py::dict>(p)) throw py::value_error("perturbation: expected a dict");
  r.perturbation = perturbation_from_dict(p.cast<py::dict>(), "perturbation");
  r.friction = real("friction");
  r.seed = fields::count(need("seed"), "seed");
  r.torque_limits = vector_of(need("torque_limits"), "torque_limits", -1, false);
  r.fingertip_force = real("fingertip_force");
  r.object_mass = real("object_mass");
  r.internal_step = real("internal_step");
  r.sequence_duration = real("sequence_duration");
  return r;
}

}  // namespace

void bind_execution(py::module_& m) {
  using fields::flag;
  using fields::integer;
  using fields::real;
  const auto vec3 = [](const py::object& v, const char* name) -> Vec3 { return vector_of(v, name, 3, false); };

  py::class_<ExecutionRequest> req(m, "ExecutionRequest", R"doc(
Every knob of one simulated execution (the C++ ``taskwrench::ExecutionRequest``; the protocol is
described in cpp/include/taskwrench/execution.hpp and taskwrench.validation). Every default is
the C++ default; :meth:`validate` is the one check (ValueError naming the field).
)doc");
  req.def(py::init<>())
      .def(py::init<const ExecutionRequest&>(), py::arg("other"), "A copy.")
      .def("__copy__", [](const ExecutionRequest& r) { return ExecutionRequest(r); })
      .def("__deepcopy__", [](const ExecutionRequest& r, const py::dict&) { return ExecutionRequest(r); },
           py::arg("memo"))
      .def("validate", &ExecutionRequest::validate, "ValueError naming the first bad field.");
  fields::property(req, "gravity", &ExecutionRequest::gravity, vec3,
                   "(3,) float, m/s^2, default (0, 0, -9.80665): in the object's nominal frame.");
  fields::property(req, "disturbances_include_gravity", &ExecutionRequest::disturbances_include_gravity, flag,
                   "bool, default False: the samples hold the object's weight, so world gravity on "
                   "the object is off during the disturbance phase.");
  fields::property(req, "sample_rate", &ExecutionRequest::sample_rate, real,
                   "float > 0, Hz, default 100: rate of the disturbance sequence.");
  fields::property(req, "internal_step", &ExecutionRequest::internal_step, real,
                   "float > 0, s, default 5e-4: Bullet's fixed step (at most one sample period).");
  fields::property(req, "solver_iterations", &ExecutionRequest::solver_iterations, integer,
                   "int >= 1, default 100: sequential-impulse iterations.");
  fields::property(req, "friction", &ExecutionRequest::friction, real,
                   "float > 0, default 1: Coulomb mu between hand and object (the paper's).");
  fields::property(req, "fingertip_force", &ExecutionRequest::fingertip_force, real,
                   "float > 0, N, default 20: sets every joint's torque limit (force x lever).");
  fields::property(req, "closing_speed", &ExecutionRequest::closing_speed, real,
                   "float > 0, rad/s (m/s prismatic), default 1: speed of the closing motors.");
  fields::property(req, "preopen", &ExecutionRequest::preopen, real,
                   "float >= 0, rad, default 0.05: the closing joints start this much more open.");
  fields::property(req, "close_time", &ExecutionRequest::close_time, real,
                   "float >= 0, s, default 0.25: phase 1 (closing) lasts at least this long.");
  fields::property(req, "max_close_time", &ExecutionRequest::max_close_time, real,
                   "float >= close_time, s, default 1: phase 1 goes on after close_time while a "
                   "closing joint still moves (more than 2 % of its free closing speed times "
                   "20 ms within the last 20 ms), but not beyond this.");
  fields::property(req, "hold_object_while_closing", &ExecutionRequest::hold_object_while_closing, flag,
                   "bool, default False: hold the object static while the fingers close (the "
                   "earlier protocol) instead of free, without gravity and damped.");
  fields::property(req, "closing_damping", &ExecutionRequest::closing_damping, real,
                   "float in [0, 1], default 0.99: Bullet damping of the free object in phase 1.");
  fields::property(req, "equalize_time", &ExecutionRequest::equalize_time, real,
                   "float >= 0, s, default 0 (off; non-backdrivable hands): after the fingers "
                   "stall, phase 1 goes on this long with the ratchet released (each closing "
                   "joint a torque-limited servo), so the squeeze becomes the motors' and not "
                   "what the closing impact left; then the ratchet locks again.");
  fields::property(req, "settle_time", &ExecutionRequest::settle_time, real,
                   "float > 0, s, default 0.5: phase 2 (held against gravity).");
  fields::property(req, "slip_distance", &ExecutionRequest::slip_distance, real,
                   "float > 0, m, default 0.01: the position threshold of success.");
  fields::property(req, "slip_angle", &ExecutionRequest::slip_angle, real,
                   "float > 0, rad, default 10 degrees: the orientation threshold of success.");
  fields::property(req, "close_slip_distance", &ExecutionRequest::close_slip_distance, real,
                   "float > 0, m, default 0.01 (inf: not judged): a free object the closing "
                   "fingers push farther fails with phase 'closing' (not the planned grasp).");
  fields::property(req, "close_slip_angle", &ExecutionRequest::close_slip_angle, real,
                   "float > 0, rad, default 15 degrees (inf: not judged): the closing-drift "
                   "orientation threshold.");
  fields::property(req, "object_density", &ExecutionRequest::object_density, real,
                   "float >= 0, kg/m^3, default 0 (the PlanningObject's own mass).");
  fields::property(req, "link_density", &ExecutionRequest::link_density, real,
                   "float > 0, kg/m^3, default 2700 (aluminium): hand link masses.");
  fields::property(req, "object_margin", &ExecutionRequest::object_margin, real,
                   "float >= 0, m, default 3e-4: Bullet margin of the object hull.");
  fields::property(req, "link_contact_pieces", &ExecutionRequest::link_contact_pieces, integer,
                   "int >= 1, default 1 (Bullet only): each hand link's capsules, boxes and hulls "
                   "cut into up to this many pieces per long axis, so that a line or face contact "
                   "holds at several points (1: links whole, one point per link).");
  fields::property(req, "split_impulse", &ExecutionRequest::split_impulse, flag,
                   "bool, default True (Bullet only, Bullet's default): a joint limit (and the "
                   "ratchet) violated by more than 0.04 rad loses its position correction; "
                   "False corrects every violation (the limits then jam the rigid contacts).");
  fields::property(req, "backdrivable", &ExecutionRequest::backdrivable, flag,
                   "bool, default False: the joints do not backdrive (the Barrett's worm gears).");
  fields::property(req, "stop_at_failure", &ExecutionRequest::stop_at_failure, flag,
                   "bool, default True: stop at the first threshold crossing.");

  py::class_<TrialRequest> trial(m, "TrialRequest", R"doc(
Seeded trials of every grasp (the C++ ``taskwrench::TrialRequest``): trial i meets the same
object-placement and friction perturbation for every grasp.
)doc");
  trial.def(py::init<>())
      .def(py::init<const TrialRequest&>(), py::arg("other"), "A copy.")
      .def("validate", &TrialRequest::validate, "ValueError naming the first bad field.");
  fields::property(trial, "trials", &TrialRequest::trials, integer, "int >= 1, default 10: per grasp.");
  fields::property(trial, "seed", &TrialRequest::seed, fields::count, "int >= 0, default 0.");
  fields::property(trial, "pose_jitter", &TrialRequest::pose_jitter, real,
                   "float >= 0, m, default 0.003: translation uniform in a ball of this radius.");
  fields::property(trial, "angle_jitter", &TrialRequest::angle_jitter, real,
                   "float >= 0, rad, default 3 degrees: rotation angle uniform in [0, this] about a "
                   "uniform axis.");
  fields::property(trial, "friction_jitter", &TrialRequest::friction_jitter, real,
                   "float in [0, 1), default 0.2: friction scale uniform in [1 - j, 1 + j].");
  fields::property(trial, "threads", &TrialRequest::threads, integer,
                   "int >= 0, default 0 (one per hardware thread).");

  py::class_<Perturbation> pert(m, "Perturbation", R"doc(
Where the object actually sits relative to the planned pose, and how far friction differs.
)doc");
  pert.def(py::init<>())
      .def("validate", &Perturbation::validate, "ValueError naming the first bad field.")
      .def("to_dict", &perturbation_to_dict, "JSON-ready dict: translation, rotation, friction_scale.")
      .def_static(
          "from_dict", [](const py::dict& d) { return perturbation_from_dict(d, "perturbation"); },
          py::arg("doc"), "From :meth:`to_dict`'s dict (ValueError naming a bad field).")
      .def(py::pickle([](const Perturbation& p) { return perturbation_to_dict(p); },
                      [](const py::dict& d) { return perturbation_from_dict(d, "perturbation"); }));
  fields::property(pert, "translation", &Perturbation::translation, vec3,
                   "(3,) float, m: COM offset, object nominal frame.");
  fields::property(pert, "rotation", &Perturbation::rotation, vec3,
                   "(3,) float, rad: rotation vector about the COM, nominal frame.");
  fields::property(pert, "friction_scale", &Perturbation::friction_scale, real,
                   "float > 0, default 1: mu used = request.friction x this.");

  py::class_<ExecutionResult>(m, "ExecutionResult", "The outcome of one execution (C++ taskwrench::ExecutionResult).")
      .def_readwrite("success", &ExecutionResult::success, "bool")
      .def_readwrite("failure", &ExecutionResult::failure,
                     "str: '' on success, 'closing' (pushed beyond the closing-drift thresholds: not the "
                     "planned grasp), 'settle' (lost while held against gravity) or 'disturbance'")
      .def_readwrite("failure_time", &ExecutionResult::failure_time,
                     "float, s since the start of the failing phase; nan on success")
      .def_readwrite("max_slip_distance", &ExecutionResult::max_slip_distance,
                     "float, m: largest COM slip during the disturbance phase")
      .def_readwrite("max_slip_angle", &ExecutionResult::max_slip_angle,
                     "float, rad: largest rotation during the disturbance phase")
      .def_readwrite("settle_slip_distance", &ExecutionResult::settle_slip_distance, "float, m: drift while held")
      .def_readwrite("settle_slip_angle", &ExecutionResult::settle_slip_angle, "float, rad: drift while held")
      .def_readwrite("close_slip_distance", &ExecutionResult::close_slip_distance,
                     "float, m: drift of the free object while the fingers closed")
      .def_readwrite("close_slip_angle", &ExecutionResult::close_slip_angle,
                     "float, rad: drift of the free object while the fingers closed")
      .def_readwrite("close_duration", &ExecutionResult::close_duration,
                     "float, s: how long the closing lasted (until the fingers stalled)")
      .def_readwrite("slip_distance_threshold", &ExecutionResult::slip_distance_threshold, "float, m, as used")
      .def_readwrite("slip_angle_threshold", &ExecutionResult::slip_angle_threshold, "float, rad, as used")
      .def_readwrite("close_slip_distance_threshold", &ExecutionResult::close_slip_distance_threshold,
                     "float, m, as used (inf: closing drift not judged)")
      .def_readwrite("close_slip_angle_threshold", &ExecutionResult::close_slip_angle_threshold,
                     "float, rad, as used (inf: closing drift not judged)")
      .def_readwrite("slip_trace", &ExecutionResult::slip_trace,
                     "(K, 2) float: slip distance (m) and angle (rad) after each disturbance sample")
      .def_readwrite("perturbation", &ExecutionResult::perturbation, "Perturbation, as applied")
      .def_readwrite("friction", &ExecutionResult::friction, "float: mu as used")
      .def_readwrite("seed", &ExecutionResult::seed, "int: the trial's seed (0 for one execute_grasp)")
      .def_readwrite("torque_limits", &ExecutionResult::torque_limits,
                     "(n_joints,) float, N m (N prismatic); 0 for fixed joints")
      .def_readwrite("fingertip_force", &ExecutionResult::fingertip_force, "float, N")
      .def_readwrite("object_mass", &ExecutionResult::object_mass, "float, kg, as simulated")
      .def_readwrite("internal_step", &ExecutionResult::internal_step, "float, s")
      .def_readwrite("sequence_duration", &ExecutionResult::sequence_duration, "float, s of disturbances")
      .def("to_dict", &result_to_dict, py::arg("trace") = false,
           "JSON-ready dict of every field (a NaN failure time as None; the slip trace only if "
           "``trace``): the one serializer of an execution outcome.")
      .def_static("from_dict", &result_from_dict, py::arg("doc"),
                  "From :meth:`to_dict`'s dict (ValueError naming a missing or bad field).")
      .def(py::pickle([](const ExecutionResult& r) { return result_to_dict(r, true); },
                      [](const py::dict& d) { return result_from_dict(d); }))
      .def("__repr__", [](const ExecutionResult& r) {
        return std::string("ExecutionResult(success=") + (r.success ? "True" : "False") +
               ", failure='" + r.failure + "', seed=" + std::to_string(r.seed) + ")";
      });

  py::class_<TrialsResult>(m, "TrialsResult", "The trials of one grasp (C++ taskwrench::TrialsResult).")
      .def_readwrite("trials", &TrialsResult::trials, "list of ExecutionResult")
      .def_readwrite("success_rate", &TrialsResult::success_rate, "float: successes / trials")
      .def_readwrite("seed", &TrialsResult::seed, "int");

  m.def(
      "_execute_grasp",
      [](const HandModel& hand, const PlanningObject& object, const py::object& wrist,
         const py::object& joints, const py::object& disturbances, const ExecutionRequest& request,
         const Perturbation& perturbation) {
        const ExecutionGrasp g = grasp_of(hand, wrist, joints, "wrist");
        const Wrenches w = wrenches_of(disturbances);
        py::gil_scoped_release release;
        return execute_grasp(hand, object, g, w, request, perturbation);
      },
      py::arg("hand"), py::arg("object"), py::arg("wrist"), py::arg("joints"),
      py::arg("disturbances"), py::arg("request"), py::arg("perturbation") = Perturbation(),
      "Native single execution behind taskwrench.validation.execute_grasp (see there).");

  m.def(
      "_run_trials",
      [](const HandModel& hand, const PlanningObject& object, const py::object& wrists,
         const py::object& joints, const py::object& disturbances, const ExecutionRequest& request,
         const TrialRequest& trials, const py::object& on_progress) {
        const py::list ws = wrists.cast<py::list>(), js = joints.cast<py::list>();
        if (ws.size() != js.size())
          throw py::value_error("grasps: expected as many joint vectors as wrist poses, got " +
                                std::to_string(js.size()) + " and " + std::to_string(ws.size()));
        std::vector<ExecutionGrasp> grasps;
        for (std::size_t i = 0; i < ws.size(); ++i) {
          const std::string name = "grasps[" + std::to_string(i) + "].wrist";
          grasps.push_back(grasp_of(hand, ws[i], js[i], name.c_str()));
        }
        const Wrenches w = wrenches_of(disturbances);
        Progress progress;
        return run_watched(
            [&] { return run_trials(hand, object, grasps, w, request, trials, &progress); },
            progress, on_progress);
      },
      py::arg("hand"), py::arg("object"), py::arg("wrists"), py::arg("joints"),
      py::arg("disturbances"), py::arg("request"), py::arg("trials"),
      py::arg("on_progress") = py::none(),
      "Native seeded trials behind taskwrench.validation.validate (see there).");

  m.def("_joint_torque_limits", &joint_torque_limits, py::arg("hand"), py::arg("fingertip_force"),
        "Torque limit (N m) of every joint: fingertip_force x the joint's lever to its fingertip.");
}

}  // namespace taskwrench::bindings
