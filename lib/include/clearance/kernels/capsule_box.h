#pragma once
// Capsule–box signed distance, exact (a finite enumeration, no iteration).
//
// Parametrisation: the capsule is its core segment s(t) = P + t (Q − P),
// t in [0, 1], grown by the radius r; the box is {x_B : |x_B[i]| <= h[i]} in
// its frame B. The work is done in B (the segment moved by X_WB⁻¹) and the
// answer moved back to W.
//
// Algorithm (separating axes, then a 1-D exact minimisation; Ericson,
// Real-Time Collision Detection, 4.4.2, 5.1.3 and 5.2.1):
// 1. Core vs box by separating axes: the 3 box axes e_i and the 3 axes
//    e_i × d (d = Q − P). B ⊕ (−core) is a zonotope whose facet normals are
//    all among these axes, so if none separates the core meets the box and
//    the capsule's depth is r + min over the axes of the projection overlap
//    (how far B must move along ±u to clear the core). The normal is that
//    axis, pointing the way B moves (from A to B).
// 2. Core separated: g(t) = dist²(P + t·d, box) is convex and C¹ and its
//    derivative is non-decreasing and piecewise linear, with at most 6 kinks
//    (where a coordinate crosses ±h); its minimiser is found exactly (locate
//    the piece by the derivative's sign at the sorted kinks, solve a linear
//    equation). This covers the endpoint clamps and all 12 edges at once,
//    and stays accurate for a core nearly parallel to an edge, where general
//    segment–segment closest points lose digits. distance = core distance
//    − r; if negative the capsule still penetrates, by r minus the core
//    distance, along the closest-point direction (exact: the origin is
//    outside B ⊕ (−core)).
// 3. Witnesses: core separated: p_WB = clamp(s), the box point closest to
//    the closest core point s. Core meeting the box: p_WB on the box's
//    support set along −n (a face point over the core, or the point where
//    the shifted core crosses the edge). In both, p_WA = p_WB − distance·n
//    (computed in W, so the invariant p_WB − p_WA = distance · n_AB_W holds
//    to one rounding): s + r·n when separated, the core's support point
//    along n plus r·n when overlapping, equal up to rounding (at most
//    1e-13 · scale after the normal correction described below).
//
// Touching means distance 0: a capsule resting on a face, or a zero-radius
// capsule whose core meets the box surface only.
//
// Accuracy, for shapes in the valid range (shapes.h): distance and witnesses
// within 1e-12 · scale of the exact reference (scale: the sizes, the
// coordinates and the gap; asserted at the range's corners by
// EveryPair.RangeCornersAgreeWithTheReference); measured at most 1.2e-13 · scale.
//
// Degenerate configurations and the answer given:
// - Zero-length segment (P = Q): a sphere; the answer is the sphere–box
//   closed form (clamp outside; inside, depth r + min_k (h_k − |c_k|)).
// - Segment parallel to a face (|d_k| <= 1e-13 |d|) with the core meeting
//   the box through that face: p_WB is the midpoint of the part of the
//   segment that lies over the face, pushed onto the face.
// - Segment parallel to a face or an edge (|d_k| <= 1e-13 |d| for every
//   coordinate outside the box at the minimiser), core separated: the closest
//   points are not unique, and a rounding-level tilt would pick either end of
//   them; the witness is the middle of the run of segment parameters over
//   which the other coordinates stay within the box's slabs; the distance is
//   the minimum's, the witnesses within 1e-13 |d| of their surfaces.
// - Segment nearly parallel to a box axis (|e_i × d|² <= 1e-30 |d|²): that
//   cross axis is skipped; depth too large by at most angle · |d|.
// - Equal overlaps (a segment through the centre of a cube, along an axis;
//   a core touching the surface at an edge or corner, where the depth is
//   exactly r): the lowest axis wins, in the order face x, y, z, e_x × d,
//   e_y × d, e_z × d, where a cross axis must beat the best face axis by
//   the touch tolerance below (one equal to a face axis up to rounding, d in
//   a coordinate plane, has no edge contact); on one axis the box moving
//   along −u wins over +u. A
//   zero-length segment at the centre of a cube gets n_AB_W = −X_WB x̂
//   (the box's +x face is the nearest), like an endpoint on the edge
//   x = h_x, y = h_y gets −X_WB x̂ (not the mean of the face normals).
// - Segment axis through the box along a box axis, e.g. P, Q = ∓L x̂ with
//   L > h_x: depth = r + min(h_y, h_z), the shortest sideways move.
// - Core within 1e-13 · scale of the box (scale = largest coordinate of P, Q,
//   h and the box origin; the frame change alone costs a few ulps of it):
//   treated as touching, answered by the axes of step 1; the distance is
//   off by at most that gap. Just above it the closest-point direction is
//   ill-conditioned (~ulp/gap); at an interior core point the normal is then
//   made exactly perpendicular to the core so p_WA stays on the capsule.
// - Zero half extents (rectangle, segment or point box) and zero radius: no
//   special case; the same rules hold (depth is 0 when the core only touches).

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Capsule (shape A) to the Box (shape B); see
/// SignedDistanceResult for the sign convention and the invariant. Inputs
/// are assumed valid (clearance::validate); allocation-free, thread-safe.
SignedDistanceResult signed_distance(const Capsule& a, const Box& b) noexcept;

}  // namespace clearance
