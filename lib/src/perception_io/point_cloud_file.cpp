#include "clearance/perception_io/point_cloud_file.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "perception_io/file_reading.h"

namespace clearance::perception_io {
namespace {

using detail::LineReader;
using detail::parse_count;
using detail::parse_double;
using detail::tokens;
using detail::where;

// Longest header line accepted (characters): PCL's are well under 1 KiB;
// a binary blob without a newline must fail fast, not fill memory.
constexpr std::size_t kMaxHeaderLine = 64 * 1024;
// Longest ascii data line: a point of a few hundred fields.
constexpr std::size_t kMaxDataLine = 1024 * 1024;
// Header lines read before giving up on finding DATA / end_header.
constexpr std::size_t kMaxHeaderLines = 1000;
// Points decoded per read of binary data: bounds the read buffer (~1 MiB
// for a 16-byte point).
constexpr std::uint64_t kBinaryChunkPoints = 65536;
// A VIEWPOINT quaternion is accepted when its norm is 1 to this: PCL prints
// it with 6 significant digits; it is normalised after the check.
constexpr double kViewpointUnitTolerance = 1e-4;

std::string join(std::string_view a) { return std::string(a); }

// ---------------------------------------------------------------- shared --

// A point's layout: where x, y and z are (byte offset in binary, token index
// in ascii) and their sizes.
struct Layout {
  std::array<std::uint64_t, 3> byte_offset{};
  std::array<std::uint64_t, 3> token_index{};
  std::array<std::uint64_t, 3> size{};
  std::uint64_t point_bytes = 0;   // binary point size
  std::uint64_t point_tokens = 0;  // ascii tokens per point
};

void check_count(const char* reader, const std::string& path, std::size_t line, const char* what,
                 std::uint64_t count) {
  if (count > kMaxFilePoints) {
    throw std::invalid_argument(where(reader, path, line) + what + " " + std::to_string(count) +
                                " is over the limit of " + std::to_string(kMaxFilePoints) + " points");
  }
}

// Smallest ascii text holding `count` points of `tokens_per_point` tokens
// (one character each, one separator after each but the last).
std::uint64_t min_ascii_bytes(std::uint64_t count, std::uint64_t tokens_per_point) {
  return count == 0 ? 0 : count * 2 * tokens_per_point - 1;
}

void check_fits(const char* reader, const std::string& path, std::uint64_t count, std::uint64_t need,
                std::uint64_t have, const char* unit) {
  if (need > have) {
    throw std::invalid_argument(where(reader, path) + "the header declares " + std::to_string(count) + " points (" +
                                std::to_string(need) + " bytes at least" + unit + ") but only " +
                                std::to_string(have) + " bytes follow the header: truncated file or wrong header");
  }
}

std::uint64_t remaining_bytes(std::ifstream& stream, std::uint64_t file_size) {
  const std::streamoff pos = stream.tellg();
  if (pos < 0) return 0;
  return file_size - std::min<std::uint64_t>(file_size, static_cast<std::uint64_t>(pos));
}

// Reads `count` binary points of layout `layout` into out.xyz.
void read_binary_points(const char* reader, const std::string& path, std::ifstream& stream, std::uint64_t count,
                        const Layout& layout, PointCloudFile& out) {
  out.xyz.resize(3 * count);
  std::vector<unsigned char> buffer;
  std::uint64_t done = 0;
  while (done < count) {
    const std::uint64_t n = std::min(kBinaryChunkPoints, count - done);
    buffer.resize(n * layout.point_bytes);
    stream.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(buffer.size()));
    if (static_cast<std::uint64_t>(stream.gcount()) != buffer.size()) {
      throw std::invalid_argument(where(reader, path) + "binary data truncated at point " +
                                  std::to_string(done + static_cast<std::uint64_t>(stream.gcount()) /
                                                            std::max<std::uint64_t>(1, layout.point_bytes)) +
                                  " of " + std::to_string(count));
    }
    for (std::uint64_t i = 0; i < n; ++i) {
      const unsigned char* point = buffer.data() + i * layout.point_bytes;
      for (int k = 0; k < 3; ++k) {
        out.xyz[3 * (done + i) + k] = detail::load_float(point + layout.byte_offset[k], layout.size[k]);
      }
    }
    done += n;
  }
  out.count = count;
}

// Reads `count` ascii points (one per line, blank lines skipped) into out.xyz.
// With `exact`, non-blank lines after the last point are an error.
void read_ascii_points(const char* reader, const std::string& path, LineReader& lines, std::uint64_t count,
                       const Layout& layout, bool exact, PointCloudFile& out) {
  out.xyz.resize(3 * count);
  std::string line;
  bool too_long = false;
  std::uint64_t done = 0;
  while (done < count) {
    if (!lines.next(line, too_long)) {
      throw std::invalid_argument(where(reader, path, lines.line_number()) + "ascii data truncated: " +
                                  std::to_string(done) + " of " + std::to_string(count) + " points read");
    }
    if (too_long) {
      throw std::invalid_argument(where(reader, path, lines.line_number()) + "line longer than " +
                                  std::to_string(kMaxDataLine) + " characters");
    }
    const std::vector<std::string_view> t = tokens(line);
    if (t.empty()) continue;
    if (t.size() != layout.point_tokens) {
      throw std::invalid_argument(where(reader, path, lines.line_number()) + std::to_string(t.size()) +
                                  " values, expected " + std::to_string(layout.point_tokens) + " per point");
    }
    for (int k = 0; k < 3; ++k) {
      const std::string_view token = t[layout.token_index[k]];
      double v = 0.0;
      if (!parse_double(token, v)) {
        throw std::invalid_argument(where(reader, path, lines.line_number()) + "'" + join(token) + "' is not a number (" +
                                    "xyz"[k] + ")");
      }
      out.xyz[3 * done + k] = v;
    }
    ++done;
  }
  if (exact) {
    while (lines.next(line, too_long)) {
      if (too_long || !tokens(line).empty()) {
        throw std::invalid_argument(where(reader, path, lines.line_number()) +
                                    "more data than the header declares (" + std::to_string(count) + " points)");
      }
    }
  }
  out.count = count;
}

// ------------------------------------------------------------------- PCD --

struct PcdField {
  std::string name;
  std::uint64_t size = 0;
  char type = 0;
  std::uint64_t count = 1;
};

enum class PcdData { kAscii, kBinary };

struct PcdHeader {
  std::vector<PcdField> fields;
  bool have_size = false, have_type = false;
  std::uint64_t width = 0, height = 0, points = 0;
  bool have_width = false, have_height = false, have_points = false;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  PcdData data = PcdData::kAscii;
};

[[noreturn]] void pcd_error(const std::string& path, std::size_t line, const std::string& what) {
  throw std::invalid_argument(where("read_pcd", path, line) + what);
}

std::uint64_t pcd_count(const std::string& path, std::size_t line, std::string_view key, std::string_view token) {
  std::uint64_t v = 0;
  if (!parse_count(token, v)) pcd_error(path, line, join(key) + ": '" + join(token) + "' is not a count");
  return v;
}

// Reads the header up to and including the DATA line.
PcdHeader read_pcd_header(const std::string& path, LineReader& lines) {
  PcdHeader h;
  std::string line;
  bool too_long = false;
  bool have_fields = false;
  while (lines.next(line, too_long)) {
    const std::size_t n = lines.line_number();
    if (too_long) pcd_error(path, n, "header line longer than " + std::to_string(kMaxHeaderLine) + " characters");
    if (n > kMaxHeaderLines) pcd_error(path, n, "no DATA line in the first " + std::to_string(kMaxHeaderLines) + " lines");
    const std::vector<std::string_view> t = tokens(line);
    if (t.empty() || t[0].front() == '#') continue;
    const std::string_view key = t[0];
    const std::size_t args = t.size() - 1;
    if (key == "VERSION") {
      continue;  // 0.7 and the older .7 / 0.6 headers read alike
    } else if (key == "FIELDS" || key == "COLUMNS") {
      if (args == 0) pcd_error(path, n, "FIELDS lists no field");
      h.fields.assign(args, PcdField{});
      for (std::size_t i = 0; i < args; ++i) h.fields[i].name = join(t[i + 1]);
      have_fields = true;
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (!have_fields) pcd_error(path, n, join(key) + " before FIELDS");
      if (args != h.fields.size()) {
        pcd_error(path, n, join(key) + " has " + std::to_string(args) + " entries for " +
                               std::to_string(h.fields.size()) + " FIELDS");
      }
      for (std::size_t i = 0; i < args; ++i) {
        PcdField& f = h.fields[i];
        if (key == "TYPE") {
          if (t[i + 1].size() != 1 || std::string_view("IUF").find(t[i + 1][0]) == std::string_view::npos) {
            pcd_error(path, n, "TYPE of field '" + f.name + "': '" + join(t[i + 1]) + "' is not I, U or F");
          }
          f.type = t[i + 1][0];
        } else {
          const std::uint64_t v = pcd_count(path, n, key, t[i + 1]);
          if (key == "SIZE" && v != 1 && v != 2 && v != 4 && v != 8) {
            pcd_error(path, n, "SIZE of field '" + f.name + "': " + std::to_string(v) + " is not 1, 2, 4 or 8");
          }
          if (key == "COUNT" && (v == 0 || v > 1'000'000)) {
            pcd_error(path, n, "COUNT of field '" + f.name + "': " + std::to_string(v) + " is not in [1, 1e6]");
          }
          (key == "SIZE" ? f.size : f.count) = v;
        }
      }
      if (key == "SIZE") h.have_size = true;
      if (key == "TYPE") h.have_type = true;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (args != 1) pcd_error(path, n, join(key) + " takes one count");
      const std::uint64_t v = pcd_count(path, n, key, t[1]);
      check_count("read_pcd", path, n, key == "WIDTH" ? "WIDTH" : key == "HEIGHT" ? "HEIGHT" : "POINTS", v);
      if (key == "WIDTH") h.width = v, h.have_width = true;
      if (key == "HEIGHT") h.height = v, h.have_height = true;
      if (key == "POINTS") h.points = v, h.have_points = true;
    } else if (key == "VIEWPOINT") {
      if (args != 7) pcd_error(path, n, "VIEWPOINT takes 7 numbers (tx ty tz qw qx qy qz), got " + std::to_string(args));
      std::array<double, 7> v{};
      for (std::size_t i = 0; i < 7; ++i) {
        if (!parse_double(t[i + 1], v[i]) || !std::isfinite(v[i])) {
          pcd_error(path, n, "VIEWPOINT: '" + join(t[i + 1]) + "' is not a finite number");
        }
      }
      Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      if (std::abs(q.norm() - 1.0) > kViewpointUnitTolerance) {
        pcd_error(path, n, "VIEWPOINT: the quaternion (w x y z) has norm " + std::to_string(q.norm()) + ", not 1");
      }
      q.normalize();
      h.X_WS = Eigen::Isometry3d::Identity();
      h.X_WS.linear() = q.toRotationMatrix();
      h.X_WS.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (key == "DATA") {
      if (args != 1) pcd_error(path, n, "DATA takes one kind (ascii or binary)");
      if (t[1] == "ascii") {
        h.data = PcdData::kAscii;
      } else if (t[1] == "binary") {
        h.data = PcdData::kBinary;
      } else if (t[1] == "binary_compressed") {
        pcd_error(path, n, "DATA binary_compressed (LZF) is not supported: save the cloud as binary or ascii");
      } else {
        pcd_error(path, n, "unknown DATA kind '" + join(t[1]) + "' (ascii or binary)");
      }
      // Consistency of what was declared.
      if (!have_fields) pcd_error(path, n, "no FIELDS line before DATA");
      if (!h.have_size) pcd_error(path, n, "no SIZE line before DATA");
      if (!h.have_type) pcd_error(path, n, "no TYPE line before DATA");
      if (!h.have_width) pcd_error(path, n, "no WIDTH line before DATA");
      if (!h.have_height) h.height = 1;
      const std::uint64_t wh = h.width * h.height;  // both <= 5e7: no overflow
      // The product too: without POINTS it is the count, and the data size
      // computed from it must not wrap around 64 bits.
      check_count("read_pcd", path, n, "WIDTH x HEIGHT", wh);
      if (!h.have_points) h.points = wh;
      if (wh != h.points) {
        pcd_error(path, n, "WIDTH x HEIGHT = " + std::to_string(wh) + " but POINTS = " + std::to_string(h.points));
      }
      return h;
    } else {
      pcd_error(path, n, "unknown header keyword '" + join(key) + "'");
    }
  }
  pcd_error(path, lines.line_number(), "end of file before the DATA line");
}

Layout pcd_layout(const std::string& path, const PcdHeader& h) {
  Layout layout;
  std::array<bool, 3> found{false, false, false};
  std::uint64_t bytes = 0, tokens_before = 0;
  for (const PcdField& f : h.fields) {
    for (int k = 0; k < 3; ++k) {
      if (f.name != std::string(1, "xyz"[k])) continue;
      if (found[k]) throw std::invalid_argument(where("read_pcd", path) + "field '" + f.name + "' listed twice");
      if (f.type != 'F' || (f.size != 4 && f.size != 8) || f.count != 1) {
        throw std::invalid_argument(where("read_pcd", path) + "field '" + f.name +
                                    "' must be TYPE F, SIZE 4 or 8, COUNT 1 (is TYPE " + std::string(1, f.type) +
                                    ", SIZE " + std::to_string(f.size) + ", COUNT " + std::to_string(f.count) + ")");
      }
      found[k] = true;
      layout.byte_offset[k] = bytes;
      layout.token_index[k] = tokens_before;
      layout.size[k] = f.size;
    }
    bytes += f.size * f.count;  // sizes <= 8, counts <= 1e6, fields < 64 Ki per line: no overflow
    tokens_before += f.count;
  }
  for (int k = 0; k < 3; ++k) {
    if (!found[k]) {
      throw std::invalid_argument(where("read_pcd", path) + "no field '" + std::string(1, "xyz"[k]) + "' in FIELDS");
    }
  }
  layout.point_bytes = bytes;
  layout.point_tokens = tokens_before;
  return layout;
}

// ------------------------------------------------------------------- PLY --

enum class PlyFormat { kAscii, kBinaryLittleEndian };

struct PlyProperty {
  std::string name;
  std::uint64_t size = 0;        // scalar size, or the list's item size
  std::uint64_t count_size = 0;  // list count size; 0 for a scalar
  bool is_float = false;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

[[noreturn]] void ply_error(const std::string& path, std::size_t line, const std::string& what) {
  throw std::invalid_argument(where("read_ply", path, line) + what);
}

// Size of a PLY scalar type name (0 when unknown); is_float for float types.
std::uint64_t ply_type_size(std::string_view type, bool& is_float) {
  is_float = type == "float" || type == "float32" || type == "double" || type == "float64";
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// Little-endian unsigned integer of 1, 2 or 4 bytes (a list's count).
std::uint64_t load_count(const unsigned char* bytes, std::uint64_t size) {
  std::uint64_t v = 0;
  for (std::uint64_t i = 0; i < size; ++i) v |= static_cast<std::uint64_t>(bytes[i]) << (8 * i);
  return v;
}

// Skips the binary items of `e` (an element before the vertices).
void skip_binary_element(const std::string& path, std::ifstream& stream, std::uint64_t file_size, const PlyElement& e) {
  bool has_list = false;
  std::uint64_t item = 0;
  for (const PlyProperty& p : e.properties) {
    has_list = has_list || p.count_size != 0;
    item += p.size;
  }
  if (!has_list) {
    const std::uint64_t have = remaining_bytes(stream, file_size);
    if (item != 0 && e.count > have / item) {
      throw std::invalid_argument(where("read_ply", path) + "element '" + e.name + "' truncated");
    }
    stream.seekg(static_cast<std::streamoff>(e.count * item), std::ios::cur);
    return;
  }
  for (std::uint64_t i = 0; i < e.count; ++i) {
    for (const PlyProperty& p : e.properties) {
      std::uint64_t skip = p.size;
      if (p.count_size != 0) {
        unsigned char c[4] = {0, 0, 0, 0};
        stream.read(reinterpret_cast<char*>(c), static_cast<std::streamsize>(p.count_size));
        if (static_cast<std::uint64_t>(stream.gcount()) != p.count_size) {
          throw std::invalid_argument(where("read_ply", path) + "element '" + e.name + "' truncated");
        }
        skip = load_count(c, p.count_size) * p.size;
      }
      if (skip > remaining_bytes(stream, file_size)) {
        throw std::invalid_argument(where("read_ply", path) + "element '" + e.name + "' truncated");
      }
      stream.seekg(static_cast<std::streamoff>(skip), std::ios::cur);
    }
  }
}

}  // namespace

PointCloudFile read_pcd(const std::string& path) {
  detail::OpenedFile file = detail::open_for_reading("read_pcd", path);
  LineReader header_lines(file.stream, kMaxHeaderLine);
  const PcdHeader h = read_pcd_header(path, header_lines);
  const Layout layout = pcd_layout(path, h);
  const std::uint64_t have = remaining_bytes(file.stream, file.size);

  PointCloudFile out;
  out.X_WS = h.X_WS;
  if (h.data == PcdData::kBinary) {
    const std::uint64_t need = h.points * layout.point_bytes;  // <= 5e7 x 8e6 x 64 Ki: fits in 64 bits
    check_fits("read_pcd", path, h.points, need, have, "");
    if (need != have) {
      throw std::invalid_argument(where("read_pcd", path) + std::to_string(have - need) +
                                  " bytes after the declared binary data (" + std::to_string(h.points) + " points of " +
                                  std::to_string(layout.point_bytes) + " bytes): the header does not match the data");
    }
    read_binary_points("read_pcd", path, file.stream, h.points, layout, out);
  } else {
    check_fits("read_pcd", path, h.points, min_ascii_bytes(h.points, layout.point_tokens), have, " of ascii");
    LineReader data_lines(file.stream, kMaxDataLine, header_lines.line_number());
    read_ascii_points("read_pcd", path, data_lines, h.points, layout, true, out);
  }
  return out;
}

PointCloudFile read_ply(const std::string& path) {
  detail::OpenedFile file = detail::open_for_reading("read_ply", path);
  LineReader lines(file.stream, kMaxHeaderLine);
  std::string line;
  bool too_long = false;

  if (!lines.next(line, too_long) || too_long || line != "ply") ply_error(path, 1, "not a PLY file (first line is not 'ply')");
  PlyFormat format = PlyFormat::kAscii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (!ended && lines.next(line, too_long)) {
    const std::size_t n = lines.line_number();
    if (too_long) ply_error(path, n, "header line longer than " + std::to_string(kMaxHeaderLine) + " characters");
    if (n > kMaxHeaderLines) ply_error(path, n, "no end_header in the first " + std::to_string(kMaxHeaderLines) + " lines");
    const std::vector<std::string_view> t = tokens(line);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (t.size() != 3) ply_error(path, n, "format takes a kind and a version");
      if (t[1] == "ascii") {
        format = PlyFormat::kAscii;
      } else if (t[1] == "binary_little_endian") {
        format = PlyFormat::kBinaryLittleEndian;
      } else if (t[1] == "binary_big_endian") {
        ply_error(path, n, "format binary_big_endian is not supported (ascii or binary_little_endian)");
      } else {
        ply_error(path, n, "unknown format '" + join(t[1]) + "'");
      }
      have_format = true;
    } else if (t[0] == "element") {
      if (t.size() != 3) ply_error(path, n, "element takes a name and a count");
      PlyElement e;
      e.name = join(t[1]);
      if (!parse_count(t[2], e.count)) ply_error(path, n, "element '" + e.name + "': '" + join(t[2]) + "' is not a count");
      if (e.name == "vertex") check_count("read_ply", path, n, "element vertex", e.count);
      elements.push_back(std::move(e));
    } else if (t[0] == "property") {
      if (elements.empty()) ply_error(path, n, "property before any element");
      PlyProperty p;
      bool is_float = false;
      if (t.size() == 5 && t[1] == "list") {
        p.count_size = ply_type_size(t[2], is_float);
        p.size = ply_type_size(t[3], p.is_float);
        if (p.count_size == 0 || is_float || p.count_size == 8 || p.size == 0) {
          ply_error(path, n, "property list: bad types '" + join(t[2]) + "' '" + join(t[3]) + "'");
        }
        p.name = join(t[4]);
      } else if (t.size() == 3) {
        p.size = ply_type_size(t[1], p.is_float);
        if (p.size == 0) ply_error(path, n, "property '" + join(t[2]) + "': unknown type '" + join(t[1]) + "'");
        p.name = join(t[2]);
      } else {
        ply_error(path, n, "malformed property line");
      }
      elements.back().properties.push_back(std::move(p));
    } else if (t[0] == "end_header") {
      ended = true;
    } else {
      ply_error(path, n, "unknown header keyword '" + join(t[0]) + "'");
    }
  }
  if (!ended) ply_error(path, lines.line_number(), "end of file before end_header");
  if (!have_format) ply_error(path, lines.line_number(), "no format line in the header");

  const auto vertex =
      std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) throw std::invalid_argument(where("read_ply", path) + "no element 'vertex'");
  Layout layout;
  std::array<bool, 3> found{false, false, false};
  for (const PlyProperty& p : vertex->properties) {
    if (p.count_size != 0) {
      throw std::invalid_argument(where("read_ply", path) + "element vertex: list property '" + p.name +
                                  "' is not supported");
    }
    for (int k = 0; k < 3; ++k) {
      if (p.name != std::string(1, "xyz"[k])) continue;
      if (found[k]) throw std::invalid_argument(where("read_ply", path) + "property '" + p.name + "' listed twice");
      if (!p.is_float) {
        throw std::invalid_argument(where("read_ply", path) + "property '" + p.name + "' must be float or double");
      }
      found[k] = true;
      layout.byte_offset[k] = layout.point_bytes;
      layout.token_index[k] = layout.point_tokens;
      layout.size[k] = p.size;
    }
    layout.point_bytes += p.size;
    layout.point_tokens += 1;
  }
  for (int k = 0; k < 3; ++k) {
    if (!found[k]) {
      throw std::invalid_argument(where("read_ply", path) + "element vertex has no property '" +
                                  std::string(1, "xyz"[k]) + "'");
    }
  }

  PointCloudFile out;
  const std::uint64_t count = vertex->count;
  if (format == PlyFormat::kBinaryLittleEndian) {
    for (auto e = elements.begin(); e != vertex; ++e) skip_binary_element(path, file.stream, file.size, *e);
    check_fits("read_ply", path, count, count * layout.point_bytes, remaining_bytes(file.stream, file.size), "");
    read_binary_points("read_ply", path, file.stream, count, layout, out);
  } else {
    LineReader data_lines(file.stream, kMaxDataLine, lines.line_number());
    std::string skipped;
    for (auto e = elements.begin(); e != vertex; ++e) {
      for (std::uint64_t i = 0; i < e->count; ++i) {
        if (!data_lines.next(skipped, too_long)) {
          throw std::invalid_argument(where("read_ply", path) + "element '" + e->name + "' truncated");
        }
      }
    }
    check_fits("read_ply", path, count, min_ascii_bytes(count, layout.point_tokens),
               remaining_bytes(file.stream, file.size), " of ascii");
    read_ascii_points("read_ply", path, data_lines, count, layout, false, out);
  }
  return out;
}

PointCloudFile read_point_cloud(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash) ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "pcd") return read_pcd(path);
  if (ext == "ply") return read_ply(path);
  throw std::invalid_argument(where("read_point_cloud", path) + "unknown extension '" + ext + "' (.pcd or .ply)");
}

}  // namespace clearance::perception_io
