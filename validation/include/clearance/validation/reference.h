#pragma once
// Exact reference for signed distance between clearance's primitive shapes.
//
// Written independently of lib/src/kernels: it shares only the shape types.
// It is slow and meant to be obviously right: every input is converted once
// to long double, closest features are found by brute-force enumeration, and
// penetration depth by exhaustive separating-axis enumeration over the
// complete candidate set. The validation suite compares the fast kernels
// against it.
//
// Method (per pair of cores, see reference/reference.cpp for the algebra):
// every shape is a core (point, segment, box or half-space) dilated by a
// radius. For convex K and a ball B_r, h_{K+B_r}(u) = h_K(u) + r|u|, so the
// signed distance of two shapes is the signed distance of their cores minus
// the sum of their radii.
// - Separated cores: the exact minimum over an enumeration that contains the
//   minimiser (segment–segment: interior stationary point and four clamped
//   edges of the (s,t) square; segment–box: every quadratic piece of the
//   squared distance between slab-plane crossings; box–box: 16 vertex–box
//   and 144 edge–edge pairs).
// - Intersecting cores: depth = min over unit u of h_A(u) + h_B(-u), taken
//   over all normalised cross products of the cores' directions (the facet
//   normals of their Minkowski difference), the directions themselves, and
//   perpendiculars for flat differences.
// - Half-space pairs: the other shape's deepest point along -n.
//
// Degenerate configurations and the answer given (the normal is
// informative; the distance is exact in every case):
// - coincident sphere centres, or zero-radius shapes at one point: n = +x;
// - crossing capsule axes: n = ±(d_A × d_B)/|d_A × d_B|, depth r_A + r_B;
// - parallel overlapping capsule axes: n perpendicular to the axes;
// - ties between separating axes: the first axis in enumeration order;
// - box rotations are re-orthonormalised (polar decomposition) in long
//   double, so the reference box is an exact box within 1e-16 of the input.

#include <Eigen/Core>

#include "clearance/geometry/shapes.h"

namespace clearance::validation {

using Vec3L = Eigen::Matrix<long double, 3, 1>;

/// Exact signed distance between shapes A and B, in the world frame W.
/// - `distance` (m): > 0 separated, 0 touching, < 0 minus the penetration
///   depth (length of the shortest translation separating the shapes).
/// - `p_WA`, `p_WB` (m): closest points when separated; when penetrating, a
///   point of A and of B on their surfaces that touch once B is translated by
///   -distance · n_AB_W (informative only).
/// - `n_AB_W`: unit normal from A to B; p_WB − p_WA = distance · n_AB_W up to
///   long-double rounding.
struct ReferenceResult {
  long double distance;
  Vec3L p_WA, p_WB;
  Vec3L n_AB_W;
};

/// All nine unordered pairs of sphere, capsule, box and half-space, in
/// either order.
/// @throws std::invalid_argument if both shapes are half-spaces, or if a
///         shape fails clearance::validate.
ReferenceResult reference_signed_distance(const Shape& a, const Shape& b);

/// Signed distance (m) from point p_W to the surface of `s`: negative inside.
/// Used to check that witness points lie on surfaces.
/// @throws std::invalid_argument if `s` fails clearance::validate.
long double reference_point_signed_distance(const Shape& s, const Vec3L& p_W);

/// Support function h_S(u) = max over x in S of u · x (u need not be unit).
/// For a half-space it is +inf unless u is a non-negative multiple of n_W
/// (to a relative tolerance of kHalfspaceParallelTolerance), where it is
/// (u · n_W) · offset.
/// @throws std::invalid_argument if `s` fails clearance::validate.
long double reference_support(const Shape& s, const Vec3L& u);

/// Relative tolerance on |u × n| / |u| deciding that u is along a
/// half-space's normal: a few ulps of double, the precision of the inputs.
inline constexpr long double kHalfspaceParallelTolerance = 1e-14L;

}  // namespace clearance::validation
