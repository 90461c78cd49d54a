// Simulated grasp execution (the Table 1 analogue): one run, and seeded trials over threads.
// Results come back as plain dicts; taskwrench.validation wraps them in documented dataclasses.
#include <taskwrench/execution.hpp>

#include "common.hpp"
#include "watch.hpp"

namespace taskwrench::bindings {

Eigen::Isometry3d pose_from_python(const py::object& obj, const char* name);

namespace {

py::object field(const py::dict& kw, const char* key) {
  return kw.contains(key) ? py::reinterpret_borrow<py::object>(kw[key]) : py::none();
}

void refuse_unknown(const py::dict& kw, const char* what, std::initializer_list<const char*> known) {
  for (auto item : kw) {
    const std::string key = py::str(item.first);
    if (std::find_if(known.begin(), known.end(), [&](const char* k) { return key == k; }) ==
        known.end())
      throw py::value_error(std::string(what) + ": unknown field '" + key + "'");
  }
}

ExecutionRequest make_request(const py::dict& kw) {
  refuse_unknown(kw, "request",
                 {"gravity", "disturbances_include_gravity", "sample_rate", "internal_step",
                  "solver_iterations", "friction", "fingertip_force", "closing_speed", "preopen",
                  "close_time", "settle_time", "slip_distance", "slip_angle", "object_density",
                  "link_density", "object_margin", "backdrivable", "stop_at_failure",
                  "hold_object_while_closing", "closing_damping"});
  ExecutionRequest r;
  if (!field(kw, "gravity").is_none()) r.gravity = vector_of(field(kw, "gravity"), "gravity", 3, false);
  auto num = [&](const char* key, double& into) {
    if (!field(kw, key).is_none()) into = field(kw, key).cast<double>();
  };
  auto flag = [&](const char* key, bool& into) {
    if (!field(kw, key).is_none()) into = field(kw, key).cast<bool>();
  };
  flag("disturbances_include_gravity", r.disturbances_include_gravity);
  num("sample_rate", r.sample_rate);
  num("internal_step", r.internal_step);
  if (!field(kw, "solver_iterations").is_none()) r.solver_iterations = field(kw, "solver_iterations").cast<int>();
  num("friction", r.friction);
  num("fingertip_force", r.fingertip_force);
  num("closing_speed", r.closing_speed);
  num("preopen", r.preopen);
  num("close_time", r.close_time);
  num("settle_time", r.settle_time);
  num("slip_distance", r.slip_distance);
  num("slip_angle", r.slip_angle);
  num("object_density", r.object_density);
  num("link_density", r.link_density);
  num("object_margin", r.object_margin);
  flag("backdrivable", r.backdrivable);
  flag("stop_at_failure", r.stop_at_failure);
  flag("hold_object_while_closing", r.hold_object_while_closing);
  num("closing_damping", r.closing_damping);
  return r;
}

TrialRequest make_trials(const py::dict& kw) {
  refuse_unknown(kw, "trials", {"trials", "seed", "pose_jitter", "angle_jitter", "friction_jitter",
                                "threads"});
  TrialRequest t;
  if (!field(kw, "trials").is_none()) t.trials = field(kw, "trials").cast<int>();
  if (!field(kw, "seed").is_none()) {
    const long long s = field(kw, "seed").cast<long long>();
    if (s < 0) throw py::value_error("seed: expected an integer >= 0, got " + std::to_string(s));
    t.seed = static_cast<std::uint64_t>(s);
  }
  if (!field(kw, "pose_jitter").is_none()) t.pose_jitter = field(kw, "pose_jitter").cast<double>();
  if (!field(kw, "angle_jitter").is_none()) t.angle_jitter = field(kw, "angle_jitter").cast<double>();
  if (!field(kw, "friction_jitter").is_none()) t.friction_jitter = field(kw, "friction_jitter").cast<double>();
  if (!field(kw, "threads").is_none()) t.threads = field(kw, "threads").cast<int>();
  return t;
}

Perturbation make_perturbation(const py::object& obj) {
  Perturbation p;
  if (obj.is_none()) return p;
  const py::dict kw = obj.cast<py::dict>();
  refuse_unknown(kw, "perturbation", {"translation", "rotation", "friction_scale"});
  if (!field(kw, "translation").is_none()) p.translation = vector_of(field(kw, "translation"), "perturbation.translation", 3, false);
  if (!field(kw, "rotation").is_none()) p.rotation = vector_of(field(kw, "rotation"), "perturbation.rotation", 3, false);
  if (!field(kw, "friction_scale").is_none()) p.friction_scale = field(kw, "friction_scale").cast<double>();
  return p;
}

py::dict to_dict(const ExecutionResult& r) {
  py::dict d;
  d["success"] = r.success;
  d["failure"] = r.failure;
  d["failure_time"] = r.failure_time;
  d["max_slip_distance"] = r.max_slip_distance;
  d["max_slip_angle"] = r.max_slip_angle;
  d["settle_slip_distance"] = r.settle_slip_distance;
  d["settle_slip_angle"] = r.settle_slip_angle;
  d["close_slip_distance"] = r.close_slip_distance;
  d["close_slip_angle"] = r.close_slip_angle;
  d["slip_distance_threshold"] = r.slip_distance_threshold;
  d["slip_angle_threshold"] = r.slip_angle_threshold;
  d["slip_trace"] = MatrixXr(r.slip_trace);
  py::dict p;
  p["translation"] = Vec3(r.perturbation.translation);
  p["rotation"] = Vec3(r.perturbation.rotation);
  p["friction_scale"] = r.perturbation.friction_scale;
  d["perturbation"] = p;
  d["friction"] = r.friction;
  d["seed"] = r.seed;
  d["torque_limits"] = VectorX(r.torque_limits);
  d["fingertip_force"] = r.fingertip_force;
  d["object_mass"] = r.object_mass;
  d["internal_step"] = r.internal_step;
  d["sequence_duration"] = r.sequence_duration;
  return d;
}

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

}  // namespace

void bind_execution(py::module_& m) {
  m.def(
      "_execute_grasp",
      [](const HandModel& hand, const PlanningObject& object, const py::object& wrist,
         const py::object& joints, const py::object& disturbances, const py::dict& request,
         const py::object& perturbation) {
        const ExecutionGrasp g = grasp_of(hand, wrist, joints, "wrist");
        const Wrenches w = wrenches_of(disturbances);
        const ExecutionRequest r = make_request(request);
        const Perturbation p = make_perturbation(perturbation);
        ExecutionResult out;
        {
          py::gil_scoped_release release;
          out = execute_grasp(hand, object, g, w, r, p);
        }
        return to_dict(out);
      },
      py::arg("hand"), py::arg("object"), py::arg("wrist"), py::arg("joints"),
      py::arg("disturbances"), py::arg("request"), py::arg("perturbation") = py::none(),
      "Native single execution behind taskwrench.validation.execute_grasp (see there).");

  m.def(
      "_run_trials",
      [](const HandModel& hand, const PlanningObject& object, const py::object& wrists,
         const py::object& joints, const py::object& disturbances, const py::dict& request,
         const py::dict& trials, const py::object& on_progress) {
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
        const ExecutionRequest r = make_request(request);
        const TrialRequest t = make_trials(trials);
        Progress progress;
        const auto results = run_watched(
            [&] { return run_trials(hand, object, grasps, w, r, t, &progress); }, progress,
            on_progress);
        py::list out;
        for (const TrialsResult& tr : results) {
          py::dict d;
          py::list runs;
          for (const ExecutionResult& e : tr.trials) runs.append(to_dict(e));
          d["trials"] = runs;
          d["success_rate"] = tr.success_rate;
          d["seed"] = tr.seed;
          out.append(d);
        }
        return out;
      },
      py::arg("hand"), py::arg("object"), py::arg("wrists"), py::arg("joints"),
      py::arg("disturbances"), py::arg("request"), py::arg("trials"),
      py::arg("on_progress") = py::none(),
      "Native seeded trials behind taskwrench.validation.validate (see there).");

  m.def("_joint_torque_limits", &joint_torque_limits, py::arg("hand"), py::arg("fingertip_force"),
        "Torque limit (N m) of every joint: fingertip_force x the joint's lever to its fingertip.");
}

}  // namespace taskwrench::bindings
