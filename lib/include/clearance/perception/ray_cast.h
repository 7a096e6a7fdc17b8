#pragma once
// Exact ray casts against our shapes: the first point of a shape on a ray,
// its distance along the ray and the shape's outward surface normal there.
//
// A ray is the half-line {p_WO + t · d_W : t >= 0} from the origin p_WO (m,
// world frame W) along the unit direction d_W. A cast looks for the least t
// in [0, max_range] (m) at which the point lies in the shape, the shape taken
// as a closed solid set (its surface included), and reports it.
//
// Methods, each in closed form (no iteration):
// - sphere: the quadratic |m + t d|² = r² (m = p_WO − centre), with the
//   discriminant formed as r² − |m − (m · d) d|², the squared gap between
//   the ray's closest approach and the radius, and the root as c / q with no
//   cancellation (Ericson 5.3.2; Haines et al., "Precision Improvements for
//   Ray/Sphere Intersection", Ray Tracing Gems, 2019, ch. 7).
// - capsule: the infinite cylinder around the core, solved in the plane
//   perpendicular to the core; an entry point beyond an end of the core
//   means the first hit lies on that end's sphere (the sphere holds the
//   cylinder's cross-section at the end, which the ray must cross first), so
//   the cast goes on against that sphere (Ericson 5.3.7).
// - box: slabs in the box frame (Kay and Kajiya; Ericson 5.3.3).
// - half-space: the plane's height along the ray.
//
// Degenerate configurations and their answers:
// - origin inside the shape or on its surface: distance 0, hit point p_WO,
//   normal the outward normal of the surface point nearest the origin (minus
//   the n_AB_W of signed_distance(Sphere{p_WO, 0}, shape)), whatever the
//   direction. A ray that starts on a surface and points away still touches
//   the shape at t = 0.
// - a hit exactly on an edge or corner of a box: the normal is the
//   normalised mean of the outward normals of the faces whose slabs the ray
//   enters last (ties in the entry distance, exact comparison).
// - a ray tangent to a sphere, a capsule or a box face: a hit (the touching
//   point counts) when rounding leaves the discriminant at 0 or above.
// - a ray parallel to a capsule's core, or a zero-length core: the cast goes
//   to the end sphere on the origin's side; a ray parallel to a box face
//   misses unless its origin lies within that face's slab.
// - zero radius or zero half extents: the shape is a segment, a point, a
//   rectangle; the same formulas apply (a point is hit only by a ray through
//   it to rounding).
// - max_range: a hit at exactly max_range counts; +infinity means no limit;
//   a NaN max_range finds nothing.
//
// Accuracy: for shapes in the valid range (shapes.h) and a unit direction
// (| |d_W| − 1 | <= 1e-12), the hit point's signed distance to the shape, by
// our kernels, is 0 to 1e-12 of the scale (|p_WO|, the shape's coordinates
// and sizes, and the hit distance); tests/perception/ray_cast_test.cpp
// asserts that over random rays, and that the ray misses the shape before
// the hit (sphere tracing with the kernels as the independent oracle).
//
// Every cast is noexcept, allocation-free and safe to call concurrently. The
// inputs are not validated here (real-time path): the shapes must be valid
// (clearance::validate) and d_W of unit length; the results for non-finite
// input are unspecified but never crash.

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

#include "clearance/geometry/shapes.h"

namespace clearance {

/// The half-line {p_WO + t · d_W : t >= 0}: origin p_WO (m, world frame),
/// unit direction d_W (world frame).
struct Ray {
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_W = Eigen::Vector3d::UnitX();

  /// The point at distance t (m) along the ray.
  [[nodiscard]] Eigen::Vector3d at(double t) const noexcept { return p_WO + t * d_W; }
};

/// The first point of a shape on a ray.
/// - `hit`: whether the ray meets the shape within [0, max_range];
/// - `distance` (m): the least t in [0, max_range] with p_WO + t · d_W in the
///   closed shape; 0 when the origin lies in the shape;
/// - `p_WH` (m, world frame): the hit point p_WO + distance · d_W;
/// - `n_W`: the shape's unit outward normal at p_WH (for an origin inside,
///   at the surface point nearest the origin; see the header's list).
/// Fields other than `hit` start as NaN and stay NaN on a miss.
struct RayHit {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

  bool hit = false;
  double distance = kUnset;
  Eigen::Vector3d p_WH = Eigen::Vector3d::Constant(kUnset);
  Eigen::Vector3d n_W = Eigen::Vector3d::Constant(kUnset);
};

/// First hit of `ray` on the shape within [0, max_range] (m). See the header
/// for the methods and the degenerate configurations. Never throws,
/// allocates nothing.
RayHit ray_cast(const Sphere& sphere, const Ray& ray, double max_range) noexcept;
RayHit ray_cast(const Capsule& capsule, const Ray& ray, double max_range) noexcept;
RayHit ray_cast(const Box& box, const Ray& ray, double max_range) noexcept;
RayHit ray_cast(const Halfspace& halfspace, const Ray& ray, double max_range) noexcept;
/// Run-time dispatch over the shape variant.
RayHit ray_cast(const Shape& shape, const Ray& ray, double max_range) noexcept;

/// The first hit of `ray` among `count` shapes (`shapes` may be null when
/// count is 0): the least distance over all of them within [0, max_range];
/// on a tie the lowest index wins. When `shape_index` is not null it
/// receives the index of the shape hit (unchanged on a miss). Each cast after
/// a hit is bounded by the best distance so far. Never throws, allocates
/// nothing.
RayHit ray_cast_first(const Shape* shapes, std::size_t count, const Ray& ray, double max_range,
                      std::size_t* shape_index = nullptr) noexcept;
inline RayHit ray_cast_first(const std::vector<Shape>& shapes, const Ray& ray, double max_range,
                             std::size_t* shape_index = nullptr) noexcept {
  return ray_cast_first(shapes.data(), shapes.size(), ray, max_range, shape_index);
}

}  // namespace clearance
