#pragma once
// Box–box signed distance, exact (separating axes and a finite enumeration
// of features, no iteration tolerance).
//
// Parametrisation: box A is {x_A : |x_A[i]| <= a[i]} in its frame A (pose
// a.X_WB), box B likewise with half extents b in frame B. The work is done in
// A's frame: R = R_WA^T R_WB (column j = B's axis c_j) and t = R_WA^T
// (p_WBo − p_WAo); the answer is moved back to W.
//
// Algorithm (Ericson, Real-Time Collision Detection, 4.4.1 for the axes,
// 5.1.9 for segment pairs; Gottschalk's OBB test for the axis formulas):
// 1. Separating axes: A's faces e_i, B's faces c_j and the 9 cross axes
//    e_i × c_j. overlap(u) = h_A(u) + h_B(u) − |t · u| is how far B must move
//    along ±u to clear A. The cross axes' components are entries of R (no
//    cancellation); one is skipped only when |e_i × c_j|² <= 1e-200.
// 2. Separated (some axis separates by more than 1e-13 · scale, scale =
//    Σa + Σb + |t|₁): guess a closest pair, certify it, else enumerate.
//    Guesses: the support vertex of one box along the best axis projected
//    onto the other (clamps), then alternating projections, accepted when
//    the support-function certificate (KKT) holds: with u = p_B − p_A,
//    h_A(u) − u · p_A + h_B(−u) + u · p_B <= 1e-13 · scale · |u|, which
//    proves distance >= |u| − 1e-13 · scale; and the crossing of the support
//    edges of the most separating cross axis, accepted when it is inside
//    both edges (its length then equals that axis's separation, a lower
//    bound). If none is accepted (1.6% of the benchmark's random separated
//    pairs), the full enumeration: (i) A's
//    vertices clamped into B and B's vertices clamped into A, keeping only
//    vertices whose three face planes the other box reaches (the closest
//    direction lies in the normal cone, whose face normals are orthogonal,
//    so this never drops the optimum; proof in box_box.cpp), and (ii) for
//    each cross axis that separates by less than the best so far, the two
//    support edges along ±u, if the common perpendicular of their lines
//    meets both inside (an edge pair touched at an endpoint is a vertex
//    case). n_AB_W = (p_WB − p_WA) / distance, where for a certified guess
//    p_WB − p_WA is the projection step's own offset u (exact zeros off the
//    clamped coordinates, so vertex–face normals are exact).
// 3. Overlapping or touching: depth = least overlap over the 15 axes (the
//    facets of A ⊕ (−B) have exactly these normals), n_AB_W = that axis
//    pointing from A to B (translating B by depth · n makes them touch), and
//    distance = −depth. Witnesses: the support sets of A along n and of B
//    along −n meet once B has moved; p_WA is a point of that meeting and
//    p_WB = p_WA − depth · n. Face axis: the other box's support feature
//    (vertex, edge or face) is projected on the face and clipped to it
//    (Liang–Barsky for an edge, Sutherland–Hodgman on fixed arrays for a
//    face). Edge axis: the crossing of the two support edges.
// Accuracy, for shapes in the valid range (shapes.h), scale = Σa + Σb + |t|₁:
// |distance error| <= 2e-13 · scale from the contact and axis-tie
// tolerances (validation, near-touching families included: <= 6e-13, the
// reference seeing rotations rounded differently); p_WB − p_WA = distance ·
// n_AB_W to rounding; every witness on its box's surface to 1e-12 · scale,
// except near-touching aligned contacts where a face axis wins an axis tie
// by the tie tolerance and the incident vertex is clamped onto the face:
// up to 2.4e-12 · scale measured (4 in 20,000 near-touching pairs).
//
// Touching means distance 0: the boxes meet only on their surfaces.
//
// Degenerate configurations and the answer given:
// - Equal overlaps (ties between axes): the first wins in the order A's faces
//   x, y, z, then B's faces x, y, z, then cross axes (i, j) in row order; a
//   cross axis must beat the best face by 1e-14 · scale (so a B edge lying
//   on an A face is answered by the face: depth too large by at most that).
//   The normal points along +u when t · u = 0.
// - Identical coincident boxes: depth 2 · min h, along A's axis of smallest
//   half extent (first among equal ones, up to the rounding of R), n = +that
//   axis, p_WA = its face centre, p_WB = the opposite face centre.
// - Aligned boxes face to face, overlapping or touching (support sets are
//   faces, ties within |cos| <= 1e-13): p_WA is the area centroid of the
//   overlap of the two face rectangles on A's face, computed as a convex
//   combination of fan-triangle centroids so it lies in the overlap whatever
//   the rounding; a sliver (twice-area below 1e-4 of its squared bounding
//   size: a segment or a point up to rounding, as in an edge–edge contact of
//   aligned boxes or a face contact with one side flush) takes the point of
//   the overlap nearest its bounding-box centre, which rounding cannot move
//   along it.
// - Separated with a face axis best and the other box's support set along it
//   an edge or a face (ties within |cos| <= 1e-13) over the face: the same
//   centre of the overlap, p_WB = p_WA + distance · n (not a vertex, so a
//   rounding-level tilt does not move the witnesses).
// - An edge of the other box parallel to the reference face (e.g. a cube
//   turned 45° about the face normal): the midpoint of the part of the edge
//   over the face.
// - One box inside the other: depth = the shortest way out through a face;
//   the witnesses are the centre of the inner box's far face and its
//   projection on the outer face.
// - Vertex exactly on a face, edges crossing at 90°, faces flush: distance 0,
//   witnesses the contact point, normal the face (resp. cross) axis.
// - Separated with non-unique closest points not covered above (parallel
//   edges, an edge parallel to a face but not over it): the first certified guess (usually a vertex of the box whose
//   face is not the best axis, or its projection), else the first minimal
//   candidate of the enumeration in the order A's vertices, B's vertices
//   (interleaved by index), then cross axes in row order.
// - Nearly touching (best separation within 1e-13 · scale): answered as
//   touching, by step 3; the distance is off by at most ~2e-13 · scale.
// - Zero half extents (rectangles, segments, points): no special case; a
//   zero-length edge counts as a vertex. Two coincident points: distance 0,
//   n_AB_W = A's x axis.
// - Nearly parallel edges (|e_i × c_j|² < 1e-8): the support-edge crossing
//   uses the robust segment–segment routine; in an overlapping edge–edge
//   contact the witness can slide along the near-common direction by about
//   1e-16 · extent / sin θ, keeping p_WB on B's edge line to rounding.
// - Faces reached only by rounding: face planes count as reached within
//   1e-12 · scale (only an extra candidate is tried).

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Signed distance from the Box (shape A) to the Box (shape B); see
/// SignedDistanceResult for the sign convention and the invariant. Inputs
/// are assumed valid (clearance::validate); allocation-free, thread-safe,
/// finite for every valid input.
SignedDistanceResult signed_distance(const Box& a, const Box& b) noexcept;

}  // namespace clearance
