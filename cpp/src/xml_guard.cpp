#include "xml_guard.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "check.hpp"

namespace taskwrench::detail {

namespace {

// Attributes whose value must be one or more finite numbers, per URDF element.
bool numeric_attribute(std::string_view element, std::string_view attribute) {
  auto any = [&](std::initializer_list<const char*> names) {
    for (const char* n : names)
      if (attribute == n) return true;
    return false;
  };
  if (element == "box") return any({"size"});
  if (element == "cylinder") return any({"radius", "length"});
  if (element == "sphere") return any({"radius"});
  if (element == "capsule") return any({"radius", "length"});
  if (element == "mesh") return any({"scale"});
  if (element == "origin") return any({"xyz", "rpy"});
  if (element == "axis") return any({"xyz"});
  if (element == "limit") return any({"lower", "upper", "effort", "velocity"});
  if (element == "mimic") return any({"multiplier", "offset"});
  if (element == "mass") return any({"value"});
  if (element == "inertia") return any({"ixx", "ixy", "ixz", "iyy", "iyz", "izz"});
  if (element == "dynamics") return any({"damping", "friction"});
  if (element == "safety_controller")
    return any({"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"});
  return false;
}

bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

bool finite_numbers(std::string_view value) {
  std::string text(value);  // strtod needs a terminator
  const char* p = text.c_str();
  int count = 0;
  for (;;) {
    while (*p && space(*p)) ++p;
    if (!*p) break;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v) || (*end && !space(*end))) return false;
    ++count;
    p = end;
  }
  return count > 0;
}

// The spans of a URDF's capsule element names (open and close tags), to become "cylinder".
using Spans = std::vector<std::pair<std::size_t, std::size_t>>;

class Scanner {
 public:
  Scanner(std::string_view text, const std::string& what, const XmlLimits& limits,
          std::vector<UrdfCapsule>* capsules = nullptr)
      : s_(text), what_(what), limits_(limits), capsules_(capsules) {}

  const Spans& renames() const { return renames_; }

  void run() {
    while (i_ < s_.size()) {
      const std::size_t lt = s_.find('<', i_);
      if (lt == std::string_view::npos) break;
      advance_to(lt);
      if (starts("<!--")) {
        skip_past("-->", "comment");
      } else if (starts("<![CDATA[")) {
        skip_past("]]>", "CDATA section");
      } else if (starts("<?")) {
        skip_past("?>", "processing instruction");
      } else if (starts("<!")) {
        const std::size_t start_line = line_;
        const std::size_t gt = s_.find('>', i_);
        const std::size_t bracket = s_.find('[', i_);
        if (bracket != std::string_view::npos && (gt == std::string_view::npos || bracket < gt))
          fail(what_, ": line ", start_line,
               ": expected no DOCTYPE internal subset (entity definitions), got one");
        if (gt == std::string_view::npos) unterminated("declaration", start_line);
        advance_to(gt + 1);
      } else if (starts("</")) {
        const std::size_t start_line = line_;
        const std::size_t gt = s_.find('>', i_);
        if (gt == std::string_view::npos) unterminated("closing tag", start_line);
        if (capsules_ && !stack_.empty() && stack_.back().renamed && starts("</capsule"))
          renames_.emplace_back(i_ + 2, std::strlen("capsule"));
        advance_to(gt + 1);
        if (depth_ > 0) --depth_;
        if (!stack_.empty()) stack_.pop_back();
      } else {
        open_tag();
      }
    }
  }

 private:
  bool starts(const char* p) const { return s_.substr(i_, std::strlen(p)) == p; }

  void advance_to(std::size_t j) {
    for (; i_ < j && i_ < s_.size(); ++i_)
      if (s_[i_] == '\n') ++line_;
  }

  [[noreturn]] void unterminated(const std::string& what, std::size_t line) const {
    fail(what_, ": line ", line, ": expected the ", what, " to end, got the end of the file");
  }

  void skip_past(const char* end, const char* what) {
    const std::size_t start_line = line_;
    const std::size_t at = s_.find(end, i_ + 1);
    if (at == std::string_view::npos) unterminated(what, start_line);
    advance_to(at + std::strlen(end));
  }

  void open_tag() {
    const std::size_t start_line = line_;
    advance_to(i_ + 1);
    const std::size_t name_start = i_;
    while (i_ < s_.size() && !space(s_[i_]) && s_[i_] != '>' && s_[i_] != '/') ++i_;
    const std::string_view name = s_.substr(name_start, i_ - name_start);
    if (name.empty()) fail(what_, ": line ", start_line, ": expected an element name after '<'");
    Attributes attributes;
    for (;;) {
      while (i_ < s_.size() && space(s_[i_])) advance_to(i_ + 1);
      if (i_ >= s_.size()) unterminated("tag <" + std::string(name) + ">", start_line);
      if (s_[i_] == '>') {
        advance_to(i_ + 1);
        if (++depth_ > limits_.max_depth)
          fail(what_, ": line ", start_line, ": expected elements nested at most ",
               limits_.max_depth, " deep, got deeper (at <", name, ">)");
        const bool renamed = capsules_ && element(name, name_start, attributes, start_line);
        if (capsules_) stack_.push_back({name, attribute(attributes, "name"), renamed});
        return;
      }
      if (s_[i_] == '/') {
        if (i_ + 1 < s_.size() && s_[i_ + 1] == '>') {
          advance_to(i_ + 2);
          if (capsules_) element(name, name_start, attributes, start_line);
          return;
        }
        fail(what_, ": line ", line_, ": expected '/>' in <", name, ">");
      }
      const std::size_t attr_start = i_;
      while (i_ < s_.size() && !space(s_[i_]) && s_[i_] != '=' && s_[i_] != '>' && s_[i_] != '/')
        ++i_;
      const std::string_view attr = s_.substr(attr_start, i_ - attr_start);
      while (i_ < s_.size() && space(s_[i_])) advance_to(i_ + 1);
      if (attr.empty() || i_ >= s_.size() || s_[i_] != '=')
        fail(what_, ": line ", line_, ": expected attribute=\"value\" in <", name, ">");
      advance_to(i_ + 1);
      while (i_ < s_.size() && space(s_[i_])) advance_to(i_ + 1);
      if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\''))
        fail(what_, ": line ", line_, ": expected a quoted value for ", attr, " in <", name, ">");
      const char quote = s_[i_];
      const std::size_t value_line = line_;
      const std::size_t close = s_.find(quote, i_ + 1);
      if (close == std::string_view::npos) unterminated("attribute value", value_line);
      const std::string_view value = s_.substr(i_ + 1, close - i_ - 1);
      advance_to(close + 1);
      if (numeric_attribute(name, attr) && !finite_numbers(value))
        fail(what_, ": line ", value_line, ": <", name, "> ", attr,
             ": expected finite numbers, got \"", std::string(value.substr(0, 80)), "\"");
      if (capsules_) attributes.emplace_back(attr, value);
    }
  }

  using Attributes = std::vector<std::pair<std::string_view, std::string_view>>;

  static std::string_view attribute(const Attributes& attributes, std::string_view key) {
    for (const auto& [k, v] : attributes)
      if (k == key) return v;
    return {};
  }

  struct Open {
    std::string_view name, name_attribute;
    bool renamed = false;  ///< a capsule whose closing tag is renamed too
    int children = 0;      ///< child elements seen so far
    int collisions = 0;    ///< <collision> children seen so far (of a <link>)
  };

  // The URDF meaning of an element about to open below stack_: a capsule that is the first child
  // of a link's collision or visual geometry is renamed (true); a collision's one is recorded.
  bool element(std::string_view name, std::size_t name_start, const Attributes& attributes,
               std::size_t line) {
    int first_child = -1;
    if (!stack_.empty()) first_child = stack_.back().children++;
    if (name == "collision" && stack_.size() == 2 && stack_[0].name == "robot" &&
        stack_[1].name == "link")
      ++stack_[1].collisions;
    if (name != "capsule" || stack_.size() != 4 || first_child != 0 || stack_[0].name != "robot" ||
        stack_[1].name != "link" || stack_[3].name != "geometry" ||
        (stack_[2].name != "collision" && stack_[2].name != "visual"))
      return false;
    const std::string link(stack_[1].name_attribute);
    const std::string_view r = attribute(attributes, "radius"), l = attribute(attributes, "length");
    if (r.empty() || l.empty())
      fail(what_, ": line ", line, ": link \"", link,
           "\": <capsule>: expected radius and length attributes (m), got ",
           r.empty() ? "no radius" : "a radius", " and ", l.empty() ? "no length" : "a length");
    // finite_numbers accepted them above; a capsule takes one number each.
    const auto number = [&](std::string_view value, const char* key) {
      const std::string text(value);
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      while (*end && space(*end)) ++end;
      if (*end)
        fail(what_, ": line ", line, ": link \"", link, "\": <capsule> ", key,
             ": expected one number (m), got \"", text.substr(0, 80), "\"");
      return v;
    };
    const double radius = number(r, "radius"), length = number(l, "length");
    if (!(radius > 0.0) || !(length >= 0.0))
      fail(what_, ": line ", line, ": link \"", link,
           "\": <capsule>: expected radius > 0 and length >= 0 (m, the distance between the cap "
           "centres), got radius ", radius, " and length ", length);
    renames_.emplace_back(name_start, name.size());
    if (stack_[2].name == "collision")
      capsules_->push_back({link, stack_[1].collisions - 1, radius, length});
    return true;
  }

  std::string_view s_;
  const std::string& what_;
  const XmlLimits& limits_;
  std::size_t i_ = 0, line_ = 1;
  int depth_ = 0;
  std::vector<UrdfCapsule>* capsules_;
  std::vector<Open> stack_;  // kept only while collecting capsules
  Spans renames_;
};

}  // namespace

void check_xml(std::string_view text, const std::string& what, const XmlLimits& limits) {
  if (text.size() > limits.max_bytes)
    fail(what, ": expected at most ", limits.max_bytes, " bytes of XML, got ", text.size());
  Scanner(text, what, limits).run();
}

std::string rename_urdf_capsules(std::string_view text, const std::string& what,
                                 std::vector<UrdfCapsule>& capsules, const XmlLimits& limits) {
  if (text.size() > limits.max_bytes)
    fail(what, ": expected at most ", limits.max_bytes, " bytes of XML, got ", text.size());
  capsules.clear();
  Scanner scanner(text, what, limits, &capsules);
  scanner.run();
  std::string out;
  out.reserve(text.size() + scanner.renames().size());
  std::size_t at = 0;
  for (const auto& [start, size] : scanner.renames()) {
    out.append(text.substr(at, start - at));
    out.append("cylinder");
    at = start + size;
  }
  out.append(text.substr(at));
  return out;
}

}  // namespace taskwrench::detail
