#pragma once
// Angles in radians.

namespace clearance {

/// The angle equal to `angle` modulo 2 pi in (-pi, pi]; NaN stays NaN,
/// infinities give NaN.
double wrap_angle(double angle) noexcept;

}  // namespace clearance
