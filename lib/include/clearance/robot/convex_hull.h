#pragma once
// Volume of the convex hull of a point set (mesh vertices): the denominator of
// a fitted primitive's tightness (issue 3: primitive volume / hull volume).
//
// Incremental hull (de Berg et al., Computational Geometry, 11.2, with
// Quickhull's outside sets for the conflicts: each point not yet added is
// listed by one face it lies beyond): start from a non-degenerate tetrahedron
// of extreme points; add the other points in a fixed pseudo-random order, each
// replacing the connected faces it sees (or is within tolerance of) by a fan
// from the horizon to it, and testing only the points of the replaced faces
// against the new ones. Expected O(n log n): ~0.1 s for the 62k vertices of
// the Gen3's largest link mesh (2.6 s with a scan of every face per point;
// both on the loaded shared machine).
// Setup code, not the real-time path: it allocates.
//
// Degenerate inputs: fewer than four points, or all points collinear or
// coplanar (within kHullPlaneTolerance of the extent) -> 0. Repeated points
// are harmless (a point on the hull sees no face and is skipped).

#include <Eigen/Core>
#include <vector>

namespace clearance {

/// A point closer than this fraction of the point set's extent (AABB diagonal)
/// to a face's plane counts as on it, not beyond it: far above the rounding of
/// the plane test (~1e-16 of the extent), far below any mesh feature, so the
/// volume it can miss (~1e-10 of the hull's) is negligible.
inline constexpr double kHullPlaneTolerance = 1e-10;

/// Volume (m^3) of the convex hull of `points` (metres, any frame); 0 for
/// fewer than four points or a collinear or coplanar set.
/// @pre every point finite.
double convex_hull_volume(const std::vector<Eigen::Vector3d>& points);

}  // namespace clearance
