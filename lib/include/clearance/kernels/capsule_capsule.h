#pragma once
// Capsule–capsule signed distance: the distance between the core segments
// (Ericson 5.1.9, robust for parallel segments) minus the sum of the radii.
// When the cores cross, the Minkowski difference of the cores is a flat
// parallelogram containing the origin, so the depth is exactly r_A + r_B
// along the normal of its plane.
//
// Accuracy, for shapes in the valid range (shapes.h): distance and witnesses
// within 1e-12 · scale of the exact reference (scale: the sizes, the
// coordinates and the gap; asserted at the range's corners by
// EveryPair.RangeCornersAgreeWithTheReference); measured over 900,000 pairs
// (`clearance validate`, seeds 1, 7, 42): distance within 4.4e-16 · scale,
// witnesses within 9.1e-16 · scale.
//
// Degenerate configurations:
// - zero-length cores: treated as spheres.
// - parallel cores: the closest pair is the one Ericson's clamp picks (the
//   middle of the overlap is not sought); the distance is exact either way.
// - crossing cores (distance between cores 0): normal = cross(core A, core B)
//   normalised, signed so that it points from A's centre to B's centre (+ if
//   tied); witnesses at the crossing point displaced by the radii.
// - collinear overlapping cores, or a zero-length core on the other core:
//   normal = any_perpendicular of the non-degenerate core (+z if both are
//   points).

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Capsule (shape A) to the Capsule (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Capsule& a, const Capsule& b) noexcept;

}  // namespace clearance
