#include "clearance/kernels/sphere_capsule.h"

#include "kernels/geometry_primitives.h"

namespace clearance {

SignedDistanceResult signed_distance(const Sphere& a, const Capsule& b) noexcept {
  const Eigen::Vector3d core = b.p_WQ - b.p_WP;
  const double core_squared = core.squaredNorm();
  const double projection = (a.p_WC - b.p_WP).dot(core);
  // The case is chosen on the projection's numerator, not on the parameter:
  // the branch resolves before any division, and an end point needs none
  // (the kernel is latency-bound: a branch-free clamp, which makes every
  // case wait for the division, measured 40% slower).
  Eigen::Vector3d p_WCore;
  Eigen::Vector3d offset;
  if (projection > 0.0 && projection < core_squared && core_squared > detail::kNormalisableSquaredNorm) {
    const double inv_core_squared = 1.0 / core_squared;
    p_WCore = b.p_WP + (projection * inv_core_squared) * core;
    const Eigen::Vector3d d = p_WCore - a.p_WC;
    // At an interior core point the offset is perpendicular to the core; drop
    // the rounding left along it so the witness stays on the capsule's surface.
    offset = d - (d.dot(core) * inv_core_squared) * core;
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
