#include <taskwrench/thumb_regions.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

#include "check.hpp"
#include "json.hpp"
#include "tolerances.hpp"

namespace taskwrench {

namespace {

std::string hex(const std::array<std::uint8_t, 3>& c) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c[0], c[1], c[2]);
  return text;
}

Points six_axes() {
  Points axes(6, 3);
  axes << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  return axes;
}

}  // namespace

std::array<std::uint8_t, 3> parse_hex_color(const std::string& text, const std::string& name) {
  auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  bool ok = text.size() == 7 && text[0] == '#';
  std::array<std::uint8_t, 3> color{};
  for (int k = 0; ok && k < 3; ++k) {
    const int hi = digit(text[1 + 2 * k]), lo = digit(text[2 + 2 * k]);
    ok = hi >= 0 && lo >= 0;
    if (ok) color[k] = static_cast<std::uint8_t>(16 * hi + lo);
  }
  if (!ok) detail::fail(name, ": expected a colour \"#rrggbb\", got \"", text, "\"");
  return color;
}

Vec3 parse_axis(const std::string& text, const std::string& name) {
  std::string axis = text;
  double sign = 1.0;
  if (!axis.empty() && (axis[0] == '+' || axis[0] == '-')) {
    sign = axis[0] == '-' ? -1.0 : 1.0;
    axis = axis.substr(1);
  }
  if (axis == "x" || axis == "X") return Vec3(sign, 0, 0);
  if (axis == "y" || axis == "Y") return Vec3(0, sign, 0);
  if (axis == "z" || axis == "Z") return Vec3(0, 0, sign);
  detail::fail(name, ": expected an axis \"+x\", \"-x\", \"+y\", \"-y\", \"+z\" or \"-z\", got \"",
               text, "\"");
}

ThumbRegions unconstrained_thumb_regions(const TriangleMesh& mesh) {
  ThumbRegions out;
  ThumbRegion all;
  all.name = "all";
  all.color = {255, 255, 255};
  all.directions = six_axes();
  all.vertices.resize(static_cast<std::size_t>(mesh.vertices.rows()));
  for (std::size_t v = 0; v < all.vertices.size(); ++v) all.vertices[v] = static_cast<int>(v);
  out.regions.push_back(std::move(all));
  out.painted = false;
  out.warning = (mesh.source.empty() ? std::string("mesh") : "mesh '" + mesh.source + "'") +
                ": no painted thumb region; every vertex is a thumb site, thumb along +-x, +-y, +-z";
  return out;
}

ThumbRegions load_thumb_regions(const TriangleMesh& mesh, const std::string& sidecar_path) {
  if (sidecar_path.empty()) return unconstrained_thumb_regions(mesh);
  using detail::json::Value;
  const Value doc = detail::json::parse_file(sidecar_path);
  const std::string& f = sidecar_path;
  if (!doc.is_object())
    detail::fail(f, ": expected a JSON object at the top, got ", detail::json::kind_name(doc.kind));
  if (const Value* format = doc.find("format");
      format && !(format->is_string() && format->string.rfind("taskwrench.thumb_regions/", 0) == 0))
    detail::fail(f, ": \"format\": expected \"taskwrench.thumb_regions/1\", got ",
                 format->is_string() ? "\"" + format->string + "\"" : kind_name(format->kind));
  const Value* regions = doc.find("regions");
  if (!regions || !regions->is_array())
    detail::fail(f, ": \"regions\": expected an array of regions, got ",
                 regions ? detail::json::kind_name(regions->kind) : "nothing");
  if (regions->array.empty()) {
    ThumbRegions out = unconstrained_thumb_regions(mesh);
    out.warning += " (sidecar '" + f + "' lists no region)";
    return out;
  }

  ThumbRegions out;
  out.painted = true;
  for (std::size_t i = 0; i < regions->array.size(); ++i) {
    const Value& entry = regions->array[i];
    const std::string here = f + ": regions[" + std::to_string(i) + "]";
    if (!entry.is_object())
      detail::fail(here, ": expected an object, got ", detail::json::kind_name(entry.kind));
    for (const auto& [key, value] : entry.object)
      if (key != "name" && key != "color" && key != "directions")
        detail::fail(here, ": expected members \"name\", \"color\", \"directions\", got \"", key,
                     "\"");
    const Value* color = entry.find("color");
    if (!color || !color->is_string())
      detail::fail(here, ".color: expected a string \"#rrggbb\", got ",
                   color ? detail::json::kind_name(color->kind) : "nothing");
    ThumbRegion region;
    region.color = parse_hex_color(color->string, here + ".color");
    for (const ThumbRegion& earlier : out.regions)
      if (earlier.color == region.color)
        detail::fail(here, ".color: expected each colour once, got ", hex(region.color), " again");
    if (const Value* name = entry.find("name")) {
      if (!name->is_string())
        detail::fail(here, ".name: expected a string, got ", detail::json::kind_name(name->kind));
      region.name = name->string;
    } else {
      region.name = hex(region.color);
    }
    const Value* directions = entry.find("directions");
    if (!directions || !directions->is_array() || directions->array.empty())
      detail::fail(here, ".directions: expected a non-empty array of axes or vectors, got ",
                   directions ? (directions->is_array() ? "an empty array"
                                                        : detail::json::kind_name(directions->kind))
                              : "nothing");
    region.directions.resize(static_cast<Eigen::Index>(directions->array.size()), 3);
    for (std::size_t d = 0; d < directions->array.size(); ++d) {
      const Value& dir = directions->array[d];
      const std::string dname = here + ".directions[" + std::to_string(d) + "]";
      Vec3 v;
      if (dir.is_string()) {
        v = parse_axis(dir.string, dname);
      } else if (dir.is_array() && dir.array.size() == 3 &&
                 std::all_of(dir.array.begin(), dir.array.end(),
                             [](const Value& x) { return x.is_number(); })) {
        v = Vec3(dir.array[0].number, dir.array[1].number, dir.array[2].number);
        if (!(v.norm() > detail::tol::kZeroLength))
          detail::fail(dname, ": expected a non-zero vector, got [", v.transpose(), "]");
        v.normalize();
      } else {
        detail::fail(dname, ": expected an axis string or a vector [x, y, z], got ",
                     detail::json::kind_name(dir.kind));
      }
      region.directions.row(static_cast<Eigen::Index>(d)) = v.transpose();
    }
    for (Eigen::Index v = 0; v < mesh.colors.rows(); ++v)
      if (mesh.colors(v, 0) == region.color[0] && mesh.colors(v, 1) == region.color[1] &&
          mesh.colors(v, 2) == region.color[2])
        region.vertices.push_back(static_cast<int>(v));
    if (region.vertices.empty())
      detail::fail(f, ": colour ", hex(region.color), " (region \"", region.name,
                   "\") matches no vertex of mesh '", mesh.source, "'",
                   mesh.has_colors() ? "" : ", which has no vertex colours");
    out.regions.push_back(std::move(region));
  }
  return out;
}

}  // namespace taskwrench
