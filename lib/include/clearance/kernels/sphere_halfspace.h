#pragma once
// Sphere–half-space signed distance: the signed distance of the centre to the
// boundary plane minus the radius. The normal from the sphere to the
// half-space is always minus the half-space normal.
//
// Accuracy, for shapes in the valid range (shapes.h): distance and witnesses
// within 1e-12 · scale of the exact reference (scale: the sizes, the
// coordinates and the gap; asserted at the range's corners by
// EveryPair.RangeCornersAgreeWithTheReference); measured at most 6.1e-16 · scale.
//
// Degenerate configurations: none (every pose has a unique answer).

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Sphere (shape A) to the Halfspace (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Sphere& a, const Halfspace& b) noexcept;

}  // namespace clearance
