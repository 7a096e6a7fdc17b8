#include "clearance/kernels/box_halfspace.h"

namespace clearance {

SignedDistanceResult signed_distance(const Box& a, const Halfspace& b) noexcept {
  // Deepest vertex: the support point of the box along -n. In the box frame
  // its coordinates are -sign(n_B[i]) h[i]; a zero component (an edge or
  // face parallel to the plane) takes 0, the centre of that edge or face.
  const Eigen::Matrix3d& R_WB = a.X_WB.linear();
  const Eigen::Vector3d n_B = R_WB.transpose() * b.n_W;
  Eigen::Vector3d p_B;
  for (int i = 0; i < 3; ++i) {
    // Branch-free: the signs of random normals are unpredictable.
    const double sign = static_cast<double>(n_B[i] > 0.0) - static_cast<double>(n_B[i] < 0.0);
    p_B[i] = -sign * a.half_extents[i];
  }
  const Eigen::Vector3d p_WDeepest = a.X_WB * p_B;
  const double height = b.n_W.dot(p_WDeepest) - b.offset;
  SignedDistanceResult r;
  r.n_AB_W = -b.n_W;
  r.distance = height;
  r.p_WA = p_WDeepest;
  r.p_WB = p_WDeepest - height * b.n_W;
  return r;
}

}  // namespace clearance
