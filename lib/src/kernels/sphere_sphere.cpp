#include "clearance/kernels/sphere_sphere.h"

#include "kernels/geometry_primitives.h"

namespace clearance {

SignedDistanceResult signed_distance(const Sphere& a, const Sphere& b) noexcept {
  const Eigen::Vector3d d = b.p_WC - a.p_WC;
  SignedDistanceResult r;
  // Coincident centres: every direction is a minimum; +z is the documented choice.
  r.n_AB_W = detail::normalized_or(d, Eigen::Vector3d::UnitZ());
  r.distance = d.norm() - a.radius - b.radius;
  r.p_WA = a.p_WC + a.radius * r.n_AB_W;
  r.p_WB = b.p_WC - b.radius * r.n_AB_W;
  return r;
}

}  // namespace clearance
