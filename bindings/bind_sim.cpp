// Demonstrations in Bullet (demonstration.hpp): shapes (shape.hpp), tool, environment, coupling,
// recorder.
// Inputs are checked by the core (InvalidArgument -> ValueError naming the argument); the run
// itself goes off the GIL through run_watched (progress callback, Ctrl-C).
#include <taskwrench/demonstration.hpp>

#include "common.hpp"
#include "watch.hpp"

namespace taskwrench::bindings {

namespace {
using TriangleIndices = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

// One orientation from Python: a (4,) (w, x, y, z) array or a scipy Rotation, checked and
// converted by the package's one quaternion helper (taskwrench._quaternion.as_wxyz).
Eigen::Quaterniond quat_arg(const py::handle& obj, const char* name) {
  static const py::handle as_wxyz =
      py::module_::import("taskwrench._quaternion").attr("as_wxyz").cast<py::object>().release();
  const VectorX q = vector_of(as_wxyz(obj, name, py::arg("series") = false), name, 4, false);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

VectorX wxyz_of(const Eigen::Quaterniond& q) {
  VectorX out(4);
  out << q.w(), q.x(), q.y(), q.z();
  return out;
}
Vec3 vec3_arg(const py::handle& obj, const char* name) { return vector_of(obj, name, 3, false); }

}  // namespace

void bind_sim(py::module_& m) {
  py::enum_<ShapeType>(m, "ShapeType", "The type of a Shape.")
      .value("Box", ShapeType::Box)
      .value("Sphere", ShapeType::Sphere)
      .value("Cylinder", ShapeType::Cylinder)
      .value("Capsule", ShapeType::Capsule)
      .value("ConvexHull", ShapeType::ConvexHull)
      .value("Plane", ShapeType::Plane)
      .value("TriangleMesh", ShapeType::TriangleMesh);

  py::class_<Shape>(m, "Shape", R"doc(
One geometric shape in its own frame (read-only here; ShapePart's factories build them).

Attributes
----------
type : ShapeType
half_sizes : (3,) float, m
    Every entry a half size: box (hx, hy, hz) half extents; sphere (r, 0, 0); cylinder (r, h, 0)
    along z from -h to h; capsule (r, h, 0), cap centres at z = -h and h. Unused otherwise.
points : (n, 3) float, m
    Convex hull points, or a triangle mesh's vertices.
triangles : (T, 3) int
    A triangle mesh's vertex indices.)doc")
      .def_readonly("type", &Shape::type, "ShapeType: the geometry.")
      .def_readonly("half_sizes", &Shape::half_sizes,
                    "(3,) float, m: half sizes (see the class); unused by hulls, planes and "
                    "meshes.")
      .def_readonly("points", &Shape::points,
                    "(n, 3) float, m: convex hull points or mesh vertices ((0, 3) otherwise).")
      .def_readonly("triangles", &Shape::triangles,
                    "(T, 3) int: a triangle mesh's vertex indices ((0, 3) otherwise).")
      .def("__repr__", [](const Shape& s) {
        return std::string("<Shape ") + shape_type_name(s.type) + ">";
      });

  py::class_<ShapePart>(m, "ShapePart", R"doc(
One convex part of a tool (object frame) or one static part of the environment (world frame):
a ``shape`` (Shape) placed by ``position`` (m) and ``orientation``, a unit quaternion (w, x, y, z)
given as a (4,) array or a scipy Rotation (read back as the (4,) (w, x, y, z) array). Build with
the static factories.
Environment parts also carry ``friction``, ``contact_stiffness`` (N/m, 0 = rigid) and
``contact_damping`` (N s/m). ``margin`` (m) is Bullet's collision margin (hulls grow by it).)doc")
      .def_static(
          "box",
          [](const py::object& half, const py::object& position, const py::object& orientation) {
            return ShapePart::box(vec3_arg(half, "half_extents"), vec3_arg(position, "position"),
                                  quat_arg(orientation, "orientation"));
          },
          py::arg("half_extents"), py::arg("position") = py::make_tuple(0.0, 0.0, 0.0),
          py::arg("orientation") = py::make_tuple(1.0, 0.0, 0.0, 0.0),
          "A box of half extents (3,) m; orientation (4,) (w, x, y, z) or a scipy Rotation.")
      .def_static(
          "sphere",
          [](double radius, const py::object& position) {
            return ShapePart::sphere(radius, vec3_arg(position, "position"));
          },
          py::arg("radius"), py::arg("position") = py::make_tuple(0.0, 0.0, 0.0))
      .def_static(
          "cylinder",
          [](double radius, double half_length, const py::object& position,
             const py::object& orientation) {
            return ShapePart::cylinder(radius, half_length, vec3_arg(position, "position"),
                                       quat_arg(orientation, "orientation"));
          },
          py::arg("radius"), py::arg("half_length"),
          py::arg("position") = py::make_tuple(0.0, 0.0, 0.0),
          py::arg("orientation") = py::make_tuple(1.0, 0.0, 0.0, 0.0),
          "A cylinder along the part's z axis, from -half_length to half_length (m); orientation "
          "(4,) (w, x, y, z) or a scipy Rotation.")
      .def_static(
          "convex_hull",
          [](const py::object& points) {
            DoubleArray a = as_array(points, "points");
            return ShapePart::convex_hull(rows_of<3>(a, "points", "n"));
          },
          py::arg("points"), "The convex hull of (n >= 4, 3) points, m.")
      .def_static(
          "plane",
          [](const py::object& normal, const py::object& point) {
            return ShapePart::plane(vec3_arg(normal, "normal"), vec3_arg(point, "point"));
          },
          py::arg("normal"), py::arg("point") = py::make_tuple(0.0, 0.0, 0.0),
          "The plane through point with outward normal (solid behind it). Environment only.")
      .def_static(
          "triangle_mesh",
          [](const py::object& vertices, const py::object& triangles) {
            DoubleArray v = as_array(vertices, "vertices");
            auto tri = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(
                triangles);
            if (!tri || tri.ndim() != 2 || tri.shape(1) != 3)
              throw py::value_error("triangles: expected an (n, 3) integer array");
            Eigen::Map<const TriangleIndices> t(tri.data(), tri.shape(0), 3);
            return ShapePart::triangle_mesh(rows_of<3>(v, "vertices", "n"), t);
          },
          py::arg("vertices"), py::arg("triangles"),
          "A static triangle mesh (BVH). Environment only.")
      .def_readonly("shape", &ShapePart::shape, "Shape: the geometry, in the part's frame.")
      .def_readwrite("position", &ShapePart::position,
                     "(3,) float, m: the part's origin in its owner's frame.")
      .def_property(
          "orientation", [](const ShapePart& p) { return wxyz_of(p.orientation); },
          [](ShapePart& p, const py::object& q) { p.orientation = quat_arg(q, "orientation"); },
          "(4,) float: unit quaternion (w, x, y, z), the part's axes in its owner's frame; set "
          "from a (4,) (w, x, y, z) array or a scipy Rotation")
      .def_readwrite("margin", &ShapePart::margin,
                     "float, m: Bullet's collision margin (convex shapes grow by it).")
      .def_readwrite("friction", &ShapePart::friction,
                     "float: Coulomb coefficient of an environment part (Bullet multiplies the "
                     "two bodies' values).")
      .def_readwrite("contact_stiffness", &ShapePart::contact_stiffness,
                     "float, N/m: stiffness of a soft environment surface (0: rigid).")
      .def_readwrite("contact_damping", &ShapePart::contact_damping,
                     "float, N s/m: damping of a soft environment surface.")
      .def("__repr__", [](const ShapePart& p) {
        return std::string("<ShapePart ") + shape_type_name(p.shape.type) + ">";
      });

  py::class_<ToolModel>(m, "ToolModel", R"doc(
The tool: convex parts and mass properties in the OBJECT frame (the TWC's frame).

Parameters
----------
parts : list of ShapePart (box, sphere, cylinder, convex_hull)
mass : float, kg
center_of_mass : (3,) float, m
inertia : (3, 3) float, kg m^2 about the COM, object axes (symmetric positive definite)
friction : float, Coulomb coefficient (Bullet multiplies it with the surface's))doc")
      .def(py::init([](std::vector<ShapePart> parts, double mass, const py::object& com,
                       const Eigen::Matrix3d& inertia, double friction) {
             ToolModel t;
             t.parts = std::move(parts);
             t.mass = mass;
             t.center_of_mass = vec3_arg(com, "center_of_mass");
             t.inertia = inertia;
             t.friction = friction;
             return t;
           }),
           py::arg("parts"), py::arg("mass"), py::arg("center_of_mass"), py::arg("inertia"),
           py::arg("friction") = 0.5)
      .def_readwrite("parts", &ToolModel::parts, "list of ShapePart: convex parts, object frame.")
      .def_readwrite("mass", &ToolModel::mass, "float, kg.")
      .def_readwrite("center_of_mass", &ToolModel::center_of_mass, "(3,) float, m, object frame.")
      .def_readwrite("inertia", &ToolModel::inertia,
                     "(3, 3) float, kg m^2: about the COM, object axes.")
      .def_readwrite("friction", &ToolModel::friction, "float: the tool's Coulomb coefficient.");

  py::class_<Environment>(m, "Environment", "The static world: parts (world frame) and gravity.")
      .def(py::init([](std::vector<ShapePart> parts, const py::object& gravity) {
             Environment e;
             e.parts = std::move(parts);
             e.gravity = vec3_arg(gravity, "gravity");
             return e;
           }),
           py::arg("parts") = std::vector<ShapePart>{},
           py::arg("gravity") = py::make_tuple(0.0, 0.0, -9.80665))
      .def_readwrite("parts", &Environment::parts, "list of ShapePart: static parts, world frame.")
      .def_readwrite("gravity", &Environment::gravity, "(3,) float, m/s^2, world frame.");

  py::class_<Coupling>(m, "Coupling", R"doc(
The 6-DOF virtual spring-damper between the operator's pose and the tool:
f = Kp (p_op - p) + Kd (v_op - v) at the COM (world), tau = R [Kr e + Dr (w_op - w)] with
object-frame 3x3 gains and e the rotation vector of R_op R^T (in object axes).)doc")
      .def(py::init([](double kp, double kd, const Eigen::Matrix3d& kr, const Eigen::Matrix3d& dr) {
             Coupling c;
             c.linear_stiffness = kp;
             c.linear_damping = kd;
             c.angular_stiffness = kr;
             c.angular_damping = dr;
             return c;
           }),
           py::arg("linear_stiffness") = 0.0, py::arg("linear_damping") = 0.0,
           py::arg("angular_stiffness") = Eigen::Matrix3d::Zero().eval(),
           py::arg("angular_damping") = Eigen::Matrix3d::Zero().eval())
      .def_static("for_tool", &Coupling::for_tool, py::arg("tool"), py::arg("linear_stiffness"),
                  py::arg("angular_frequency") = 60.0, py::arg("damping_ratio") = 1.0,
                  "Kd = 2 zeta sqrt(Kp m), Kr = omega^2 I, Dr = 2 zeta omega I (inertia-scaled, "
                  "so every axis has the same natural frequency).")
      .def_readwrite("linear_stiffness", &Coupling::linear_stiffness, "float, N/m: Kp.")
      .def_readwrite("linear_damping", &Coupling::linear_damping, "float, N s/m: Kd.")
      .def_readwrite("angular_stiffness", &Coupling::angular_stiffness,
                     "(3, 3) float, N m/rad: Kr, object axes.")
      .def_readwrite("angular_damping", &Coupling::angular_damping,
                     "(3, 3) float, N m s/rad: Dr, object axes.");

  m.def(
      "record_demonstration",
      [](const ToolModel& tool, const Environment& env, const py::object& times,
         const py::object& positions, const py::object& orientations, const Coupling& coupling,
         double sample_rate, double internal_step, int solver_iterations,
         const py::object& on_progress) {
        OperatorTrajectory tr;
        tr.times = vector_of(times, "times", -1, false);
        DoubleArray p = as_array(positions, "positions");
        tr.positions = rows_of<3>(p, "positions", "N");
        DoubleArray q = as_array(orientations, "orientations");
        tr.orientations = rows_of<4>(q, "orientations", "N");
        RecorderOptions o;
        o.sample_rate = sample_rate;
        o.internal_step = internal_step;
        o.solver_iterations = solver_iterations;
        Progress progress;
        DemonstrationRecord r = run_watched(
            [&] { return record_demonstration(tool, env, tr, coupling, o, &progress); }, progress,
            on_progress);
        py::dict out;
        out["times"] = r.times;
        out["contact"] = r.contact;
        out["noncontact"] = r.noncontact;
        out["coupling"] = r.coupling;
        out["positions"] = r.positions;
        out["orientations"] = r.orientations;
        out["contact_points"] = r.contact_points;
        out["internal_step"] = r.internal_step;
        out["sample_rate"] = r.sample_rate;
        return out;
      },
      py::arg("tool"), py::arg("environment"), py::arg("times"), py::arg("positions"),
      py::arg("orientations"), py::arg("coupling"), py::arg("sample_rate") = 100.0,
      py::arg("internal_step") = 1e-3, py::arg("solver_iterations") = 50,
      py::arg("on_progress") = py::none(),
      R"doc(
Runs one demonstration in Bullet and records it (paper sec. 2.2, eq. 7).

Parameters
----------
tool : ToolModel
environment : Environment
times : (N,) float, s, strictly increasing, N >= 2
positions : (N, 3) float, m: the operator's object-frame origin in the world
orientations : (N, 4) float: the operator's object-to-world quaternions (w, x, y, z), unit
coupling : Coupling
sample_rate : float, Hz (100: the paper's rate)
internal_step : float, s (1 ms); 1 / sample_rate must be a whole number of steps
solver_iterations : int
on_progress : callable(int) or None
    Called about every 0.1 s with the number of internal steps done.

Returns
-------
dict
    ``times`` (K,) s; ``contact`` (K, 6) w_c, the environment on the tool; ``noncontact`` (K, 6)
    w_n = [R^T m (g - a), -(I alpha + omega x I omega)] as a disturbance; ``coupling`` (K, 6) the
    hand's wrench (= -(contact + noncontact) by Newton-Euler); all N and N m in the object frame
    about the COM, averaged over each sample window. ``positions`` (K, 3) m and ``orientations``
    (K, 4) (w, x, y, z) of the object frame at the window ends; ``contact_points`` (K,).
)doc");
}

}  // namespace taskwrench::bindings
