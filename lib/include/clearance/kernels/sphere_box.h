#pragma once
// Sphere–box signed distance: the signed distance of the sphere centre to the
// box (clamping in the box frame outside, the nearest face inside; Ericson
// 5.1.3) minus the radius.
//
// Accuracy, for shapes in the valid range (shapes.h): distance and witnesses
// within 1e-12 · scale of the exact reference (scale: the sizes, the
// coordinates and the gap; asserted at the range's corners by
// EveryPair.RangeCornersAgreeWithTheReference); measured over 900,000 pairs
// (`clearance validate`, seeds 1, 7, 42): distance within 1.2e-15 · scale,
// witnesses within 1.9e-15 · scale.
//
// Degenerate configurations:
// - centre inside the box: the nearest face gives the depth; on a tie the
//   lowest axis index wins, then the +side of that axis.
// - centre exactly on the surface (an edge or corner included): distance =
//   -radius (0 for a zero radius) and the normal is minus the normalised mean
//   of the outward normals of the faces through the centre.
// - zero half extents: the box is a rectangle, segment or point; the rules
//   above still apply (an inside centre lies on the zero-extent faces).

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Sphere (shape A) to the Box (shape B); see
/// SignedDistanceResult for the sign convention and the invariant.
SignedDistanceResult signed_distance(const Sphere& a, const Box& b) noexcept;

}  // namespace clearance
