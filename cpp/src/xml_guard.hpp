// Private: a defensive pre-check of XML text (URDF) before a DOM parser sees it. tinyxml2 recurses
// once per nesting level (a file 100,000 elements deep overflows the stack) and urdfdom drops a
// shape whose sizes do not parse as finite numbers instead of refusing it, so both are checked
// here first, in one bounded, non-recursive pass.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace taskwrench::detail {

struct XmlLimits {
  std::size_t max_bytes = std::size_t(64) << 20;  ///< larger files are refused
  int max_depth = 256;                            ///< deepest element nesting allowed
};

/// Throws InvalidArgument, prefixed with `what` (e.g. "hand URDF 'a.urdf'") and naming the line,
/// when `text` is larger than the limits allow, nests deeper than limits.max_depth, has an
/// unterminated tag, comment, CDATA or processing instruction, declares a DOCTYPE with an
/// internal subset (entity definitions), or when a URDF numeric attribute (box size, cylinder
/// radius and length, sphere radius, mesh scale, origin xyz and rpy, axis xyz, limit, mimic,
/// mass, inertia, dynamics) is not a list of finite numbers.
void check_xml(std::string_view text, const std::string& what, const XmlLimits& limits = {});

}  // namespace taskwrench::detail
