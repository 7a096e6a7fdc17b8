#pragma once
// Point-cloud obstacle sets: the points of a depth camera or lidar frame, each
// a sphere of one common radius, with exact closest-point and within-distance
// queries against our shapes.
//
// Structure: a balanced k-d tree over buckets of at most kLeafSize points.
// Each node splits its points at the median of the widest axis of its box and
// keeps the tight axis-aligned box of its points' centres; a query descends
// branch-and-bound, the nearer child first, pruning a node whose lower bound
// on the distance to the shape is no better than the best point so far (or
// than the caller's bound). The lower bounds are the separating-axis gaps
// along the world axes, and for a capsule also along the direction from its
// core to the node's centre, for a box also along the box's own axes. The
// answer is then computed by our kernel, signed_distance(shape, Sphere{p, r}),
// so it is the brute-force loop's answer (see "Exactness").
//
// Cost:
// - build: O(N log N) (a median partition per tree level), ~60–80 ns a point
//   at 10^5 points on one core; memory ~100 bytes a point, reused between
//   builds (reserve()).
// - closest(): O(log N + k), k the points in the leaves whose boxes come
//   closer to the shape than the nearest point sphere. k grows with the
//   cloud's density times the area of surface near the shape, so with the
//   distance to the nearest point (roughly quadratically for points on
//   surfaces) and with the shape's size, not with N: a 30 cm capsule whose
//   nearest point is 10–50 cm away in a room scan of 10^5 points takes well
//   under 1 µs (benchmarks/perception_bench.cpp). A bound below the nearest
//   point's distance ends the query after a few nodes.
// - for_each_within(): O(log N + m), m the points within max_distance plus
//   those of the leaves the band touches.
//
// Exactness: closest() returns a point whose signed distance, as computed by
// signed_distance(shape_W, Sphere{p, r}), is the least over all points to
// rounding (1e-15 of the scene's scale; the tests assert 1e-12 m against a
// brute-force loop over the kernel); on ties, or distances equal to rounding,
// any of the tied points may be returned. for_each_within() reports exactly
// the points whose kernel distance is <= max_distance. The half-space is
// answered by the same tree.
//
// Frames and units: metres; points, shapes and results in the world frame W.
// Input given in a sensor frame S comes with X_WS and is stored in W.
//
// Thread safety: a built PointCloud is immutable; any number of threads may
// query it at once. build() and reserve() must not run concurrently with
// anything else on the same object (a perception thread builds into its own
// object and hands it over, e.g. by swapping buffers).
//
// Allocation: queries allocate nothing, throw nothing and take no lock.
// build() allocates only when the input is larger than any earlier one (or
// than reserve()): rebuilding a cloud of at most the reserved size allocates
// nothing.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "clearance/geometry/aabb.h"
#include "clearance/geometry/shapes.h"
#include "clearance/kernels/batch.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// One point sphere found by a PointCloud query.
/// - `index`: the point's index in the caller's input array (dropped points
///   keep their place in the numbering), so the caller can map it back.
/// - `result`: signed_distance(shape_W, Sphere{p_W, radius}): shape A is the
///   query shape, shape B the point sphere; p_WB lies on the point sphere and
///   n_AB_W points from the shape towards the point.
struct PointHit {
  std::size_t index = static_cast<std::size_t>(-1);
  SignedDistanceResult result;
};

/// N points (m) in the world frame, each a sphere of radius `radius()`, in a
/// tree for distance queries. Build once per sensor frame, query many times.
///
/// Input rules (build()):
/// - a point with a non-finite coordinate (after the transform by X_WS) is
///   dropped and counted in dropped_points(): sensors mark missing returns
///   with NaN or infinity;
/// - a point with a world coordinate outside ±kMaxCoordinate (1e5 m, the
///   shapes' valid range) is dropped and counted likewise: the kernels' error
///   bounds hold only inside that range, and such a return is no real
///   obstacle near a robot;
/// - an empty cloud (or one whose points were all dropped) is valid and is no
///   obstacle: closest() returns false, for_each_within() calls nothing.
class PointCloud {
 public:
  /// Largest accepted input count (points, dropped ones included).
  static constexpr std::size_t kMaxPoints = 50'000'000;
  /// Most points in a leaf of the tree. Leaves are scanned with the batched
  /// kernels (batch.h), a fraction of a nanosecond a point; measured at 10^5
  /// points (perception_bench PointCloudClosest, AVX-512), 64 gave box
  /// queries 27% and within queries 13% less time than 8, sphere and capsule
  /// queries the same to noise.
  static constexpr std::size_t kLeafSize = 64;

  /// Row-major N × 3 matrix of points, one x, y, z row each (m). A matrix of
  /// another layout converts through a temporary copy (an allocation).
  using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

  /// An empty cloud (size() 0, radius 0).
  PointCloud() = default;

  /// Sizes every buffer for inputs of up to `count` points, so that build()
  /// of at most that many allocates nothing.
  /// @throws std::invalid_argument naming the count above kMaxPoints.
  void reserve(std::size_t count);

  /// Replaces the cloud with `count` points given as row-major x, y, z
  /// triples (`xyz` holds 3 · count doubles; may be null when count is 0) in
  /// the world frame W, each a sphere of `radius` (m).
  /// @throws std::invalid_argument naming `radius` if it is negative, not
  ///         finite or above kMaxShapeSize, or naming the count if it is above
  ///         kMaxPoints. On a throw the cloud is left empty.
  void build(const double* xyz_W, std::size_t count, double radius);
  /// As above, the points given in a sensor frame S whose pose in W is X_WS.
  /// @throws std::invalid_argument naming `X_WS` if it is not finite, its
  ///         last row is not (0, 0, 0, 1) or its rotation is not orthonormal
  ///         with determinant +1 to kRigidityTolerance (shapes.h).
  void build(const double* xyz_S, std::size_t count, const Eigen::Isometry3d& X_WS, double radius);
  void build(const Eigen::Ref<const PointMatrix>& p_W, double radius);
  void build(const Eigen::Ref<const PointMatrix>& p_S, const Eigen::Isometry3d& X_WS, double radius);
  void build(const std::vector<Eigen::Vector3d>& p_W, double radius);
  void build(const std::vector<Eigen::Vector3d>& p_S, const Eigen::Isometry3d& X_WS, double radius);

  /// The point sphere at the least signed distance from `shape_W`, if that
  /// distance is strictly below `bound` (m; +infinity for no bound; a bound
  /// tightens the search, so pass the best distance already known). On true
  /// *hit holds the point's input index and signed_distance(shape_W,
  /// Sphere{p, radius()}); on false *hit is untouched. Any shape type
  /// (sphere, capsule, box, half-space), assumed valid (clearance::validate).
  /// A NaN bound finds nothing. Never throws, allocates nothing.
  bool closest(const Shape& shape_W, double bound, PointHit* hit) const noexcept;

  /// Calls f(const PointHit&) once for every point sphere whose signed
  /// distance from `shape_W` is <= max_distance (m; negative: only points
  /// penetrating at least that deep), in no particular order. f must not
  /// throw (the query is noexcept) nor rebuild this cloud. Allocates nothing
  /// itself.
  template <class F>
  void for_each_within(const Shape& shape_W, double max_distance, F&& f) const noexcept {
    using Callable = std::remove_reference_t<F>;
    visit_within(shape_W, max_distance,
                 [](void* context, const PointHit& hit) { (*static_cast<Callable*>(context))(hit); },
                 const_cast<void*>(static_cast<const void*>(&f)));
  }

  /// Box holding every point sphere (the centres' box grown by radius());
  /// empty (lower = +inf, upper = -inf) for an empty cloud.
  const Aabb& bounds() const noexcept { return bounds_; }
  /// Points kept (input count minus dropped_points()).
  std::size_t size() const noexcept { return entries_.size(); }
  /// Points of the last build() dropped as non-finite or out of range.
  std::size_t dropped_points() const noexcept { return dropped_; }
  /// Points of the last build()'s input, kept and dropped: the range of
  /// PointHit::index and of point()'s argument.
  std::size_t input_size() const noexcept { return slot_of_input_.size(); }
  /// The spheres' common radius (m).
  double radius() const noexcept { return radius_; }
  /// Centre (m, world frame) of the point with input index `input_index`
  /// (< input_size()); NaN for a dropped point.
  Eigen::Vector3d point(std::size_t input_index) const noexcept;

  /// Exchanges two clouds without allocating (hand-over between threads).
  void swap(PointCloud& other) noexcept;

 private:
  /// A stored point: its world centre and its input index.
  struct Entry {
    Eigen::Vector3d p_W;
    std::uint32_t input_index;
  };
  /// A tree node: the box of its points' centres, as centre and half extents.
  struct Node {
    Eigen::Vector3d centre;
    Eigen::Vector3d half;
  };
  using HitCallback = void (*)(void*, const PointHit&);

  void visit_within(const Shape& shape_W, double max_distance, HitCallback f, void* context) const noexcept;
  template <class Source>
  void build_from(const Source& source, std::size_t count, const Eigen::Isometry3d* X_WS, double radius);
  void build_tree(std::size_t node, std::size_t begin, std::size_t end);

  // Tree order: the leaves of the implicit complete tree (node i has
  // children 2i+1 and 2i+2; leaves are the last leaf_count_ nodes) hold
  // consecutive runs of entries_, a node over [begin, end) splitting it at
  // begin + (end - begin) / 2.
  std::vector<Entry> entries_;
  /// entries_' centres (and radius_) as columns, for the batched kernels
  /// that scan a leaf.
  SphereColumns columns_;
  std::vector<std::uint32_t> slot_of_input_;
  std::vector<Node> nodes_;
  std::size_t leaf_count_ = 0;
  std::size_t dropped_ = 0;
  double radius_ = 0.0;
  Aabb bounds_;
};

inline void swap(PointCloud& a, PointCloud& b) noexcept { a.swap(b); }

}  // namespace clearance
