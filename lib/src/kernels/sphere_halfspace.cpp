#include "clearance/kernels/sphere_halfspace.h"

namespace clearance {

SignedDistanceResult signed_distance(const Sphere& a, const Halfspace& b) noexcept {
  const double centre_height = b.n_W.dot(a.p_WC) - b.offset;
  SignedDistanceResult r;
  r.n_AB_W = -b.n_W;
  r.distance = centre_height - a.radius;
  r.p_WA = a.p_WC - a.radius * b.n_W;
  r.p_WB = a.p_WC - centre_height * b.n_W;
  return r;
}

}  // namespace clearance
