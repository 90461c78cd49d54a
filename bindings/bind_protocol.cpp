// The execution protocol (execution_protocol.hpp) for backends written in Python: the backend
// interface as a class Python subclasses (a pybind11 trampoline), the run's setup, the protocol's
// constants and the MuJoCo scene settings. taskwrench.simulators.mujoco_backend is the MuJoCo
// backend; run_protocol calls its methods step by step, so no rule of a run is written in Python.
#include <taskwrench/execution_protocol.hpp>

#include "common.hpp"
#include "request_fields.hpp"

namespace taskwrench::bindings {

// From bind_execution.cpp: the disturbance sequence and the grasp of an execution from Python.
Wrenches wrenches_of(const py::object& obj);
ExecutionGrasp grasp_of(const HandModel& hand, const py::object& wrist, const py::object& joints,
                        const char* name);

namespace {

// The trampoline: each virtual call goes to the Python subclass's method of the same name.
class PyExecutionBackend : public ExecutionBackend {
 public:
  using ExecutionBackend::ExecutionBackend;
  double step_size() const override { PYBIND11_OVERRIDE_PURE(double, ExecutionBackend, step_size, ); }
  VectorX joint_positions() override { PYBIND11_OVERRIDE_PURE(VectorX, ExecutionBackend, joint_positions, ); }
  void command_joints(const VectorX& velocity, const VectorX& lower, const VectorX& upper) override {
    PYBIND11_OVERRIDE_PURE(void, ExecutionBackend, command_joints, velocity, lower, upper);
  }
  void set_object_regime(const ObjectRegime& regime) override {
    PYBIND11_OVERRIDE_PURE(void, ExecutionBackend, set_object_regime, regime);
  }
  void apply_object_wrench(const Vec3& force, const Vec3& torque) override {
    PYBIND11_OVERRIDE_PURE(void, ExecutionBackend, apply_object_wrench, force, torque);
  }
  void step() override { PYBIND11_OVERRIDE_PURE(void, ExecutionBackend, step, ); }
  ObjectPose object_pose() override { PYBIND11_OVERRIDE_PURE(ObjectPose, ExecutionBackend, object_pose, ); }
  PalmOverlap palm_overlap() override { PYBIND11_OVERRIDE_PURE(PalmOverlap, ExecutionBackend, palm_overlap, ); }
  void translate_object(const Vec3& shift) override {
    PYBIND11_OVERRIDE_PURE(void, ExecutionBackend, translate_object, shift);
  }
  std::vector<LinkContact> link_contacts() override {
    PYBIND11_OVERRIDE_PURE(std::vector<LinkContact>, ExecutionBackend, link_contacts, );
  }
  void save_state() override { PYBIND11_OVERRIDE(void, ExecutionBackend, save_state, ); }
  void restore_state() override { PYBIND11_OVERRIDE(void, ExecutionBackend, restore_state, ); }
};

}  // namespace

void bind_protocol(py::module_& m) {
  using fields::integer;
  using fields::real;
  using fields::text;

  // A class of constants rather than a submodule, so that the typing stub stays one file.
  struct ProtocolConstants {};
  py::class_<ProtocolConstants> consts(
      m, "protocol", "The execution protocol's fixed numbers (C++ taskwrench::protocol).");
  consts.attr("STALL_FRACTION") = protocol::kStallFraction;
  consts.attr("STALL_TIME") = protocol::kStallTime;
  consts.attr("HOLD_SERVO_GAIN") = protocol::kHoldServoGain;
  consts.attr("PALM_CLEAR_PASSES") = protocol::kPalmClearPasses;
  consts.attr("MIN_LINK_MASS") = protocol::kMinLinkMass;
  consts.attr("MIN_LINK_INERTIA") = protocol::kMinLinkInertia;
  consts.attr("MIN_LINK_CONTACT_FORCE") = protocol::kMinLinkContactForce;
  py::tuple phases(std::size(protocol::kFailurePhases));
  for (std::size_t i = 0; i < std::size(protocol::kFailurePhases); ++i)
    phases[i] = py::str(protocol::kFailurePhases[i]);
  consts.attr("FAILURE_PHASES") = phases;

  py::class_<ObjectRegime>(m, "ObjectRegime", "What the object does in a phase of the protocol.")
      .def(py::init<>())
      .def_readwrite("held", &ObjectRegime::held, "bool: pinned where it is (static)")
      .def_readwrite("weight", &ObjectRegime::weight, "bool: the world's gravity acts on it")
      .def_readwrite("damping", &ObjectRegime::damping,
                     "float in [0, 1]: fraction of its velocity lost per second");

  py::class_<ObjectPose>(m, "ObjectPose", "The object's COM (m) and orientation in the world.")
      .def(py::init<>())
      .def(py::init([](const py::object& com, const py::object& rotation) {
             ObjectPose p;
             p.com = vector_of(com, "com", 3, false);
             DoubleArray r = as_array(rotation, "rotation");
             if (r.ndim() != 2 || r.shape(0) != 3 || r.shape(1) != 3)
               throw py::value_error("rotation: expected a (3, 3) matrix");
             for (int i = 0; i < 3; ++i)
               for (int j = 0; j < 3; ++j) p.rotation(i, j) = r.at(i, j);
             return p;
           }),
           py::arg("com"), py::arg("rotation"), "From a (3,) COM (m) and a (3, 3) rotation.")
      .def_readwrite("com", &ObjectPose::com, "(3,) float, m, world frame")
      .def_readwrite("rotation", &ObjectPose::rotation, "(3, 3) float: the object axes as columns");

  py::class_<PalmOverlap>(m, "PalmOverlap", "The deepest object-palm overlap and the way out.")
      .def(py::init<>())
      .def(py::init([](double depth, const py::object& direction) {
             PalmOverlap o;
             o.depth = depth;
             o.direction = vector_of(direction, "direction", 3, false);
             return o;
           }),
           py::arg("depth"), py::arg("direction"), "From a depth (m) and a (3,) unit direction.")
      .def_readwrite("depth", &PalmOverlap::depth, "float, m (0: no overlap)")
      .def_readwrite("direction", &PalmOverlap::direction, "(3,) float: the way the object moves out");

  py::class_<LinkContact>(m, "LinkContact", "One hand link touching the object.")
      .def(py::init([](std::string link, double force, int points) {
             return LinkContact{std::move(link), force, points};
           }),
           py::arg("link"), py::arg("force"), py::arg("points"))
      .def_readwrite("link", &LinkContact::link, "str: the link's name")
      .def_readwrite("force", &LinkContact::force, "float, N: summed normal force")
      .def_readwrite("points", &LinkContact::points, "int: contact points");

  py::class_<ClosingState>(m, "ClosingState", "The state when the fingers have closed (phase 1).")
      .def_readonly("links", &ClosingState::links, "list of LinkContact")
      .def_readonly("close_slip_distance", &ClosingState::close_slip_distance, "float, m")
      .def_readonly("close_slip_angle", &ClosingState::close_slip_angle, "float, rad")
      .def_readonly("close_duration", &ClosingState::close_duration, "float, s")
      .def_readonly("ratchet_reopening", &ClosingState::ratchet_reopening,
                    "float, rad (m for prismatic): the most a ratcheted closing joint stood open "
                    "past its ratchet while closing (the worm gear allows none); 0 when backdrivable")
      .def_readonly("weight", &ClosingState::weight, "float, N: object mass x |gravity|");

  py::class_<ExecutionSetup>(m, "ExecutionSetup", R"doc(
What the protocol decides for one run before any physics (C++ taskwrench::ExecutionSetup, made by
:func:`_execution_setup`): a backend builds its scene from it. Per-joint arrays are in the hand's
joint order.
)doc")
      .def_property_readonly("wrist", [](const ExecutionSetup& s) { return Eigen::Matrix4d(s.grasp.wrist.matrix()); },
                             "(4, 4) float: the wrist pose, object frame = world")
      .def_property_readonly("joints", [](const ExecutionSetup& s) { return s.grasp.joints; },
                             "(n_joints,) float: the planned joint values")
      .def_readonly("start_joints", &ExecutionSetup::start_joints, "(n_joints,) float: preopened start")
      .def_readonly("closing_rates", &ExecutionSetup::closing_rates, "(n_joints,) float")
      .def_readonly("torque_limits", &ExecutionSetup::torque_limits, "(n_joints,) float, N m (N)")
      .def_readonly("locked", &ExecutionSetup::locked, "list of bool: locked at the grasp value")
      .def_readonly("range_lower", &ExecutionSetup::range_lower, "(n_joints,) float")
      .def_readonly("range_upper", &ExecutionSetup::range_upper, "(n_joints,) float")
      .def_readonly("friction", &ExecutionSetup::friction, "float: mu as used")
      .def_readonly("object_mass", &ExecutionSetup::object_mass, "float, kg")
      .def_readonly("object_rotation", &ExecutionSetup::object_rotation,
                    "(3, 3) float: the object's start orientation (about its COM)")
      .def_readonly("object_com", &ExecutionSetup::object_com, "(3,) float, m: the start COM")
      .def_readonly("perturbation", &ExecutionSetup::perturbation, "Perturbation");

  py::class_<ExecutionBackend, PyExecutionBackend>(m, "ExecutionBackend", R"doc(
A physics engine behind the execution protocol (C++ taskwrench::ExecutionBackend). Subclass it in
Python and implement every method; :func:`_run_protocol` calls, per step, ``joint_positions()``,
``command_joints(velocity, lower, upper)`` (and ``apply_object_wrench(force, torque)`` in the
disturbance phase), ``step()``, ``object_pose()``; ``set_object_regime(regime)`` at each phase;
``palm_overlap()`` / ``translate_object(shift)`` before the first step; ``link_contacts()`` after
closing (diagnosis only); ``save_state()`` / ``restore_state()`` (one snapshot slot) for the
coverage protocol only (:func:`_run_coverage`; the base class refuses). Call
``super().__init__()`` in ``__init__``.
)doc")
      .def(py::init<>())
      .def("step_size", &ExecutionBackend::step_size, "float, s: the engine's fixed step.")
      .def("joint_positions", &ExecutionBackend::joint_positions, "(n_joints,) float: joint values now.")
      .def("command_joints", &ExecutionBackend::command_joints, py::arg("velocity"), py::arg("lower"),
           py::arg("upper"), "Velocity targets and ranges (n_joints,) for the next step.")
      .def("set_object_regime", &ExecutionBackend::set_object_regime, py::arg("regime"),
           "The object's ObjectRegime from now on.")
      .def("apply_object_wrench", &ExecutionBackend::apply_object_wrench, py::arg("force"),
           py::arg("torque"), "(3,) N at the COM and (3,) N m, world frame, for the next step.")
      .def("step", &ExecutionBackend::step, "One step.")
      .def("object_pose", &ExecutionBackend::object_pose, "ObjectPose now.")
      .def("palm_overlap", &ExecutionBackend::palm_overlap, "PalmOverlap now.")
      .def("translate_object", &ExecutionBackend::translate_object, py::arg("shift"),
           "Move the object rigidly by (3,) m, world frame.")
      .def("link_contacts", &ExecutionBackend::link_contacts, "list of LinkContact now.")
      .def("save_state", &ExecutionBackend::save_state,
           "Keep the whole dynamic state now in the one snapshot slot (the coverage protocol).")
      .def("restore_state", &ExecutionBackend::restore_state,
           "Return to the snapshot: runs from it repeat bit for bit.");

  py::class_<MujocoSettings> ms(m, "MujocoSettings", R"doc(
The MuJoCo scene's own settings (C++ taskwrench::MujocoSettings; the protocol's are
ExecutionRequest's). Every default is the C++ default; :meth:`validate` is the one check.
taskwrench.simulators.mujoco_scene says why each value.
)doc");
  ms.def(py::init<>())
      .def(py::init<const MujocoSettings&>(), py::arg("other"), "A copy.")
      .def("validate", &MujocoSettings::validate, "ValueError naming the first bad field.");
  fields::property(ms, "internal_step", &MujocoSettings::internal_step, real,
                   "float > 0, s, default 1e-3: MuJoCo's fixed step (implicitfast).");
  fields::property(ms, "condim", &MujocoSettings::condim, integer,
                   "int, 3 (default, sliding friction) or 4 (and torsional).");
  fields::property(ms, "torsional", &MujocoSettings::torsional, real,
                   "float > 0, m, default 0.005: torsional friction = this x mu (condim 4).");
  fields::property(ms, "impratio", &MujocoSettings::impratio, real,
                   "float > 0, default 10: frictional / normal impedance of elliptic cones.");
  fields::property(ms, "solref_time", &MujocoSettings::solref_time, real,
                   "float > 0, s, default 0.004: contact time constant.");
  fields::property(ms, "solver_iterations", &MujocoSettings::solver_iterations, integer,
                   "int >= 1, default 100: Newton iterations.");
  fields::property(ms, "noslip_iterations", &MujocoSettings::noslip_iterations, integer,
                   "int >= 0, default 10: noslip passes.");
  fields::property(ms, "armature", &MujocoSettings::armature, real,
                   "float > 0, kg m^2, default 1e-3: reflected motor inertia per hand joint.");
  fields::property(ms, "object_collision", &MujocoSettings::object_collision, text,
                   "str, 'hull' (default) or 'coacd': the object's collision geometry.");
  fields::property(ms, "coacd_threshold", &MujocoSettings::coacd_threshold, real,
                   "float in (0, 1], default 0.05: CoACD's concavity threshold.");

  m.def(
      "_execution_object_mass",
      [](const PlanningObject& object, double density) {
        ExecutionRequest r;
        r.object_density = density;
        r.validate();
        return execution_object_mass(object, r);
      },
      py::arg("object"), py::arg("object_density") = 0.0,
      "kg: the object's mass in a run (density x volume, or its own mass for density 0).");
  m.def("_closing_rates", &closing_rates, py::arg("hand"),
        "(n_joints,) float: the closing rate of every joint (0: holding or fixed).");
  m.def(
      "_execution_setup",
      [](const HandModel& hand, const PlanningObject& object, const py::object& wrist,
         const py::object& joints, const ExecutionRequest& request, const Perturbation& perturbation) {
        const ExecutionGrasp g = grasp_of(hand, wrist, joints, "wrist");
        return execution_setup(hand, object, g, request, perturbation);
      },
      py::arg("hand"), py::arg("object"), py::arg("wrist"), py::arg("joints"), py::arg("request"),
      py::arg("perturbation") = Perturbation(),
      "The protocol's setup of one run (checks every input; ValueError naming it).");
  // The GIL stays held: every step calls back into the Python backend (whose engine may release
  // it, as mujoco.mj_step does).
  m.def(
      "_run_protocol",
      [](ExecutionBackend& backend, const HandModel& hand, const ExecutionSetup& setup,
         const py::object& disturbances, const ExecutionRequest& request) {
        const Wrenches w = wrenches_of(disturbances);
        return run_protocol(backend, hand, setup, w, request);
      },
      py::arg("backend"), py::arg("hand"), py::arg("setup"), py::arg("disturbances"),
      py::arg("request"), "One run of the protocol on a backend: ExecutionResult.");
  m.def(
      "_run_closing",
      [](ExecutionBackend& backend, const HandModel& hand, const ExecutionSetup& setup,
         const ExecutionRequest& request) { return run_closing(backend, hand, setup, request); },
      py::arg("backend"), py::arg("hand"), py::arg("setup"), py::arg("request"),
      "Phase 1 of the protocol on a backend, then its link contacts: ClosingState.");
  m.def(
      "_closing_state",
      [](const HandModel& hand, const PlanningObject& object, const py::object& wrist,
         const py::object& joints, const ExecutionRequest& request, const Perturbation& perturbation) {
        const ExecutionGrasp g = grasp_of(hand, wrist, joints, "wrist");
        py::gil_scoped_release release;
        return closing_state(hand, object, g, request, perturbation);
      },
      py::arg("hand"), py::arg("object"), py::arg("wrist"), py::arg("joints"), py::arg("request"),
      py::arg("perturbation") = Perturbation(),
      "Phase 1 in Bullet, then the links touching the object: ClosingState.");
  m.def(
      "_trial_perturbations",
      [](const TrialRequest& request) { return trial_perturbations(request); }, py::arg("trials"),
      "[(Perturbation, trial seed)] of every trial: the one seeded draw both simulators use.");
}

}  // namespace taskwrench::bindings
