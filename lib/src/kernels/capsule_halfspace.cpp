#include "clearance/kernels/capsule_halfspace.h"

namespace clearance {

SignedDistanceResult signed_distance(const Capsule& a, const Halfspace& b) noexcept {
  const double height_p = b.n_W.dot(a.p_WP) - b.offset;
  const double height_q = b.n_W.dot(a.p_WQ) - b.offset;
  // The deeper endpoint; equal heights (core parallel to the plane) take the midpoint.
  Eigen::Vector3d p_WCore;
  double height;
  if (height_p < height_q) {
    p_WCore = a.p_WP;
    height = height_p;
  } else if (height_q < height_p) {
    p_WCore = a.p_WQ;
    height = height_q;
  } else {
    p_WCore = 0.5 * (a.p_WP + a.p_WQ);
    height = b.n_W.dot(p_WCore) - b.offset;
  }
  SignedDistanceResult r;
  r.n_AB_W = -b.n_W;
  r.distance = height - a.radius;
  r.p_WA = p_WCore - a.radius * b.n_W;
  r.p_WB = p_WCore - height * b.n_W;
  return r;
}

}  // namespace clearance
