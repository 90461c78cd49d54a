#include <taskwrench/hand_model.hpp>

#include <algorithm>
#include <console_bridge/console.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>
#include <taskwrench/mesh.hpp>
#include <urdf_parser/urdf_parser.h>

#include "check.hpp"
#include "hull3d.hpp"
#include "json.hpp"
#include "xml_guard.hpp"

namespace taskwrench {

using detail::fail;
using detail::json::kind_name;
using detail::json::Value;
namespace fs = std::filesystem;

int HandModel::link_index(const std::string& name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  return -1;
}

int HandModel::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

int HandModel::dof_index(const std::string& name) const {
  const int j = joint_index(name);
  if (j < 0) fail("joint: expected a joint of hand '", this->name, "', got \"", name, "\"");
  if (joints[j].dof < 0)
    fail("joint: expected an actuated joint of hand '", this->name, "', got \"", name, "\" (",
         joints[j].mimic_joint >= 0 ? "a mimic of \"" + joints[joints[j].mimic_joint].name + "\""
                                    : std::string("fixed"),
         ")");
  return joints[j].dof;
}

VectorX HandModel::lower_limits() const {
  VectorX out(n_dofs());
  for (int d = 0; d < n_dofs(); ++d) out[d] = joints[dof_joints[d]].lower;
  return out;
}

VectorX HandModel::upper_limits() const {
  VectorX out(n_dofs());
  for (int d = 0; d < n_dofs(); ++d) out[d] = joints[dof_joints[d]].upper;
  return out;
}

namespace {

// urdfdom reports through console_bridge, which prints by default. While we parse, a handler of
// ours collects the messages so they go into the exception instead of the terminal. The handler
// is process-global, hence the lock.
class CollectMessages : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Vec3(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  out.linear() = q.normalized().toRotationMatrix();
  return out;
}

std::string resolve_mesh_path(const std::string& uri, const fs::path& urdf_dir,
                              const std::vector<std::string>& package_dirs,
                              const std::string& urdf_path, const std::string& link) {
  const std::string file_scheme = "file://", package_scheme = "package://";
  if (uri.rfind(file_scheme, 0) == 0) return uri.substr(file_scheme.size());
  if (uri.rfind(package_scheme, 0) == 0) {
    // package://<pkg>/<rest>: look for <dir>/<pkg>/<rest>, then for <rest> below the URDF's
    // ancestors (a hand checked out on its own usually keeps its meshes beside its URDF).
    const std::string rest = uri.substr(package_scheme.size());
    const auto slash = rest.find('/');
    const std::string tail = slash == std::string::npos ? rest : rest.substr(slash + 1);
    for (const auto& dir : package_dirs) {
      fs::path candidate = fs::path(dir) / rest;
      if (fs::exists(candidate)) return candidate.string();
    }
    for (fs::path dir = urdf_dir; !dir.empty(); dir = dir.parent_path()) {
      if (fs::exists(dir / tail)) return (dir / tail).string();
      if (dir == dir.parent_path()) break;
    }
    fail("hand URDF '", urdf_path, "': link \"", link, "\": expected mesh ", uri,
         " under a package directory, got no such file (pass package_dirs)");
  }
  fs::path path(uri);
  if (path.is_relative()) path = urdf_dir / path;
  return path.string();
}

CollisionShape convert_geometry(const urdf::Collision& collision, const fs::path& urdf_dir,
                                const std::vector<std::string>& package_dirs,
                                const std::string& urdf_path, const std::string& link) {
  CollisionShape shape;
  shape.origin = to_isometry(collision.origin);
  const urdf::GeometrySharedPtr& g = collision.geometry;
  if (!g) fail("hand URDF '", urdf_path, "': link \"", link, "\": expected a collision geometry, got none");
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*g);
      shape.type = ShapeType::Box;
      shape.size = Vec3(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(*g);
      shape.type = ShapeType::Cylinder;
      shape.size = Vec3(cyl.radius, cyl.length, 0.0);
      break;
    }
    case urdf::Geometry::SPHERE: {
      shape.type = ShapeType::Sphere;
      shape.size = Vec3(static_cast<const urdf::Sphere&>(*g).radius, 0.0, 0.0);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      shape.type = ShapeType::ConvexMesh;
      shape.mesh_file = resolve_mesh_path(m.filename, urdf_dir, package_dirs, urdf_path, link);
      TriangleMesh mesh;
      try {
        mesh = load_mesh(shape.mesh_file);
      } catch (const InvalidArgument& e) {
        fail("hand URDF '", urdf_path, "': link \"", link, "\": ", e.what());
      }
      const Vec3 scale(m.scale.x, m.scale.y, m.scale.z);
      Points scaled = mesh.vertices.array().rowwise() * scale.transpose().array();
      const detail::Hull3d hull = detail::convex_hull_3d(scaled);
      if (hull.ok) {
        shape.points.resize(static_cast<Eigen::Index>(hull.vertex_ids.size()), 3);
        for (std::size_t i = 0; i < hull.vertex_ids.size(); ++i)
          shape.points.row(static_cast<Eigen::Index>(i)) = scaled.row(hull.vertex_ids[i]);
      } else {
        shape.points = scaled;  // flat: the points themselves are their hull
      }
      break;
    }
    default:
      fail("hand URDF '", urdf_path, "': link \"", link,
           "\": expected box, cylinder, sphere or mesh geometry, got an unknown type");
  }
  if (!shape.size.allFinite() || (shape.size.array() < 0).any())
    fail("hand URDF '", urdf_path, "': link \"", link,
         "\": expected finite, non-negative shape sizes, got ", shape.size.transpose());
  return shape;
}

// --- sidecar helpers: every failure names the sidecar and the member ------------------------

struct Sidecar {
  std::string path;
  const HandModel* hand;

  [[noreturn]] void bad(const std::string& member, const std::string& expected,
                        const std::string& got) const {
    fail("hand sidecar '", path, "': ", member, ": expected ", expected, ", got ", got);
  }
  static std::string describe(const Value* v) { return v ? kind_name(v->kind) : "nothing"; }

  int link(const Value* v, const std::string& member) const {
    if (!v || !v->is_string()) bad(member, "a link name", describe(v));
    const int l = hand->link_index(v->string);
    if (l < 0) bad(member, "a link of URDF '" + hand->urdf_path + "'", "\"" + v->string + "\"");
    return l;
  }
  int joint(const std::string& name, const std::string& member) const {
    const int j = hand->joint_index(name);
    if (j < 0) bad(member, "a joint of URDF '" + hand->urdf_path + "'", "\"" + name + "\"");
    return j;
  }
  int dof(const std::string& name, const std::string& member) const {
    const int j = joint(name, member);
    if (hand->joints[j].dof < 0)
      bad(member, "an actuated (non-fixed, non-mimic) joint", "\"" + name + "\"");
    return hand->joints[j].dof;
  }
  double number(const Value* v, const std::string& member) const {
    if (!v || !v->is_number()) bad(member, "a number", describe(v));
    return v->number;
  }
  Vec3 vec3(const Value* v, const std::string& member) const {
    if (!v || !v->is_array() || v->array.size() != 3 ||
        !std::all_of(v->array.begin(), v->array.end(), [](const Value& x) { return x.is_number(); }))
      bad(member, "an array of 3 numbers", describe(v));
    return Vec3(v->array[0].number, v->array[1].number, v->array[2].number);
  }
  bool boolean(const Value* v, const std::string& member) const {
    if (!v->is_bool()) bad(member, "true or false", describe(v));
    return v->boolean;
  }
  void only(const Value& object, const std::string& member,
            std::initializer_list<const char*> allowed) const {
    if (!object.is_object()) bad(member, "an object", describe(&object));
    for (const auto& [key, value] : object.object) {
      bool ok = key == "note";
      for (const char* a : allowed) ok = ok || key == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + "\"" + a + "\"";
        bad(member, "members among " + list + ", \"note\"", "\"" + key + "\"");
      }
    }
  }
};

// Links from `from` (exclusive) down to `to` (inclusive) with their joints, or false when `to`
// does not lie below `from`.
bool chain(const HandModel& hand, int from, int to, std::vector<int>* links, std::vector<int>* joints) {
  std::vector<int> l, j;
  for (int cur = to; cur != from; cur = hand.joints[hand.links[cur].parent_joint].parent_link) {
    if (hand.links[cur].parent_joint < 0) return false;
    l.push_back(cur);
    j.push_back(hand.links[cur].parent_joint);
  }
  std::reverse(l.begin(), l.end());
  std::reverse(j.begin(), j.end());
  if (links) *links = l;
  if (joints) *joints = j;
  return true;
}

void read_sidecar(HandModel& hand, const std::string& path) {
  if (!fs::exists(path))
    fail("hand sidecar '", path, "': expected a JSON file naming the thumb chain (no thumb chain "
         "without it), got no such file");
  const Value doc = detail::json::parse_file(path);
  const Sidecar s{path, &hand};
  s.only(doc, "top level",
         {"format", "name", "urdf", "palm_link", "thumb", "fingers", "grasp_types", "synergies",
          "clutch"});
  if (const Value* format = doc.find("format");
      format && !(format->is_string() && format->string.rfind("taskwrench.hand/", 0) == 0))
    s.bad("\"format\"", "\"taskwrench.hand/1\"", s.describe(format));

  hand.palm_link = s.link(doc.find("palm_link"), "\"palm_link\"");

  const Value* thumb = doc.find("thumb");
  if (!thumb)
    s.bad("\"thumb\"", "the thumb chain ({\"tip_link\": ...})", "none (no thumb chain)");
  s.only(*thumb, "\"thumb\"", {"tip_link", "contact_point", "contact_normal", "pointing"});
  hand.thumb.tip_link = s.link(thumb->find("tip_link"), "thumb.tip_link");
  if (!chain(hand, hand.palm_link, hand.thumb.tip_link, nullptr, &hand.thumb.joints) ||
      hand.thumb.joints.empty())
    s.bad("thumb.tip_link", "a link below palm_link \"" + hand.links[hand.palm_link].name +
                                "\" (the thumb chain)",
          "\"" + hand.links[hand.thumb.tip_link].name + "\", which is not (no thumb chain)");
  if (const Value* v = thumb->find("contact_point")) hand.thumb.contact_point = s.vec3(v, "thumb.contact_point");
  if (const Value* v = thumb->find("contact_normal")) hand.thumb.contact_normal = s.vec3(v, "thumb.contact_normal");
  if (const Value* v = thumb->find("pointing")) hand.thumb.pointing = s.vec3(v, "thumb.pointing");
  Vec3& n = hand.thumb.contact_normal;
  Vec3& p = hand.thumb.pointing;
  if (!(n.norm() > 1e-9)) s.bad("thumb.contact_normal", "a non-zero vector", "zero");
  n.normalize();
  p -= p.dot(n) * n;  // only the part across the pad normal says where the thumb points
  if (!(p.norm() > 1e-9)) s.bad("thumb.pointing", "a vector not parallel to contact_normal", "a parallel one");
  p.normalize();

  if (const Value* fingers = doc.find("fingers")) {
    if (!fingers->is_array()) s.bad("\"fingers\"", "an array", s.describe(fingers));
    for (std::size_t i = 0; i < fingers->array.size(); ++i) {
      const std::string m = "fingers[" + std::to_string(i) + "]";
      const Value& f = fingers->array[i];
      s.only(f, m, {"name", "tip_link", "closing"});
      Finger finger;
      const Value* name = f.find("name");
      if (!name || !name->is_string()) s.bad(m + ".name", "a string", s.describe(name));
      finger.name = name->string;
      finger.tip_link = s.link(f.find("tip_link"), m + ".tip_link");
      if (!chain(hand, hand.palm_link, finger.tip_link, &finger.links, nullptr))
        s.bad(m + ".tip_link", "a link below palm_link", "\"" + hand.links[finger.tip_link].name + "\"");
      finger.closing = VectorX::Zero(hand.n_dofs());
      const Value* closing = f.find("closing");
      if (!closing || !closing->is_object() || closing->object.empty())
        s.bad(m + ".closing", "an object {actuated joint: closing rate}", s.describe(closing));
      for (const auto& [joint, rate] : closing->object)
        finger.closing[s.dof(joint, m + ".closing")] = s.number(&rate, m + ".closing." + joint);
      hand.fingers.push_back(std::move(finger));
    }
  }

  if (const Value* types = doc.find("grasp_types")) {
    if (!types->is_object()) s.bad("\"grasp_types\"", "an object", s.describe(types));
    for (const auto& [name, spec] : types->object) {
      const std::string m = "grasp_types." + name;
      s.only(spec, m, {"palm_contact", "fingertips_only", "preshape"});
      GraspType type;
      type.name = name;
      if (const Value* v = spec.find("palm_contact")) type.palm_contact = s.boolean(v, m + ".palm_contact");
      if (const Value* v = spec.find("fingertips_only")) type.fingertips_only = s.boolean(v, m + ".fingertips_only");
      type.preshape = VectorX::Zero(hand.n_dofs());
      if (const Value* pre = spec.find("preshape")) {
        if (!pre->is_object()) s.bad(m + ".preshape", "an object {joint: value}", s.describe(pre));
        for (const auto& [joint, value] : pre->object)
          type.preshape[s.dof(joint, m + ".preshape")] = s.number(&value, m + ".preshape." + joint);
      }
      hand.grasp_types.push_back(std::move(type));
    }
  }

  hand.synergies.mean = VectorX::Zero(hand.n_dofs());
  hand.synergies.basis = MatrixXr::Zero(0, hand.n_dofs());
  if (const Value* syn = doc.find("synergies")) {
    s.only(*syn, "\"synergies\"", {"joints", "mean", "basis"});
    if (const Value* note = syn->find("note"); note && note->is_string()) hand.synergies.note = note->string;
    const Value* joints = syn->find("joints");
    if (!joints || !joints->is_array() || joints->array.empty())
      s.bad("synergies.joints", "a non-empty array of actuated joint names", s.describe(joints));
    std::vector<int> dofs;
    for (const Value& j : joints->array) {
      if (!j.is_string()) s.bad("synergies.joints", "joint names", kind_name(j.kind));
      dofs.push_back(s.dof(j.string, "synergies.joints"));
    }
    auto row = [&](const Value* v, const std::string& m) {
      if (!v || !v->is_array() || v->array.size() != dofs.size())
        s.bad(m, "an array of " + std::to_string(dofs.size()) + " numbers (one per synergies.joints)",
              v && v->is_array() ? std::to_string(v->array.size()) + " entries" : s.describe(v));
      VectorX out = VectorX::Zero(hand.n_dofs());
      for (std::size_t k = 0; k < dofs.size(); ++k) out[dofs[k]] = s.number(&v->array[k], m);
      return out;
    };
    hand.synergies.mean = row(syn->find("mean"), "synergies.mean");
    const Value* basis = syn->find("basis");
    if (!basis || !basis->is_array() || basis->array.empty())
      s.bad("synergies.basis", "a non-empty array of rows", s.describe(basis));
    hand.synergies.basis.resize(static_cast<Eigen::Index>(basis->array.size()), hand.n_dofs());
    for (std::size_t r = 0; r < basis->array.size(); ++r)
      hand.synergies.basis.row(static_cast<Eigen::Index>(r)) =
          row(&basis->array[r], "synergies.basis[" + std::to_string(r) + "]").transpose();
  }

  if (const Value* clutch = doc.find("clutch")) {
    s.only(*clutch, "\"clutch\"", {"pairs", "ratio", "distal_limit"});
    if (const Value* note = clutch->find("note"); note && note->is_string()) hand.clutch.note = note->string;
    hand.clutch.ratio = s.number(clutch->find("ratio"), "clutch.ratio");
    hand.clutch.distal_limit = s.number(clutch->find("distal_limit"), "clutch.distal_limit");
    const Value* pairs = clutch->find("pairs");
    if (!pairs || !pairs->is_array()) s.bad("clutch.pairs", "an array", s.describe(pairs));
    for (std::size_t i = 0; i < pairs->array.size(); ++i) {
      const std::string m = "clutch.pairs[" + std::to_string(i) + "]";
      const Value& pr = pairs->array[i];
      s.only(pr, m, {"proximal", "distal"});
      const Value* a = pr.find("proximal");
      const Value* b = pr.find("distal");
      if (!a || !a->is_string()) s.bad(m + ".proximal", "a joint name", s.describe(a));
      if (!b || !b->is_string()) s.bad(m + ".distal", "a joint name", s.describe(b));
      ClutchPair pair{s.joint(a->string, m + ".proximal"), s.joint(b->string, m + ".distal")};
      if (hand.joints[pair.distal_joint].mimic_joint != pair.proximal_joint)
        s.bad(m + ".distal", "a mimic of \"" + a->string + "\"", "\"" + b->string + "\", which is not");
      hand.clutch.pairs.push_back(pair);
    }
  }
}

}  // namespace

HandModel load_hand(const std::string& urdf_path, const std::string& sidecar_path,
                    const std::vector<std::string>& package_dirs) {
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) fail("hand URDF '", urdf_path, "': expected a readable URDF file, got none at that path");
  std::ostringstream text;
  text << in.rdbuf();
  detail::check_xml(text.str(), "hand URDF '" + urdf_path + "'");

  urdf::ModelInterfaceSharedPtr model;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(console_mutex());
    CollectMessages collector;
    console_bridge::useOutputHandler(&collector);
    try {
      model = urdf::parseURDF(text.str());
    } catch (const std::exception& e) {
      model.reset();
      messages = e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    if (messages.empty()) messages = collector.text();
  }
  if (!model)
    fail("hand URDF '", urdf_path, "': expected a valid URDF, got one urdfdom rejects: ",
         messages.empty() ? std::string("(no message)") : messages);
  if (!model->getRoot()) fail("hand URDF '", urdf_path, "': expected a root link, got none");

  HandModel hand;
  hand.name = model->getName();
  hand.urdf_path = urdf_path;
  const fs::path urdf_dir = fs::path(urdf_path).parent_path();

  // Depth-first from the root, children by joint name, so the DOF numbering never depends on
  // map order inside urdfdom.
  std::function<void(const urdf::Link&, int)> visit = [&](const urdf::Link& link, int parent_joint) {
    const int index = static_cast<int>(hand.links.size());
    Link out;
    out.name = link.name;
    out.parent_joint = parent_joint;
    for (const auto& c : link.collision_array)
      if (c) out.collisions.push_back(convert_geometry(*c, urdf_dir, package_dirs, urdf_path, link.name));
    hand.links.push_back(std::move(out));
    if (parent_joint >= 0) hand.joints[parent_joint].child_link = index;
    std::vector<urdf::JointSharedPtr> children = link.child_joints;
    std::sort(children.begin(), children.end(),
              [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const auto& j : children) {
      Joint joint;
      joint.name = j->name;
      joint.parent_link = index;
      joint.origin = to_isometry(j->parent_to_joint_origin_transform);
      switch (j->type) {
        case urdf::Joint::REVOLUTE: joint.type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: joint.type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: joint.type = JointType::Prismatic; break;
        case urdf::Joint::FIXED: joint.type = JointType::Fixed; break;
        default:
          fail("hand URDF '", urdf_path, "': joint \"", j->name,
               "\": expected a revolute, continuous, prismatic or fixed joint, got another type");
      }
      if (joint.type != JointType::Fixed) {
        const Vec3 axis(j->axis.x, j->axis.y, j->axis.z);
        if (!(axis.norm() > 1e-12))
          fail("hand URDF '", urdf_path, "': joint \"", j->name, "\": expected a non-zero axis, got zero");
        joint.axis = axis.normalized();
      }
      if (j->limits) {
        joint.effort = j->limits->effort;
        joint.velocity = j->limits->velocity;
        if (joint.type == JointType::Revolute || joint.type == JointType::Prismatic) {
          joint.lower = j->limits->lower;
          joint.upper = j->limits->upper;
          if (!(joint.lower <= joint.upper))
            fail("hand URDF '", urdf_path, "': joint \"", j->name,
                 "\": expected lower <= upper limit, got ", joint.lower, " > ", joint.upper);
        }
      }
      if (joint.type == JointType::Fixed) joint.lower = joint.upper = 0.0;
      const int jindex = static_cast<int>(hand.joints.size());
      hand.joints.push_back(joint);
      const urdf::LinkConstSharedPtr child = model->getLink(j->child_link_name);
      if (!child)
        fail("hand URDF '", urdf_path, "': joint \"", j->name, "\": expected child link \"",
             j->child_link_name, "\", got no such link");
      visit(*child, jindex);
    }
  };
  visit(*model->getRoot(), -1);

  // Mimic couplings, resolved to actuated leaders (a mimic of a mimic composes).
  std::vector<std::string> mimic_of(hand.joints.size());
  std::vector<std::pair<double, double>> coupling(hand.joints.size(), {1.0, 0.0});
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    const urdf::JointConstSharedPtr j = model->getJoint(hand.joints[i].name);
    if (j->mimic && hand.joints[i].type != JointType::Fixed) {
      mimic_of[i] = j->mimic->joint_name;
      coupling[i] = {j->mimic->multiplier, j->mimic->offset};
      if (hand.joint_index(mimic_of[i]) < 0)
        fail("hand URDF '", urdf_path, "': joint \"", hand.joints[i].name,
             "\": expected its mimic to name a joint of the hand, got unknown joint \"",
             mimic_of[i], "\" (broken mimic)");
    }
  }
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    if (mimic_of[i].empty()) continue;
    double multiplier = coupling[i].first, offset = coupling[i].second;
    std::set<std::size_t> seen{i};
    std::size_t leader = static_cast<std::size_t>(hand.joint_index(mimic_of[i]));
    while (!mimic_of[leader].empty()) {
      if (!seen.insert(leader).second)
        fail("hand URDF '", urdf_path, "': joint \"", hand.joints[i].name,
             "\": expected a mimic chain ending at an actuated joint, got a cycle (broken mimic)");
      offset = multiplier * coupling[leader].second + offset;
      multiplier *= coupling[leader].first;
      leader = static_cast<std::size_t>(hand.joint_index(mimic_of[leader]));
    }
    if (hand.joints[leader].type == JointType::Fixed)
      fail("hand URDF '", urdf_path, "': joint \"", hand.joints[i].name, "\": expected to mimic a "
           "moving joint, got fixed joint \"", hand.joints[leader].name, "\" (broken mimic)");
    hand.joints[i].mimic_joint = static_cast<int>(leader);
    hand.joints[i].multiplier = multiplier;
    hand.joints[i].offset = offset;
  }
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    Joint& joint = hand.joints[i];
    if (joint.type == JointType::Fixed || joint.mimic_joint >= 0) continue;
    joint.dof = hand.n_dofs();
    hand.dof_joints.push_back(static_cast<int>(i));
  }

  std::string sidecar = sidecar_path;
  if (sidecar.empty()) {
    fs::path p(urdf_path);
    sidecar = (p.parent_path() / (p.stem().string() + ".hand.json")).string();
  }
  hand.sidecar_path = sidecar;
  read_sidecar(hand, sidecar);
  return hand;
}

namespace {

void require_q(const HandModel& hand, const Eigen::Ref<const VectorX>& q, const char* name) {
  if (q.size() != hand.n_dofs())
    fail(name, ": expected ", hand.n_dofs(), " values (the actuated joints of hand '", hand.name,
         "'), got ", q.size());
  detail::require_finite(q, name);
}

}  // namespace

VectorX joint_positions(const HandModel& hand, const Eigen::Ref<const VectorX>& q) {
  require_q(hand, q, "q");
  VectorX out = VectorX::Zero(static_cast<Eigen::Index>(hand.joints.size()));
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    const Joint& j = hand.joints[i];
    if (j.dof >= 0) out[i] = q[j.dof];
  }
  for (std::size_t i = 0; i < hand.joints.size(); ++i) {
    const Joint& j = hand.joints[i];
    if (j.mimic_joint >= 0) out[i] = j.multiplier * out[j.mimic_joint] + j.offset;
  }
  return out;
}

VectorX clamp_to_limits(const HandModel& hand, const Eigen::Ref<const VectorX>& q) {
  require_q(hand, q, "q");
  return q.cwiseMax(hand.lower_limits()).cwiseMin(hand.upper_limits());
}

std::vector<Eigen::Isometry3d> link_poses_from_joints(const HandModel& hand,
                                                      const Eigen::Ref<const VectorX>& joint_values,
                                                      const Eigen::Isometry3d& root_pose) {
  if (joint_values.size() != static_cast<Eigen::Index>(hand.joints.size()))
    fail("joint_values: expected ", hand.joints.size(), " values (every joint of hand '", hand.name,
         "'), got ", joint_values.size());
  detail::require_finite(joint_values, "joint_values");
  std::vector<Eigen::Isometry3d> poses(hand.links.size(), Eigen::Isometry3d::Identity());
  poses[hand.root_link] = root_pose;
  // Links are stored parents first, so one forward pass suffices.
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    const int ji = hand.links[l].parent_joint;
    if (ji < 0) continue;
    const Joint& j = hand.joints[ji];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    const double value = joint_values[ji];
    if (j.type == JointType::Revolute || j.type == JointType::Continuous)
      motion.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
    else if (j.type == JointType::Prismatic)
      motion.translation() = value * j.axis;
    poses[l] = poses[j.parent_link] * j.origin * motion;
  }
  return poses;
}

std::vector<Eigen::Isometry3d> link_poses(const HandModel& hand, const Eigen::Ref<const VectorX>& q,
                                          const Eigen::Isometry3d& root_pose) {
  return link_poses_from_joints(hand, joint_positions(hand, q), root_pose);
}

Eigen::Isometry3d thumb_contact_frame(const HandModel& hand) {
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  const Vec3 x = hand.thumb.contact_normal;
  const Vec3 z = hand.thumb.pointing;
  frame.linear().col(0) = x;
  frame.linear().col(1) = z.cross(x);
  frame.linear().col(2) = z;
  frame.translation() = hand.thumb.contact_point;
  return frame;
}

Eigen::Isometry3d root_pose_for_link(const HandModel& hand, const Eigen::Ref<const VectorX>& q,
                                     int link, const Eigen::Isometry3d& link_world) {
  if (link < 0 || link >= static_cast<int>(hand.links.size()))
    fail("link: expected an index in [0, ", hand.links.size(), "), got ", link);
  const std::vector<Eigen::Isometry3d> poses = link_poses(hand, q);
  return link_world * poses[link].inverse();
}

Eigen::Isometry3d root_pose_for_thumb(const HandModel& hand, const Eigen::Ref<const VectorX>& q,
                                      const Eigen::Isometry3d& thumb_frame_world) {
  if (hand.thumb.tip_link < 0) fail("hand: expected a thumb chain, got none");
  return root_pose_for_link(hand, q, hand.thumb.tip_link,
                            thumb_frame_world * thumb_contact_frame(hand).inverse());
}

VectorX synergy_posture(const HandModel& hand, const Eigen::Ref<const VectorX>& coefficients) {
  if (hand.synergies.basis.rows() == 0)
    fail("hand '", hand.name, "': expected synergies in its sidecar, got none");
  if (coefficients.size() != hand.synergies.basis.rows())
    fail("coefficients: expected ", hand.synergies.basis.rows(), " values (one per synergy), got ",
         coefficients.size());
  detail::require_finite(coefficients, "coefficients");
  const VectorX q = hand.synergies.mean + hand.synergies.basis.transpose() * coefficients;
  return clamp_to_limits(hand, q);
}

}  // namespace taskwrench
