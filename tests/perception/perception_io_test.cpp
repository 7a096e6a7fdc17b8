// The file readers of clearance::perception_io against files whose content is
// known independently: PCD and PLY files written byte by byte here (the
// points they hold are the literals below, in the layouts PCL and the PLY
// writers use), and OctoMaps written by liboctomap itself
// (OcTree::writeBinary and AbstractOcTree::write), whose leaves are
// enumerated with liboctomap's own iterators, plus voxels whose centres and
// sizes follow by hand from the key arithmetic at resolution 0.1.
// Every documented error is provoked and its message must name the file and
// the line or field.
#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/perception_io/octomap_file.h"
#include "clearance/perception_io/octomap_tree.h"
#include "clearance/perception_io/point_cloud_file.h"
#include "support/expect_throw_naming.h"
#include "support/temp_files.h"

namespace clearance::perception_io {
namespace {

using clearance::testing::expect_throw_naming;
using clearance::testing::TempDir;
using Error = std::invalid_argument;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Coordinates read from text or doubles are exact; voxel centres are
/// products of a key and the resolution: a few ulps of ~3000 m at most.
constexpr double kExact = 0.0;
constexpr double kVoxelTolerance = 1e-9;

// ------------------------------------------------------------- helpers --

/// Little-endian bytes of a scalar appended to `out` (the host is
/// little-endian, as the readers require).
template <typename T>
void put(std::string& out, T value) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  out.append(b, sizeof(T));
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Expects point i of `cloud` to be (x, y, z) exactly; NaN matches NaN.
void expect_point(const PointCloudFile& cloud, std::size_t i, double x, double y, double z) {
  ASSERT_LT(3 * i + 2, cloud.xyz.size());
  const double want[3] = {x, y, z};
  for (int k = 0; k < 3; ++k) {
    const double got = cloud.xyz[3 * i + k];
    if (std::isnan(want[k])) {
      EXPECT_TRUE(std::isnan(got)) << "point " << i << " coordinate " << k << ": " << got;
    } else {
      EXPECT_EQ(got, want[k]) << "point " << i << " coordinate " << k;
    }
  }
}

/// A PCD header as PCL's PCDWriter prints it, fields and data kind given.
std::string pcd_header(const std::string& fields, const std::string& sizes, const std::string& types,
                       const std::string& counts, std::size_t width, std::size_t height, const std::string& data) {
  return "# .PCD v0.7 - Point Cloud Data file format\n"
         "VERSION 0.7\n"
         "FIELDS " +
         fields +
         "\n"
         "SIZE " +
         sizes +
         "\n"
         "TYPE " +
         types +
         "\n"
         "COUNT " +
         counts +
         "\n"
         "WIDTH " +
         std::to_string(width) +
         "\n"
         "HEIGHT " +
         std::to_string(height) +
         "\n"
         "VIEWPOINT 0 0 0 1 0 0 0\n"
         "POINTS " +
         std::to_string(width * height) +
         "\n"
         "DATA " +
         data + "\n";
}

/// The same header with one line replaced (by its keyword), or dropped when
/// `replacement` is empty.
std::string with_line(const std::string& header, const std::string& keyword, const std::string& replacement) {
  const std::size_t at = header.find("\n" + keyword + " ");
  EXPECT_NE(at, std::string::npos) << keyword;
  const std::size_t end = header.find('\n', at + 1);
  return header.substr(0, at + 1) + (replacement.empty() ? "" : replacement + "\n") + header.substr(end + 1);
}

// ----------------------------------------------------------------- PCD --

TEST(PcdFile, AsciiWithIntensityViewpointAndNaN) {
  TempDir dir("perception_io");
  // An organised 2 x 2 cloud of PointXYZI with one invalid pixel, as
  // pcl::io::savePCDFileASCII writes it; the viewpoint is a quarter turn
  // about z at (1, 2, 3).
  const std::string text =
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "VERSION 0.7\n"
      "FIELDS x y z intensity\n"
      "SIZE 4 4 4 4\n"
      "TYPE F F F F\n"
      "COUNT 1 1 1 1\n"
      "WIDTH 2\n"
      "HEIGHT 2\n"
      "VIEWPOINT 1 2 3 0.70710677 0 0 0.70710677\n"
      "POINTS 4\n"
      "DATA ascii\n"
      "0.5 -1.25 2 7\n"
      "nan nan nan 0\n"
      "3.75 0 -0.125 1\n"
      "1e-3 2.5e2 -4 9\n";
  const PointCloudFile cloud = read_pcd(dir.write("organised.pcd", text));
  ASSERT_EQ(cloud.count, 4u);
  ASSERT_EQ(cloud.xyz.size(), 12u);
  expect_point(cloud, 0, 0.5, -1.25, 2.0);
  expect_point(cloud, 1, kNaN, kNaN, kNaN);
  expect_point(cloud, 2, 3.75, 0.0, -0.125);
  expect_point(cloud, 3, 1e-3, 250.0, -4.0);
  // X_WS: p_W = R_z(90°) p_S + (1, 2, 3); R_z(90°) maps x to y and y to -x.
  // PCL prints the quaternion to 8 digits: the rotation is good to ~1e-8.
  const Eigen::Vector3d p_W = cloud.X_WS * Eigen::Vector3d(1.0, 0.5, 0.0);
  EXPECT_NEAR(p_W.x(), 1.0 - 0.5, 1e-7);
  EXPECT_NEAR(p_W.y(), 2.0 + 1.0, 1e-7);
  EXPECT_NEAR(p_W.z(), 3.0, 1e-7);
  EXPECT_NEAR((cloud.X_WS.linear().transpose() * cloud.X_WS.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

TEST(PcdFile, AsciiFieldsWithCountsBeforeXyz) {
  TempDir dir("perception_io");
  // A 3-value field before x and an rgb after z: x is the 4th token of a line.
  // No VIEWPOINT, no POINTS, no HEIGHT: identity pose, POINTS = WIDTH.
  const std::string text =
      "VERSION .7\n"
      "FIELDS h x y z rgb\n"
      "SIZE 4 4 4 4 4\n"
      "TYPE F F F F F\n"
      "COUNT 3 1 1 1 1\n"
      "WIDTH 2\n"
      "DATA ascii\n"
      "9 9 9 1 2 3 4.2108e+06\n"
      "\n"
      "-9 -9 -9 -1 -2 -3 0\n";
  const PointCloudFile cloud = read_pcd(dir.write("counts.pcd", text));
  ASSERT_EQ(cloud.count, 2u);
  expect_point(cloud, 0, 1.0, 2.0, 3.0);
  expect_point(cloud, 1, -1.0, -2.0, -3.0);
  EXPECT_TRUE(cloud.X_WS.isApprox(Eigen::Isometry3d::Identity(), 0.0));
}

TEST(PcdFile, BinaryXyzRgbWithPclPadding) {
  TempDir dir("perception_io");
  // PointXYZRGB as PCL's binary writer lays it out: x y z, 4 pad bytes, rgb,
  // 12 pad bytes (32 bytes a point), one point invalid (NaN).
  std::string text = pcd_header("x y z _ rgb _", "4 4 4 1 4 1", "F F F U F U", "1 1 1 4 1 12", 3, 1, "binary");
  const float points[3][3] = {{0.25f, -0.5f, 1.5f}, {NAN, NAN, NAN}, {-8.0f, 16.125f, 0.0f}};
  for (const auto& p : points) {
    for (float v : p) put(text, v);
    text.append(4, '\x7f');
    put(text, 1.0f);  // rgb, skipped
    text.append(12, '\xff');
  }
  const PointCloudFile cloud = read_pcd(dir.write("xyzrgb.pcd", text));
  ASSERT_EQ(cloud.count, 3u);
  expect_point(cloud, 0, 0.25, -0.5, 1.5);
  expect_point(cloud, 1, kNaN, kNaN, kNaN);
  expect_point(cloud, 2, -8.0, 16.125, 0.0);
}

TEST(PcdFile, BinaryDoubleXyzAfterOtherFields) {
  TempDir dir("perception_io");
  // x y z as doubles after a 2-byte unsigned field, a normal (3 floats)
  // between y and z: offsets 2, 10 and 30, 38 bytes a point. CRLF endings.
  std::string text =
      "VERSION 0.7\r\n"
      "FIELDS ring x y normal z\r\n"
      "SIZE 2 8 8 4 8\r\n"
      "TYPE U F F F F\r\n"
      "COUNT 1 1 1 3 1\r\n"
      "WIDTH 1\r\n"
      "HEIGHT 2\r\n"
      "POINTS 2\r\n"
      "DATA binary\r\n";
  const double points[2][3] = {{0.1, -1e-300, 123456.789}, {-0.0, 1e300, 2.0 / 3.0}};
  for (const auto& p : points) {
    put(text, std::uint16_t{7});
    put(text, p[0]);
    put(text, p[1]);
    for (int i = 0; i < 3; ++i) put(text, 5.0f);
    put(text, p[2]);
  }
  const PointCloudFile cloud = read_pcd(dir.write("double.pcd", text));
  ASSERT_EQ(cloud.count, 2u);
  expect_point(cloud, 0, 0.1, -1e-300, 123456.789);
  expect_point(cloud, 1, -0.0, 1e300, 2.0 / 3.0);
}

TEST(PcdFile, EmptyCloud) {
  TempDir dir("perception_io");
  for (const char* data : {"ascii", "binary"}) {
    const PointCloudFile cloud = read_pcd(
        dir.write(std::string("empty_") + data + ".pcd", pcd_header("x y z", "4 4 4", "F F F", "1 1 1", 0, 1, data)));
    EXPECT_EQ(cloud.count, 0u) << data;
    EXPECT_TRUE(cloud.xyz.empty()) << data;
  }
}

TEST(PcdFile, ReadPointCloudDispatchesByExtension) {
  TempDir dir("perception_io");
  const std::string pcd =
      dir.write("UPPER.PCD", pcd_header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii") + "1 2 3\n");
  expect_point(read_point_cloud(pcd), 0, 1.0, 2.0, 3.0);
  const std::string ply = dir.write("a.Ply",
                                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                    "property float y\nproperty float z\nend_header\n4 5 6\n");
  expect_point(read_point_cloud(ply), 0, 4.0, 5.0, 6.0);
  const std::string xyz = dir.write("cloud.xyz", "1 2 3\n");
  expect_throw_naming<Error>([&] { read_point_cloud(xyz); }, {xyz, "unknown extension 'xyz'"});
  const std::string dotted = dir.write("dir.pcd/cloud", "1 2 3\n");
  expect_throw_naming<Error>([&] { read_point_cloud(dotted); }, {dotted, "unknown extension ''"});
}

// Every documented PCD error: the message names the reader, the file and the
// line or field. Line numbers count from 1 and include header lines; the
// header of pcd_header has 11 lines.
struct BadFile {
  std::string name;
  std::string content;
  std::vector<std::string> words;
};

std::vector<BadFile> bad_pcd_files() {
  const std::string ascii = pcd_header("x y z", "4 4 4", "F F F", "1 1 1", 3, 1, "ascii");
  const std::string binary = pcd_header("x y z", "4 4 4", "F F F", "1 1 1", 3, 1, "binary");
  std::string three_binary_points;
  for (int i = 0; i < 9; ++i) put(three_binary_points, static_cast<float>(i));
  const std::string rows = "1.000 2.000 3.000\n4.000 5.000 6.000\n";
  return {
      {"empty", "", {"read_pcd", "end of file before the DATA line"}},
      {"truncated_binary",
       binary + three_binary_points.substr(0, 30),
       {"read_pcd", "3 points", "36 bytes", "only 30 bytes", "truncated"}},
      {"binary_too_long",
       binary + three_binary_points + "xyzw",
       {"read_pcd", "4 bytes after the declared binary data"}},
      {"ascii_fewer_points", ascii + rows, {"read_pcd", "line 13", "ascii data truncated: 2 of 3 points"}},
      {"ascii_fewer_bytes", ascii + "1 2 3\n", {"read_pcd", "3 points", "truncated file or wrong header"}},
      {"ascii_more_points", ascii + rows + rows, {"read_pcd", "line 15", "more data than the header declares (3"}},
      {"width_height_not_points",
       with_line(ascii, "POINTS", "POINTS 4") + rows + rows,
       {"read_pcd", "line 11", "WIDTH x HEIGHT = 3 but POINTS = 4"}},
      {"binary_compressed",
       with_line(ascii, "DATA", "DATA binary_compressed") + "\x01\x02",
       {"read_pcd", "line 11", "binary_compressed", "not supported"}},
      {"unknown_data", with_line(ascii, "DATA", "DATA hex"), {"read_pcd", "line 11", "unknown DATA kind 'hex'"}},
      {"no_data_line", with_line(ascii, "DATA", ""), {"read_pcd", "end of file before the DATA line"}},
      {"no_z",
       pcd_header("x y intensity", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii") + "1 2 3\n",
       {"read_pcd", "no field 'z' in FIELDS"}},
      {"x_twice",
       pcd_header("x y z x", "4 4 4 4", "F F F F", "1 1 1 1", 1, 1, "ascii") + "1 2 3 4\n",
       {"read_pcd", "field 'x' listed twice"}},
      {"integer_y",
       pcd_header("x y z", "4 4 4", "F U F", "1 1 1", 1, 1, "ascii") + "1 2 3\n",
       {"read_pcd", "field 'y' must be TYPE F", "TYPE U"}},
      {"z_with_count_2",
       pcd_header("x y z", "4 4 4", "F F F", "1 1 2", 1, 1, "ascii") + "1 2 3 3\n",
       {"read_pcd", "field 'z'", "COUNT 2"}},
      {"no_fields", with_line(ascii, "FIELDS", "") + rows, {"read_pcd", "line 3", "SIZE before FIELDS"}},
      {"no_size", with_line(ascii, "SIZE", "") + rows, {"read_pcd", "line 10", "no SIZE line before DATA"}},
      {"no_type", with_line(ascii, "TYPE", "") + rows, {"read_pcd", "no TYPE line before DATA"}},
      {"no_width", with_line(ascii, "WIDTH", "") + rows, {"read_pcd", "no WIDTH line before DATA"}},
      {"size_entries", with_line(ascii, "SIZE", "SIZE 4 4"), {"read_pcd", "line 4", "SIZE has 2 entries for 3 FIELDS"}},
      {"size_3", with_line(ascii, "SIZE", "SIZE 4 3 4"), {"read_pcd", "line 4", "SIZE of field 'y'", "3"}},
      {"type_d", with_line(ascii, "TYPE", "TYPE F F D"), {"read_pcd", "line 5", "TYPE of field 'z'", "'D'"}},
      {"count_0", with_line(ascii, "COUNT", "COUNT 1 0 1"), {"read_pcd", "line 6", "COUNT of field 'y'"}},
      {"width_not_a_count", with_line(ascii, "WIDTH", "WIDTH three"), {"read_pcd", "line 7", "WIDTH", "'three'"}},
      {"viewpoint_short",
       with_line(ascii, "VIEWPOINT", "VIEWPOINT 0 0 0 1 0 0"),
       {"read_pcd", "line 9", "VIEWPOINT takes 7 numbers"}},
      {"viewpoint_not_unit",
       with_line(ascii, "VIEWPOINT", "VIEWPOINT 0 0 0 1 1 0 0"),
       {"read_pcd", "line 9", "VIEWPOINT", "norm"}},
      {"viewpoint_nan",
       with_line(ascii, "VIEWPOINT", "VIEWPOINT 0 nan 0 1 0 0 0"),
       {"read_pcd", "line 9", "'nan' is not a finite number"}},
      {"unknown_keyword",
       with_line(ascii, "VERSION", "COLOUR red"),
       {"read_pcd", "line 2", "unknown header keyword 'COLOUR'"}},
      {"not_a_number", ascii + "1 2 3\n4 abc 6\n7 8 9\n", {"read_pcd", "line 13", "'abc' is not a number (y)"}},
      {"number_with_suffix", ascii + "1 2 3\n4 5 6\n7 8 9m\n", {"read_pcd", "line 14", "'9m' is not a number (z)"}},
      {"too_few_values", ascii + "1 2 3\n4 5\n7 8 9 \n", {"read_pcd", "line 13", "2 values, expected 3"}},
      {"points_over_limit",
       with_line(with_line(ascii, "POINTS", "POINTS 50000001"), "WIDTH", "WIDTH 50000001"),
       {"read_pcd", "line 7", "WIDTH 50000001 is over the limit of 50000000 points"}},
      // WIDTH and HEIGHT each under the limit, their product over it.
      {"width_height_over_limit",
       with_line(with_line(with_line(ascii, "POINTS", ""), "WIDTH", "WIDTH 50000000"), "HEIGHT", "HEIGHT 2") + rows,
       {"read_pcd", "WIDTH x HEIGHT", "100000000", "over the limit"}},
  };
}

TEST(PcdFile, EveryErrorNamesFileAndLineOrField) {
  TempDir dir("perception_io");
  for (const BadFile& bad : bad_pcd_files()) {
    SCOPED_TRACE(bad.name);
    const std::string path = dir.write(bad.name + ".pcd", bad.content);
    std::vector<std::string> words = bad.words;
    words.push_back("'" + path + "'");
    expect_throw_naming<Error>([&] { read_pcd(path); }, words);
  }
}

TEST(PcdFile, ClaimedCountOverflowingTheFileSizeIsRefusedWithoutAllocating) {
  TempDir dir("perception_io");
  // WIDTH = HEIGHT = 2^24 (each under the limit) and 65536-byte points: the
  // claimed data is 2^64 bytes, which wraps to 0 in 64 bits, the size of the
  // (empty) data. The reader must refuse the count, not try to hold 2^48
  // points.
  std::string header =
      "VERSION 0.7\n"
      "FIELDS x y z _\n"
      "SIZE 4 4 4 4\n"
      "TYPE F F F U\n"
      "COUNT 1 1 1 16381\n"
      "WIDTH 16777216\n"
      "HEIGHT 16777216\n"
      "DATA binary\n";
  const std::string path = dir.write("wrap.pcd", header);
  expect_throw_naming<Error>([&] { read_pcd(path); }, {path, "WIDTH x HEIGHT", "281474976710656", "over the limit"});
}

TEST(PointCloudFile, MissingFileAndDirectory) {
  TempDir dir("perception_io");
  const std::string missing = (dir.path / "missing.pcd").string();
  expect_throw_naming<Error>([&] { read_pcd(missing); }, {"read_pcd", missing, "no such file"});
  expect_throw_naming<Error>([&] { read_ply(missing); }, {"read_ply", missing, "no such file"});
  const std::string folder = (dir.path / "folder.ply").string();
  std::filesystem::create_directory(folder);
  expect_throw_naming<Error>([&] { read_pcd(folder); }, {"read_pcd", folder, "is a directory"});
  expect_throw_naming<Error>([&] { read_point_cloud(folder); }, {"read_ply", folder, "is a directory"});
}

// ----------------------------------------------------------------- PLY --

TEST(PlyFile, AsciiFloatWithColoursAndFaces) {
  TempDir dir("perception_io");
  const std::string text =
      "ply\n"
      "format ascii 1.0\n"
      "comment written by hand\n"
      "obj_info three vertices\n"
      "element vertex 3\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "property uchar red\n"
      "property uchar green\n"
      "property uchar blue\n"
      "element face 1\n"
      "property list uchar int vertex_indices\n"
      "end_header\n"
      "0 0 0 255 0 0\n"
      "1.5 -2 nan 0 255 0\n"
      "0 1e2 -0.25 0 0 255\n"
      "3 0 1 2\n";
  const PointCloudFile cloud = read_ply(dir.write("faces.ply", text));
  ASSERT_EQ(cloud.count, 3u);
  expect_point(cloud, 0, 0.0, 0.0, 0.0);
  expect_point(cloud, 1, 1.5, -2.0, kNaN);
  expect_point(cloud, 2, 0.0, 100.0, -0.25);
  EXPECT_TRUE(cloud.X_WS.isApprox(Eigen::Isometry3d::Identity(), 0.0));
}

TEST(PlyFile, AsciiElementBeforeVertices) {
  TempDir dir("perception_io");
  // A camera element of 2 items first: its lines are skipped.
  const std::string text =
      "ply\nformat ascii 1.0\n"
      "element camera 2\nproperty float focal\nproperty list uchar float distortion\n"
      "element vertex 2\nproperty double z\nproperty double y\nproperty double x\n"
      "end_header\n"
      "1.0 3 0.1 0.2 0.3\n"
      "2.0 0\n"
      "3 2 1\n"
      "-0.5 0.5 1e-7\n";
  const PointCloudFile cloud = read_ply(dir.write("camera.ply", text));
  ASSERT_EQ(cloud.count, 2u);
  expect_point(cloud, 0, 1.0, 2.0, 3.0);
  expect_point(cloud, 1, 1e-7, 0.5, -0.5);
}

TEST(PlyFile, BinaryLittleEndianFloat) {
  TempDir dir("perception_io");
  std::string text =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "element vertex 2\n"
      "property float32 x\n"
      "property uchar intensity\n"
      "property float32 y\n"
      "property float32 z\n"
      "property ushort ring\n"
      "element face 1\n"
      "property list uchar uint vertex_indices\n"
      "end_header\n";
  const float points[2][3] = {{1.25f, -3.5f, 0.0625f}, {NAN, 7.0f, -1.0f}};
  for (const auto& p : points) {
    put(text, p[0]);
    put(text, std::uint8_t{200});
    put(text, p[1]);
    put(text, p[2]);
    put(text, std::uint16_t{3});
  }
  put(text, std::uint8_t{3});
  for (std::uint32_t i = 0; i < 3; ++i) put(text, i % 2);
  const PointCloudFile cloud = read_ply(dir.write("float.ply", text));
  ASSERT_EQ(cloud.count, 2u);
  expect_point(cloud, 0, 1.25, -3.5, 0.0625);
  expect_point(cloud, 1, kNaN, 7.0, -1.0);
}

TEST(PlyFile, BinaryLittleEndianDoubleAfterListElement) {
  TempDir dir("perception_io");
  // Two elements before the vertices, the first with a list: skipped by
  // their declared sizes (2 x (1 + 4 + 2·2) bytes, then 3 x 8 bytes).
  std::string text =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "element face 2\n"
      "property uchar flags\n"
      "property list int short indices\n"
      "element marker 3\n"
      "property double weight\n"
      "element vertex 2\n"
      "property double x\n"
      "property double y\n"
      "property float64 z\n"
      "property float nx\n"
      "end_header\n";
  for (int f = 0; f < 2; ++f) {
    put(text, std::uint8_t{1});
    put(text, std::int32_t{2});
    put(text, std::int16_t{4});
    put(text, std::int16_t{5});
  }
  for (int m = 0; m < 3; ++m) put(text, 99.0);
  const double points[2][3] = {{0.1, 0.2, 0.3}, {-1e5, 4.0 / 3.0, 1e-12}};
  for (const auto& p : points) {
    for (double v : p) put(text, v);
    put(text, 1.0f);
  }
  const PointCloudFile cloud = read_ply(dir.write("double.ply", text));
  ASSERT_EQ(cloud.count, 2u);
  expect_point(cloud, 0, 0.1, 0.2, 0.3);
  expect_point(cloud, 1, -1e5, 4.0 / 3.0, 1e-12);
}

std::vector<BadFile> bad_ply_files() {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "end_header\n";  // 7 lines
  const std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + xyz + "end_header\n";
  std::string three_points;
  for (int i = 0; i < 9; ++i) put(three_points, static_cast<float>(i));
  return {
      {"empty", "", {"read_ply", "line 1", "not a PLY file"}},
      {"not_ply", "PLY\n", {"read_ply", "line 1", "not a PLY file"}},
      {"big_endian",
       "ply\nformat binary_big_endian 1.0\nelement vertex 1\n" + xyz + "end_header\n" + std::string(12, '\0'),
       {"read_ply", "line 2", "binary_big_endian is not supported"}},
      {"unknown_format", "ply\nformat utf8 1.0\n", {"read_ply", "line 2", "unknown format 'utf8'"}},
      {"no_format", "ply\nelement vertex 0\n" + xyz + "end_header\n", {"read_ply", "no format line"}},
      {"no_end_header",
       "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz,
       {"read_ply", "end of file before end_header"}},
      {"truncated_binary", binary + three_points.substr(0, 35), {"read_ply", "3 points", "only 35 bytes", "truncated"}},
      {"truncated_ascii",
       ascii + "0.000 1.000 2.000\n3.000 4.000 5.000\n",
       {"read_ply", "line 9", "ascii data truncated: 2 of 3 points"}},
      {"no_vertex",
       "ply\nformat ascii 1.0\nelement point 1\n" + xyz + "end_header\n1 2 3\n",
       {"read_ply", "no element 'vertex'"}},
      {"no_z",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
       {"read_ply", "element vertex has no property 'z'"}},
      {"integer_x",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty float y\nproperty float z\n"
       "end_header\n1 2 3\n",
       {"read_ply", "property 'x' must be float or double"}},
      {"unknown_type",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty half y\n",
       {"read_ply", "line 5", "property 'y': unknown type 'half'"}},
      {"vertex_list",
       "ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "property list uchar int idx\nend_header\n",
       {"read_ply", "list property 'idx' is not supported"}},
      {"property_first",
       "ply\nformat ascii 1.0\nproperty float x\n",
       {"read_ply", "line 3", "property before any element"}},
      {"count_not_a_number",
       "ply\nformat ascii 1.0\nelement vertex many\n",
       {"read_ply", "line 3", "element 'vertex': 'many' is not a count"}},
      {"vertices_over_limit",
       "ply\nformat binary_little_endian 1.0\nelement vertex 50000001\n" + xyz + "end_header\n",
       {"read_ply", "line 3", "element vertex 50000001 is over the limit of 50000000 points"}},
      {"not_a_number", ascii + "0 1 2\n3 four 5\n6 7 8\n", {"read_ply", "line 9", "'four' is not a number (y)"}},
      {"too_many_values", ascii + "0 1 2 9\n3 4 5\n6 7 8\n", {"read_ply", "line 8", "4 values, expected 3"}},
      {"truncated_face_before_vertex",
       "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int idx\nelement vertex 0\n" + xyz +
           "end_header\n\x05\x01",
       {"read_ply", "element 'face' truncated"}},
  };
}

TEST(PlyFile, EveryErrorNamesFileAndLineOrField) {
  TempDir dir("perception_io");
  for (const BadFile& bad : bad_ply_files()) {
    SCOPED_TRACE(bad.name);
    const std::string path = dir.write(bad.name + ".ply", bad.content);
    std::vector<std::string> words = bad.words;
    words.push_back("'" + path + "'");
    expect_throw_naming<Error>([&] { read_ply(path); }, words);
  }
}

// -------------------------------------------------------------- OctoMap --

using Voxel = std::tuple<double, double, double, double>;  // centre, size

std::vector<Voxel> sorted_voxels(const OccupiedVoxels& v) {
  EXPECT_EQ(v.centres.size(), v.sizes.size());
  std::vector<Voxel> out;
  for (std::size_t i = 0; i < v.centres.size() && i < v.sizes.size(); ++i) {
    out.emplace_back(v.centres[i].x(), v.centres[i].y(), v.centres[i].z(), v.sizes[i]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The occupied leaves by liboctomap's own leaf iterator, sorted.
std::vector<Voxel> tree_leaves(const octomap::OcTree& tree) {
  std::vector<Voxel> out;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (tree.isNodeOccupied(*it)) out.emplace_back(it.getX(), it.getY(), it.getZ(), it.getSize());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void expect_same_voxels(const std::vector<Voxel>& got, const std::vector<Voxel>& want, double tolerance) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(std::get<0>(got[i]), std::get<0>(want[i]), tolerance) << "voxel " << i;
    EXPECT_NEAR(std::get<1>(got[i]), std::get<1>(want[i]), tolerance) << "voxel " << i;
    EXPECT_NEAR(std::get<2>(got[i]), std::get<2>(want[i]), tolerance) << "voxel " << i;
    EXPECT_NEAR(std::get<3>(got[i]), std::get<3>(want[i]), tolerance) << "voxel " << i;
  }
}

/// A resolution-0.1 tree: the eight finest voxels of the cube [0, 0.2]^3
/// (pruned into one voxel of edge 0.2 centred at (0.1, 0.1, 0.1)), one
/// voxel centred at (0.55, -0.25, 1.05), and one free voxel.
/// Key arithmetic: a point p lies in the voxel of key floor(p / 0.1), whose
/// centre is (key + 0.5) · 0.1.
octomap::OcTree small_tree() {
  octomap::OcTree tree(0.1);
  for (double x : {0.05, 0.15})
    for (double y : {0.05, 0.15})
      for (double z : {0.05, 0.15}) tree.updateNode(octomap::point3d(x, y, z), true);
  tree.updateNode(octomap::point3d(0.55f, -0.25f, 1.05f), true);
  tree.updateNode(octomap::point3d(-0.45f, 0.35f, 0.05f), false);
  tree.prune();
  return tree;
}

const std::vector<Voxel> kSmallTreeVoxels = {Voxel{0.1, 0.1, 0.1, 0.2}, Voxel{0.55, -0.25, 1.05, 0.1}};

/// A tree of a few hundred occupied and free voxels at several depths:
/// points on a sphere of radius 1 m, a free voxel halfway towards each, and
/// a solid 0.4 m cube over keys 22 to 25 on each axis, which prunes to 8
/// leaves of edge 0.2 (keys 22-23 and 24-25; not one of 0.4, whose keys
/// would be 20-23 or 24-27).
octomap::OcTree shell_tree() {
  octomap::OcTree tree(0.1);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (int i = 0; i < 150; ++i) {
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    d.normalize();
    tree.updateNode(octomap::point3d(d.x(), d.y(), d.z()), true);
    tree.updateNode(octomap::point3d(0.5 * d.x(), 0.5 * d.y(), 0.5 * d.z()), false);
  }
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y)
      for (int z = 0; z < 4; ++z)
        tree.updateNode(octomap::point3d(2.25 + 0.1 * x, 2.25 + 0.1 * y, 2.25 + 0.1 * z), true);
  tree.prune();
  return tree;
}

TEST(OccupiedVoxels, SmallTreeByHand) {
  const octomap::OcTree tree = small_tree();
  const OccupiedVoxels voxels = occupied_voxels(tree);
  EXPECT_EQ(voxels.resolution, 0.1);
  expect_same_voxels(sorted_voxels(voxels), kSmallTreeVoxels, 1e-12);
  // And the same leaves in the order of tree.begin_leafs().
  std::vector<Voxel> in_order;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (tree.isNodeOccupied(*it)) in_order.emplace_back(it.getX(), it.getY(), it.getZ(), it.getSize());
  }
  ASSERT_EQ(in_order.size(), voxels.centres.size());
  for (std::size_t i = 0; i < in_order.size(); ++i) {
    EXPECT_EQ(voxels.centres[i],
              Eigen::Vector3d(std::get<0>(in_order[i]), std::get<1>(in_order[i]), std::get<2>(in_order[i])));
    EXPECT_EQ(voxels.sizes[i], std::get<3>(in_order[i]));
  }
}

TEST(OccupiedVoxels, EmptyTree) {
  const octomap::OcTree tree(0.05);
  const OccupiedVoxels voxels = occupied_voxels(tree);
  EXPECT_TRUE(voxels.centres.empty());
  EXPECT_TRUE(voxels.sizes.empty());
  EXPECT_EQ(voxels.resolution, 0.05);
}

TEST(LoadOctomap, SmallTreeWrittenByLiboctomap) {
  TempDir dir("perception_io");
  octomap::OcTree tree = small_tree();
  const std::string ot = (dir.path / "small.ot").string();
  ASSERT_TRUE(tree.write(ot));
  const std::string bt = (dir.path / "small.BT").string();
  ASSERT_TRUE(tree.writeBinary(bt));
  for (const std::string& path : {ot, bt}) {
    SCOPED_TRACE(path);
    const OccupiedVoxels voxels = load_octomap(path);
    EXPECT_EQ(voxels.resolution, 0.1);
    expect_same_voxels(sorted_voxels(voxels), kSmallTreeVoxels, 1e-12);
  }
}

TEST(LoadOctomap, ShellTreeMatchesTheTreesLeaves) {
  TempDir dir("perception_io");
  octomap::OcTree tree = shell_tree();
  const std::vector<Voxel> before_binary = tree_leaves(tree);
  ASSERT_GT(before_binary.size(), 100u);
  // The pruned cube: 8 leaves of edge 0.2 between 2.2 and 2.6 m.
  EXPECT_EQ(std::count_if(before_binary.begin(), before_binary.end(),
                          [](const Voxel& v) { return std::abs(std::get<3>(v) - 0.2) < 1e-12; }),
            8);
  const std::string ot = (dir.path / "shell.ot").string();
  ASSERT_TRUE(tree.write(ot));
  expect_same_voxels(sorted_voxels(load_octomap(ot)), before_binary, kExact);
  // writeBinary turns the tree into its maximum-likelihood form and prunes
  // it: compare with the tree's leaves as written.
  const std::string bt = (dir.path / "shell.bt").string();
  ASSERT_TRUE(tree.writeBinary(bt));
  expect_same_voxels(sorted_voxels(load_octomap(bt)), tree_leaves(tree), kExact);
  // An empty tree: size 0, no data.
  octomap::OcTree empty(0.2);
  const std::string empty_bt = (dir.path / "empty.bt").string();
  ASSERT_TRUE(empty.writeBinary(empty_bt));
  const OccupiedVoxels none = load_octomap(empty_bt);
  EXPECT_TRUE(none.centres.empty());
  EXPECT_EQ(none.resolution, 0.2);
}

/// A .bt file written by hand: header and node bytes.
std::string bt_file(std::size_t size, const std::string& nodes) {
  return "# Octomap OcTree binary file\nid OcTree\nsize " + std::to_string(size) + "\nres 0.1\ndata\n" + nodes;
}
std::string ot_file(std::size_t size, const std::string& nodes) {
  return "# Octomap OcTree file\nid OcTree\nsize " + std::to_string(size) + "\nres 0.1\ndata\n" + nodes;
}

TEST(LoadOctomap, DeepestChainByHand) {
  TempDir dir("perception_io");
  // Child 0 of every node down to depth 16: 15 inner nodes below the root
  // (2-bit code 3 for child 0), then an occupied leaf (code 2: low bit 0,
  // high bit 1). Child 0 takes the lower half on every axis, so the leaf's
  // key is 0 and its centre (0 - 32768 + 0.5) · 0.1 = -3276.75 m.
  std::string chain;
  for (int d = 0; d < 15; ++d) chain += std::string("\x03\x00", 2);
  chain += std::string("\x02\x00", 2);
  const std::string bt = dir.write("chain.bt", bt_file(17, chain));
  expect_same_voxels(sorted_voxels(load_octomap(bt)), {Voxel{-3276.75, -3276.75, -3276.75, 0.1}}, kVoxelTolerance);
  // The same chain in the full format: each node a float log-odds and a
  // child byte; the leaf's log-odds 2 > 0 is occupied.
  std::string full;
  for (int d = 0; d <= 16; ++d) {
    put(full, d == 16 ? 2.0f : 0.5f);
    full += d == 16 ? '\0' : '\x01';
  }
  const std::string ot = dir.write("chain.ot", ot_file(17, full));
  expect_same_voxels(sorted_voxels(load_octomap(ot)), {Voxel{-3276.75, -3276.75, -3276.75, 0.1}}, kVoxelTolerance);

  // One level deeper is refused before liboctomap reads it.
  const std::string deep_bt =
      dir.write("deep.bt", bt_file(18, std::string(chain, 0, 30) + std::string("\x03\x00\x02\x00", 4)));
  expect_throw_naming<Error>([&] { load_octomap(deep_bt); }, {deep_bt, "depth 17", "corrupt"});
  std::string deep_full;
  for (int d = 0; d <= 17; ++d) {
    put(deep_full, 1.0f);
    deep_full += d == 17 ? '\0' : '\x01';
  }
  const std::string deep_ot = dir.write("deep.ot", ot_file(18, deep_full));
  expect_throw_naming<Error>([&] { load_octomap(deep_ot); }, {deep_ot, "depth 17", "corrupt"});
}

/// `text` with the first occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(LoadOctomap, EveryErrorNamesFileAndField) {
  TempDir dir("perception_io");
  octomap::OcTree tree = small_tree();
  const std::string good_ot_path = (dir.path / "good.ot").string();
  ASSERT_TRUE(tree.write(good_ot_path));
  const std::string good_bt_path = (dir.path / "good.bt").string();
  ASSERT_TRUE(tree.writeBinary(good_bt_path));
  const std::string good_bt = read_bytes(good_bt_path);
  const std::string good_ot = read_bytes(good_ot_path);
  const std::string size_line = "size " + std::to_string(tree.size()) + "\n";
  ASSERT_NE(good_bt.find(size_line), std::string::npos);
  ASSERT_NE(good_ot.find(size_line), std::string::npos);
  const std::string more = "size " + std::to_string(tree.size() + 1) + "\n";

  octomap::ColorOcTree colour(0.1);
  colour.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  const std::string colour_bt = (dir.path / "colour.bt").string();
  ASSERT_TRUE(colour.writeBinary(colour_bt));
  const std::string colour_ot = (dir.path / "colour.ot").string();
  ASSERT_TRUE(colour.write(colour_ot));

  struct Case {
    std::string name;
    std::string file;  // name with extension
    std::string content;
    std::vector<std::string> words;
  };
  const std::vector<Case> cases = {
      {"empty", "empty.bt", "", {"first line is not '# Octomap OcTree binary file'"}},
      {"ot_as_bt", "swapped.bt", good_ot, {"first line is not"}},
      {"bt_as_ot", "swapped.ot", good_bt, {"first line is not '# Octomap OcTree file'"}},
      {"truncated_bt", "truncated.bt", good_bt.substr(0, good_bt.size() - 1), {"truncated"}},
      {"truncated_ot", "truncated.ot", good_ot.substr(0, good_ot.size() - 3), {"truncated"}},
      {"header_only", "header.bt", good_bt.substr(0, good_bt.find("data\n")), {"end of file before the 'data' line"}},
      {"colour_id_bt", "colour_id.bt", read_bytes(colour_bt), {"id 'ColorOcTree'", "only OcTree"}},
      {"colour_id_ot", "colour_id.ot", read_bytes(colour_ot), {"id 'ColorOcTree'", "only OcTree"}},
      {"size_lying_bt",
       "size.bt",
       replaced(good_bt, size_line, more),
       {"header says size " + std::to_string(tree.size() + 1)}},
      {"size_lying_ot",
       "size.ot",
       replaced(good_ot, size_line, more),
       {"size " + std::to_string(tree.size() + 1), "needs"}},
      {"size_huge_bt",
       "huge.bt",
       replaced(good_bt, size_line, "size 40000000\n"),
       {"the data holds " + std::to_string(tree.size()) + " nodes, the header says size 40000000"}},
      {"size_too_small_bt", "small.bt", replaced(good_bt, size_line, "size 1\n"), {"size 1 does not fit"}},
      {"size_over_limit",
       "limit.bt",
       replaced(good_bt, size_line, "size 50000001\n"),
       {"size 50000001 is over the limit of 50000000 nodes"}},
      {"size_negative", "negative.bt", replaced(good_bt, size_line, "size -3\n"), {"size '-3' is not a count"}},
      {"res_negative", "res_neg.bt", replaced(good_bt, "res 0.1", "res -0.1"), {"res '-0.1' is not a positive finite"}},
      {"res_nan", "res_nan.ot", replaced(good_ot, "res 0.1", "res nan"), {"res 'nan' is not a positive finite"}},
      {"res_zero", "res_zero.bt", replaced(good_bt, "res 0.1", "res 0"), {"res '0'"}},
      {"res_inf", "res_inf.bt", replaced(good_bt, "res 0.1", "res inf"), {"res 'inf'"}},
      {"res_text", "res_text.bt", replaced(good_bt, "res 0.1", "res fine"), {"res 'fine'"}},
      {"no_res", "no_res.bt", replaced(good_bt, "res 0.1\n", ""), {"no 'res' line"}},
      {"no_id", "no_id.ot", replaced(good_ot, "id OcTree\n", ""), {"no 'id' line"}},
      {"unknown_key",
       "key.bt",
       replaced(good_bt, "res 0.1\n", "res 0.1\ncolour red\n"),
       {"unknown header key 'colour'"}},
      {"garbage_bt", "garbage.bt", good_bt + "xyz", {"3 bytes after the tree's data"}},
      {"garbage_ot", "garbage.ot", good_ot + "xyz", {"needs", "truncated or corrupt"}},
      {"nan_log_odds",
       "nan.ot",
       good_ot.substr(0, good_ot.size() - 5) + std::string("\x00\x00\xc0\x7f\x00", 5),
       {"non-finite log-odds"}},
      {"extension", "map.octomap", good_bt, {"unknown extension 'octomap'"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.file, c.content);
    std::vector<std::string> words = c.words;
    words.push_back("load_octomap: '" + path + "'");
    expect_throw_naming<Error>([&] { load_octomap(path); }, words);
  }
  const std::string missing = (dir.path / "missing.bt").string();
  expect_throw_naming<Error>([&] { load_octomap(missing); }, {missing, "no such file"});
  const std::string folder = (dir.path / "folder.ot").string();
  std::filesystem::create_directory(folder);
  expect_throw_naming<Error>([&] { load_octomap(folder); }, {folder, "is a directory"});
}

/// Loads `bytes` as `name`: either succeeds or throws std::invalid_argument.
/// Returns whether it loaded. Anything worse (another exception, a crash, a
/// read past a buffer under ASan) fails the test.
bool loads_or_refuses(const TempDir& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir.write(name, bytes);
  try {
    const OccupiedVoxels voxels = load_octomap(path);
    EXPECT_EQ(voxels.centres.size(), voxels.sizes.size());
    return true;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return false;
  }
}

TEST(LoadOctomap, FlippedNodeBytesLoadOrThrow) {
  TempDir dir("perception_io");
  octomap::OcTree tree = shell_tree();
  const std::string ot_path = (dir.path / "shell.ot").string();
  ASSERT_TRUE(tree.write(ot_path));
  const std::string bt_path = (dir.path / "shell.bt").string();
  ASSERT_TRUE(tree.writeBinary(bt_path));
  std::mt19937 rng(2024);
  int refused = 0;
  for (const std::string& path : {bt_path, ot_path}) {
    const std::string good = read_bytes(path);
    const std::size_t data = good.find("data\n") + 5;
    ASSERT_LT(data, good.size());
    std::uniform_int_distribution<std::size_t> at(data, good.size() - 1);
    std::uniform_int_distribution<int> mask(1, 255);
    const std::string ext = path.substr(path.size() - 3);
    for (int i = 0; i < 40; ++i) {
      std::string bad = good;
      // One to three flipped bytes; in the full format every other try hits
      // a child byte (each 5th byte of the node stream).
      const int flips = 1 + i % 3;
      for (int f = 0; f < flips; ++f) {
        std::size_t k = at(rng);
        if (ext == ".ot" && i % 2 == 0) k = data + 4 + 5 * ((k - data) / 5);
        bad[k] = static_cast<char>(bad[k] ^ mask(rng));
      }
      if (!loads_or_refuses(dir, "flip_" + std::to_string(i) + ext, bad)) ++refused;
    }
  }
  // The structure check must refuse some: a flipped child code almost always
  // changes the node count.
  RecordProperty("refused_of_80", refused);
  EXPECT_GT(refused, 10);
}

// ----------------------------------------------------------- voxel_boxes --

TEST(VoxelBoxes, SignedDistanceToProbesByHand) {
  OccupiedVoxels voxels;
  voxels.resolution = 0.1;
  voxels.centres = {Eigen::Vector3d(0.1, 0.1, 0.1), Eigen::Vector3d(0.55, -0.25, 1.05)};
  voxels.sizes = {0.2, 0.1};
  const std::vector<Shape> boxes = voxel_boxes(voxels);
  ASSERT_EQ(boxes.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<Box>(boxes[0]));
  ASSERT_TRUE(std::holds_alternative<Box>(boxes[1]));
  EXPECT_EQ(std::get<Box>(boxes[0]).half_extents, Eigen::Vector3d::Constant(0.1));
  EXPECT_TRUE(std::get<Box>(boxes[0]).X_WB.linear().isIdentity(0.0));

  struct Probe {
    const char* name;
    std::size_t box;
    Eigen::Vector3d centre;
    double radius;
    double distance;  // by hand
  };
  const Probe probes[] = {
      // Box 0 is [0, 0.2]^3. In front of the +x face: 0.5 - 0.2 - 0.05.
      {"face", 0, {0.5, 0.1, 0.1}, 0.05, 0.25},
      // Off the edge x = 0.2, y = 0.2: sqrt(0.2² + 0.3²) = sqrt(0.13).
      {"edge", 0, {0.4, 0.5, 0.1}, 0.0, std::sqrt(0.13)},
      // Off the corner (0, 0, 0) along (-1, -1, -1) by 0.3 sqrt(3), radius 0.1.
      {"corner", 0, {-0.3, -0.3, -0.3}, 0.1, 0.3 * std::sqrt(3.0) - 0.1},
      // Centre inside: depth to the nearest face 0.1 plus the radius.
      {"inside", 0, {0.1, 0.1, 0.1}, 0.01, -0.11},
      // Inside near the -z face (z = 0): 0.03 deep, radius 0.02.
      {"near_face", 0, {0.1, 0.12, 0.03}, 0.02, -0.05},
      // Box 1 is [0.5, 0.6] x [-0.3, -0.2] x [1.0, 1.1]. Below -z: 1.0 - 0.7.
      {"small_below", 1, {0.55, -0.25, 0.7}, 0.1, 0.2},
  };
  for (const Probe& p : probes) {
    SCOPED_TRACE(p.name);
    const SignedDistanceResult r = signed_distance(Shape(Sphere(p.centre, p.radius)), boxes[p.box]);
    EXPECT_NEAR(r.distance, p.distance, 1e-12);
  }
}

TEST(VoxelBoxes, FromALoadedMap) {
  TempDir dir("perception_io");
  octomap::OcTree tree = small_tree();
  const std::string bt = (dir.path / "small.bt").string();
  ASSERT_TRUE(tree.writeBinary(bt));
  const OccupiedVoxels voxels = load_octomap(bt);
  const std::vector<Shape> boxes = voxel_boxes(voxels);
  ASSERT_EQ(boxes.size(), 2u);
  // A point at (0.55, -0.25, 0.5): the small voxel's bottom face z = 1.0 is
  // 0.5 away; the cube's nearest point (0.2, 0, 0.2) is
  // sqrt(0.35² + 0.25² + 0.3²) = sqrt(0.275) away.
  std::vector<double> distances;
  for (const Shape& b : boxes) {
    distances.push_back(signed_distance(Shape(Sphere(Eigen::Vector3d(0.55, -0.25, 0.5), 0.0)), b).distance);
  }
  std::sort(distances.begin(), distances.end());
  EXPECT_NEAR(distances[0], 0.5, 1e-9);
  EXPECT_NEAR(distances[1], std::sqrt(0.275), 1e-9);
}

TEST(VoxelBoxes, InvalidVoxelsNamed) {
  OccupiedVoxels mismatched;
  mismatched.centres = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()};
  mismatched.sizes = {0.1};
  expect_throw_naming<Error>([&] { voxel_boxes(mismatched); }, {"voxel_boxes", "2 centres but 1 sizes"});
  OccupiedVoxels non_finite;
  non_finite.centres = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, kNaN, 0.0)};
  non_finite.sizes = {0.1, 0.1};
  expect_throw_naming<Error>([&] { voxel_boxes(non_finite); }, {"voxel_boxes", "voxel 1"});
  OccupiedVoxels too_large;
  too_large.centres = {Eigen::Vector3d::Zero()};
  too_large.sizes = {3e4};
  expect_throw_naming<Error>([&] { voxel_boxes(too_large); }, {"voxel_boxes", "voxel 0"});
  EXPECT_TRUE(voxel_boxes(OccupiedVoxels{}).empty());
}

}  // namespace
}  // namespace clearance::perception_io
