#pragma once
// Axis-aligned bounding boxes in the world frame, for broad phases: every
// point of a shape lies inside its Aabb, so the gap between two boxes is a
// lower bound on the distance between what they hold.

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "clearance/geometry/shapes.h"

namespace clearance {

/// {p_W : lower <= p_W <= upper} componentwise, metres, world frame. A
/// half-space's box is infinite.
struct Aabb {
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d upper = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  /// Smallest box holding both.
  [[nodiscard]] Aabb merged(const Aabb& other) const noexcept {
    return {lower.cwiseMin(other.lower), upper.cwiseMax(other.upper)};
  }
  /// Half the surface area (m^2), the insertion cost of a bounding-volume
  /// hierarchy (Goldsmith and Salmon's surface-area heuristic).
  [[nodiscard]] double half_area() const noexcept {
    const Eigen::Vector3d e = upper - lower;
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  }
  [[nodiscard]] bool contains(const Aabb& other) const noexcept {
    return (lower.array() <= other.lower.array()).all() && (other.upper.array() <= upper.array()).all();
  }
};

/// The smallest Aabb holding `shape` (exact for spheres, capsules and boxes).
Aabb aabb_of(const Shape& shape) noexcept;
inline Aabb aabb_of(const Sphere& s) noexcept { return {s.p_WC.array() - s.radius, s.p_WC.array() + s.radius}; }
inline Aabb aabb_of(const Capsule& s) noexcept {
  return {s.p_WP.cwiseMin(s.p_WQ).array() - s.radius, s.p_WP.cwiseMax(s.p_WQ).array() + s.radius};
}
inline Aabb aabb_of(const Box& s) noexcept {
  // Half extent along world axis i: sum_j |R_ij| h_j.
  const Eigen::Vector3d reach = s.X_WB.linear().cwiseAbs() * s.half_extents;
  return {s.X_WB.translation() - reach, s.X_WB.translation() + reach};
}
inline Aabb aabb_of(const Halfspace&) noexcept {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {Eigen::Vector3d::Constant(-kInf), Eigen::Vector3d::Constant(kInf)};
}

/// Squared Euclidean gap (m^2) between the boxes: 0 when they touch or
/// overlap.
inline double gap_squared(const Aabb& a, const Aabb& b) noexcept {
  const Eigen::Vector3d g = (a.lower - b.upper).cwiseMax(b.lower - a.upper).cwiseMax(0.0);
  return g.squaredNorm();
}

/// sqrt(x2) < limit for x2 >= 0 and limit > 0, in squares while limit²
/// is a normal number; below that (limit < 1e-150 m) limit² underflows, and
/// a touching pair (x2 = 0) compared with 0 would be pruned against a
/// positive bound (found by fuzz/monitor_fuzzer.cpp: a floor at offset
/// -6.7e-287 m made every obstacle box touching the base invisible).
inline bool root_below(double x2, double limit) noexcept {
  return limit > 1e-150 ? x2 < limit * limit : std::sqrt(x2) < limit;
}

/// True when two shapes whose boxes are gap_squared = g2 apart may be at a
/// signed distance strictly below `bound` (m): the gap is below `bound`, or,
/// for a bound <= 0 (penetration), the boxes touch.
inline bool gap_may_be_closer_than(double g2, double bound) noexcept {
  return bound > 0.0 ? root_below(g2, bound) : g2 == 0.0;
}

/// gap_may_be_closer_than for the boxes `a` and `b`.
inline bool may_be_closer_than(const Aabb& a, const Aabb& b, double bound) noexcept {
  return gap_may_be_closer_than(gap_squared(a, b), bound);
}

/// True when two shapes inside `a` and `b` may be at a signed distance at
/// most `bound` (m).
inline bool may_be_within(const Aabb& a, const Aabb& b, double bound) noexcept {
  const double g2 = gap_squared(a, b);
  if (!(bound >= 0.0)) return g2 == 0.0;
  return bound > 1e-150 ? g2 <= bound * bound : std::sqrt(g2) <= bound;  // see root_below
}

}  // namespace clearance
