#pragma once
// An obstacle set of primitive shapes, built at once and then immutable: the
// occupied voxels of an OctoMap (one box each, perception_io's
// voxel_boxes), a tracker's frame of objects. A perception thread builds one
// while the control loop queries another (perception/triple_buffer.h), and
// the monitor reads it through Monitor::attach_obstacle_set.
//
// Structure: the shapes' tight boxes in an AabbTree (monitor/aabb_tree.h)
// built top-down; half-spaces, unbounded, in a list of their own. A query
// descends the tree by branch and bound and answers with our kernels, so
// its distance is the brute-force loop's (signed_distance over every shape).
//
// Frames and units: metres, world frame W.
// Thread safety: a built set is immutable; any number of threads may query
// it at once. build() and reserve() must not run concurrently with anything
// else on the same object.
// Allocation: queries allocate nothing, throw nothing and take no lock;
// build() allocates only when the set is larger than any earlier one (or
// than reserve()).

#include <cstddef>
#include <type_traits>
#include <vector>

#include "clearance/geometry/aabb.h"
#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"
#include "clearance/monitor/aabb_tree.h"

namespace clearance {

/// One shape found by a ShapeSet query: its index in the built vector, and
/// signed_distance(query_shape, set_shape) (A the query, B the set's shape).
struct ShapeHit {
  std::size_t index = static_cast<std::size_t>(-1);
  SignedDistanceResult result;
};

class ShapeSet {
 public:
  /// Largest accepted shape count.
  static constexpr std::size_t kMaxShapes = 10'000'000;

  ShapeSet() = default;

  /// Room for `count` shapes, so that build() of at most that many
  /// allocates nothing.
  /// @throws std::invalid_argument naming the count above kMaxShapes.
  void reserve(std::size_t count);
  /// Replaces the set with `shapes_W`.
  /// @throws std::invalid_argument naming "shape I" and its field for an
  ///         invalid shape (clearance::validate), or the count above
  ///         kMaxShapes. On a throw the set is left empty.
  void build(const std::vector<Shape>& shapes_W);

  /// The shape at the least signed distance from `shape_W`, if strictly
  /// below `bound` (m). On true *hit is set; on false untouched.
  bool closest(const Shape& shape_W, double bound, ShapeHit* hit) const noexcept;
  /// Calls f(const ShapeHit&) for every shape at signed distance <=
  /// max_distance (m) from `shape_W`, in no particular order. f must not
  /// throw.
  template <class F>
  void for_each_within(const Shape& shape_W, double max_distance, F&& f) const noexcept {
    using Callable = std::remove_reference_t<F>;
    visit_within(shape_W, max_distance,
                 [](void* context, const ShapeHit& hit) { (*static_cast<Callable*>(context))(hit); },
                 const_cast<void*>(static_cast<const void*>(&f)));
  }

  std::size_t size() const noexcept { return shapes_.size(); }
  const Shape& shape(std::size_t index) const noexcept { return shapes_[index]; }
  /// Box of every bounded shape; a set holding a half-space is unbounded
  /// and has_halfspaces() says so.
  const Aabb& bounds() const noexcept { return bounds_; }
  bool has_halfspaces() const noexcept { return !halfspaces_.empty(); }

  void swap(ShapeSet& other) noexcept;

 private:
  using HitCallback = void (*)(void*, const ShapeHit&);
  void visit_within(const Shape& shape_W, double max_distance, HitCallback f, void* context) const noexcept;

  std::vector<Shape> shapes_;
  std::vector<Aabb> boxes_;
  std::vector<int> halfspaces_;
  std::vector<int> bounded_;  // indices of the other shapes, by tree payload
  std::vector<Aabb> bounded_boxes_;
  AabbTree tree_;
  Aabb bounds_;
};

inline void swap(ShapeSet& a, ShapeSet& b) noexcept { a.swap(b); }

}  // namespace clearance
