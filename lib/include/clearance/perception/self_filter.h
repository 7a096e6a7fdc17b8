#pragma once
// Self-filtering: removing from a sensor's points those that lie on (or
// near) the robot itself, as ROS's robot_self_filter does, before the points
// become obstacles.
//
// A point p_W is near the shapes when, for some shape S of the set,
//   signed_distance(Sphere{p_W, 0}, S).distance <= padding,
// our exact kernels deciding (a point is a sphere of radius 0): inside a
// shape, on its surface, or at most `padding` (m) outside it. Points at a
// distance equal to the padding count as near.
//
// Structure (SelfFilter::set_shapes): the bounded shapes' boxes (aabb_of),
// grown by the padding, are marked in a uniform grid of at most kMaxCells
// cubic cells over their union; each cell holds a bit per shape whose grown
// box overlaps it. A point outside the union box is tested against the
// half-spaces only; a point inside it against the shapes of its cell only,
// by the kernel, stopping at the first near shape. The grid only culls: the
// answer is the brute-force loop's, exactly.
//
// Cost: set_shapes() is O(cells + the cells the shapes' grown boxes cover),
// with the cells bounded by kMaxCells. A query costs a box test for a point
// outside the union box and one kernel call per candidate shape of its cell
// (until one is near) for a point inside it. Measured in
// benchmarks/perception_bench.cpp, rows SelfFilter/<points> (set_shapes()
// and mask() per frame) and SelfFilter/set_shapes.
//
// Frames and units: metres, world frame W for shapes and points.
//
// Allocation and threads: set_shapes() allocates only when it is given more
// shapes than any earlier call (or reserve()); the queries allocate nothing,
// throw nothing and take no lock, and any number of threads may query one
// filter at once while nobody calls set_shapes() on it.
//
// Non-finite points: never near (kept by remove_near(), unmasked by mask());
// PointCloud::build drops them later and counts them.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "clearance/geometry/aabb.h"
#include "clearance/geometry/shapes.h"

namespace clearance {

/// A set of world shapes grown by a padding, for asking which points lie
/// near them. Set once per robot state, query many points.
class SelfFilter {
 public:
  /// Most grid cells: 32^3. A cell holds one 64-bit word per 64 shapes, so
  /// the grid of up to 64 shapes takes at most 256 KiB.
  static constexpr std::size_t kMaxCells = 32768;

  /// An empty filter: no point is near.
  SelfFilter() = default;

  /// Sizes the buffers for up to `shape_count` shapes, so that set_shapes()
  /// with at most that many allocates nothing.
  void reserve(std::size_t shape_count);

  /// Replaces the shapes (world frame; `shapes_W` may be null when count is
  /// 0) and the padding (m). The shapes are copied.
  /// @throws std::invalid_argument naming `padding` when it is negative, not
  ///         finite or above kMaxShapeSize, or naming the shape by its index
  ///         when it is invalid (clearance::validate). On a throw the filter
  ///         is left empty.
  void set_shapes(const Shape* shapes_W, std::size_t count, double padding);
  void set_shapes(const std::vector<Shape>& shapes_W, double padding) {
    set_shapes(shapes_W.data(), shapes_W.size(), padding);
  }

  /// True when p_W is near the shapes (see the header). Never throws.
  bool is_near(const Eigen::Vector3d& p_W) const noexcept;

  /// near[i] = 1 if p_W[i] is near the shapes, else 0, for i < count.
  /// Returns the number of near points.
  std::size_t mask(const Eigen::Vector3d* p_W, std::size_t count, std::uint8_t* near) const noexcept;

  /// Removes the near points from *p_W, keeping the others in their order;
  /// returns the number removed. Never allocates (the vector shrinks).
  std::size_t remove_near(std::vector<Eigen::Vector3d>* p_W) const noexcept;

  std::size_t shape_count() const noexcept { return shapes_.size(); }
  double padding() const noexcept { return padding_; }
  /// Grid cells along x, y, z (0 when no bounded shape is set).
  Eigen::Vector3i grid_dimensions() const noexcept { return dims_; }
  /// Edge of a cell (m; 0 when no bounded shape is set).
  double cell_size() const noexcept { return cell_; }

 private:
  bool near_shape(std::size_t shape, const Eigen::Vector3d& p_W) const noexcept;

  std::vector<Shape> shapes_;
  std::vector<std::uint32_t> halfspaces_;  // indices of the half-spaces
  std::vector<Aabb> grown_;                // per shape, its box grown by the padding
  std::vector<std::uint64_t> bits_;        // cells × words_, a bit per shape
  double padding_ = 0.0;
  Aabb bounds_;  // union of the bounded shapes' grown boxes
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  double cell_ = 0.0;
  double inverse_cell_ = 0.0;
  std::size_t words_ = 0;
};

/// One-shot form: removes from *p_W (m, world frame) the points near
/// `shapes_W` grown by `padding` (m), keeping the order of the others, and
/// returns the number removed. Builds a SelfFilter (allocates); per frame,
/// keep a SelfFilter and call set_shapes() and remove_near() instead.
/// @throws std::invalid_argument as SelfFilter::set_shapes.
std::size_t filter_points_near_shapes(const std::vector<Shape>& shapes_W, double padding,
                                      std::vector<Eigen::Vector3d>* p_W);

}  // namespace clearance
