// Private: a defensive pre-check of XML text (URDF) before a DOM parser sees it. tinyxml2 recurses
// once per nesting level (a file 100,000 elements deep overflows the stack) and urdfdom drops a
// shape whose sizes do not parse as finite numbers instead of refusing it, so both are checked
// here first, in one bounded, non-recursive pass.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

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
/// mass, inertia, dynamics; capsule radius and length) is not a list of finite numbers.
void check_xml(std::string_view text, const std::string& what, const XmlLimits& limits = {});

/// One `<capsule radius="r" length="l"/>` collision geometry of a URDF: the pybullet / Drake
/// extension (length = the distance between the cap centres) that urdfdom does not read.
struct UrdfCapsule {
  std::string link;    ///< the <link> it belongs to
  int collision = 0;   ///< index of its <collision> among the link's <collision> children
  double radius = 0.0, length = 0.0;  ///< m, as written (full length)
};

/// The URDF text with every capsule geometry (the first child of a <geometry>) renamed to a
/// cylinder of the same radius and length, which urdfdom reads, and the capsules of the links'
/// <collision> elements in document order; the text is checked as by check_xml first. Throws
/// InvalidArgument naming the line and the link when a capsule lacks its radius or length, or
/// when radius <= 0 or length < 0.
std::string rename_urdf_capsules(std::string_view text, const std::string& what,
                                 std::vector<UrdfCapsule>& capsules, const XmlLimits& limits = {});

}  // namespace taskwrench::detail
