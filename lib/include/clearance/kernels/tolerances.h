#pragma once
// Tolerances that are part of the kernels' contracts (see each kernel header).

namespace clearance {

/// Two candidate deepest points of a shape against a half-space (a capsule's
/// core endpoints, a box's opposite faces) whose heights above the plane
/// differ by at most this fraction of the query's scale (|offset| + |n · c| +
/// the shape's extent, c its centre) count as tied: the witness is then the
/// centre of the tied set (core midpoint, edge or face centre), so a feature
/// parallel to the plane only to rounding (~1e-16 rad) does not make the
/// witness jump between ends. The distance is still the deepest point's.
inline constexpr double kHalfspaceTieRelative = 1e-13;

}  // namespace clearance
