#pragma once
// Sphere–sphere signed distance: the distance between centres minus the
// sum of the radii (Ericson, Real-Time Collision Detection, 4.3.1).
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
