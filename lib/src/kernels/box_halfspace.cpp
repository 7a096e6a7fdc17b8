#include "clearance/kernels/box_halfspace.h"

#include <cmath>

namespace clearance {

SignedDistanceResult signed_distance(const Box& a, const Halfspace& b) noexcept {
  // Depth from the support function: the deepest vertex's height is
  // n · c − Σ |n_B[i]| h[i] − offset (n_B = the normal in the box frame).
  const Eigen::Matrix3d& R_WB = a.X_WB.linear();
  const Eigen::Vector3d& h = a.half_extents;
  const Eigen::Vector3d n_B = R_WB.transpose() * b.n_W;
  const double centre_height = b.n_W.dot(a.X_WB.translation());
  const double height = centre_height - n_B.cwiseAbs().dot(h) - b.offset;
  // Witness: the centre of the nearly tied support set. Along axis i the two
  // faces' heights differ by 2 |n_B[i]| h[i]; within the tie tolerance the
  // axis is parallel to the plane and takes 0 (the centre of that edge or
  // face), else −sign(n_B[i]) h[i].
  const double tie = 0.5 * kHalfspaceTieRelative * (std::abs(centre_height) + std::abs(b.offset) + h.sum());
  Eigen::Vector3d p_B;
  for (int i = 0; i < 3; ++i) {
    // Branch-free: the signs of random normals are unpredictable.
    const double slope = n_B[i] * h[i];
    const double sign = static_cast<double>(slope > tie) - static_cast<double>(slope < -tie);
    p_B[i] = -sign * h[i];
  }
  SignedDistanceResult r;
  r.n_AB_W = -b.n_W;
  r.distance = height;
  r.p_WA = a.X_WB * p_B;
  r.p_WB = r.p_WA - height * b.n_W;
  return r;
}

}  // namespace clearance
