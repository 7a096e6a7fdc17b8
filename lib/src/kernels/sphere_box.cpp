#include "clearance/kernels/sphere_box.h"

#include "kernels/geometry_primitives.h"

namespace clearance {

SignedDistanceResult signed_distance(const Sphere& a, const Box& b) noexcept {
  const auto R_WB = b.X_WB.linear();
  const Eigen::Vector3d& h = b.half_extents;
  const Eigen::Vector3d p_BC = R_WB.transpose() * (a.p_WC - b.X_WB.translation());
  const Eigen::Vector3d p_BClosest = detail::clamp_to_box(p_BC, h);
  const Eigen::Vector3d d_B = p_BClosest - p_BC;
  const double squared_distance = d_B.squaredNorm();
  if (squared_distance > detail::kNormalisableSquaredNorm) {
    // Centre outside: the clamp is the closest point (Ericson 5.1.3).
    const double centre_distance = std::sqrt(squared_distance);
    // Rotated before the square root, not after: the rotation leaves the
    // chain of dependent steps (the kernel is latency-bound).
    const Eigen::Vector3d d_W = R_WB * d_B;
    const Eigen::Vector3d n_AB_W = d_W * detail::inverse_of_root(centre_distance, squared_distance);
    // The closest point as the centre plus the rotated offset rather than
    // X_WB · p_BClosest: one rotation fewer, and the same rounding (both are
    // off by ~1e-16 of the coordinates).
    const Eigen::Vector3d p_WB = a.p_WC + d_W;
    const Eigen::Vector3d p_WA = a.p_WC + a.radius * n_AB_W;
    return detail::make_result(centre_distance - a.radius, p_WA, p_WB, n_AB_W);
  }
  // Centre inside or on the surface. Distance to the face on the centre's
  // side of each axis (the + side when the centre is on the mid-plane).
  const Eigen::Vector3d face_distance = (h - p_BC.cwiseAbs()).cwiseMax(0.0);
  // The nearest face, the lowest axis on a tie; selects, not branches: the
  // axis is data.
  int nearest = face_distance[1] < face_distance[0] ? 1 : 0;
  nearest = face_distance[2] < face_distance[nearest] ? 2 : nearest;
  const double depth_of_centre = face_distance[nearest];
  Eigen::Vector3d outward_W;
  if (depth_of_centre > 0.0) {
    outward_W = std::copysign(1.0, p_BC[nearest] + 0.0) * R_WB.col(nearest);
  } else {
    // On the surface: mean of the outward normals of the faces through the centre.
    Eigen::Vector3d outward_B = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      if (face_distance[i] == 0.0) outward_B[i] = p_BC[i] < 0.0 ? -1.0 : 1.0;
    }
    outward_W = R_WB * outward_B.normalized();
  }
  const Eigen::Vector3d p_WB = a.p_WC + depth_of_centre * outward_W;
  const Eigen::Vector3d p_WA = a.p_WC - a.radius * outward_W;
  return detail::make_result(-(depth_of_centre + a.radius), p_WA, p_WB, -outward_W);
}

}  // namespace clearance
