#pragma once
// Point clouds read from files: PCD (as PCL writes it) and PLY vertices.
//
// PCD (PCL's Point Cloud Data, header VERSION 0.7; 0.6 and .7 read alike):
//   - FIELDS with x, y and z among any others (rgb, intensity, normal_x, the
//     padding field "_", ...); SIZE, TYPE and COUNT per field (COUNT
//     optional, default 1). x, y and z must be TYPE F, SIZE 4 or 8, COUNT 1;
//     every other field is skipped by SIZE x COUNT (binary) or COUNT tokens
//     (ascii), whatever its type.
//   - WIDTH, HEIGHT, POINTS (POINTS = WIDTH x HEIGHT; POINTS may be left out).
//   - VIEWPOINT tx ty tz qw qx qy qz: the sensor pose X_WS (identity when
//     absent). The points are returned in the sensor frame S, as stored;
//     the caller applies X_WS (PCL does not apply it either).
//   - DATA ascii (one point per line, tokens separated by blanks; "nan" read
//     as NaN) and DATA binary (points packed, little-endian, exactly
//     POINTS x point size bytes after the DATA line).
//   - DATA binary_compressed (LZF) is NOT supported: it throws, naming the file.
// PLY (header "ply", "format ascii 1.0" or "format binary_little_endian 1.0"):
//   - the element "vertex" with float/float32 or double/float64 properties
//     x, y and z among any other scalar properties; elements before it are
//     skipped (list properties included), elements after it (faces) are not
//     read. binary_big_endian is NOT supported (throws). X_WS is identity.
//
// NaN points (PCL's invalid pixels in organised clouds) are kept as read;
// the consumer drops them. No other value is checked: infinities are kept.
//
// Bad input throws std::invalid_argument whose message names the reader, the
// file and the line (ascii, 1-based, counting header lines) or field:
// missing file or a directory, a header line that is malformed or missing,
// SIZE/TYPE/COUNT inconsistent with FIELDS, a missing x, y or z, an unknown
// DATA kind or PLY format, non-numeric or missing ascii values, more or fewer
// data than declared (truncated files), and declared counts over
// kMaxFilePoints or larger than the file could hold. Counts are checked
// before anything is allocated: memory stays bounded by the file's size.

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

namespace clearance::perception_io {

/// Largest point count a file may declare (5e7 points: 1.2 GB of xyz).
inline constexpr std::size_t kMaxFilePoints = 50'000'000;

/// A point cloud as read from a file.
struct PointCloudFile {
  /// Row-major N x 3 coordinates (m) in the sensor frame S: point i is
  /// (xyz[3i], xyz[3i + 1], xyz[3i + 2]). NaN where the file has NaN.
  std::vector<double> xyz;
  /// Sensor pose in W from the PCD VIEWPOINT (identity otherwise): apply it
  /// to bring the points into W (p_W = X_WS * p_S).
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  /// Number of points N (xyz.size() / 3).
  std::size_t count = 0;
};

/// Reads a PCD file (see the header notes).
/// @throws std::invalid_argument naming the file and line or field.
PointCloudFile read_pcd(const std::string& path);

/// Reads the vertices of a PLY file (see the header notes).
/// @throws std::invalid_argument naming the file and line or field.
PointCloudFile read_ply(const std::string& path);

/// read_pcd for a ".pcd" extension, read_ply for ".ply" (case-insensitive).
/// @throws std::invalid_argument for any other extension, or as the reader.
PointCloudFile read_point_cloud(const std::string& path);

}  // namespace clearance::perception_io
