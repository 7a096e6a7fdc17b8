#pragma once
// Capsule–half-space signed distance: the deeper core endpoint against the
// boundary plane, minus the radius.
//
// Degenerate configurations:
// - core parallel to the boundary plane: both endpoints are equally deep;
//   the witnesses are at the core's midpoint.

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Capsule (shape A) to the Halfspace (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Capsule& a, const Halfspace& b) noexcept;

}  // namespace clearance
