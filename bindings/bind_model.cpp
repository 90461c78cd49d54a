// Objects and hands: meshes (assimp), mass properties, thumb regions, URDF hand models and FK.
#include <taskwrench/hand_model.hpp>
#include <taskwrench/mass_properties.hpp>
#include <taskwrench/mesh.hpp>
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

const char* shape_name(ShapeType t) {
  switch (t) {
    case ShapeType::Box: return "box";
    case ShapeType::Cylinder: return "cylinder";
    case ShapeType::Sphere: return "sphere";
    case ShapeType::ConvexMesh: return "convex_mesh";
  }
  return "?";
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
      })
      .def_property_readonly("triangles", [](const TriangleMesh& t) { return Triangles(t.triangles); })
      .def_property_readonly("colors", [](const TriangleMesh& t) { return Colors(t.colors); })
      .def_readonly("source", &TriangleMesh::source)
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
  m.def("save_mesh", &save_mesh, py::arg("mesh"), py::arg("path"),
        "Write a mesh (PLY keeps vertex colours; OBJ/STL/DAE/glTF through assimp).");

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
      .def_readonly("watertight", &MassProperties::watertight)
      .def_readonly("warning", &MassProperties::warning,
                    "empty for a closed solid; otherwise why and which fallback was used");
  m.def("mass_properties", &mass_properties, py::arg("mesh"), py::arg("density") = 1000.0,
        "Volume, mass, COM, inertia and largest radius of a mesh's solid at `density` kg/m^3.");

  py::class_<ThumbRegion>(m, "ThumbRegion", "Painted vertices where the thumb may go, and its directions.")
      .def_readonly("name", &ThumbRegion::name)
      .def_property_readonly("color", [](const ThumbRegion& r) {
        return py::make_tuple(r.color[0], r.color[1], r.color[2]);
      })
      .def_property_readonly("directions", [](const ThumbRegion& r) { return Points(r.directions); },
                             "(k, 3) unit thumb directions, object frame")
      .def_readonly("vertices", &ThumbRegion::vertices, "indices of the region's vertices");
  py::class_<ThumbRegions>(m, "ThumbRegions", "Thumb regions of an object (paper Fig. 8).")
      .def_readonly("regions", &ThumbRegions::regions)
      .def_readonly("painted", &ThumbRegions::painted)
      .def_readonly("warning", &ThumbRegions::warning);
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
      .def_readonly("name", &HandModel::name)
      .def_readonly("urdf_path", &HandModel::urdf_path)
      .def_readonly("sidecar_path", &HandModel::sidecar_path)
      .def_property_readonly("n_dofs", &HandModel::n_dofs)
      .def_property_readonly("dof_names", [](const HandModel& h) {
        std::vector<std::string> names;
        for (int j : h.dof_joints) names.push_back(h.joints[static_cast<std::size_t>(j)].name);
        return names;
      }, "names of the actuated joints, in the order of q")
      .def_property_readonly("joint_names", [](const HandModel& h) {
        std::vector<std::string> names;
        for (const Joint& j : h.joints) names.push_back(j.name);
        return names;
      })
      .def_property_readonly("link_names", [](const HandModel& h) {
        std::vector<std::string> names;
        for (const Link& l : h.links) names.push_back(l.name);
        return names;
      })
      .def_property_readonly("lower_limits", &HandModel::lower_limits, "(n_dofs,) rad or m")
      .def_property_readonly("upper_limits", &HandModel::upper_limits, "(n_dofs,) rad or m")
      .def_property_readonly("palm_link", [](const HandModel& h) {
        return h.links[static_cast<std::size_t>(h.palm_link)].name;
      })
      .def_property_readonly("thumb_dofs", [](const HandModel& h) {
        std::vector<int> dofs;
        for (int j : h.thumb.joints)
          if (h.joints[static_cast<std::size_t>(j)].dof >= 0) dofs.push_back(h.joints[static_cast<std::size_t>(j)].dof);
        return dofs;
      }, "indices of the actuated DOFs on the thumb chain")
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
      })
      .def_property_readonly("synergy_basis", [](const HandModel& h) { return MatrixXr(h.synergies.basis); },
                             "(k, n_dofs) synergy rows (0 rows without synergies)")
      .def_property_readonly("synergy_mean", [](const HandModel& h) { return VectorX(h.synergies.mean); })
      .def_property_readonly("collision_shapes", [](const HandModel& h) {
        py::list out;
        for (std::size_t l = 0; l < h.links.size(); ++l)
          for (const CollisionShape& s : h.links[l].collisions) {
            py::dict d;
            d["link"] = h.links[l].name;
            d["link_index"] = static_cast<int>(l);
            d["type"] = shape_name(s.type);
            d["size"] = Vec3(s.size);
            d["origin"] = Eigen::Matrix4d(s.origin.matrix());
            d["points"] = Points(s.points);
            out.append(d);
          }
        return out;
      }, "every collision shape: link, type, size (box full sides; cylinder (r, length)), origin 4x4, points")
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
      [](const std::string& urdf, const py::object& sidecar, const std::vector<std::string>& packages) {
        return std::make_shared<HandModel>(
            load_hand(urdf, sidecar.is_none() ? std::string() : sidecar.cast<std::string>(), packages));
      },
      py::arg("urdf"), py::arg("sidecar") = py::none(), py::arg("package_dirs") = std::vector<std::string>(),
      R"doc(
Load a hand from a URDF and its sidecar (default ``<urdf stem>.hand.json`` beside it).

Raises
------
ValueError
    A URDF or sidecar that does not parse, a missing link, a broken mimic, no thumb chain
    (the message names the file).
)doc");
}

}  // namespace taskwrench::bindings
