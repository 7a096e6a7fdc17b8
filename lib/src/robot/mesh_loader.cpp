#include "clearance/robot/mesh_loader.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "clearance/geometry/shapes.h"

namespace clearance {
namespace {

namespace fs = std::filesystem;

// A mesh whose vertices all lie within this fraction of its size of one plane
// has no volume to fit. Far below float32 rounding (6e-8), so only meshes
// flat as written are refused.
constexpr double kFlatness = 1e-12;

// Largest index the COLLADA pre-scan lets through: assimp keeps indices in
// 32-bit unsigned ints, and a valid index is far smaller than any array.
constexpr unsigned long kMaxColladaIndex = 2147483647UL;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw MeshError("mesh '" + path + "'" + what);
}

std::string lowercase_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// COLLADA by extension, or by content as assimp detects it.
bool is_collada(const std::string& path) {
  if (lowercase_extension(path) == ".dae") return true;
  std::ifstream in(path, std::ios::binary);
  std::string head(1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find("<COLLADA") != std::string::npos;
}

// PLY (by extension, or a file starting "ply" as assimp detects it): the
// header must be made of ply, format, comment, obj_info, element and
// property lines and end with end_header within its first 64 KiB. assimp 5.2
// loops forever on a header line it does not know ("prop@rty", found by
// fuzz/mesh_fuzzer.cpp: tests/data/fuzz-findings/ply_bad_keyword.ply).
// An ASCII body is then read through as the header declares it, one
// element a line, every value a number of its type and every list no longer
// than kMaxPlyList: assimp aborts the process on some malformed face lines
// and leaks on malformed vertex lines (mesh_fuzzer).
constexpr long kMaxPlyList = 1 << 16;

struct PlyProperty {
  bool list = false;
  bool integer = false;  // the value's type (a list's items)
};
struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

bool is_ply_integer_type(const std::string& type) {
  static const char* const kIntegers[] = {"char",  "uchar",  "short",  "ushort",  "int",    "uint",
                                          "int8",  "uint8",  "int16",  "uint16",  "int32",  "uint32"};
  return std::any_of(std::begin(kIntegers), std::end(kIntegers), [&](const char* t) { return type == t; });
}
bool is_ply_type(const std::string& type) {
  return is_ply_integer_type(type) || type == "float" || type == "double" || type == "float32" ||
         type == "float64";
}

// Whole token a number: an integer for integer types.
bool is_number(const std::string& token, bool integer) {
  if (token.empty()) return false;
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  if (integer) {
    std::strtoll(begin, &end, 10);
  } else {
    std::strtod(begin, &end);
  }
  return end == begin + token.size() && errno == 0;
}

void prescan_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(std::size_t{64} << 10, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const bool by_content = head.compare(0, 4, "ply\n") == 0 || head.compare(0, 5, "ply\r\n") == 0;
  if (lowercase_extension(path) != ".ply" && !by_content) return;
  std::istringstream lines(head);
  std::string line;
  int number = 0;
  bool ascii = false;
  std::vector<PlyElement> elements;
  const auto malformed_header = [&](const std::string& why) {
    fail(path, ": malformed PLY header (line " + std::to_string(number) + ": " + why + ")");
  };
  bool ended = false;
  while (!ended && std::getline(lines, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (number == 1 ? keyword == "ply" : keyword == "end_header") {
      ended = number > 1;
      continue;
    }
    if (keyword == "format") {
      std::string format;
      words >> format;
      ascii = format == "ascii";
    } else if (keyword == "element") {
      PlyElement e;
      std::string count;
      words >> e.name >> count;
      if (!is_number(count, true) || count[0] == '-') malformed_header("element count '" + count.substr(0, 40) + "'");
      e.count = std::strtoull(count.c_str(), nullptr, 10);
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty()) malformed_header("a property before any element");
      std::string type;
      words >> type;
      PlyProperty property;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type;
        if (!is_ply_integer_type(count_type) || !is_ply_type(item_type)) {
          malformed_header("list types '" + count_type.substr(0, 40) + "' '" + item_type.substr(0, 40) + "'");
        }
        property.list = true;
        property.integer = is_ply_integer_type(item_type);
      } else {
        if (!is_ply_type(type)) malformed_header("property type '" + type.substr(0, 40) + "'");
        property.integer = is_ply_integer_type(type);
      }
      elements.back().properties.push_back(property);
    } else if (keyword != "comment" && keyword != "obj_info") {
      malformed_header("'" + keyword.substr(0, 40) + "' is not a PLY header keyword");
    }
  }
  if (!ended) fail(path, ": malformed PLY header (no end_header in the first 64 KiB)");
  if (!ascii) return;
  // The body: from just after end_header's line, through the whole file.
  in.clear();
  in.seekg(static_cast<std::streamoff>(lines.tellg() < 0 ? head.size() : static_cast<std::size_t>(lines.tellg())));
  for (const PlyElement& e : elements) {
    for (unsigned long long i = 0; i < e.count; ++i) {
      do {
        if (!std::getline(in, line)) {
          fail(path, ": PLY data ends after " + std::to_string(i) + " of " + std::to_string(e.count) + " '" +
                         e.name.substr(0, 40) + "' elements (line " + std::to_string(number) + ")");
        }
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
      } while (line.find_first_not_of(" \t") == std::string::npos);
      std::istringstream tokens(line);
      const auto bad = [&](const std::string& why) {
        fail(path, ": malformed PLY data (line " + std::to_string(number) + ", '" + e.name.substr(0, 40) +
                       "' element " + std::to_string(i) + ": " + why + ")");
      };
      std::string token;
      for (const PlyProperty& property : e.properties) {
        long items = 1;
        if (property.list) {
          if (!(tokens >> token) || !is_number(token, true)) bad("a list count that is not an integer");
          items = std::strtol(token.c_str(), nullptr, 10);
          if (items < 0 || items > kMaxPlyList) bad("a list of " + token.substr(0, 40) + " items");
        }
        for (long k = 0; k < items; ++k) {
          if (!(tokens >> token)) bad("fewer values than its properties");
          if (!is_number(token, property.integer)) bad("'" + token.substr(0, 40) + "' is not a number of its type");
        }
      }
      if (tokens >> token) bad("more values than its properties");
    }
  }
}

// The element after `e` in document order within `root`, without recursion.
const tinyxml2::XMLElement* next_element(const tinyxml2::XMLElement* e, const tinyxml2::XMLElement* root) {
  if (const tinyxml2::XMLElement* child = e->FirstChildElement()) return child;
  while (e != root) {
    if (const tinyxml2::XMLElement* sibling = e->NextSiblingElement()) return sibling;
    e = e->Parent()->ToElement();
  }
  return nullptr;
}

bool is_index_list(const tinyxml2::XMLElement& e) {
  static const char* const kLists[] = {"p", "vcount", "v", "h"};
  static const char* const kOwners[] = {"triangles", "polylist",  "polygons", "lines",         "linestrips",
                                        "trifans",   "tristrips", "ph",       "vertex_weights"};
  const tinyxml2::XMLElement* parent = e.Parent() ? e.Parent()->ToElement() : nullptr;
  if (parent == nullptr) return false;
  const auto named = [](const char* name) { return [name](const char* n) { return std::string(n) == name; }; };
  return std::any_of(std::begin(kLists), std::end(kLists), named(e.Name())) &&
         std::any_of(std::begin(kOwners), std::end(kOwners), named(parent->Name()));
}

// A whole decimal number from 0 to kMaxColladaIndex, or false.
bool parse_whole_number(const char* text, unsigned long* out) {
  if (text == nullptr) return false;
  const std::string token(text);
  if (token.empty() || token.size() > 10 ||
      !std::all_of(token.begin(), token.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
    return false;
  }
  *out = std::strtoul(token.c_str(), nullptr, 10);
  return *out <= kMaxColladaIndex;
}

// Every token of an index list a plain non-negative integer in range.
void check_index_list(const std::string& path, const tinyxml2::XMLElement& e) {
  for (const tinyxml2::XMLNode* node = e.FirstChild(); node != nullptr; node = node->NextSibling()) {
    const tinyxml2::XMLText* text = node->ToText();
    if (text == nullptr) continue;
    std::istringstream tokens(text->Value());
    for (std::string token; tokens >> token;) {
      unsigned long index = 0;
      if (!parse_whole_number(token.c_str(), &index)) {
        fail(path, ": index '" + token.substr(0, 40) + "' in <" + e.Name() + "> (line " +
                       std::to_string(e.GetLineNum()) + ") is not an integer from 0 to 2^31 - 1");
      }
    }
  }
}

bool is_data_array(const tinyxml2::XMLElement& e) {
  static const char* const kArrays[] = {"float_array", "int_array", "Name_array", "IDREF_array", "bool_array"};
  return std::any_of(std::begin(kArrays), std::end(kArrays), [&e](const char* n) { return std::string(n) == e.Name(); });
}

unsigned long count_tokens(const tinyxml2::XMLElement& e) {
  unsigned long tokens = 0;
  for (const tinyxml2::XMLNode* node = e.FirstChild(); node != nullptr; node = node->NextSibling()) {
    const tinyxml2::XMLText* text = node->ToText();
    if (text == nullptr) continue;
    std::istringstream in(text->Value());
    for (std::string token; in >> token;) ++tokens;
  }
  return tokens;
}

// Data arrays and their accessors as assimp 5.2 trusts them: an array's
// count must be what it holds (a missing, zero or unreadable count with an
// accessor on it crashed assimp with a null read, found by the mesh
// harness; a count of 4e9 made it allocate 16 GB), and an accessor must
// name an array of the file that holds the values it reads.
void check_data_arrays(const std::string& path, const tinyxml2::XMLElement& root) {
  std::unordered_map<std::string, unsigned long> counts;
  const auto where = [](const tinyxml2::XMLElement& e) {
    return "<" + std::string(e.Name()) + "> (line " + std::to_string(e.GetLineNum()) + ")";
  };
  for (const tinyxml2::XMLElement* e = &root; e != nullptr; e = next_element(e, &root)) {
    if (!is_data_array(*e)) continue;
    unsigned long count = 0;
    if (!parse_whole_number(e->Attribute("count"), &count)) {
      fail(path, ": " + where(*e) + " has no count attribute that is a whole number from 0 to 2^31 - 1");
    }
    const unsigned long tokens = count_tokens(*e);
    if (tokens != count) {
      fail(path, ": " + where(*e) + " says count=\"" + std::to_string(count) + "\" but holds " +
                     std::to_string(tokens) + " values");
    }
    if (const char* id = e->Attribute("id")) counts[id] = count;
  }
  for (const tinyxml2::XMLElement* e = &root; e != nullptr; e = next_element(e, &root)) {
    if (std::string(e->Name()) != "accessor") continue;
    const char* source = e->Attribute("source");
    const auto array = source != nullptr && source[0] == '#' ? counts.find(source + 1) : counts.end();
    if (array == counts.end()) {
      fail(path, ": " + where(*e) + " source '" + std::string(source ? source : "") +
                     "' names no data array of this file");
    }
    unsigned long count = 0;
    unsigned long stride = 1;
    unsigned long offset = 0;
    if (!parse_whole_number(e->Attribute("count"), &count) ||
        (e->Attribute("stride") != nullptr && (!parse_whole_number(e->Attribute("stride"), &stride) || stride == 0)) ||
        (e->Attribute("offset") != nullptr && !parse_whole_number(e->Attribute("offset"), &offset))) {
      fail(path, ": " + where(*e) + " needs whole-number count, stride (at least 1) and offset");
    }
    // The last element's values end at offset + stride (count - 1) + its
    // params (COLLADA 1.4's accessor); all below 2^31, so no overflow in 64 bits.
    unsigned long long params = 0;
    for (const tinyxml2::XMLElement* p = e->FirstChildElement("param"); p != nullptr;
         p = p->NextSiblingElement("param")) {
      ++params;
    }
    const unsigned long long needed =
        count == 0 ? 0ULL
                   : static_cast<unsigned long long>(count - 1) * stride + offset + std::max<unsigned long long>(params, 1);
    if (needed > array->second) {
      fail(path, ": " + where(*e) + " reads " + std::to_string(needed) + " values of '" + std::string(source + 1) +
                     "', which holds " + std::to_string(array->second));
    }
  }
}

// Reads the COLLADA file with tinyxml2 before assimp does: the depth, the
// index lists, the data arrays and their accessors, and the unit, returned
// in metres.
double prescan_collada(const std::string& path) {
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLError status = doc.LoadFile(path.c_str());
  if (status == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED) {
    fail(path, ": XML nested deeper than " + std::to_string(kMaxXmlDepth) + " elements (line " +
                   std::to_string(doc.ErrorLineNum()) + ")");
  }
  if (status != tinyxml2::XML_SUCCESS)
    fail(path, ": malformed COLLADA XML (tinyxml2: " + std::string(doc.ErrorStr()) + ")");
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string(root->Name()) != "COLLADA") {
    fail(path, ": not a COLLADA file (root element <" + std::string(root ? root->Name() : "") + ">)");
  }
  for (const tinyxml2::XMLElement* e = root; e != nullptr; e = next_element(e, root)) {
    if (is_index_list(*e)) check_index_list(path, *e);
  }
  check_data_arrays(path, *root);
  const tinyxml2::XMLElement* asset = root->FirstChildElement("asset");
  const tinyxml2::XMLElement* unit = asset ? asset->FirstChildElement("unit") : nullptr;
  const char* meter = unit ? unit->Attribute("meter") : nullptr;
  if (meter == nullptr) return 1.0;  // COLLADA's default unit
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(meter, &end);
  while (end != nullptr && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (end == meter || *end != '\0' || errno == ERANGE || !std::isfinite(value) || value <= 0.0) {
    fail(path, ": <unit meter=\"" + std::string(meter) + "\"> (line " + std::to_string(unit->GetLineNum()) +
                   ") is zero, negative or not a finite number of metres");
  }
  return value;
}

void check_scale(const std::string& path, const Eigen::Vector3d& scale) {
  for (int k = 0; k < 3; ++k) {
    const char* problem = !std::isfinite(scale[k]) ? "not finite" : scale[k] == 0.0 ? "zero" : nullptr;
    if (problem == nullptr) continue;
    const char axis = "xyz"[k];
    std::ostringstream text;
    text << ": scale " << axis << " is " << problem << " (scale " << scale.transpose() << ")";
    fail(path, text.str());
  }
}

void check_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::is_regular_file(status)) {
    throw MeshError("cannot read mesh '" + path + "': " + (fs::exists(status) ? "not a regular file" : "no such file"));
  }
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxMeshFileBytes) {
    fail(path, " is " + std::to_string(bytes) + " bytes, over the limit of " + std::to_string(kMaxMeshFileBytes) +
                   " (kMaxMeshFileBytes)");
  }
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  for (unsigned int r = 0; r < 4; ++r) {
    for (unsigned int c = 0; c < 4; ++c) out(r, c) = m[r][c];
  }
  return out;
}

// Appends one instance of `mesh` placed by X_MN (node N in file frame M),
// each vertex then scaled; mirrored instances get their winding reversed.
void append_mesh(const std::string& path, const aiMesh& mesh, unsigned int mesh_index, const Eigen::Matrix4d& X_MN,
                 const Eigen::Vector3d& scale, TriangleMesh& out) {
  const int offset = static_cast<int>(out.vertices.size());
  for (unsigned int v = 0; v < mesh.mNumVertices; ++v) {
    const aiVector3D& p = mesh.mVertices[v];
    const Eigen::Vector4d p_M = X_MN * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
    const Eigen::Vector3d p_scaled = scale.cwiseProduct(p_M.head<3>());
    if (!p_scaled.allFinite()) fail(path, " has a non-finite vertex (mesh " + std::to_string(mesh_index) + ")");
    out.vertices.push_back(p_scaled);
  }
  const bool mirrored = X_MN.topLeftCorner<3, 3>().determinant() * scale.prod() < 0.0;
  for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;
    for (int k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= mesh.mNumVertices) {
        fail(path, ": face " + std::to_string(f) + " of mesh " + std::to_string(mesh_index) + " has vertex index " +
                       std::to_string(face.mIndices[k]) + ", beyond its " + std::to_string(mesh.mNumVertices) +
                       " vertices");
      }
    }
    const int a = offset + static_cast<int>(face.mIndices[0]);
    const int b = offset + static_cast<int>(face.mIndices[1]);
    const int c = offset + static_cast<int>(face.mIndices[2]);
    out.triangles.insert(out.triangles.end(), {a, mirrored ? c : b, mirrored ? b : c});
  }
}

// Every node's meshes in the file frame, depth first with an explicit stack
// (a deep node hierarchy cannot overflow the call stack).
void append_scene(const std::string& path, const aiScene& scene, const Eigen::Matrix4d& X_MRoot,
                  const Eigen::Vector3d& scale, TriangleMesh& out) {
  struct Placed {
    const aiNode* node;
    Eigen::Matrix4d X_MN;
  };
  std::vector<Placed> stack{{scene.mRootNode, X_MRoot}};
  while (!stack.empty()) {
    const Placed placed = stack.back();
    stack.pop_back();
    const aiNode& node = *placed.node;
    for (unsigned int k = 0; k < node.mNumMeshes; ++k) {
      const unsigned int index = node.mMeshes[k];
      if (index >= scene.mNumMeshes)
        fail(path, ": a node refers to mesh " + std::to_string(index) + ", not in the file");
      append_mesh(path, *scene.mMeshes[index], index, placed.X_MN, scale, out);
    }
    for (unsigned int c = node.mNumChildren; c-- > 0;) {
      stack.push_back({node.mChildren[c], placed.X_MN * to_eigen(node.mChildren[c]->mTransformation)});
    }
  }
}

// A fit needs volume: four vertices not in one plane. Picks p0, the vertex
// farthest from it, the one farthest from that line, the one farthest from
// that plane, and compares the last distance with the mesh's size.
void check_volume(const std::string& path, const std::vector<Eigen::Vector3d>& p) {
  if (p.size() < 4) {
    fail(path, " has " + std::to_string(p.size()) + " vertices; a fit needs at least four not in one plane");
  }
  const auto farthest = [&p](const auto& distance) {
    return *std::max_element(p.begin(), p.end(), [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return distance(a) < distance(b);
    });
  };
  const Eigen::Vector3d p0 = p[0];
  const Eigen::Vector3d p1 = farthest([&](const Eigen::Vector3d& q) { return (q - p0).squaredNorm(); });
  const double size = (p1 - p0).norm();
  const Eigen::Vector3d u = size > 0.0 ? Eigen::Vector3d((p1 - p0) / size) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d p2 = farthest([&](const Eigen::Vector3d& q) { return (q - p0).cross(u).squaredNorm(); });
  const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
  const double n_norm = n.norm();
  const Eigen::Vector3d n_unit = n_norm > 0.0 ? Eigen::Vector3d(n / n_norm) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d p3 = farthest([&](const Eigen::Vector3d& q) { return std::abs((q - p0).dot(n_unit)); });
  if (!(std::abs((p3 - p0).dot(n_unit)) > kFlatness * size)) {
    fail(path, ": all " + std::to_string(p.size()) +
                   " vertices lie in one plane, on one line or on one point; a fit needs volume");
  }
}

// The fit's primitives must be shapes (shapes.h): every vertex within
// ±kMaxCoordinate keeps their centres and endpoints there, and a bounding box
// whose diagonal is at most kMaxShapeSize keeps every size (a radius or half
// extent is at most the mesh's diameter) within kMaxShapeSize.
void check_range(const std::string& path, const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d lo = p[0];
  Eigen::Vector3d hi = p[0];
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p[i].cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
      std::ostringstream why;
      why << ": vertex " << i << " (" << p[i].transpose() << ") m, scaled, is beyond +-" << kMaxCoordinate
          << " m";
      fail(path, why.str());
    }
    lo = lo.cwiseMin(p[i]);
    hi = hi.cwiseMax(p[i]);
  }
  const double diagonal = (hi - lo).norm();
  if (!(diagonal <= kMaxShapeSize)) {
    std::ostringstream why;
    why << ": its bounding box's diagonal, " << diagonal << " m scaled, is beyond " << kMaxShapeSize << " m";
    fail(path, why.str());
  }
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, const Eigen::Vector3d& scale) {
  check_scale(path, scale);
  check_file(path);
  const bool collada = is_collada(path);
  const double meter = collada ? prescan_collada(path) : 1.0;
  if (!collada) prescan_ply(path);
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // ValidateDataStructure runs first and refuses out-of-range indices before
  // any other step reads them.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure | aiProcess_FindInvalidData |
                                                     aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    // assimp also refuses a file with no vertices ("No output meshes").
    throw MeshError("cannot read mesh '" + path + "', or it has no vertices (assimp: " + importer.GetErrorString() +
                    ")");
  }
  // assimp 5.2 puts COLLADA's unit and up-axis rotation in the root node's
  // transform; the root is replaced by the unit alone (scene root nodes carry
  // nothing else in COLLADA).
  const Eigen::Matrix4d X_MRoot = collada ? Eigen::Matrix4d(Eigen::Vector4d(meter, meter, meter, 1.0).asDiagonal())
                                          : to_eigen(scene->mRootNode->mTransformation);
  TriangleMesh out;
  append_scene(path, *scene, X_MRoot, scale, out);
  if (out.vertices.empty()) fail(path, " has no vertices");
  check_range(path, out.vertices);
  check_volume(path, out.vertices);
  return out;
}

}  // namespace clearance
