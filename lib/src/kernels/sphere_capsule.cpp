#include "clearance/kernels/sphere_capsule.h"

#include "kernels/geometry_primitives.h"

namespace clearance {

SignedDistanceResult signed_distance(const Sphere& a, const Capsule& b) noexcept {
  const Eigen::Vector3d core = b.p_WQ - b.p_WP;
  const double t = detail::closest_parameter_on_segment(a.p_WC, b.p_WP, b.p_WQ);
  const Eigen::Vector3d p_WCore = b.p_WP + t * core;
  const Eigen::Vector3d d = p_WCore - a.p_WC;
  // At an interior core point the offset is perpendicular to the core; drop
  // the rounding left along it so the witness stays on the capsule's surface.
  const bool interior = t > 0.0 && t < 1.0;
  const Eigen::Vector3d offset = interior ? detail::perpendicular_part(d, core) : d;
  const double coordinates = std::max({a.p_WC.cwiseAbs().maxCoeff(), b.p_WP.cwiseAbs().maxCoeff(),
                                       b.p_WQ.cwiseAbs().maxCoeff()});
  SignedDistanceResult r;
  if (offset.norm() > detail::kCoincidentRelative * coordinates &&
      offset.squaredNorm() > detail::kNormalisableSquaredNorm) {
    r.n_AB_W = offset.normalized();
  } else {
    // Centre on the core: any direction perpendicular to the core separates fastest.
    r.n_AB_W = core.squaredNorm() > 0.0 ? detail::any_perpendicular(core) : Eigen::Vector3d::UnitZ();
  }
  r.distance = d.norm() - a.radius - b.radius;
  r.p_WA = a.p_WC + a.radius * r.n_AB_W;
  r.p_WB = p_WCore - b.radius * r.n_AB_W;
  return r;
}

}  // namespace clearance
