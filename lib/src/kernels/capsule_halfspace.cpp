#include "clearance/kernels/capsule_halfspace.h"

#include <algorithm>
#include <cmath>

namespace clearance {

SignedDistanceResult signed_distance(const Capsule& a, const Halfspace& b) noexcept {
  const double level_p = b.n_W.dot(a.p_WP);
  const double level_q = b.n_W.dot(a.p_WQ);
  const double height_p = level_p - b.offset;
  const double height_q = level_q - b.offset;
  // Depth from the deeper endpoint; the witness is that endpoint, or the
  // core's midpoint (the centre of the nearly tied set) when the endpoints'
  // heights are within the tie tolerance (core parallel to the plane).
  const double height = std::min(height_p, height_q);
  const double tie = kHalfspaceTieRelative *
                     (std::abs(level_p) + std::abs(level_q) + std::abs(b.offset) + (a.p_WQ - a.p_WP).cwiseAbs().sum());
  Eigen::Vector3d p_WCore;
  if (height_p < height_q - tie) {
    p_WCore = a.p_WP;
  } else if (height_q < height_p - tie) {
    p_WCore = a.p_WQ;
  } else {
    p_WCore = 0.5 * (a.p_WP + a.p_WQ);
  }
  SignedDistanceResult r;
  r.n_AB_W = -b.n_W;
  r.distance = height - a.radius;
  r.p_WA = p_WCore - a.radius * b.n_W;
  r.p_WB = r.p_WA - r.distance * b.n_W;
  return r;
}

}  // namespace clearance
