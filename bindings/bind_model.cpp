// Objects and hands: meshes (assimp), mass properties, thumb regions, URDF hand models and FK.
#include <map>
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

// A collision shape with the link it belongs to: what HandModel.collision_shapes and
// HandLink.shapes give (one class, HandShape, for both).
struct ShapeRecord {
  LinkCollision collision;
  int link_index = -1;
  std::string link;
};

std::vector<ShapeRecord> shape_records(const Link& l, int index) {
  std::vector<ShapeRecord> out;
  for (const LinkCollision& c : l.collisions) out.push_back({c, index, l.name});
  return out;
}

// A link with its index (HandDescription.links), so its shapes know their link.
struct LinkRecord {
  Link link;
  int index = -1;
};

std::vector<LinkRecord> link_records(const std::vector<Link>& links) {
  std::vector<LinkRecord> out;
  for (std::size_t i = 0; i < links.size(); ++i) out.push_back({links[i], static_cast<int>(i)});
  return out;
}

// A joint with the name of the joint it follows (HandModel.joints, HandDescription.joints).
struct JointRecord {
  Joint joint;
  std::string leader;  ///< "" when it follows none
};

std::vector<JointRecord> joint_records(const std::vector<Joint>& joints, const std::vector<MimicSpec>& mimics) {
  std::vector<JointRecord> out;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    JointRecord r{joints[j], j < mimics.size() ? mimics[j].leader : std::string()};
    if (!r.leader.empty() && r.joint.mimic_joint < 0) {  // a description before build_hand
      for (std::size_t k = 0; k < joints.size(); ++k)
        if (joints[k].name == r.leader) r.joint.mimic_joint = static_cast<int>(k);
      if (j < mimics.size()) r.joint.multiplier = mimics[j].multiplier, r.joint.offset = mimics[j].offset;
    }
    out.push_back(std::move(r));
  }
  return out;
}

// The records of an immutable description, converted once: the simulators index them in loops.
template <typename Make>
py::object cached(const py::object& self, const char* key, Make make) {
  py::dict attrs = self.attr("__dict__");
  if (!attrs.contains(key)) attrs[key] = make();
  return attrs[key];
}

// A finger with its links named (HandModel.fingers).
struct FingerRecord {
  std::string name;
  std::string tip_link;
  int tip_link_index = -1;
  std::vector<int> links;
  VectorX closing;
};

// Item access by the attribute names below, for callers written against the dicts these
// records replace (``shape["points"]``): the keys are exactly the attributes.
template <typename Class>
void add_item_access(Class& cls, std::vector<std::string> keys,
                     std::map<std::string, std::string> aliases = {}) {
  for (const auto& [key, attribute] : aliases) keys.push_back(key);
  auto lookup = [keys, aliases](const py::object& self, const std::string& key) -> py::object {
    const auto alias = aliases.find(key);
    if (alias != aliases.end()) return self.attr(alias->second.c_str());
    for (const std::string& k : keys)
      if (k == key) return self.attr(key.c_str());
    return py::object();
  };
  cls.def(
      "__getitem__",
      [lookup](const py::object& self, const std::string& key) -> py::object {
        py::object value = lookup(self, key);
        if (!value) throw py::key_error(key);
        return value;
      },
      py::arg("key"), "The attribute ``key`` (see the class; KeyError for other names).");
  cls.def(
      "get",
      [lookup](const py::object& self, const std::string& key, const py::object& fallback) -> py::object {
        py::object value = lookup(self, key);
        return value ? value : fallback;
      },
      py::arg("key"), py::arg("default") = py::none(), "The item ``key``, or ``default``.");
  cls.def("keys", [keys](const py::object&) { return keys; }, "The names item access takes.");
}

const char* joint_type_name(JointType t) {
  switch (t) {
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Fixed: return "fixed";
  }
  return "fixed";
}

JointType parse_joint_type(const std::string& type, const std::string& joint) {
  for (JointType t : {JointType::Revolute, JointType::Continuous, JointType::Prismatic, JointType::Fixed})
    if (type == joint_type_name(t)) return t;
  throw py::value_error("description: joint \"" + joint + "\": expected type revolute, "
                        "continuous, prismatic or fixed, got \"" + type + "\"");
}

// The one reader of a hand description's dict form (HandDescription.to_dict writes it): what
// taskwrench.planning.mjcf.read_mjcf returns, and what build_hand takes besides the class.
HandDescription description_from_dict(const py::handle& d) {
  if (!py::isinstance<py::dict>(d))
    throw py::value_error("description: expected a HandDescription or its dict, got " +
                          std::string(py::str(py::type::of(d).attr("__name__"))));
  auto entry = [](const py::handle& obj, const char* key, const std::string& where) {
    if (!py::isinstance<py::dict>(obj) || !obj.contains(key))
      throw py::value_error("description: " + where + "expected a \"" + key + "\" entry");
    return py::reinterpret_borrow<py::object>(obj[key]);
  };
  auto str = [&](const py::handle& obj, const char* key, const std::string& where) {
    const py::object v = entry(obj, key, where);
    if (!py::isinstance<py::str>(v))
      throw py::value_error("description: " + where + "\"" + key + "\": expected a string, got " +
                            std::string(py::repr(v)));
    return v.cast<std::string>();
  };
  auto pose = [&](const py::handle& obj, const char* name) {
    return pose_of(obj.contains("origin") ? py::reinterpret_borrow<py::object>(obj["origin"]) : py::none(), name);
  };
  auto real = [&](const py::handle& obj, const char* key, const std::string& where) {
    return number_arg(entry(obj, key, where), key);
  };
  auto index = [&](const py::handle& obj, const char* key, const std::string& where) {
    const py::object v = entry(obj, key, where);
    py::object i;
    if (!py::isinstance<py::bool_>(v)) {
      try {
        i = py::module_::import("operator").attr("index")(v);
      } catch (const py::error_already_set&) {
      }
    }
    if (!i) throw py::value_error("description: " + where + "\"" + key +
                                  "\": expected a link index, got " + std::string(py::repr(v)));
    return i.cast<int>();
  };
  HandDescription desc;
  desc.name = str(d, "name", "");
  desc.source = str(d, "source", "");
  for (const py::handle& l : entry(d, "links", "")) {
    Link link;
    link.name = str(l, "name", "link: ");
    const std::string where = "link \"" + link.name + "\": ";
    for (const py::handle& sh : entry(l, "shapes", where)) {
      LinkCollision collision;
      collision.origin = pose(sh, "shape origin");
      Shape& shape = collision.shape;
      shape.type = hand_shape_type(str(sh, "type", where), link.name);
      if (shape.type == ShapeType::ConvexHull) {
        DoubleArray pts = as_array(entry(sh, "points", where), "points");
        shape.points = rows_of<3>(pts, "points", "n");
      } else {
        shape.half_sizes = vector_of(entry(sh, "half_sizes", where), "half_sizes", 3, false);
      }
      link.collisions.push_back(std::move(collision));
    }
    desc.links.push_back(std::move(link));
  }
  for (const py::handle& jd : entry(d, "joints", "")) {
    Joint joint;
    joint.name = str(jd, "name", "joint: ");
    const std::string where = "joint \"" + joint.name + "\": ";
    joint.type = parse_joint_type(str(jd, "type", where), joint.name);
    joint.parent_link = index(jd, "parent_link", where);
    joint.child_link = index(jd, "child_link", where);
    joint.origin = pose(jd, "joint origin");
    joint.axis = vector_of(entry(jd, "axis", where), "axis", 3, false);
    joint.lower = real(jd, "lower", where);
    joint.upper = real(jd, "upper", where);
    MimicSpec mimic;
    if (jd.contains("mimic") && !jd["mimic"].is_none()) {
      const py::handle mm = jd["mimic"];
      mimic = {str(mm, "joint", where + "mimic: "), real(mm, "multiplier", where + "mimic: "),
               real(mm, "offset", where + "mimic: ")};
    }
    desc.joints.push_back(std::move(joint));
    desc.mimics.push_back(std::move(mimic));
  }
  return desc;
}

py::dict description_to_dict(const HandDescription& desc) {
  py::dict d;
  d["name"] = desc.name;
  d["source"] = desc.source;
  py::list links;
  for (const Link& l : desc.links) {
    py::dict ld;
    ld["name"] = l.name;
    py::list shapes;
    for (const LinkCollision& c : l.collisions) {
      py::dict sd;
      sd["type"] = shape_type_name(c.shape.type);
      sd["origin"] = Eigen::Matrix4d(c.origin.matrix());
      sd["half_sizes"] = Vec3(c.shape.half_sizes);
      sd["points"] = Points(c.shape.points);
      shapes.append(sd);
    }
    ld["shapes"] = shapes;
    links.append(ld);
  }
  d["links"] = links;
  py::list joints;
  for (std::size_t j = 0; j < desc.joints.size(); ++j) {
    const Joint& joint = desc.joints[j];
    py::dict jd;
    jd["name"] = joint.name;
    jd["type"] = joint_type_name(joint.type);
    jd["parent_link"] = joint.parent_link;
    jd["child_link"] = joint.child_link;
    jd["origin"] = Eigen::Matrix4d(joint.origin.matrix());
    jd["axis"] = Vec3(joint.axis);
    jd["lower"] = joint.lower;
    jd["upper"] = joint.upper;
    const MimicSpec* mimic = j < desc.mimics.size() ? &desc.mimics[j] : nullptr;
    if (mimic && !mimic->leader.empty()) {
      py::dict md;
      md["joint"] = mimic->leader;
      md["multiplier"] = mimic->multiplier;
      md["offset"] = mimic->offset;
      jd["mimic"] = md;
    } else {
      jd["mimic"] = py::none();
    }
    joints.append(jd);
  }
  d["joints"] = joints;
  return d;
}

// The description of a loaded model: its links and joints as built (couplings resolved, DOFs
// numbered: Joint::dof and Joint::mimic_joint set), with the mimics by leader name.
HandDescription model_description(const HandModel& h) {
  HandDescription desc;
  desc.name = h.name;
  desc.source = h.urdf_path;
  desc.links = h.links;
  desc.joints = h.joints;
  for (const Joint& j : h.joints) {
    MimicSpec m;
    if (j.mimic_joint >= 0)
      m = {h.joints[static_cast<std::size_t>(j.mimic_joint)].name, j.multiplier, j.offset};
    desc.mimics.push_back(m);
  }
  return desc;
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
  m.def("mass_properties", &mass_properties, py::arg("mesh"), py::arg("density") = kDefaultDensity,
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

  py::class_<HullOptions>(m, "HullOptions", R"doc(
How mesh collision shapes of a hand are reduced (the C++ ``taskwrench::HullOptions``): the convex
hull, then at most ``max_vertices`` of its vertices chosen farthest first until every hull vertex
is within ``tolerance`` of their hull. Its defaults are those of :func:`load_hand` and
:func:`build_hand`.
)doc")
      .def(py::init<>())
      .def_readwrite("max_vertices", &HullOptions::max_vertices, "int >= 4, default 48")
      .def_readwrite("tolerance", &HullOptions::tolerance, "float > 0, m, default 0.5e-3");

  // The hand's tree, one definition for every reader and writer: the C++ structs of
  // hand_model.hpp (Joint, LinkCollision, Link, HandDescription) bound as classes. The
  // simulators build their hands from HandModel.description(); build_hand takes a description
  // (or its dict form, read by HandDescription.from_dict only).
  py::class_<ShapeRecord> hand_shape(m, "HandShape", R"doc(
One collision shape of a hand link, in the link frame (the C++ ``taskwrench::LinkCollision``, with
the link it belongs to).

Attributes
----------
link : str
link_index : int
    The link (``HandModel.link_names`` order).
type : {"box", "sphere", "cylinder", "capsule", "convex_hull"}
origin : (4, 4) float, m
    The shape frame in the link frame (cylinders and capsules along the shape's z).
half_sizes : (3,) float, m
    Box: half sides. Cylinder and capsule: (radius, half length of the axis or of the capsule's
    cylinder part, 0). Sphere: (radius, 0, 0). Convex hull: unused (zeros).
points : (P, 3) float, m
    Convex hull vertices in the shape frame ((0, 3) otherwise).
mesh_file : str
    The mesh a hull came from ('' for primitives).
hull_deviation : float, m
    How far the mesh's full hull reaches outside ``points``' hull (0 if whole).

Item access (``shape["points"]``) takes the same names.
)doc");
  hand_shape
      .def_readonly("link", &ShapeRecord::link, "str: the link's name")
      .def_readonly("link_index", &ShapeRecord::link_index, "int: the link's index")
      .def_property_readonly("type", [](const ShapeRecord& r) { return std::string(shape_type_name(r.collision.shape.type)); },
                             "str: box, sphere, cylinder, capsule or convex_hull")
      .def_property_readonly("origin", [](const ShapeRecord& r) { return Eigen::Matrix4d(r.collision.origin.matrix()); },
                             "(4, 4) float, m: the shape frame in the link frame")
      .def_property_readonly("pose", [](const ShapeRecord& r) { return Eigen::Matrix4d(r.collision.origin.matrix()); },
                             "(4, 4) float, m: ``origin`` (the name the simulators read)")
      .def_property_readonly("half_sizes", [](const ShapeRecord& r) { return Vec3(r.collision.shape.half_sizes); },
                             "(3,) float, m: half sizes (see the class)")
      .def_property_readonly("points", [](const ShapeRecord& r) { return Points(r.collision.shape.points); },
                             "(P, 3) float, m: convex hull vertices ((0, 3) otherwise)")
      .def_property_readonly("mesh_file", [](const ShapeRecord& r) { return r.collision.mesh_file; },
                             "str: a hull's mesh file ('' otherwise)")
      .def_property_readonly("hull_deviation", [](const ShapeRecord& r) { return r.collision.hull_deviation; },
                             "float, m (see the class)")
      .def("__repr__", [](const ShapeRecord& r) {
        return "<taskwrench.HandShape " + std::string(shape_type_name(r.collision.shape.type)) + " on '" +
               r.link + "'>";
      });
  add_item_access(hand_shape, {"link", "link_index", "type", "origin", "half_sizes", "points",
                               "mesh_file", "hull_deviation"});

  py::class_<FingerRecord> hand_finger(m, "HandFinger", R"doc(
One finger of a hand's sidecar (the C++ ``taskwrench::Finger``, its tip link named).

Attributes
----------
name : str
tip_link : str
tip_link_index : int
links : list of int
    Links from the palm (exclusive) to the tip (inclusive).
closing : (n_dofs,) float
    Closing rate per actuated DOF (0 for the others).

Item access (``finger["tip_link"]``) takes the same names.
)doc");
  hand_finger.def_readonly("name", &FingerRecord::name, "str")
      .def_readonly("tip_link", &FingerRecord::tip_link, "str: the tip link's name")
      .def_readonly("tip_link_index", &FingerRecord::tip_link_index, "int: the tip link's index")
      .def_readonly("links", &FingerRecord::links, "list of int: palm (exclusive) to tip (inclusive)")
      .def_readonly("closing", &FingerRecord::closing, "(n_dofs,) float: closing rate per actuated DOF")
      .def("__repr__", [](const FingerRecord& f) { return "<taskwrench.HandFinger '" + f.name + "'>"; });
  add_item_access(hand_finger, {"name", "tip_link", "tip_link_index", "links", "closing"});

  py::class_<LinkRecord>(m, "HandLink", "One link of a hand: its name, the joint that moves it and its shapes.")
      .def_property_readonly("name", [](const LinkRecord& r) { return r.link.name; }, "str")
      .def_readonly("index", &LinkRecord::index, "int: its index (``HandModel.link_names`` order)")
      .def_property_readonly("parent_joint", [](const LinkRecord& r) { return r.link.parent_joint; },
                             "int: index of the joint that moves it; -1 for the root")
      .def_property_readonly("shapes", [](const LinkRecord& r) { return shape_records(r.link, r.index); },
                             "list of HandShape: its collision shapes (link frame)")
      .def("__repr__", [](const LinkRecord& r) { return "<taskwrench.HandLink '" + r.link.name + "'>"; });

  py::class_<JointRecord> hand_joint(m, "HandJoint", R"doc(
One joint of a hand's tree (the C++ ``taskwrench::Joint``, with the name of the joint it follows).

The child link frame is ``origin`` (in the parent link frame) at value 0, then moved about or
along ``axis`` (unit, child frame) by the joint's value. Item access (``joint["child_link"]``)
takes the attribute names, except ``"mimic"``, which gives ``mimic_leader`` (the leader's name, as
the dicts these records replace did).
)doc");
  hand_joint.def_property_readonly("name", [](const JointRecord& r) { return r.joint.name; }, "str")
      .def_property_readonly("type", [](const JointRecord& r) { return std::string(joint_type_name(r.joint.type)); },
                             "str: revolute, continuous, prismatic or fixed")
      .def_property_readonly("parent_link", [](const JointRecord& r) { return r.joint.parent_link; },
                             "int: index of the parent link")
      .def_property_readonly("child_link", [](const JointRecord& r) { return r.joint.child_link; },
                             "int: index of the child link")
      .def_property_readonly("parent", [](const JointRecord& r) { return r.joint.parent_link; },
                             "int: ``parent_link`` (the name the simulators read)")
      .def_property_readonly("child", [](const JointRecord& r) { return r.joint.child_link; },
                             "int: ``child_link`` (the name the simulators read)")
      .def_property_readonly("origin", [](const JointRecord& r) { return Eigen::Matrix4d(r.joint.origin.matrix()); },
                             "(4, 4) float, m: the child frame in the parent frame at value 0")
      .def_property_readonly("axis", [](const JointRecord& r) { return Vec3(r.joint.axis); },
                             "(3,) float: unit, child frame")
      .def_property_readonly("lower", [](const JointRecord& r) { return r.joint.lower; },
                             "float, rad or m (-inf for continuous joints)")
      .def_property_readonly("upper", [](const JointRecord& r) { return r.joint.upper; },
                             "float, rad or m (inf for continuous joints)")
      .def_property_readonly("effort", [](const JointRecord& r) { return r.joint.effort; },
                             "float, N m or N (0 if the model gives none)")
      .def_property_readonly("velocity", [](const JointRecord& r) { return r.joint.velocity; },
                             "float, rad/s or m/s (0 if the model gives none)")
      .def_property_readonly("dof", [](const JointRecord& r) { return r.joint.dof; },
                             "int: index into the actuated vector q; -1 for fixed and mimic joints (and "
                             "in a description not built yet)")
      .def_property_readonly("mimic_joint", [](const JointRecord& r) { return r.joint.mimic_joint; },
                             "int: index of the joint this one follows (-1: none); its value is "
                             "multiplier times the leader's plus offset")
      .def_property_readonly("mimic", [](const JointRecord& r) { return r.joint.mimic_joint; },
                             "int: ``mimic_joint`` (the name the simulators read)")
      .def_property_readonly("mimic_leader",
                             [](const JointRecord& r) -> py::object {
                               if (r.leader.empty()) return py::none();
                               return py::str(r.leader);
                             },
                             "str or None: the name of the joint this one follows")
      .def_property_readonly("multiplier", [](const JointRecord& r) { return r.joint.multiplier; }, "float")
      .def_property_readonly("offset", [](const JointRecord& r) { return r.joint.offset; }, "float, rad or m")
      .def("__repr__", [](const JointRecord& r) {
        return "<taskwrench.HandJoint '" + r.joint.name + "' " + joint_type_name(r.joint.type) + ">";
      });
  add_item_access(hand_joint, {"name", "type", "parent_link", "child_link", "origin", "axis", "lower",
                               "upper", "effort", "velocity", "dof", "mimic_joint", "mimic_leader",
                               "multiplier", "offset"},
                  {{"mimic", "mimic_leader"}});

  py::class_<HandDescription>(m, "HandDescription", py::dynamic_attr(), R"doc(
A hand's kinematic tree and collision shapes (the C++ ``taskwrench::HandDescription``): what a
model file gives (the URDF parser, the MJCF reader) and what a loaded ``HandModel`` is made of
(:meth:`HandModel.description`). ``links[0]`` is the root; links come parents first.

Its dict form (:meth:`to_dict`, :meth:`from_dict`, the one reader and writer):
``{"name", "source", "links": [{"name", "shapes": [{"type", "origin", "half_sizes",
"points"}]}], "joints": [{"name", "type", "parent_link", "child_link", "origin", "axis",
"lower", "upper", "mimic": None or {"joint", "multiplier", "offset"}}]}`` (arrays as numpy
arrays, m and rad).
)doc")
      .def_readonly("name", &HandDescription::name, "str: the hand's name")
      .def_readonly("source", &HandDescription::source, "str: the model file")
      .def_property_readonly("links", [](const py::object& self) {
        return cached(self, "_links", [&] { return py::cast(link_records(self.cast<const HandDescription&>().links)); });
      }, "list of HandLink, root first, parents before children (the same list at every access)")
      .def_property_readonly("joints", [](const py::object& self) {
        return cached(self, "_joints", [&] {
          const auto& d = self.cast<const HandDescription&>();
          return py::cast(joint_records(d.joints, d.mimics));
        });
      }, "list of HandJoint (the same list at every access)")
      .def_property_readonly("root", [](const HandDescription&) { return 0; },
                             "int: index of the root link (the wrist, fixed in the world): 0")
      .def("to_dict", &description_to_dict, "The dict form (see the class).")
      .def_static("from_dict", &description_from_dict, py::arg("doc"),
                  "A description from its dict form (see the class); ValueError naming the entry.")
      .def("__repr__", [](const HandDescription& d) {
        return "<taskwrench.HandDescription '" + d.name + "' links=" + std::to_string(d.links.size()) +
               " joints=" + std::to_string(d.joints.size()) + ">";
      });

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
        return joint_records(h.joints, model_description(h).mimics);
      }, "list of HandJoint: every joint, in model order (couplings resolved: ``mimic_leader`` names "
         "the actuated joint a mimic follows)")
      .def_property_readonly("thumb_dofs", [](const HandModel& h) { return thumb_dofs(h); },
                             "indices of the actuated DOFs on the thumb chain, palm first")
      .def_property_readonly("fingers", [](const HandModel& h) {
        std::vector<FingerRecord> out;
        for (const Finger& f : h.fingers)
          out.push_back({f.name, h.links[static_cast<std::size_t>(f.tip_link)].name, f.tip_link, f.links, f.closing});
        return out;
      }, "list of HandFinger: the sidecar's fingers (name, tip_link, closing rate per DOF)")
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
        std::vector<ShapeRecord> out;
        for (std::size_t l = 0; l < h.links.size(); ++l)
          for (ShapeRecord& r : shape_records(h.links[l], static_cast<int>(l))) out.push_back(std::move(r));
        return out;
      }, "list of HandShape: every collision shape, links in model order (type box, sphere, cylinder, "
         "capsule or convex_hull; half_sizes (3,) m: box half extents, sphere (r, 0, 0), cylinder and "
         "capsule (r, half length, 0) along z; origin 4x4; points (n, 3) m; hull_deviation m)")
      .def("description", &model_description,
           "HandDescription: the model's links and joints as built (couplings resolved, DOFs "
           "numbered), what the simulators build their hands from.")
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
      [](const py::object& description, const py::object& sidecar, int max_hull_vertices, double hull_tolerance) {
        const HandDescription desc = py::isinstance<HandDescription>(description)
                                         ? description.cast<HandDescription>()
                                         : description_from_dict(description);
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
description : HandDescription or dict
    A description, or its dict form (read by :meth:`HandDescription.from_dict`).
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
