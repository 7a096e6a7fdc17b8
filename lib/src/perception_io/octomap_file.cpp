#include "clearance/perception_io/octomap_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "clearance/perception_io/octomap_tree.h"
#include "perception_io/file_reading.h"

namespace clearance::perception_io {
namespace {

using detail::parse_count;
using detail::parse_double;
using detail::tokens;
using detail::where;

constexpr const char* kReader = "load_octomap";
// liboctomap's OcTree has 16 levels below the root; leaves sit at depth <= 16.
constexpr int kTreeDepth = 16;
// Header bytes accepted before "data" (liboctomap writes ~150).
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
// Bytes per node in a .ot file: float log-odds and the child byte.
constexpr std::size_t kFullNodeBytes = sizeof(float) + 1;

enum class Format { kBinary, kFull };

struct Header {
  std::string id;
  std::uint64_t size = 0;
  double resolution = 0.0;
  std::size_t data_offset = 0;  // first byte after the "data" line
};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument(where(kReader, path) + what);
}

// The header lines after the first, up to and including "data".
Header parse_header(const std::string& path, const std::string& bytes, std::size_t pos) {
  Header h;
  bool have_id = false, have_size = false, have_res = false;
  std::size_t line_number = 1;
  while (pos < bytes.size()) {
    if (pos > kMaxHeaderBytes) fail(path, "no 'data' line in the first " + std::to_string(kMaxHeaderBytes) + " bytes");
    const std::size_t end = std::min(bytes.find('\n', pos), bytes.size());
    std::string_view line(bytes.data() + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_number;
    const std::string at = "header line " + std::to_string(line_number) + ": ";
    const std::vector<std::string_view> t = tokens(line);
    if (t.empty() || t[0].front() == '#') continue;
    if (t[0] == "data") {
      if (t.size() != 1) fail(path, at + "'data' takes no value");
      if (!have_id) fail(path, "no 'id' line in the header");
      if (!have_size) fail(path, "no 'size' line in the header");
      if (!have_res) fail(path, "no 'res' line in the header");
      h.data_offset = std::min(pos, bytes.size());
      if (end == bytes.size()) h.data_offset = bytes.size();  // "data" on the last line, no newline
      return h;
    }
    if (t.size() != 2) fail(path, at + "expected a key and one value, got '" + std::string(line) + "'");
    if (t[0] == "id") {
      h.id = std::string(t[1]);
      have_id = true;
    } else if (t[0] == "size") {
      if (!parse_count(t[1], h.size)) fail(path, at + "size '" + std::string(t[1]) + "' is not a count");
      if (h.size > kMaxOctomapNodes) {
        fail(path, at + "size " + std::to_string(h.size) + " is over the limit of " +
                       std::to_string(kMaxOctomapNodes) + " nodes");
      }
      have_size = true;
    } else if (t[0] == "res") {
      if (!parse_double(t[1], h.resolution) || !std::isfinite(h.resolution) || h.resolution <= 0.0) {
        fail(path, at + "res '" + std::string(t[1]) + "' is not a positive finite resolution");
      }
      have_res = true;
    } else {
      fail(path, at + "unknown header key '" + std::string(t[0]) + "'");
    }
  }
  fail(path, "end of file before the 'data' line");
}

// Walks the node stream of either format exactly as liboctomap's readers
// will, counting nodes and bytes, with the depth bounded: recursion is at
// most kTreeDepth + 1 deep.
class StreamCheck {
 public:
  StreamCheck(const std::string& path, const std::string& bytes, std::size_t pos)
      : path_(path), bytes_(bytes), pos_(pos) {}

  // .bt: a node's 2 bytes give 2 bits per child: 01 occupied leaf, 10 free
  // leaf, 11 a child with children (its 2 bytes follow, depth first).
  void binary_node(int depth) {
    if (bytes_.size() - pos_ < 2) truncated();
    const unsigned char b[2] = {static_cast<unsigned char>(bytes_[pos_]), static_cast<unsigned char>(bytes_[pos_ + 1])};
    pos_ += 2;
    bool inner[8] = {};
    for (int i = 0; i < 8; ++i) {
      const unsigned code = (b[i / 4] >> (2 * (i % 4))) & 3u;
      if (code == 0) continue;
      ++nodes_;
      if (code == 3) {
        if (depth + 1 >= kTreeDepth) too_deep(depth + 2);
        inner[i] = true;
      }
    }
    for (int i = 0; i < 8; ++i) {
      if (inner[i]) binary_node(depth + 1);
    }
  }

  // .ot: a node is its float log-odds and a child byte; each set bit is a
  // child, written after it depth first.
  void full_node(int depth) {
    if (bytes_.size() - pos_ < kFullNodeBytes) truncated();
    float log_odds;
    std::memcpy(&log_odds, bytes_.data() + pos_, sizeof(float));
    const auto children = static_cast<unsigned char>(bytes_[pos_ + sizeof(float)]);
    pos_ += kFullNodeBytes;
    ++nodes_;
    if (!std::isfinite(log_odds)) {
      fail(path_, "node " + std::to_string(nodes_) + " has a non-finite log-odds value: corrupt data");
    }
    if (children != 0 && depth >= kTreeDepth) too_deep(depth + 1);
    for (int i = 0; i < 8; ++i) {
      if (children & (1u << i)) full_node(depth + 1);
    }
  }

  void start_binary_root() {
    ++nodes_;
    binary_node(0);
  }
  std::uint64_t nodes() const noexcept { return nodes_; }
  std::size_t pos() const noexcept { return pos_; }

 private:
  [[noreturn]] void truncated() const {
    fail(path_, "data truncated after " + std::to_string(nodes_) + " nodes (" + std::to_string(bytes_.size()) +
                    " bytes in the file)");
  }
  [[noreturn]] void too_deep(int depth) const {
    fail(path_, "a node at depth " + std::to_string(depth) + ", below the tree's " + std::to_string(kTreeDepth) +
                    " levels: corrupt data");
  }
  const std::string& path_;
  const std::string& bytes_;
  std::size_t pos_;
  std::uint64_t nodes_ = 0;
};

void check_data(const std::string& path, const std::string& bytes, const Header& h, Format format) {
  const std::size_t available = bytes.size() - h.data_offset;
  if (h.size == 0) {
    if (available != 0) fail(path, "size 0 but " + std::to_string(available) + " bytes of data follow");
    return;
  }
  // Cheap bounds first: a .bt node with children costs 2 bytes and each is
  // one of the `size` nodes (so 2 to 2 size bytes); a .ot node costs 5.
  if (format == Format::kFull && available != kFullNodeBytes * h.size) {
    fail(path, "size " + std::to_string(h.size) + " needs " + std::to_string(kFullNodeBytes * h.size) +
                   " bytes of data, the file has " + std::to_string(available) + ": truncated or corrupt");
  }
  if (format == Format::kBinary && (available < 2 || available > 2 * h.size)) {
    fail(path, "size " + std::to_string(h.size) + " does not fit the " + std::to_string(available) +
                   " bytes of data: truncated or corrupt");
  }
  StreamCheck check(path, bytes, h.data_offset);
  if (format == Format::kBinary) {
    check.start_binary_root();
  } else {
    check.full_node(0);
  }
  if (check.nodes() != h.size) {
    fail(path, "the data holds " + std::to_string(check.nodes()) + " nodes, the header says size " +
                   std::to_string(h.size));
  }
  if (check.pos() != bytes.size()) {
    fail(path, std::to_string(bytes.size() - check.pos()) + " bytes after the tree's data: corrupt file");
  }
}

std::string lower_extension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

OccupiedVoxels occupied_voxels(const octomap::OcTree& tree) {
  OccupiedVoxels out;
  out.resolution = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    out.centres.emplace_back(it.getX(), it.getY(), it.getZ());
    out.sizes.push_back(it.getSize());
  }
  return out;
}

OccupiedVoxels load_octomap(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "bt" && ext != "ot") fail(path, "unknown extension '" + ext + "' (.bt or .ot)");
  const Format format = ext == "bt" ? Format::kBinary : Format::kFull;

  detail::OpenedFile file = detail::open_for_reading(kReader, path);
  if (file.size > kMaxHeaderBytes + kFullNodeBytes * kMaxOctomapNodes) {
    fail(path, std::to_string(file.size) + " bytes: larger than a tree of " + std::to_string(kMaxOctomapNodes) +
                   " nodes can be");
  }
  std::string bytes(static_cast<std::size_t>(file.size), '\0');
  file.stream.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::uint64_t>(file.stream.gcount()) != file.size) fail(path, "could not read the whole file");

  const char* first_line = format == Format::kBinary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  const std::size_t first_end = std::min(bytes.find('\n'), bytes.size());
  std::string_view first(bytes.data(), first_end);
  if (!first.empty() && first.back() == '\r') first.remove_suffix(1);
  if (first.substr(0, std::strlen(first_line)) != first_line ||
      (format == Format::kFull && first.size() != std::strlen(first_line))) {
    fail(path, "first line is not '" + std::string(first_line) + "' (not an OctoMap ." + ext +
                   " file, or the old headerless format)");
  }
  const Header h = parse_header(path, bytes, first_end + 1);
  if (h.id != "OcTree") fail(path, "id '" + h.id + "': only OcTree maps are supported");
  check_data(path, bytes, h, format);

  std::istringstream stream(std::move(bytes));
  if (format == Format::kBinary) {
    octomap::OcTree tree(h.resolution);
    if (!tree.readBinary(stream)) fail(path, "liboctomap's readBinary failed");
    return occupied_voxels(tree);
  }
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(stream));
  if (!abstract) fail(path, "liboctomap's AbstractOcTree::read failed");
  const auto* tree = dynamic_cast<const octomap::OcTree*>(abstract.get());
  if (tree == nullptr) fail(path, "liboctomap read a " + abstract->getTreeType() + ", not an OcTree");
  return occupied_voxels(*tree);
}

std::vector<Shape> voxel_boxes(const OccupiedVoxels& voxels) {
  if (voxels.centres.size() != voxels.sizes.size()) {
    throw std::invalid_argument("voxel_boxes: " + std::to_string(voxels.centres.size()) + " centres but " +
                                std::to_string(voxels.sizes.size()) + " sizes");
  }
  std::vector<Shape> boxes;
  boxes.reserve(voxels.centres.size());
  for (std::size_t i = 0; i < voxels.centres.size(); ++i) {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = voxels.centres[i];
    try {
      boxes.emplace_back(Box(X_WB, Eigen::Vector3d::Constant(0.5 * voxels.sizes[i])));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("voxel_boxes: voxel " + std::to_string(i) + ": " + e.what());
    }
  }
  return boxes;
}

}  // namespace clearance::perception_io
