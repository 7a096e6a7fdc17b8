#pragma once
// Sphere–capsule signed distance: the sphere centre against the capsule's
// core segment (Ericson 5.1.2), minus both radii.
//
// Accuracy, for shapes in the valid range (shapes.h): distance and witnesses
// within 1e-12 · scale of the exact reference (scale: the sizes, the
// coordinates and the gap; asserted at the range's corners by
// EveryPair.RangeCornersAgreeWithTheReference); measured over 900,000 pairs
// (`clearance validate`, seeds 1, 7, 42): distance within 5.0e-16 · scale,
// witnesses within 8.9e-16 · scale.
//
// Degenerate configurations:
// - zero-length core: the capsule is a sphere (same answer as sphere–sphere).
// - sphere centre on the core segment: distance = -(r_A + r_B), normal a
//   fixed unit vector perpendicular to the core (any_perpendicular of the
//   core direction); for a zero-length core on the centre, +z of the world.

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Sphere (shape A) to the Capsule (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Sphere& a, const Capsule& b) noexcept;

}  // namespace clearance
