#include "clearance/kernels/sphere_sphere.h"

#include "kernels/geometry_primitives.h"

namespace clearance {

SignedDistanceResult signed_distance(const Sphere& a, const Sphere& b) noexcept {
  const Eigen::Vector3d d = b.p_WC - a.p_WC;
  const double squared_norm = d.squaredNorm();
  const double norm = std::sqrt(squared_norm);
  // Coincident centres: every direction is a minimum; +z is the documented choice.
  const Eigen::Vector3d n = squared_norm > detail::kNormalisableSquaredNorm
                                ? Eigen::Vector3d(d * detail::inverse_of_root(norm, squared_norm))
                                : Eigen::Vector3d::UnitZ();
  const double distance = norm - a.radius - b.radius;
  const Eigen::Vector3d p_WA = a.p_WC + a.radius * n;
  const Eigen::Vector3d p_WB = b.p_WC - b.radius * n;
  return detail::make_result(distance, p_WA, p_WB, n);
}

}  // namespace clearance
