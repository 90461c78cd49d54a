#include "ply_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "check.hpp"

namespace taskwrench::detail {

namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<Type> parse_type(std::string_view t) {
  if (t == "char" || t == "int8") return Type::Int8;
  if (t == "uchar" || t == "uint8") return Type::UInt8;
  if (t == "short" || t == "int16") return Type::Int16;
  if (t == "ushort" || t == "uint16") return Type::UInt16;
  if (t == "int" || t == "int32") return Type::Int32;
  if (t == "uint" || t == "uint32") return Type::UInt32;
  if (t == "float" || t == "float32") return Type::Float32;
  if (t == "double" || t == "float64") return Type::Float64;
  return std::nullopt;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 8;
}

bool is_integral(Type t) { return t != Type::Float32 && t != Type::Float64; }

struct Property {
  std::string name;
  Type type = Type::Float32;       // the value type (the item type of a list)
  bool list = false;
  Type count_type = Type::UInt8;   // lists only
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t header_line = 0;
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

// Splits a header line into whitespace-separated words.
std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

constexpr std::size_t kMaxHeaderBytes = 1 << 20;
constexpr std::uint64_t kMaxListLength = 1 << 16;  // a polygon with more corners is not a mesh

// Reads one value of any type as a double, from the binary body, bounds-checked.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view body, std::size_t body_offset, bool big_endian,
               const std::string& path)
      : body_(body), offset_(body_offset), big_(big_endian), path_(path) {}

  double value(Type t, const char* what) {
    const std::size_t n = type_size(t);
    if (body_.size() - pos_ < n)
      fail("mesh file '", path_, "': expected ", what, " at byte ", offset_ + pos_,
           ", got the end of the file (truncated binary body)");
    unsigned char b[8];
    std::memcpy(b, body_.data() + pos_, n);
    pos_ += n;
    if (big_) std::reverse(b, b + n);  // x86 and ARM hosts are little-endian
    switch (t) {
      case Type::Int8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case Type::UInt8: return b[0];
      case Type::Int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::UInt16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::Int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::UInt32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::Float32: { float v; std::memcpy(&v, b, 4); return v; }
      case Type::Float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0.0;
  }
  std::size_t remaining() const { return body_.size() - pos_; }
  std::size_t position() const { return offset_ + pos_; }
  std::string where() const { return "byte " + std::to_string(position()); }
  void begin_item() {}
  void end_item() {}

 private:
  std::string_view body_;
  std::size_t offset_, pos_ = 0;
  bool big_;
  const std::string& path_;
};

// Reads the ASCII body one item per line (blank lines are skipped), so that a short or long line
// is reported where it is instead of shifting every later value.
class AsciiCursor {
 public:
  AsciiCursor(std::string_view body, std::size_t first_line, const std::string& path)
      : body_(body), line_(first_line), path_(path) {}

  void begin_item() {
    for (;;) {
      if (pos_ >= body_.size())
        fail("mesh file '", path_, "': expected more data at line ", line_,
             ", got the end of the file (the header's counts promise more items)");
      const std::size_t end = std::min(body_.find('\n', pos_), body_.size());
      std::string_view line = body_.substr(pos_, end - pos_);
      current_ = words(line);
      item_line_ = line_;
      pos_ = end + 1;
      ++line_;
      if (!current_.empty()) break;
    }
    token_ = 0;
  }

  void end_item() {
    if (token_ != current_.size())
      fail("mesh file '", path_, "': line ", item_line_, ": expected ", token_,
           " values, got ", current_.size());
  }

  double value(Type t, const char* what) {
    if (token_ >= current_.size())
      fail("mesh file '", path_, "': line ", item_line_, ": expected ", what, " (value ",
           token_ + 1, "), got the end of the line");
    const std::string_view tok = current_[token_++];
    const char* first = tok.data();
    const char* last = tok.data() + tok.size();
    if (is_integral(t)) {
      long long v = 0;
      auto [ptr, ec] = std::from_chars(first, last, v);
      if (ec != std::errc() || ptr != last)
        fail("mesh file '", path_, "': line ", item_line_, ": expected an integer for ", what,
             ", got '", tok, "'");
      return static_cast<double>(v);
    }
    if (*first == '+') ++first;  // from_chars refuses a leading plus
    double v = 0.0;
    auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec == std::errc::result_out_of_range) v = std::numeric_limits<double>::infinity();
    else if (ec != std::errc() || ptr != last)
      fail("mesh file '", path_, "': line ", item_line_, ": expected a number for ", what,
           ", got '", tok, "'");
    return t == Type::Float32 ? static_cast<double>(static_cast<float>(v)) : v;
  }

  std::size_t remaining() const { return body_.size() - std::min(pos_, body_.size()); }
  std::string where() const { return "line " + std::to_string(item_line_); }

  void expect_end() {
    while (pos_ < body_.size()) {
      const std::size_t end = std::min(body_.find('\n', pos_), body_.size());
      if (!words(body_.substr(pos_, end - pos_)).empty())
        fail("mesh file '", path_, "': line ", line_,
             ": expected the end of the data (the header's counts are all read), got more");
      pos_ = end + 1;
      ++line_;
    }
  }

 private:
  std::string_view body_;
  std::size_t pos_ = 0, line_, item_line_ = 0, token_ = 0;
  std::vector<std::string_view> current_;
  const std::string& path_;
};

std::uint8_t color_byte(double v, Type t) {
  if (t == Type::Float32 || t == Type::Float64) v *= 255.0;
  if (!(v > 0.0)) return 0;  // also NaN
  if (v >= 255.0) return 255;
  return static_cast<std::uint8_t>(std::lround(v));
}

template <typename Cursor>
void read_body(Cursor& cur, const std::vector<Element>& elements, std::uint64_t vertex_count,
               const std::string& path, PlyData& out) {
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    // Roles of the vertex and face properties.
    int xyz[3] = {-1, -1, -1}, rgb[3] = {-1, -1, -1}, indices = -1;
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      const std::string& n = e.properties[p].name;
      const bool scalar = !e.properties[p].list;
      if (is_vertex && scalar) {
        if (n == "x") xyz[0] = int(p);
        if (n == "y") xyz[1] = int(p);
        if (n == "z") xyz[2] = int(p);
        if (n == "red" || n == "diffuse_red") rgb[0] = int(p);
        if (n == "green" || n == "diffuse_green") rgb[1] = int(p);
        if (n == "blue" || n == "diffuse_blue") rgb[2] = int(p);
      }
      if (is_face && !scalar && (n == "vertex_indices" || n == "vertex_index")) indices = int(p);
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
      fail("mesh file '", path, "': header line ", e.header_line,
           ": expected the vertex element to have scalar properties x, y and z");
    const bool colored = is_vertex && rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0;
    // Every item takes at least one byte per scalar (two in ASCII, with its separator): a count
    // the remaining bytes cannot hold is refused before anything is allocated for it.
    std::uint64_t min_bytes = 0;
    for (const Property& p : e.properties)
      min_bytes += p.list ? type_size(p.count_type) : type_size(p.type);
    if (std::is_same_v<Cursor, AsciiCursor>) min_bytes = 2 * e.properties.size();
    if (min_bytes == 0) min_bytes = 1;
    if (e.count > (cur.remaining() + 1) / min_bytes)
      fail("mesh file '", path, "': header line ", e.header_line, ": element ", e.name,
           " declares ", e.count, " items, got data for at most ",
           (cur.remaining() + 1) / min_bytes);
    if (is_vertex) {
      out.vertices.reserve(e.count);
      if (colored) out.colors.reserve(e.count);
    }
    std::vector<long long> corner;
    for (std::uint64_t item = 0; item < e.count; ++item) {
      cur.begin_item();
      Vec3 point = Vec3::Zero();
      std::array<std::uint8_t, 3> color{255, 255, 255};
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const Property& prop = e.properties[p];
        if (!prop.list) {
          const double v = cur.value(prop.type, prop.name.c_str());
          for (int k = 0; k < 3; ++k) {
            if (int(p) == xyz[k]) point[k] = v;
            if (colored && int(p) == rgb[k]) color[k] = color_byte(v, prop.type);
          }
          continue;
        }
        const double n = cur.value(prop.count_type, "a list length");
        if (!(n >= 0 && n <= double(kMaxListLength)))
          fail("mesh file '", path, "': ", cur.where(), ": element ", e.name, " ", item,
               ": expected a list length in [0, ", kMaxListLength, "], got ", n);
        const auto length = static_cast<std::size_t>(n);
        if (int(p) == indices && length == 0)
          fail("mesh file '", path, "': ", cur.where(), ": face ", item,
               ": expected at least 3 vertex indices, got 0");
        if (length * type_size(prop.type) > cur.remaining() + 1 && !std::is_same_v<Cursor, AsciiCursor>)
          fail("mesh file '", path, "': ", cur.where(), ": element ", e.name, " ", item,
               ": expected ", length, " list values, got the end of the file");
        corner.clear();
        for (std::size_t i = 0; i < length; ++i) {
          const double v = cur.value(prop.type, "a list value");
          if (int(p) != indices) continue;
          if (!(v >= 0 && v < double(vertex_count)) || v != std::floor(v))
            fail("mesh file '", path, "': ", cur.where(), ": face ", item,
                 ": expected vertex indices in [0, ", vertex_count, "), got ", v);
          corner.push_back(static_cast<long long>(v));
        }
        // Points and lines are dropped; polygons become a fan (exact for convex polygons).
        for (std::size_t i = 2; i < corner.size(); ++i)
          out.triangles.push_back({int(corner[0]), int(corner[i - 1]), int(corner[i])});
      }
      cur.end_item();
      if (is_vertex) {
        if (!point.allFinite())
          fail("mesh file '", path, "': ", cur.where(), ": vertex ", item,
               ": expected finite coordinates, got ", point.transpose());
        out.vertices.push_back(point);
        if (colored) out.colors.push_back(color);
      }
    }
  }
}

}  // namespace

PlyData read_ply(std::string_view bytes, const std::string& path) {
  // --- header -----------------------------------------------------------------------------
  if (bytes.substr(0, 4) != "ply\n" && bytes.substr(0, 5) != "ply\r\n")
    fail("mesh file '", path, "': expected a PLY file starting with the line \"ply\", got ",
         bytes.empty() ? std::string("an empty file") : std::string("other data"));
  std::size_t pos = bytes.find('\n') + 1, line_no = 1;
  std::optional<Format> format;
  std::vector<Element> elements;
  bool ended = false;
  while (!ended) {
    if (pos >= bytes.size() || pos > kMaxHeaderBytes)
      fail("mesh file '", path, "': expected the header to end with \"end_header\", got ",
           pos >= bytes.size() ? "the end of the file" : "more than 1 MiB of header",
           " after line ", line_no);
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos)
      fail("mesh file '", path, "': expected the header to end with \"end_header\", got the end "
           "of the file after line ", line_no + 1);
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const auto w = words(line);
    if (w.empty()) continue;
    const std::string_view key = w[0];
    auto bad = [&](const std::string& expected) {
      fail("mesh file '", path, "': header line ", line_no, ": expected ", expected, ", got \"",
           std::string(line.substr(0, 80)), "\"");
    };
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      ended = true;
    } else if (key == "format") {
      if (w.size() != 3 || w[2].substr(0, 1) != "1") bad("\"format <ascii|binary_...> 1.0\"");
      if (w[1] == "ascii") format = Format::Ascii;
      else if (w[1] == "binary_little_endian") format = Format::BinaryLittle;
      else if (w[1] == "binary_big_endian") format = Format::BinaryBig;
      else bad("format ascii, binary_little_endian or binary_big_endian");
    } else if (key == "element") {
      std::uint64_t count = 0;
      if (w.size() != 3) bad("\"element <name> <count>\"");
      auto [ptr, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), count);
      if (ec != std::errc() || ptr != w[2].data() + w[2].size())
        bad("an element count (a non-negative integer)");
      elements.push_back({std::string(w[1]), count, {}, line_no});
    } else if (key == "property") {
      if (elements.empty()) bad("an element before its properties");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        const auto ct = parse_type(w[2]), it = parse_type(w[3]);
        if (!ct || !it || !is_integral(*ct)) bad("\"property list <integer type> <type> <name>\"");
        p = {std::string(w[4]), *it, true, *ct};
      } else if (w.size() == 3) {
        const auto t = parse_type(w[1]);
        if (!t) bad("a property type (char, uchar, short, ushort, int, uint, float, double)");
        p = {std::string(w[2]), *t, false, Type::UInt8};
      } else {
        bad("\"property <type> <name>\" or \"property list <type> <type> <name>\"");
      }
      elements.back().properties.push_back(p);
    } else {
      bad("a header keyword (format, element, property, comment, obj_info, end_header)");
    }
  }
  if (!format)
    fail("mesh file '", path, "': expected a \"format\" line in the header, got none");
  // The body starts right after the newline that ends "end_header": its first byte may be any
  // value, 0x0a and 0x0d included.
  std::uint64_t vertex_count = 0;
  bool have_vertices = false;
  for (const Element& e : elements) {
    if (e.name == "vertex") {
      if (have_vertices)
        fail("mesh file '", path, "': header line ", e.header_line,
             ": expected one vertex element, got a second");
      have_vertices = true;
      vertex_count = e.count;
      if (vertex_count > std::uint64_t(std::numeric_limits<int>::max()))
        fail("mesh file '", path, "': header line ", e.header_line, ": expected at most ",
             std::numeric_limits<int>::max(), " vertices, got ", vertex_count);
    }
  }
  if (!have_vertices) fail("mesh file '", path, "': expected a vertex element, got none");

  PlyData out;
  const std::string_view body = bytes.substr(pos);
  if (*format == Format::Ascii) {
    AsciiCursor cur(body, line_no + 1, path);
    read_body(cur, elements, vertex_count, path, out);
    cur.expect_end();
  } else {
    BinaryCursor cur(body, pos, *format == Format::BinaryBig, path);
    read_body(cur, elements, vertex_count, path, out);
    // Trailing padding (newlines, spaces, zeros) is harmless; anything else means the header's
    // counts or types do not describe the body.
    for (std::size_t i = bytes.size() - cur.remaining(); i < bytes.size(); ++i) {
      const char c = bytes[i];
      if (c != '\n' && c != '\r' && c != ' ' && c != '\0')
        fail("mesh file '", path, "': expected the binary body to end at byte ",
             bytes.size() - cur.remaining(), ", got ", cur.remaining(),
             " more bytes (the header does not describe the data)");
    }
  }
  return out;
}

}  // namespace taskwrench::detail
