#pragma once
// Box–half-space signed distance: the deepest box vertex against the boundary
// plane (the support point of the box along minus the half-space normal),
// from the support function: distance = n · c − Σ |n_B[i]| h[i] − offset.
//
// Accuracy, for shapes in the valid range (shapes.h): distance and witnesses
// within 1e-12 · scale of the exact reference (scale: the sizes, the
// coordinates and the gap; asserted at the range's corners by
// EveryPair.RangeCornersAgreeWithTheReference); measured: distance at most 1.2e-15 · scale,
// witnesses 2.2e-13 (the tie: p_WB off the plane by the tied height).
//
// Degenerate configurations:
// - an edge or face of the box parallel to the plane, exactly or to within
//   kHalfspaceTieRelative · scale of height across it (tolerances.h): the
//   witness p_WA is the centre of the deepest edge or face (the mean of its
//   vertices), so a tilt at rounding level does not move it to a corner;
//   the distance is still the deepest vertex's, p_WB = p_WA + distance ·
//   n_AB_W, within kHalfspaceTieRelative · scale of the plane.

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"
#include "clearance/kernels/tolerances.h"

namespace clearance {

/// Signed distance from the Box (shape A) to the Halfspace (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Box& a, const Halfspace& b) noexcept;

}  // namespace clearance
