#include "clearance/kernels/sphere_capsule.h"

#include "kernels/geometry_primitives.h"

namespace clearance {

SignedDistanceResult signed_distance(const Sphere& a, const Capsule& b) noexcept {
  const Eigen::Vector3d core = b.p_WQ - b.p_WP;
  const double core_squared = core.squaredNorm();
  // One reciprocal serves the parameter and the projection below. A core
  // whose squared length is below the zero threshold (never, in the valid
  // range: shapes.h) acts as its start point, which keeps the reciprocal
  // finite.
  const double inv_core_squared = core_squared > detail::kNormalisableSquaredNorm ? 1.0 / core_squared : 0.0;
  const double t_line = (a.p_WC - b.p_WP).dot(core) * inv_core_squared;
  const double t = detail::clamp01(t_line);
  const Eigen::Vector3d p_WCore = b.p_WP + t * core;
  const Eigen::Vector3d d = p_WCore - a.p_WC;
  // At an interior core point the offset is perpendicular to the core; drop
  // the rounding left along it so the witness stays on the capsule's surface.
  const bool interior = t_line > 0.0 && t_line < 1.0;
  const double along = interior ? d.dot(core) * inv_core_squared : 0.0;
  const Eigen::Vector3d offset = d - along * core;
  const double coordinates =
      std::max({a.p_WC.cwiseAbs().maxCoeff(), b.p_WP.cwiseAbs().maxCoeff(), b.p_WQ.cwiseAbs().maxCoeff()});
  const double offset_squared = offset.squaredNorm();
  // |offset| is the centre's distance from the core (what was dropped is
  // rounding), so it gives the distance too: one square root.
  const double offset_norm = std::sqrt(offset_squared);
  Eigen::Vector3d n;
  if (offset_norm > detail::kCoincidentRelative * coordinates && offset_squared > detail::kNormalisableSquaredNorm) {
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
