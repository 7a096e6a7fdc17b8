#include "clearance/kernels/sphere_capsule.h"

#include "kernels/geometry_primitives.h"

namespace clearance {

SignedDistanceResult signed_distance(const Sphere& a, const Capsule& b) noexcept {
  const Eigen::Vector3d core = b.p_WQ - b.p_WP;
  const double t = detail::closest_parameter_on_segment(a.p_WC, b.p_WP, b.p_WQ);
  const Eigen::Vector3d p_WCore = b.p_WP + t * core;
  const Eigen::Vector3d d = p_WCore - a.p_WC;
  // Centre on the core: any direction perpendicular to the core separates fastest.
  const Eigen::Vector3d fallback =
      core.squaredNorm() > 0.0 ? detail::any_perpendicular(core) : Eigen::Vector3d::UnitZ();
  SignedDistanceResult r;
  r.n_AB_W = detail::normalized_or(d, fallback);
  r.distance = d.norm() - a.radius - b.radius;
  r.p_WA = a.p_WC + a.radius * r.n_AB_W;
  r.p_WB = p_WCore - b.radius * r.n_AB_W;
  return r;
}

}  // namespace clearance
