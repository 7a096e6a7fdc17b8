#pragma once
// Simulated range sensors: a pinhole depth camera and a planar lidar that
// ray-cast every beam against a list of shapes (ray_cast.h) and write the
// points a real sensor would return, for tests, benchmarks and scenarios.
//
// Units and frames: metres and radians; the sensor's pose is given in the
// world frame W, and the points are written in W.
//
// What a beam returns (both sensors):
// - the beam is the ray from the sensor origin along its unit direction; it
//   sees from min_range to max_range: the nearest shape point on the beam at
//   a range in [min_range, max_range] is its return. Whatever lies nearer
//   than min_range is invisible (the sensor's own housing, say a head
//   shape that holds the camera), except that a beam whose point at
//   min_range lies inside a shape (or on its surface) returns nothing: an
//   object too close to measure blinds it, as it does a real sensor.
// - with noise_sigma > 0 the measured range is the true range plus a
//   Gaussian draw of standard deviation noise_sigma along the beam; a
//   measured range outside [min_range, max_range] returns nothing.
// - a return is the point p_WS + range · d_W; a beam that returns nothing
//   (no shape within range, blinded, or pushed out of range by the noise)
//   writes a point of three NaNs and a NaN range. No beam is skipped: the
//   buffer always holds one entry per beam, in the sensor's beam order.
//   PointCloud::build drops the NaN points and counts them in
//   dropped_points().
//
// Noise: each sensor owns a std::mt19937_64 seeded with `seed`; scan()
// draws one normal deviate per beam that hits, in beam order, so a scan is
// reproducible from the seed and the number of scans before it (reseed()
// restarts the sequence).
//
// Allocation and threads: the constructors and set_pose() validate and
// throw; scan() into a caller-owned buffer of ray_count() entries allocates
// nothing and never throws (the vector overloads allocate only when the
// vector is smaller than ray_count()). scan() advances the sensor's noise
// generator, so one sensor object is used by one thread at a time; the
// shapes are only read. The shapes must be valid (clearance::validate).
// Cost: a camera casts each shape's beams only over the pixels its bounding
// ball may cover (every pixel for a half-space or a shape reaching the image
// plane), with the answer of ray_cast_first over all shapes for every beam;
// a lidar casts every beam against every shape. A camera holds two scratch
// buffers of ray_count() entries (32 bytes a pixel), sized at construction.

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "clearance/geometry/shapes.h"

namespace clearance {

/// Largest accepted beam count of one sensor (width · height for a camera):
/// the largest cloud PointCloud accepts (PointCloud::kMaxPoints).
inline constexpr std::size_t kMaxSensorRays = 50'000'000;

/// The range and noise of a sensor's beams.
/// - `min_range`, `max_range` (m): 0 <= min_range < max_range <=
///   kMaxCoordinate (1e5 m), finite;
/// - `noise_sigma` (m, >= 0, <= kMaxShapeSize): standard deviation of the
///   Gaussian range noise along the beam;
/// - `seed`: of the noise generator.
struct RangeSpec {
  double min_range = 0.0;
  double max_range = 10.0;
  double noise_sigma = 0.0;
  std::uint64_t seed = 0;
};

/// Pinhole camera parameters.
/// - `width`, `height` (pixels, >= 1, width · height <= kMaxSensorRays);
/// - `horizontal_fov` (rad, in (0, pi)): the angle between the left edge of
///   the first pixel column and the right edge of the last; pixels are
///   square, so the vertical field of view is 2 atan(tan(horizontal_fov / 2)
///   · height / width).
struct DepthCameraSpec {
  int width = 0;
  int height = 0;
  double horizontal_fov = 0.0;
  RangeSpec range;
};

/// A pinhole depth camera at pose X_WC.
///
/// Camera frame C (the ROS optical frame): origin at the optical centre, z
/// forward along the optical axis, x right, y down in the image. Pixel (u,
/// v), u the column from the left (0 ... width − 1), v the row from the top
/// (0 ... height − 1), looks through its centre: its beam has the direction
/// of ((u + 1/2 − width/2) / f, (v + 1/2 − height/2) / f, 1) in C, f =
/// (width / 2) / tan(horizontal_fov / 2) the focal length in pixels. Beam
/// order, and the buffers' layout: row-major, index v · width + u.
///
/// range() is the distance along the beam; a depth image's value (the z of
/// the point in C) is range · cos(angle between the beam and the axis).
class DepthCamera {
 public:
  /// @throws std::invalid_argument naming the field (`width`, `height`,
  ///         `horizontal_fov`, `min_range`, `max_range`, `noise_sigma`, or
  ///         `X_WC`) when it is out of its range: a non-positive resolution,
  ///         a field of view outside (0, pi), a negative sigma or range, a
  ///         pose that is not finite or not rigid (rotation orthonormal with
  ///         determinant +1 to kRigidityTolerance, last row (0, 0, 0, 1)), or
  ///         a translation outside ±kMaxCoordinate.
  DepthCamera(const DepthCameraSpec& spec, const Eigen::Isometry3d& X_WC);

  /// Moves the camera. @throws std::invalid_argument naming `X_WC` (see the
  /// constructor); the pose is unchanged then.
  void set_pose(const Eigen::Isometry3d& X_WC);
  const Eigen::Isometry3d& pose() const noexcept { return X_WC_; }
  const DepthCameraSpec& spec() const noexcept { return spec_; }
  /// Focal length (pixels).
  double focal_length() const noexcept { return focal_; }
  /// Vertical field of view (rad).
  double vertical_fov() const noexcept;
  /// width · height.
  std::size_t ray_count() const noexcept { return static_cast<std::size_t>(spec_.width) * spec_.height; }
  /// Unit beam direction of pixel (u, v) in C (u, v in range, unchecked).
  Eigen::Vector3d ray_direction_C(int u, int v) const noexcept;

  /// Casts every beam against `count` shapes (world frame; null when count
  /// is 0) and writes one point per beam into p_W (ray_count() entries, m,
  /// world frame; NaN where nothing returns) and, when not null, its
  /// measured range into `ranges` (ray_count() entries, m; NaN likewise).
  /// Returns the number of beams that returned a point. Never throws,
  /// allocates nothing.
  std::size_t scan(const Shape* shapes, std::size_t count, Eigen::Vector3d* p_W, double* ranges = nullptr) noexcept;
  /// As above, resizing the vectors to ray_count() (`ranges` may be null).
  std::size_t scan(const std::vector<Shape>& shapes, std::vector<Eigen::Vector3d>* p_W,
                   std::vector<double>* ranges = nullptr);

  /// Restarts the noise sequence from `seed`.
  void reseed(std::uint64_t seed) noexcept;

 private:
  /// Pixels [u_first, u_last] x [v_first, v_last].
  struct Window {
    int u_first, u_last, v_first, v_last;
  };
  /// The pixels whose beams may meet `shape` (a superset, from its bounding
  /// ball); false when none may.
  bool pixel_window(const Shape& shape, Window* window) const noexcept;

  DepthCameraSpec spec_;
  Eigen::Isometry3d X_WC_;
  double focal_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  // Per-scan scratch, one entry per beam: its world direction and the
  // distance of its nearest hit so far.
  std::vector<Eigen::Vector3d> d_W_;
  std::vector<double> nearest_;
};

/// Planar lidar parameters.
/// - `beam_count` (>= 1, <= kMaxSensorRays);
/// - `angle_min`, `angle_max` (rad, finite): the first and the last beam's
///   angle; beam i is at angle_min + i · (angle_max − angle_min) /
///   (beam_count − 1) (angle_min alone for one beam), both ends included as
///   in a ROS LaserScan. angle_min <= angle_max, angle_max − angle_min <=
///   2 pi, and angle_min < angle_max when beam_count > 1.
struct PlanarLidarSpec {
  int beam_count = 0;
  double angle_min = 0.0;
  double angle_max = 0.0;
  RangeSpec range;
};

/// A planar (2D) lidar at pose X_WL. Lidar frame L: the beams lie in its x–y
/// plane, the beam at angle θ along (cos θ, sin θ, 0) in L (θ = 0 along x,
/// increasing counter-clockwise about z). Beam order: by increasing index i.
class PlanarLidar {
 public:
  /// @throws std::invalid_argument naming the field (`beam_count`,
  ///         `angle_min`, `angle_max`, `min_range`, `max_range`,
  ///         `noise_sigma` or `X_WL`); see DepthCamera's constructor for the
  ///         pose and range rules.
  PlanarLidar(const PlanarLidarSpec& spec, const Eigen::Isometry3d& X_WL);

  /// Moves the lidar. @throws std::invalid_argument naming `X_WL`; the pose
  /// is unchanged then.
  void set_pose(const Eigen::Isometry3d& X_WL);
  const Eigen::Isometry3d& pose() const noexcept { return X_WL_; }
  const PlanarLidarSpec& spec() const noexcept { return spec_; }
  std::size_t ray_count() const noexcept { return static_cast<std::size_t>(spec_.beam_count); }
  /// Angle (rad) of beam i.
  double beam_angle(int i) const noexcept;
  /// Unit direction of beam i in L.
  Eigen::Vector3d ray_direction_L(int i) const noexcept;

  /// As DepthCamera::scan, one entry per beam.
  std::size_t scan(const Shape* shapes, std::size_t count, Eigen::Vector3d* p_W, double* ranges = nullptr) noexcept;
  std::size_t scan(const std::vector<Shape>& shapes, std::vector<Eigen::Vector3d>* p_W,
                   std::vector<double>* ranges = nullptr);

  void reseed(std::uint64_t seed) noexcept;

 private:
  PlanarLidarSpec spec_;
  Eigen::Isometry3d X_WL_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

}  // namespace clearance
