#include "hand_sidecar.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "check.hpp"
#include "json.hpp"
#include "tolerances.hpp"

namespace taskwrench::detail {

using json::kind_name;
using json::Value;
namespace fs = std::filesystem;

namespace {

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

}  // namespace

Value parse_sidecar(const std::string& path) {
  if (!fs::exists(path))
    fail("hand sidecar '", path, "': expected a JSON file naming the thumb chain (no thumb chain "
         "without it), got no such file (draft one with: taskwrench hand init HAND_FILE --thumb "
         "LINK --out SIDECAR)");
  return json::parse_file(path);
}

std::vector<SidecarCoupling> read_couplings(const HandModel& hand, const Value& doc,
                                            const std::string& path) {
  std::vector<SidecarCoupling> out;
  const Value* couplings = doc.is_object() ? doc.find("couplings") : nullptr;
  if (!couplings) return out;
  const Sidecar s{path, &hand};
  if (!couplings->is_object())
    s.bad("\"couplings\"", "an object {joint: {\"follows\": ...}}", s.describe(couplings));
  for (const auto& [follower, spec] : couplings->object) {
    const std::string m = "couplings." + follower;
    SidecarCoupling c;
    c.follower = s.joint(follower, m);
    s.only(spec, m, {"follows", "ratio", "offset"});
    const Value* follows = spec.find("follows");
    if (!follows || !follows->is_string())
      s.bad(m + ".follows", "the name of the joint it follows", s.describe(follows));
    c.leader = s.joint(follows->string, m + ".follows");
    c.ratio = s.number(spec.find("ratio"), m + ".ratio");
    if (const Value* offset = spec.find("offset")) c.offset = s.number(offset, m + ".offset");
    if (!std::isfinite(c.ratio) || !std::isfinite(c.offset))
      s.bad(m, "a finite ratio and offset", "a non-finite one");
    if (hand.joints[static_cast<std::size_t>(c.follower)].type == JointType::Fixed)
      s.bad(m, "a moving joint to couple", "fixed joint \"" + follower + "\"");
    if (c.leader == c.follower) s.bad(m + ".follows", "another joint", "the joint itself");
    out.push_back(c);
  }
  return out;
}

void read_sidecar(HandModel& hand, const Value& doc, const std::string& path) {
  const Sidecar s{path, &hand};
  s.only(doc, "top level",
         {"format", "name", "urdf", "mjcf", "mjcf_body", "palm_link", "thumb", "fingers", "grasp_types",
          "synergies", "clutch", "couplings"});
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
  if (!(n.norm() > tol::kZeroSidecarVector)) s.bad("thumb.contact_normal", "a non-zero vector", "zero");
  n.normalize();
  p -= p.dot(n) * n;  // only the part across the pad normal says where the thumb points
  if (!(p.norm() > tol::kZeroSidecarVector)) s.bad("thumb.pointing", "a vector not parallel to contact_normal", "a parallel one");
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
      const Joint& distal = hand.joints[static_cast<std::size_t>(pair.distal_joint)];
      if (distal.mimic_joint != pair.proximal_joint) {
        const double r = hand.clutch.ratio;
        const std::string now =
            distal.mimic_joint >= 0
                ? "coupled to \"" + hand.joints[static_cast<std::size_t>(distal.mimic_joint)].name + "\" instead"
                : std::string(distal.dof >= 0 ? "an independent joint" : "a fixed joint");
        std::ostringstream fix;
        fix << "\"" << b->string << "\", which is " << now << ". The clutch needs the distal "
            << "joint to follow the proximal one. Either add <mimic joint=\"" << a->string
            << "\" multiplier=\"" << r << "\" offset=\"0\"/> to joint \"" << b->string
            << "\" in the model, or add \"couplings\": {\"" << b->string << "\": {\"follows\": \""
            << a->string << "\", \"ratio\": " << r << ", \"offset\": 0}} to this sidecar";
        s.bad(m + ".distal", "a joint coupled to \"" + a->string + "\"", fix.str());
      }
      hand.clutch.pairs.push_back(pair);
    }
  }
}

}  // namespace taskwrench::detail
