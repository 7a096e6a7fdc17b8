#pragma once
// Box–half-space signed distance: the deepest box vertex against the boundary
// plane (the support point of the box along minus the half-space normal).
//
// Degenerate configurations:
// - an edge or face of the box parallel to the plane: the witness is the
//   centre of the deepest edge or face (the mean of its vertices).

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Box (shape A) to the Halfspace (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Box& a, const Halfspace& b) noexcept;

}  // namespace clearance
