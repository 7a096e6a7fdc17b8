#include "clearance/kernels/sphere_capsule.h"

#include "kernels/geometry_primitives.h"

namespace clearance {
namespace {

// An interior offset with |offset|² at or below this times |w|² has its
// rounding along the core removed: above it the tilt δ is below
// ~3e-16 / 1e-7 = 3e-9 rad, and the witnesses sink by under 5e-18 of the
// radius.
constexpr double kRepairBelowSquared = 1e-14;

}  // namespace

SignedDistanceResult signed_distance(const Sphere& a, const Capsule& b) noexcept {
  const Eigen::Vector3d core = b.p_WQ - b.p_WP;
  const double core_squared = core.squaredNorm();
  const Eigen::Vector3d w = a.p_WC - b.p_WP;
  const double projection = w.dot(core);
  // The case is chosen on the projection's numerator, not on the parameter:
  // the branch resolves before any division, and an end point needs none
  // (the kernel is latency-bound: a branch-free clamp, which makes every
  // case wait for the division, measured 40% slower).
  Eigen::Vector3d p_WCore;
  Eigen::Vector3d offset;
  if (projection > 0.0 && projection < core_squared && core_squared > detail::kNormalisableSquaredNorm) {
    const double inv_core_squared = 1.0 / core_squared;
    const Eigen::Vector3d along = (projection * inv_core_squared) * core;
    p_WCore = b.p_WP + along;
    // |core|² · offset, formed without waiting for the division: the square
    // root starts sooner (the kernel is latency-bound). Taken when its
    // rounding along the core is negligible and it is long enough to give
    // a normal; else the offset below.
    const Eigen::Vector3d scaled = projection * core - core_squared * w;
    const double scaled_squared = scaled.squaredNorm();
    const double core_fourth = core_squared * core_squared;
    if (scaled_squared > kRepairBelowSquared * core_fourth * w.squaredNorm() &&
        scaled_squared > detail::kNeverCoincidentSquared * core_fourth) {
      const double scaled_norm = std::sqrt(scaled_squared);
      const Eigen::Vector3d n = scaled * detail::inverse_of_root(scaled_norm, scaled_squared);
      const Eigen::Vector3d p_WA = a.p_WC + a.radius * n;
      const Eigen::Vector3d p_WB = p_WCore - b.radius * n;
      return detail::make_result(scaled_norm * inv_core_squared - a.radius - b.radius, p_WA, p_WB, n);
    }
    // The offset is perpendicular to the core, up to rounding of about
    // ε |w| along it. Only when that is not negligible next to |offset| is it
    // dropped (a second projection, rarely needed, off the common chain), so
    // that the witnesses stay on the surfaces: tilted by δ, they sink by
    // r δ² / 2.
    offset = along - w;
    if (offset.squaredNorm() <= kRepairBelowSquared * w.squaredNorm()) {
      offset -= (offset.dot(core) * inv_core_squared) * core;
    }
  } else {
    // An end point. A core whose squared length is below the zero threshold
    // (never, in the valid range: shapes.h) acts as its start point.
    p_WCore = projection > 0.0 && core_squared > detail::kNormalisableSquaredNorm ? b.p_WQ : b.p_WP;
    offset = p_WCore - a.p_WC;
  }
  const double offset_squared = offset.squaredNorm();
  // |offset| is the centre's distance from the core (what was dropped is
  // rounding), so it gives the distance too: one square root.
  const double offset_norm = std::sqrt(offset_squared);
  Eigen::Vector3d n;
  if (detail::offset_gives_normal(offset_norm, offset_squared, a.p_WC, b.p_WP, b.p_WQ)) {
    n = offset * detail::inverse_of_root(offset_norm, offset_squared);
  } else {
    // Centre on the core: any direction perpendicular to the core separates fastest.
    n = core_squared > 0.0 ? detail::any_perpendicular(core) : Eigen::Vector3d::UnitZ();
  }
  const double distance = offset_norm - a.radius - b.radius;
  const Eigen::Vector3d p_WA = a.p_WC + a.radius * n;
  const Eigen::Vector3d p_WB = p_WCore - b.radius * n;
  return detail::make_result(distance, p_WA, p_WB, n);
}

}  // namespace clearance
