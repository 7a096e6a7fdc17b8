#pragma once
// Box–box signed distance. (Documentation of the algorithm and its
// degenerate configurations: see box_box.cpp until written here.)

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Box (shape A) to the Box (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Box& a, const Box& b) noexcept;

}  // namespace clearance
