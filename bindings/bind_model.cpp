// Objects and hands: meshes (assimp), mass properties, thumb regions, URDF hand models and FK.
#include <taskwrench/hand_model.hpp>
#include <taskwrench/mass_properties.hpp>
#include <taskwrench/mesh.hpp>
#include <taskwrench/preshapes.hpp>
#include <taskwrench/thumb_regions.hpp>

#include "common.hpp"

namespace taskwrench::bindings {

namespace {

py::array_t<double> poses_array(const std::vector<Eigen::Isometry3d>& poses) {
  py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t(4), py::ssize_t(4)});
  auto a = out.mutable_unchecked<3>();
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) a(static_cast<py::ssize_t>(i), r, c) = poses[i].matrix()(r, c);
  return out;
}

Eigen::Isometry3d pose_of(const py::object& obj, const char* name) {
  if (obj.is_none()) return Eigen::Isometry3d::Identity();
  DoubleArray a = as_array(obj, name);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error(std::string(name) + ": expected a 4 x 4 homogeneous transform");
  Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data());
  Eigen::Isometry3d pose;
  pose.matrix() = m;
  return pose;
}

// A hand description's shape type, by the names of shape_type_name.
ShapeType hand_shape_type(const std::string& type, const std::string& link) {
  for (ShapeType t : {ShapeType::Box, ShapeType::Sphere, ShapeType::Cylinder, ShapeType::Capsule,
                      ShapeType::ConvexHull})
    if (type == shape_type_name(t)) return t;
  throw py::value_error("description: link \"" + link + "\": expected shape type box, sphere, "
                        "cylinder, capsule or convex_hull, got \"" + type + "\"");
}

}  // namespace

Eigen::Isometry3d pose_from_python(const py::object& obj, const char* name) { return pose_of(obj, name); }
py::array_t<double> poses_to_python(const std::vector<Eigen::Isometry3d>& poses) {
  return poses_array(poses);
}

void bind_model(py::module_& m) {
  py::class_<TriangleMesh>(m, "TriangleMesh", R"doc(
A triangle mesh in metres (object frame), with optional per-vertex RGB colours.

Attributes
----------
vertices : (V, 3) float, metres
triangles : (T, 3) int, counter-clockwise seen from outside
colors : (V, 3) uint8 or (0, 3)
source : str, the file it came from
)doc")
      .def(py::init([](const py::object& vertices, const py::object& triangles,
                       const py::object& colors) {
             DoubleArray v = as_array(vertices, "vertices");
             auto vm = rows_of<3>(v, "vertices", "V");
             py::array_t<int, py::array::c_style | py::array::forcecast> t =
                 py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(triangles);
             if (!t || t.ndim() != 2 || t.shape(1) != 3)
               throw py::value_error("triangles: expected an integer array of shape (T, 3)");
             Triangles tm = Eigen::Map<const Triangles>(t.data(), t.shape(0), 3);
             Colors cm(0, 3);
             if (!colors.is_none()) {
               auto c = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(colors);
               if (!c || c.ndim() != 2 || c.shape(1) != 3)
                 throw py::value_error("colors: expected a uint8 array of shape (V, 3)");
               cm = Eigen::Map<const Colors>(c.data(), c.shape(0), 3);
             }
             return TriangleMesh::make(vm, tm, cm);
           }),
           py::arg("vertices"), py::arg("triangles"), py::arg("colors") = py::none())
      .def_property_readonly("vertices", [](py::object self) {
        return view_of(self.cast<TriangleMesh&>().vertices, self);
      }, "(V, 3) float, metres: the vertices (a view on the mesh's own array, no copy).")
      .def_property_readonly(
          "triangles", [](const TriangleMesh& t) { return Triangles(t.triangles); },
          "(T, 3) int: vertex indices of each triangle, counter-clockwise seen from outside (a copy).")
      .def_property_readonly(
          "colors", [](const TriangleMesh& t) { return Colors(t.colors); },
          "(V, 3) uint8: RGB per vertex, or (0, 3) when the file has none (a copy).")
      .def_readonly("source", &TriangleMesh::source,
                    "str: the file the mesh was loaded from ('' when built in memory).")
      .def("__repr__", [](const TriangleMesh& t) {
        return "<taskwrench.TriangleMesh V=" + std::to_string(t.vertices.rows()) +
               " T=" + std::to_string(t.triangles.rows()) + ">";
      });

  m.def(
      "load_mesh",
      [](const std::string& path, const std::string& unit) {
        const LengthUnit u = parse_length_unit(unit);
        py::gil_scoped_release release;
        return load_mesh(path, u);
      },
      py::arg("path"), py::arg("unit") = "m", R"doc(
Load a PLY, OBJ, STL, DAE or glTF mesh (assimp) into one triangle mesh in metres.

Parameters
----------
path : str
unit : {"m", "cm", "mm"}, default "m"
    The file's length unit; vertices are scaled to metres.

Raises
------
ValueError
    The file is missing, does not parse, or holds no triangle (the message names it).
)doc");
  m.def(
      "save_mesh",
      [](const TriangleMesh& mesh, const std::string& path, bool ascii, bool single_precision,
         int significant_digits, const std::vector<std::string>& comments) {
        MeshSaveOptions options;
        options.ascii = ascii;
        options.single_precision = single_precision;
        options.significant_digits = significant_digits;
        options.comments = comments;
        save_mesh(mesh, path, options);
      },
      py::arg("mesh"), py::arg("path"), py::kw_only(), py::arg("ascii") = false,
      py::arg("single_precision") = false, py::arg("significant_digits") = 0,
      py::arg("comments") = std::vector<std::string>(),
      R"doc(Write a mesh, atomically (a temporary file in the same folder, then a rename).

The format follows the extension: PLY by our own writer (vertex colours kept), OBJ, STL, DAE,
glTF and GLB through assimp (geometry only). Coordinates are in metres.

Parameters
----------
mesh : TriangleMesh
path : str
ascii : bool, default False
    PLY only: ASCII text instead of binary little-endian doubles.
single_precision : bool, default False
    ASCII PLY only: declare the coordinates ``float`` (readers take them as float32).
significant_digits : int, default 0
    ASCII PLY only: significant digits per coordinate (C's ``%.*g``), 1 to 17; 0 writes enough
    to read the declared type back exactly (17 for double, 9 for float).
comments : list of str, default []
    PLY only: extra header comment lines (one line each).

Raises
------
ValueError
    An unknown extension, an option the format does not take, or a write failure (the message
    names the file or the option).
)doc");

  py::class_<MassProperties>(m, "MassProperties", "Mass properties of the solid a mesh bounds.")
      .def_readonly("volume", &MassProperties::volume, "m^3")
      .def_readonly("density", &MassProperties::density, "kg/m^3")
      .def_readonly("mass", &MassProperties::mass, "kg")
      .def_property_readonly("center_of_mass", [](const MassProperties& p) { return Vec3(p.center_of_mass); },
                             "(3,) m, mesh frame")
      .def_property_readonly("inertia", [](const MassProperties& p) { return Eigen::Matrix3d(p.inertia); },
                             "(3, 3) kg m^2 about the COM")
      .def_readonly("max_radius", &MassProperties::max_radius,
                    "largest COM-to-surface distance, m (the default torque scale)")
      .def_readonly("watertight", &MassProperties::watertight,
                    "bool: every edge shared by exactly two consistently wound triangles.")
      .def_readonly("warning", &MassProperties::warning,
                    "empty for a closed solid; otherwise why and which fallback was used");
  m.def("mass_properties", &mass_properties, py::arg("mesh"), py::arg("density") = 1000.0,
        "Volume, mass, COM, inertia and largest radius of a mesh's solid at `density` kg/m^3.");

  py::class_<ThumbRegion>(m, "ThumbRegion", "Painted vertices where the thumb may go, and its directions.")
      .def_readonly("name", &ThumbRegion::name, "str: the region's name in the sidecar.")
      .def_property_readonly(
          "color",
          [](const ThumbRegion& r) { return py::make_tuple(r.color[0], r.color[1], r.color[2]); },
          "(r, g, b) ints 0-255: the vertex colour that marks the region.")
      .def_property_readonly("directions", [](const ThumbRegion& r) { return Points(r.directions); },
                             "(k, 3) unit thumb directions, object frame")
      .def_readonly("vertices", &ThumbRegion::vertices, "indices of the region's vertices");
  py::class_<ThumbRegions>(m, "ThumbRegions", "Thumb regions of an object (paper Fig. 8).")
      .def_readonly("regions", &ThumbRegions::regions, "list of ThumbRegion.")
      .def_readonly("painted", &ThumbRegions::painted,
                    "bool: False when nothing was painted or matched: then ``regions`` is one "
                    "region 'all' with every vertex and the six axis directions.")
      .def_readonly("warning", &ThumbRegions::warning,
                    "str: empty when the regions were painted and matched, else why not.");
  m.def(
      "load_thumb_regions",
      [](const TriangleMesh& mesh, const py::object& sidecar) {
        return load_thumb_regions(mesh, sidecar.is_none() ? std::string() : sidecar.cast<std::string>());
      },
      py::arg("mesh"), py::arg("sidecar") = py::none(), R"doc(
Match a thumb-region sidecar (JSON: colour -> thumb directions) against the mesh's vertex colours.
No sidecar: every vertex allowed along the six axes, with a warning in ``.warning``.
)doc");

  py::class_<HandModel, std::shared_ptr<HandModel>>(m, "HandModel", R"doc(
A robot hand from a URDF and its sidecar (thumb chain, fingers, grasp types, synergies, clutch).
)doc")
      .def_readonly("name", &HandModel::name, "str: the hand's name (the URDF's robot name).")
      .def_readonly("urdf_path", &HandModel::urdf_path, "str: the URDF it was loaded from.")
      .def_readonly("sidecar_path", &HandModel::sidecar_path,
                    "str: the sidecar it was loaded from ('' when none).")
      .def_property_readonly("n_dofs", &HandModel::n_dofs,
                             "int: actuated joints, the length of a joint vector q.")
      .def_property_readonly("dof_names", [](const HandModel& h) {
        std::vector<std::string> names;
        for (int j : h.dof_joints) names.push_back(h.joints[static_cast<std::size_t>(j)].name);
        return names;
      }, "names of the actuated joints, in the order of q")
      .def_property_readonly("joint_names", [](const HandModel& h) {
        std::vector<std::string> names;
        for (const Joint& j : h.joints) names.push_back(j.name);
        return names;
      }, "list of str: every joint of the URDF (fixed and mimic ones too), in model order")
      .def_property_readonly("link_names", [](const HandModel& h) {
        std::vector<std::string> names;
        for (const Link& l : h.links) names.push_back(l.name);
        return names;
      }, "list of str: every link, in model order (contact_links index into it)")
      .def_property_readonly("lower_limits", &HandModel::lower_limits, "(n_dofs,) rad or m")
      .def_property_readonly("upper_limits", &HandModel::upper_limits, "(n_dofs,) rad or m")
      .def_property_readonly("palm_link", [](const HandModel& h) -> py::object {
        if (h.palm_link < 0) return py::none();
        return py::str(h.links[static_cast<std::size_t>(h.palm_link)].name);
      }, "the palm link's name (None for a kinematics-only model)")
      .def_property_readonly("thumb_tip_link", [](const HandModel& h) -> py::object {
        if (h.thumb.tip_link < 0) return py::none();
        return py::str(h.links[static_cast<std::size_t>(h.thumb.tip_link)].name);
      }, "the thumb's tip link (None for a kinematics-only model)")
      .def_property_readonly("thumb_contact_point", [](const HandModel& h) { return Vec3(h.thumb.contact_point); },
                             "(3,) m, the pad point in the thumb tip link frame")
      .def_property_readonly("thumb_contact_normal", [](const HandModel& h) { return Vec3(h.thumb.contact_normal); },
                             "(3,) unit, out of the pad, thumb tip link frame")
      .def_property_readonly("thumb_pointing", [](const HandModel& h) { return Vec3(h.thumb.pointing); },
                             "(3,) unit, where the thumb points, thumb tip link frame")
      .def_property_readonly("thumb_contact_frame", [](const HandModel& h) {
        return Eigen::Matrix4d(thumb_contact_frame(h).matrix());
      }, "(4, 4) the pad frame in the tip link: x out of the pad, z along pointing")
      .def_property_readonly("joints", [](const HandModel& h) {
        py::list out;
        for (const Joint& j : h.joints) {
          py::dict d;
          d["name"] = j.name;
          d["type"] = j.type == JointType::Revolute     ? "revolute"
                      : j.type == JointType::Continuous ? "continuous"
                      : j.type == JointType::Prismatic  ? "prismatic"
                                                        : "fixed";
          d["parent_link"] = j.parent_link;
          d["child_link"] = j.child_link;
          d["origin"] = Eigen::Matrix4d(j.origin.matrix());
          d["axis"] = Vec3(j.axis);
          d["lower"] = j.lower;
          d["upper"] = j.upper;
          d["dof"] = j.dof;
          d["mimic"] = j.mimic_joint >= 0 ? py::object(py::str(h.joints[static_cast<std::size_t>(j.mimic_joint)].name))
                                          : py::object(py::none());
          d["multiplier"] = j.multiplier;
          d["offset"] = j.offset;
          out.append(d);
        }
        return out;
      }, "every joint: name, type, parent_link and child_link (indices into link_names), origin "
         "4x4, axis, lower, upper, dof (-1 if none), mimic (the actuated leader or None), "
         "multiplier, offset")
      .def_property_readonly("thumb_dofs", [](const HandModel& h) { return thumb_dofs(h); },
                             "indices of the actuated DOFs on the thumb chain, palm first")
      .def_property_readonly("fingers", [](const HandModel& h) {
        py::list out;
        for (const Finger& f : h.fingers) {
          py::dict d;
          d["name"] = f.name;
          d["tip_link"] = h.links[static_cast<std::size_t>(f.tip_link)].name;
          d["closing"] = f.closing;
          out.append(d);
        }
        return out;
      }, "list of dicts: name, tip_link, closing rate per DOF")
      .def_property_readonly("grasp_types", [](const HandModel& h) {
        std::vector<std::string> names;
        for (const GraspType& g : h.grasp_types) names.push_back(g.name);
        return names;
      }, "list of str: the grasp types of the sidecar (preshape families)")
      .def_property_readonly("synergy_basis", [](const HandModel& h) { return MatrixXr(h.synergies.basis); },
                             "(k, n_dofs) synergy rows (0 rows without synergies)")
      .def_property_readonly(
          "synergy_mean", [](const HandModel& h) { return VectorX(h.synergies.mean); },
          "(n_dofs,) rad or m: the synergy origin, q = mean + basis^T c (empty without synergies)")
      .def_property_readonly("collision_shapes", [](const HandModel& h) {
        py::list out;
        for (std::size_t l = 0; l < h.links.size(); ++l)
          for (const LinkCollision& c : h.links[l].collisions) {
            py::dict d;
            d["link"] = h.links[l].name;
            d["link_index"] = static_cast<int>(l);
            d["type"] = shape_type_name(c.shape.type);
            d["half_sizes"] = Vec3(c.shape.half_sizes);
            d["origin"] = Eigen::Matrix4d(c.origin.matrix());
            d["points"] = Points(c.shape.points);
            d["hull_deviation"] = c.hull_deviation;
            out.append(d);
          }
        return out;
      }, "every collision shape: link, link_index, type (box, sphere, cylinder, capsule, convex_hull), "
         "half_sizes (3,) m (box half extents; sphere (r, 0, 0); cylinder and capsule (r, half length, 0) "
         "along z), origin 4x4, points (n, 3) m, hull_deviation (m)")
      .def("dof_index", &HandModel::dof_index, py::arg("joint"))
      .def("joint_positions", [](const HandModel& h, const py::object& q) {
        return joint_positions(h, vector_of(q, "q", h.n_dofs(), false));
      }, py::arg("q"), "Every joint's value for actuated values q (mimic joints follow).")
      .def("clamp", [](const HandModel& h, const py::object& q) {
        return clamp_to_limits(h, vector_of(q, "q", h.n_dofs(), false));
      }, py::arg("q"), "q clamped into the joint limits.")
      .def("link_poses", [](const HandModel& h, const py::object& q, const py::object& root) {
        return poses_array(link_poses(h, vector_of(q, "q", h.n_dofs(), false), pose_of(root, "root")));
      }, py::arg("q"), py::arg("root") = py::none(),
         "World poses of every link, (n_links, 4, 4), for actuated values q and the root pose.")
      .def("link_poses_from_joints", [](const HandModel& h, const py::object& joints, const py::object& root) {
        return poses_array(link_poses_from_joints(
            h, vector_of(joints, "joints", static_cast<py::ssize_t>(h.joints.size()), false), pose_of(root, "root")));
      }, py::arg("joints"), py::arg("root") = py::none(),
         "The same from the values of every joint (as planned grasps report them).")
      .def("synergy_posture", [](const HandModel& h, const py::object& c) {
        return synergy_posture(h, vector_of(c, "coefficients", -1, false));
      }, py::arg("coefficients"), "Posture from synergy coefficients, clamped to the limits.")
      .def("__repr__", [](const HandModel& h) {
        return "<taskwrench.HandModel '" + h.name + "' dofs=" + std::to_string(h.n_dofs()) + ">";
      });
  m.def(
      "load_hand",
      [](const std::string& urdf, const py::object& sidecar, const std::vector<std::string>& packages,
         bool kinematics_only, int max_hull_vertices, double hull_tolerance) {
        const HullOptions hulls{max_hull_vertices, hull_tolerance};
        if (kinematics_only) {
          if (!sidecar.is_none())
            throw py::value_error("sidecar: expected None with kinematics_only=True, got a path");
          return std::make_shared<HandModel>(build_hand(parse_urdf(urdf, packages), "", hulls));
        }
        return std::make_shared<HandModel>(load_hand(
            urdf, sidecar.is_none() ? std::string() : sidecar.cast<std::string>(), packages, hulls));
      },
      py::arg("urdf"), py::arg("sidecar") = py::none(), py::arg("package_dirs") = std::vector<std::string>(),
      py::arg("kinematics_only") = false, py::arg("max_hull_vertices") = HullOptions{}.max_vertices,
      py::arg("hull_tolerance") = HullOptions{}.tolerance,
      R"doc(
Load a hand from a URDF and its sidecar (default ``<urdf stem>.hand.json`` beside it).

Parameters
----------
urdf : str
sidecar : str, optional
package_dirs : list of str
    Where ``package://`` mesh URIs are searched.
kinematics_only : bool, default False
    Read the URDF alone (no sidecar: no palm, thumb or fingers), for drafting a sidecar.
max_hull_vertices : int >= 4, default 48
hull_tolerance : float, m, default 0.5e-3
    Mesh collision shapes become their convex hull reduced to at most ``max_hull_vertices``
    vertices, stopping once every hull vertex is within ``hull_tolerance``.

Raises
------
ValueError
    A URDF or sidecar that does not parse, a missing link, a broken mimic or coupling, no thumb
    chain (the message names the file).
)doc");
  m.def(
      "build_hand",
      [](const py::dict& d, const py::object& sidecar, int max_hull_vertices, double hull_tolerance) {
        HandDescription desc;
        auto str = [&](const py::handle& obj, const char* key) {
          if (!obj.contains(key)) throw py::value_error(std::string("description: expected a \"") + key + "\" entry");
          return obj[key].cast<std::string>();
        };
        auto pose = [&](const py::handle& obj, const char* name) {
          return pose_of(obj.contains("origin") ? py::reinterpret_borrow<py::object>(obj["origin"]) : py::none(), name);
        };
        desc.name = str(d, "name");
        desc.source = str(d, "source");
        for (const py::handle& l : d["links"].cast<py::list>()) {
          Link link;
          link.name = str(l, "name");
          for (const py::handle& sh : l["shapes"].cast<py::list>()) {
            LinkCollision collision;
            collision.origin = pose(sh, "shape origin");
            Shape& shape = collision.shape;
            shape.type = hand_shape_type(str(sh, "type"), link.name);
            if (shape.type == ShapeType::ConvexHull) {
              DoubleArray pts = as_array(sh["points"], "points");
              shape.points = rows_of<3>(pts, "points", "n");
            } else {
              shape.half_sizes = vector_of(sh["half_sizes"], "half_sizes", 3, false);
            }
            link.collisions.push_back(std::move(collision));
          }
          desc.links.push_back(std::move(link));
        }
        for (const py::handle& jd : d["joints"].cast<py::list>()) {
          Joint joint;
          joint.name = str(jd, "name");
          const std::string type = str(jd, "type");
          if (type == "revolute") joint.type = JointType::Revolute;
          else if (type == "continuous") joint.type = JointType::Continuous;
          else if (type == "prismatic") joint.type = JointType::Prismatic;
          else if (type == "fixed") joint.type = JointType::Fixed;
          else throw py::value_error("description: joint \"" + joint.name + "\": expected type revolute, "
                                     "continuous, prismatic or fixed, got \"" + type + "\"");
          joint.parent_link = jd["parent"].cast<int>();
          joint.child_link = jd["child"].cast<int>();
          joint.origin = pose(jd, "joint origin");
          joint.axis = vector_of(jd["axis"], "axis", 3, false);
          joint.lower = jd["lower"].cast<double>();
          joint.upper = jd["upper"].cast<double>();
          MimicSpec mimic;
          if (jd.contains("mimic") && !jd["mimic"].is_none()) {
            const py::handle mm = jd["mimic"];
            mimic = {str(mm, "joint"), mm["multiplier"].cast<double>(), mm["offset"].cast<double>()};
          }
          desc.joints.push_back(std::move(joint));
          desc.mimics.push_back(std::move(mimic));
        }
        const std::string path = sidecar.is_none() ? std::string() : sidecar.cast<std::string>();
        py::gil_scoped_release release;
        return std::make_shared<HandModel>(build_hand(desc, path, HullOptions{max_hull_vertices, hull_tolerance}));
      },
      py::arg("description"), py::arg("sidecar") = py::none(),
      py::arg("max_hull_vertices") = HullOptions{}.max_vertices, py::arg("hull_tolerance") = HullOptions{}.tolerance,
      R"doc(
Build a hand from a description (what ``taskwrench.planning.mjcf.read_mjcf`` returns): the same
native model a URDF gives, with its forward kinematics.

Parameters
----------
description : dict
    ``name``, ``source``, ``links`` (root first; each ``name`` and ``shapes``: ``type`` box,
    sphere, cylinder, capsule or convex_hull, ``origin`` 4x4, ``half_sizes`` (3,) m as in
    ``collision_shapes`` or ``points`` (n, 3) m) and ``joints`` (``name``, ``type``, ``parent``
    and ``child`` link indices, ``origin`` 4x4, ``axis``, ``lower``, ``upper``, ``mimic``
    None or ``{"joint", "multiplier", "offset"}``).
sidecar : str, optional
    The hand sidecar; None gives a kinematics-only model.
max_hull_vertices, hull_tolerance
    As in :func:`load_hand`.

Raises
------
ValueError
    A malformed description (the entry named), and every error of :func:`load_hand`.
)doc");
}

}  // namespace taskwrench::bindings
