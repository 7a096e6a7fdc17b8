#pragma once
// Sphere–sphere signed distance: the distance between centres minus the
// sum of the radii (Ericson, Real-Time Collision Detection, 4.3.1).
//
// Accuracy, for shapes in the valid range (shapes.h): distance and witnesses
// within 1e-12 · scale of the exact reference (scale: the sizes, the
// coordinates and the gap; asserted at the range's corners by
// EveryPair.RangeCornersAgreeWithTheReference); measured at most 4.1e-16 · scale.
//
// Degenerate configurations:
// - coincident centres: distance = -(r_A + r_B), normal +z of the world,
//   witnesses the centres displaced along it by the radii.

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Sphere (shape A) to the Sphere (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Sphere& a, const Sphere& b) noexcept;

}  // namespace clearance
