#pragma once
// Signed distance and overlap between any two shapes.
//
// One kernel per unordered pair in the order sphere, capsule, box, half-space
// (each in its own header, which lists its degenerate configurations); the
// reverse order swaps the arguments and the result. The half-space–half-space
// pair has no finite answer and is not offered.
//
// Every kernel is exact (closed form or a finite enumeration, no iteration
// tolerance), noexcept, allocation-free and safe to call concurrently.
// Inputs are assumed valid (see clearance::validate); results are finite for
// every valid input.

#include "clearance/kernels/box_box.h"
#include "clearance/kernels/box_halfspace.h"
#include "clearance/kernels/capsule_box.h"
#include "clearance/kernels/capsule_capsule.h"
#include "clearance/kernels/capsule_halfspace.h"
#include "clearance/kernels/signed_distance_result.h"
#include "clearance/kernels/sphere_box.h"
#include "clearance/kernels/sphere_capsule.h"
#include "clearance/kernels/sphere_halfspace.h"
#include "clearance/kernels/sphere_sphere.h"

namespace clearance {

// Reverse orders: computed by the canonical kernel and swapped.
inline SignedDistanceResult signed_distance(const Capsule& a, const Sphere& b) noexcept {
  return signed_distance(b, a).swapped();
}
inline SignedDistanceResult signed_distance(const Box& a, const Sphere& b) noexcept {
  return signed_distance(b, a).swapped();
}
inline SignedDistanceResult signed_distance(const Halfspace& a, const Sphere& b) noexcept {
  return signed_distance(b, a).swapped();
}
inline SignedDistanceResult signed_distance(const Box& a, const Capsule& b) noexcept {
  return signed_distance(b, a).swapped();
}
inline SignedDistanceResult signed_distance(const Halfspace& a, const Capsule& b) noexcept {
  return signed_distance(b, a).swapped();
}
inline SignedDistanceResult signed_distance(const Halfspace& a, const Box& b) noexcept {
  return signed_distance(b, a).swapped();
}
SignedDistanceResult signed_distance(const Halfspace& a, const Halfspace& b) = delete;

/// True when the pair has a signed-distance kernel (all but half-space with
/// half-space).
bool is_supported_pair(const Shape& a, const Shape& b) noexcept;

/// Run-time dispatch over the shape variant. For an unsupported pair (two
/// half-spaces) every field of the result is NaN.
SignedDistanceResult signed_distance(const Shape& a, const Shape& b) noexcept;

/// True when the shapes are closer than `margin` (m): signed distance <
/// margin. Touching shapes (distance 0) do not overlap with margin 0.
/// Two half-spaces overlap unless their boundaries are parallel and facing
/// away with a gap of at least `margin`.
bool overlaps(const Shape& a, const Shape& b, double margin = 0.0) noexcept;

}  // namespace clearance
