#include <taskwrench/hand_model.hpp>

// Loading a hand, the URDF part: links, joints, limits, mimics and collision geometry through
// urdfdom (meshes through assimp, reduced to their convex hulls); then the sidecar. urdfdom has no
// capsule: a `<capsule radius length>` geometry (the pybullet / Drake extension, length between
// the cap centres) is renamed to a cylinder for urdfdom and turned back into a capsule here.

#include <algorithm>
#include <console_bridge/console.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <taskwrench/mesh.hpp>
#include <urdf_parser/urdf_parser.h>

#include "check.hpp"
#include "hull3d.hpp"
#include "tolerances.hpp"
#include "xml_guard.hpp"

namespace taskwrench {

using detail::fail;
namespace fs = std::filesystem;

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

// URDF sizes are full: a box's sides and a cylinder's length. Halved here, the file boundary, to
// the half sizes of shape.hpp (exact in binary).
LinkCollision convert_geometry(const urdf::Collision& collision, const fs::path& urdf_dir,
                               const std::vector<std::string>& package_dirs,
                               const std::string& urdf_path, const std::string& link,
                               const detail::UrdfCapsule* capsule) {
  LinkCollision out;
  out.origin = to_isometry(collision.origin);
  Shape& shape = out.shape;
  const urdf::GeometrySharedPtr& g = collision.geometry;
  if (!g) fail("hand URDF '", urdf_path, "': link \"", link, "\": expected a collision geometry, got none");
  if (capsule) {
    // Renamed from <capsule> by rename_urdf_capsules: urdfdom read it as a cylinder.
    if (g->type != urdf::Geometry::CYLINDER)
      fail("hand URDF '", urdf_path, "': link \"", link,
           "\": expected the capsule geometry to read as a cylinder, got another type");
    shape.type = ShapeType::Capsule;
    shape.half_sizes = Vec3(capsule->radius, 0.5 * capsule->length, 0.0);
    return out;
  }
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*g);
      shape.type = ShapeType::Box;
      shape.half_sizes = 0.5 * Vec3(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(*g);
      shape.type = ShapeType::Cylinder;
      shape.half_sizes = Vec3(cyl.radius, 0.5 * cyl.length, 0.0);
      break;
    }
    case urdf::Geometry::SPHERE: {
      shape.type = ShapeType::Sphere;
      shape.half_sizes = Vec3(static_cast<const urdf::Sphere&>(*g).radius, 0.0, 0.0);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      shape.type = ShapeType::ConvexHull;
      out.mesh_file = resolve_mesh_path(m.filename, urdf_dir, package_dirs, urdf_path, link);
      TriangleMesh mesh;
      try {
        mesh = load_mesh(out.mesh_file);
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
           "\": expected box, cylinder, sphere, capsule or mesh geometry, got an unknown type");
  }
  return out;
}

}  // namespace

HandDescription parse_urdf(const std::string& urdf_path,
                           const std::vector<std::string>& package_dirs) {
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) fail("hand URDF '", urdf_path, "': expected a readable URDF file, got none at that path");
  std::ostringstream text;
  text << in.rdbuf();
  // urdfdom's XML parser recurses per element and reads NaN sizes as given: bounded depth and
  // finite geometry are checked first, in the same pass that renames capsules for urdfdom.
  std::vector<detail::UrdfCapsule> capsules;
  const std::string urdf_text =
      detail::rename_urdf_capsules(text.str(), "hand URDF '" + urdf_path + "'", capsules);

  urdf::ModelInterfaceSharedPtr model;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(console_mutex());
    CollectMessages collector;
    console_bridge::useOutputHandler(&collector);
    try {
      model = urdf::parseURDF(urdf_text);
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

  std::map<std::pair<std::string, int>, const detail::UrdfCapsule*> capsule_at;
  for (const auto& cap : capsules) capsule_at[{cap.link, cap.collision}] = &cap;

  HandDescription hand;
  hand.name = model->getName();
  hand.source = urdf_path;
  const fs::path urdf_dir = fs::path(urdf_path).parent_path();

  // Depth-first from the root, children by joint name, so the DOF numbering never depends on
  // map order inside urdfdom.
  std::function<void(const urdf::Link&, int)> visit = [&](const urdf::Link& link, int parent_joint) {
    const int index = static_cast<int>(hand.links.size());
    Link out;
    out.name = link.name;
    out.parent_joint = parent_joint;
    for (std::size_t k = 0; k < link.collision_array.size(); ++k) {
      const auto& c = link.collision_array[k];
      if (!c) continue;
      const auto found = capsule_at.find({link.name, static_cast<int>(k)});
      const detail::UrdfCapsule* capsule = found == capsule_at.end() ? nullptr : found->second;
      out.collisions.push_back(
          convert_geometry(*c, urdf_dir, package_dirs, urdf_path, link.name, capsule));
    }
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
        if (!(axis.norm() > detail::tol::kZeroLength))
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
      MimicSpec mimic;
      if (j->mimic && joint.type != JointType::Fixed)
        mimic = {j->mimic->joint_name, j->mimic->multiplier, j->mimic->offset};
      hand.mimics.push_back(mimic);
      const urdf::LinkConstSharedPtr child = model->getLink(j->child_link_name);
      if (!child)
        fail("hand URDF '", urdf_path, "': joint \"", j->name, "\": expected child link \"",
             j->child_link_name, "\", got no such link");
      visit(*child, jindex);
    }
  };
  visit(*model->getRoot(), -1);
  return hand;
}

HandModel load_hand(const std::string& urdf_path, const std::string& sidecar_path,
                    const std::vector<std::string>& package_dirs, const HullOptions& hulls) {
  std::string sidecar = sidecar_path;
  if (sidecar.empty()) {
    fs::path p(urdf_path);
    sidecar = (p.parent_path() / (p.stem().string() + ".hand.json")).string();
  }
  return build_hand(parse_urdf(urdf_path, package_dirs), sidecar, hulls);
}

}  // namespace taskwrench
