#include "xml_guard.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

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

class Scanner {
 public:
  Scanner(std::string_view text, const std::string& what, const XmlLimits& limits)
      : s_(text), what_(what), limits_(limits) {}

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
        advance_to(gt + 1);
        if (depth_ > 0) --depth_;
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
    for (;;) {
      while (i_ < s_.size() && space(s_[i_])) advance_to(i_ + 1);
      if (i_ >= s_.size()) unterminated("tag <" + std::string(name) + ">", start_line);
      if (s_[i_] == '>') {
        advance_to(i_ + 1);
        if (++depth_ > limits_.max_depth)
          fail(what_, ": line ", start_line, ": expected elements nested at most ",
               limits_.max_depth, " deep, got deeper (at <", name, ">)");
        return;
      }
      if (s_[i_] == '/') {
        if (i_ + 1 < s_.size() && s_[i_ + 1] == '>') {
          advance_to(i_ + 2);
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
    }
  }

  std::string_view s_;
  const std::string& what_;
  const XmlLimits& limits_;
  std::size_t i_ = 0, line_ = 1;
  int depth_ = 0;
};

}  // namespace

void check_xml(std::string_view text, const std::string& what, const XmlLimits& limits) {
  if (text.size() > limits.max_bytes)
    fail(what, ": expected at most ", limits.max_bytes, " bytes of XML, got ", text.size());
  Scanner(text, what, limits).run();
}

}  // namespace taskwrench::detail
