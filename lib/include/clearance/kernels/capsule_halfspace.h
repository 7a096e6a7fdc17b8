#pragma once
// Capsule–half-space signed distance: the deeper core endpoint against the
// boundary plane, minus the radius.
//
// Accuracy, for shapes in the valid range (shapes.h): distance and witnesses
// within 1e-12 · scale of the exact reference (scale: the sizes, the
// coordinates and the gap; asserted at the range's corners by
// EveryPair.RangeCornersAgreeWithTheReference); measured: distance at most 6.9e-16 · scale,
// witnesses 2.5e-13 (the tie: p_WB off the plane by the tied height).
//
// Degenerate configurations:
// - core parallel to the boundary plane, exactly or with endpoint heights
//   within kHalfspaceTieRelative · scale (tolerances.h): the witnesses are
//   at the core's midpoint (the centre of the nearly tied set), so a tilt at
//   rounding level does not make them jump between the endpoints; the
//   distance is still the deeper endpoint's, and p_WB = p_WA + distance ·
//   n_AB_W lies within kHalfspaceTieRelative · scale of the plane.

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"
#include "clearance/kernels/tolerances.h"

namespace clearance {

/// Signed distance from the Capsule (shape A) to the Halfspace (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Capsule& a, const Halfspace& b) noexcept;

}  // namespace clearance
