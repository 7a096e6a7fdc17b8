// Mesh loading fidelity: one small non-symmetric tetrahedron, written here as
// binary and ASCII STL and as COLLADA with each up axis and in millimetres,
// read back through load_mesh and load_urdf. The expected vertices are the
// numbers this file writes (times the unit and the scale), never the loader's
// output; the expected volume is the tetrahedron's by hand.
#include "clearance/robot/mesh_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "clearance/robot/mesh_fit.h"
#include "clearance/robot/urdf_loader.h"
#include "support/expect_throw_naming.h"
#include "support/mesh_vertices.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

using testing::excess;
using testing::TempDir;

// The tetrahedron in millimetres as written: extents 90, 180 and 270 mm along
// x, y and z, so any swap or sign change of an axis moves a vertex by at
// least 0.04 m. Faces wound outward (right hand), checked by hand: e.g.
// (B - A) x (D - A) = (0, -24300, 0) points away from C.
const std::vector<Eigen::Vector3d> kVerticesMm = {{10, 20, 30}, {100, 20, 30}, {10, 200, 30}, {10, 20, 300}};
const std::vector<std::array<int, 3>> kFaces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
// |det(B - A, C - A, D - A)| / 6 = 90 * 180 * 270 / 6 mm^3.
constexpr double kVolumeM3 = 90.0 * 180.0 * 270.0 / 6.0 * 1e-9;
// float32 STL coordinates of at most 0.3 m round by 0.3 * 2^-24 = 1.8e-8 m.
constexpr double kFloatTolerance = 1e-7;

std::vector<Eigen::Vector3d> expected_vertices(double metres_per_mm, const Eigen::Vector3d& scale) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& v : kVerticesMm) out.push_back(scale.cwiseProduct(v * metres_per_mm));
  return out;
}

std::string binary_stl(double unit) {
  std::string out(80, ' ');
  const auto put = [&out](const void* data, std::size_t n) { out.append(static_cast<const char*>(data), n); };
  const std::uint32_t count = static_cast<std::uint32_t>(kFaces.size());
  put(&count, 4);
  for (const auto& f : kFaces) {
    float values[12] = {};
    for (int v = 0; v < 3; ++v) {
      for (int k = 0; k < 3; ++k) values[3 + 3 * v + k] = static_cast<float>(kVerticesMm[f[v]][k] * unit);
    }
    put(values, sizeof values);
    const std::uint16_t attributes = 0;
    put(&attributes, 2);
  }
  return out;
}

std::string ascii_stl(double unit) {
  std::ostringstream out;
  out.precision(17);
  out << "solid tetra\n";
  for (const auto& f : kFaces) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (int v = 0; v < 3; ++v) {
      const Eigen::Vector3d p = kVerticesMm[f[v]] * unit;
      out << "   vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid tetra\n";
  return out.str();
}

// Coordinates written in millimetres; `meter` and `up` go into <asset>.
std::string collada(const std::string& meter, const std::string& up) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "  <asset><unit name=\"u\" meter=\""
      << meter << "\"/><up_axis>" << up
      << "</up_axis></asset>\n"
         "  <library_geometries><geometry id=\"g\"><mesh>\n"
         "    <source id=\"p\"><float_array id=\"pa\" count=\"12\">";
  for (const Eigen::Vector3d& v : kVerticesMm) out << v.x() << " " << v.y() << " " << v.z() << " ";
  out << "</float_array>\n"
         "      <technique_common><accessor source=\"#pa\" count=\"4\" stride=\"3\"><param name=\"X\" type=\"float\"/>"
         "<param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common>"
         "</source>\n"
         "    <vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
         "    <triangles count=\"4\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>";
  for (const auto& f : kFaces) out << f[0] << " " << f[1] << " " << f[2] << " ";
  out << "</p></triangles>\n"
         "  </mesh></geometry></library_geometries>\n"
         "  <library_visual_scenes><visual_scene id=\"s\"><node id=\"n\"><instance_geometry url=\"#g\"/></node>"
         "</visual_scene></library_visual_scenes>\n"
         "  <scene><instance_visual_scene url=\"#s\"/></scene>\n"
         "</COLLADA>\n";
  return out.str();
}

struct MeshFile {
  const char* name;      // file name, its extension picks the format
  std::string contents;  // as written
  double metres_per_mm;  // what one millimetre of kVerticesMm became: the unit written times the file's unit
};

std::vector<MeshFile> tetra_files() {
  return {
      {"tetra_binary.stl", binary_stl(0.001), 0.001},         {"tetra_ascii.stl", ascii_stl(0.001), 0.001},
      {"tetra_y_up_mm.dae", collada("0.001", "Y_UP"), 0.001}, {"tetra_z_up_mm.dae", collada("0.001", "Z_UP"), 0.001},
      {"tetra_x_up_mm.dae", collada("0.001", "X_UP"), 0.001}, {"tetra_z_up_m.dae", collada("1", "Z_UP"), 1.0},
  };
}

// Σ a · (b × c) / 6 over the triangles: positive when wound outward.
double signed_volume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (std::size_t t = 0; t + 2 < mesh.triangles.size(); t += 3) {
    const Eigen::Vector3d& a = mesh.vertices[mesh.triangles[t]];
    const Eigen::Vector3d& b = mesh.vertices[mesh.triangles[t + 1]];
    const Eigen::Vector3d& c = mesh.vertices[mesh.triangles[t + 2]];
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

double nearest(const std::vector<Eigen::Vector3d>& set, const Eigen::Vector3d& p) {
  double best = 1e300;
  for (const Eigen::Vector3d& q : set) best = std::min(best, (q - p).norm());
  return best;
}

const std::vector<Eigen::Vector3d> kScales = {{1, 1, 1}, {1, -1, 1}, {-0.5, 2, -1}};

TEST(MeshLoader, CoordinatesAsWrittenTimesUnitAndScale) {
  TempDir dir;
  for (const MeshFile& file : tetra_files()) {
    const std::string path = dir.write(file.name, file.contents);
    for (const Eigen::Vector3d& scale : kScales) {
      SCOPED_TRACE(std::string(file.name) + " scale " + std::to_string(scale.x()) + " " + std::to_string(scale.y()) +
                   " " + std::to_string(scale.z()));
      const TriangleMesh mesh = load_mesh(path, scale);
      const std::vector<Eigen::Vector3d> expected = expected_vertices(file.metres_per_mm, scale);
      ASSERT_FALSE(mesh.vertices.empty());
      for (const Eigen::Vector3d& v : mesh.vertices) EXPECT_LE(nearest(expected, v), kFloatTolerance) << v.transpose();
      for (const Eigen::Vector3d& v : expected) EXPECT_LE(nearest(mesh.vertices, v), kFloatTolerance) << v.transpose();
      EXPECT_EQ(mesh.triangles.size(), 12u);
      // Outward winding kept through a mirror: the volume stays positive.
      const double volume = kVolumeM3 * std::pow(file.metres_per_mm / 0.001, 3) * std::abs(scale.prod());
      EXPECT_NEAR(signed_volume(mesh), volume, 1e-6 * volume);
    }
  }
}

std::string urdf_with_mesh(const std::string& file, const std::string& scale) {
  return "<robot name=\"probe\"><link name=\"probe_link\"><collision name=\"shell\"><origin xyz=\"0.1 0 0\"/>"
         "<geometry><mesh filename=\"" +
         file + "\" scale=\"" + scale + "\"/></geometry></collision></link></robot>";
}

// The fit (one or several primitives) holds every expected vertex, touches
// one, and has the mesh's volume.
TEST(MeshLoader, ThroughUrdfFitEnclosesExpectedVertices) {
  TempDir dir;
  const std::vector<std::pair<std::string, Eigen::Vector3d>> scales = {{"1 1 1", {1, 1, 1}}, {"1 -1 1", {1, -1, 1}}};
  for (const MeshFile& file : tetra_files()) {
    const std::string mesh_path = dir.write(file.name, file.contents);
    for (const auto& [scale_text, scale] : scales) {
      SCOPED_TRACE(std::string(file.name) + " scale " + scale_text);
      const RobotModel model = load_urdf(dir.write("probe.urdf", urdf_with_mesh(mesh_path, scale_text)));
      ASSERT_EQ(model.links().size(), 1u);
      const std::vector<CollisionElement>& parts = model.links()[0].collisions;
      ASSERT_FALSE(parts.empty());
      const Eigen::Vector3d p_LC(0.1, 0.0, 0.0);
      double worst = -1.0;
      for (const Eigen::Vector3d& v : expected_vertices(file.metres_per_mm, scale)) {
        double inside = 1e300;
        for (const CollisionElement& c : parts) inside = std::min(inside, excess(c.shape_L, p_LC + v));
        worst = std::max(worst, inside);
      }
      EXPECT_LE(worst, 1e-9 * file.metres_per_mm / 0.001);
      EXPECT_GE(worst, -1e-6 * file.metres_per_mm / 0.001);         // tight: the fit touches a vertex
      const double cube = std::pow(file.metres_per_mm / 0.001, 3);  // (metres per millimetre written)^3
      // A fit with several parts shares the mesh's volumes out among them.
      double enclosed = 0.0, aabb = 0.0;
      for (const CollisionElement& c : parts) {
        enclosed += c.source_volume;
        aabb += c.mesh_aabb_volume;
      }
      EXPECT_NEAR(enclosed, kVolumeM3 * cube, 1e-6 * kVolumeM3 * cube);
      // The box holding the expected vertices: 90 x 180 x 270 written units.
      EXPECT_NEAR(aabb, 90.0 * 180.0 * 270.0 * 1e-9 * cube, 1e-6 * cube);
    }
  }
}

// ---- refused meshes: each message names the file and the cause ----

constexpr auto expect_mesh_error = testing::expect_throw_naming<MeshError>;

std::string ascii_stl_of(const std::vector<std::array<Eigen::Vector3d, 3>>& triangles) {
  std::ostringstream out;
  out << "solid s\n";
  for (const auto& t : triangles) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (const Eigen::Vector3d& p : t) out << "   vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid s\n";
  return out.str();
}

TEST(MeshLoaderErrors, NoVolumeToFit) {
  TempDir dir;
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(1, 1, 0);
  const std::string triangle = dir.write("triangle.stl", ascii_stl_of({{a, b, c}}));
  expect_mesh_error([&] { load_mesh(triangle); }, {triangle, "has 3 vertices", "at least four"});
  const std::string square = dir.write("square.stl", ascii_stl_of({{a, b, d}, {a, d, c}}));
  expect_mesh_error([&] { load_mesh(square); }, {square, "all 4 vertices lie in one plane"});
}

TEST(MeshLoaderErrors, BadScale) {
  TempDir dir;
  const std::string stl = dir.write("tetra.stl", binary_stl(0.001));
  expect_mesh_error([&] { load_mesh(stl, Eigen::Vector3d(1, 0, -1)); }, {stl, "scale y is zero"});
  expect_mesh_error([&] { load_mesh(stl, Eigen::Vector3d(1, 1, NAN)); }, {stl, "scale z is not finite"});
}

// The fit's primitives must be valid shapes (shapes.h). The tetrahedron's
// largest coordinate is 0.3 m (z), its extents 0.09, 0.18 and 0.27 m.
TEST(MeshLoaderErrors, BeyondTheShapesRange) {
  TempDir dir;
  const std::string stl = dir.write("tetra.stl", ascii_stl(0.001));
  // z up to 0.3 * 1e6 = 3e5 m > kMaxCoordinate.
  expect_mesh_error([&] { load_mesh(stl, Eigen::Vector3d(1, 1, 1e6)); }, {stl, "vertex", "beyond +-100000 m"});
  // Coordinates up to 2e4 m, but the diagonal is over 0.18 * 1e5 = 18,000 m.
  expect_mesh_error([&] { load_mesh(stl, Eigen::Vector3d(1e5, 1e5, 1)); },
                    {stl, "bounding box's diagonal", "beyond 10000 m"});
  // Extents 9,000 x 0.18 x 0.27 m: diagonal just under 1e4 m, loads and fits.
  const TriangleMesh long_mesh = load_mesh(stl, Eigen::Vector3d(1e5, 1, 1));
  EXPECT_EQ(long_mesh.vertices.size(), 4u);
  EXPECT_NO_THROW(fit_enclosing_primitive(long_mesh.vertices));
}

TEST(MeshLoaderErrors, ColladaPrescan) {
  TempDir dir;
  struct Case {
    const char* name;
    std::string text;
    std::vector<std::string> words;
  };
  std::string indices = collada("0.001", "Z_UP");
  indices.replace(indices.find("<p>0 2 1"), 8, "<p>0 2 -1");
  std::string huge = collada("0.001", "Z_UP");
  huge.replace(huge.find("<p>0 2 1"), 8, "<p>0 2 4294967296");
  // 120 nodes nested around the geometry's instance.
  std::string deep = collada("0.001", "Z_UP"), open, close;
  for (int i = 0; i < 120; ++i) {
    open += "<node>";
    close += "</node>";
  }
  deep.insert(deep.find("</node>"), close).insert(deep.find("<instance_geometry"), open);
  // Data arrays and accessors (the mesh harness: a float_array without its
  // count crashed assimp with a null read; 4e9 made it allocate 16 GB).
  const auto edited = [](const std::string& from, const std::string& to) {
    std::string text = collada("0.001", "Z_UP");
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  const std::vector<Case> cases = {
      {"no_count.dae", edited(" count=\"12\"", ""), {"<float_array> (line 5)", "no count attribute"}},
      {"zero_count.dae", edited("count=\"12\"", "count=\"0\""), {"<float_array>", "count=\"0\" but holds 12 values"}},
      {"word_count.dae", edited("count=\"12\"", "count=\"t2\""), {"<float_array>", "no count attribute"}},
      {"huge_count.dae", edited("count=\"12\"", "count=\"4000000000\""), {"<float_array>", "no count attribute"}},
      {"long_accessor.dae", edited("count=\"4\" stride", "count=\"5\" stride"),
       {"<accessor> (line 6)", "reads 15 values of 'pa', which holds 12"}},
      {"unknown_source.dae", edited("source=\"#pa\"", "source=\"#qa\""), {"<accessor>", "'#qa' names no data array"}},
      {"zero_stride.dae", edited("stride=\"3\"", "stride=\"0\""), {"<accessor>", "stride (at least 1)"}},
      {"unit_nan.dae", collada("nan", "Y_UP"), {"<unit meter=\"nan\">", "line 3"}},
      {"unit_word.dae", collada("1m", "Y_UP"), {"<unit meter=\"1m\">"}},
      {"negative_index.dae", indices, {"index '-1' in <p>", "line 8"}},
      {"huge_index.dae", huge, {"index '4294967296' in <p>"}},
      {"deep.dae", deep, {"nested deeper than 100"}},
      {"broken.dae", "<COLLADA><asset>", {"malformed COLLADA XML"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.name, c.text);
    expect_mesh_error([&] { load_mesh(path); },
                      [&] {
                        std::vector<std::string> words = c.words;
                        words.push_back(path);
                        return words;
                      }());
  }
}

// The tetrahedron as an ASCII PLY, body lines replaced where asked.
std::string ascii_ply(const std::string& vertex_3 = "0.01 0.02 0.3", const std::string& face_3 = "3 1 2 3") {
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment the test's tetrahedron (m)\nelement vertex 4\nproperty float x\n"
         "property float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
      << "0.01 0.02 0.03\n0.1 0.02 0.03\n0.01 0.2 0.03\n" << vertex_3 << "\n"
      << "3 0 2 1\n3 0 1 3\n3 0 3 2\n" << face_3 << "\n";
  return out.str();
}

// ASCII PLY bodies are read through before assimp, which aborts the process
// on some malformed face lines and leaks on malformed vertex lines
// (mesh_fuzzer). Line numbers count from the file's first line.
TEST(MeshLoaderErrors, MalformedPlyData) {
  TempDir dir;
  const std::string good = dir.write("good.ply", ascii_ply());
  EXPECT_EQ(load_mesh(good).vertices.size(), 4u);
  const std::string garbage = dir.write("garbage.ply", ascii_ply("0.01 \xd3\xd3 0.3"));
  expect_mesh_error([&] { load_mesh(garbage); }, {garbage, "line 14", "'vertex' element 3", "not a number"});
  const std::string fractional_index = dir.write("fraction.ply", ascii_ply("0.01 0.02 0.3", "3 1 2.5 3"));
  expect_mesh_error([&] { load_mesh(fractional_index); }, {fractional_index, "line 18", "'face' element 3"});
  const std::string short_list = dir.write("short.ply", ascii_ply("0.01 0.02 0.3", "200 1 2 3"));
  expect_mesh_error([&] { load_mesh(short_list); }, {short_list, "fewer values than its properties"});
  const std::string extra = dir.write("extra.ply", ascii_ply("0.01 0.02 0.3 7"));
  expect_mesh_error([&] { load_mesh(extra); }, {extra, "more values than its properties"});
  const std::string negative = dir.write("negative.ply", ascii_ply("0.01 0.02 0.3", "-3 1 2 3"));
  expect_mesh_error([&] { load_mesh(negative); }, {negative, "a list of -3 items"});
  const std::string cut = dir.write("cut.ply", ascii_ply().substr(0, ascii_ply().size() - 8));
  expect_mesh_error([&] { load_mesh(cut); }, {cut, "ends after 3 of 4 'face' elements"});
}

TEST(MeshLoaderErrors, MissingOrDirectory) {
  TempDir dir;
  const std::string missing = (dir.path / "none.stl").string();
  expect_mesh_error([&] { load_mesh(missing); }, {missing, "cannot read mesh", "no such file"});
  expect_mesh_error([&] { load_mesh(dir.path.string()); }, {dir.path.string(), "not a regular file"});
}

}  // namespace
}  // namespace clearance
