#include "clearance/kernels/capsule_capsule.h"

#include "kernels/geometry_primitives.h"

namespace clearance {
namespace {

// Direction along which crossing or collinear cores separate fastest: the
// normal of the plane holding both cores, else a perpendicular of the longer
// core. Parallel cores share their perpendiculars; a core that acts as a
// point next to the other takes any direction, the other only one across it
// (kernels_fuzzer: a 3e-28 m capsule at a core's end got a perpendicular of
// its own direction, and B's witness landed 0.32 m inside B).
Eigen::Vector3d crossing_normal(const Capsule& a, const Capsule& b, const Eigen::Vector3d& plane_normal,
                                bool cores_parallel) noexcept {
  const Eigen::Vector3d d_a = a.p_WQ - a.p_WP;
  const Eigen::Vector3d d_b = b.p_WQ - b.p_WP;
  if (!cores_parallel) {
    const Eigen::Vector3d n = plane_normal.normalized();
    const Eigen::Vector3d centres = 0.5 * (b.p_WP + b.p_WQ - a.p_WP - a.p_WQ);
    return n.dot(centres) < 0.0 ? Eigen::Vector3d(-n) : n;
  }
  const double length_a = d_a.squaredNorm();
  const double length_b = d_b.squaredNorm();
  if (length_a >= length_b && length_a > 0.0) return detail::any_perpendicular(d_a);
  if (length_b > 0.0) return detail::any_perpendicular(d_b);
  return Eigen::Vector3d::UnitZ();
}

}  // namespace

SignedDistanceResult signed_distance(const Capsule& a, const Capsule& b) noexcept {
  const detail::SegmentSegmentClosest closest = detail::closest_points_segment_segment(a.p_WP, a.p_WQ, b.p_WP, b.p_WQ);
  const Eigen::Vector3d d_a = a.p_WQ - a.p_WP;
  const Eigen::Vector3d d_b = b.p_WQ - b.p_WP;
  const Eigen::Vector3d& plane_normal = closest.d1_cross_d2;
  const double sin2_scaled = plane_normal.squaredNorm();
  const double lengths_squared = closest.d1_squared * closest.d2_squared;
  const bool cores_parallel =
      !(sin2_scaled > detail::kParallelSinSquared * lengths_squared && sin2_scaled > detail::kNormalisableSquaredNorm);
  const bool interior_a = closest.s > 0.0 && closest.s < 1.0;
  const bool interior_b = closest.t > 0.0 && closest.t < 1.0;
  const double coordinates = std::max({a.p_WP.cwiseAbs().maxCoeff(), a.p_WQ.cwiseAbs().maxCoeff(),
                                       b.p_WP.cwiseAbs().maxCoeff(), b.p_WQ.cwiseAbs().maxCoeff()});
  // The offset between closest points is perpendicular to each core at an
  // interior point; impose that so the witnesses stay on the surfaces. With
  // both points interior the cores' common normal is known to ε / sinθ and
  // the offset's own direction to ε · coordinates / |offset|: take the
  // better of the two.
  const Eigen::Vector3d d = closest.c2 - closest.c1;
  const double core_distance = std::sqrt(closest.squared_distance);
  Eigen::Vector3d offset = d;
  // |offset|² and |offset| when offset is d itself: saves a square root on
  // the common path.
  double offset_squared = closest.squared_distance;
  double offset_norm = core_distance;
  if (interior_a && interior_b && !cores_parallel) {
    if (closest.squared_distance * lengths_squared < sin2_scaled * coordinates * coordinates) {
      offset = (d.dot(plane_normal) / sin2_scaled) * plane_normal;
      offset_squared = offset.squaredNorm();
      offset_norm = std::sqrt(offset_squared);
    }
  } else if (interior_a) {
    offset = detail::perpendicular_part(d, d_a);
    offset_squared = offset.squaredNorm();
    offset_norm = std::sqrt(offset_squared);
  } else if (interior_b) {
    offset = detail::perpendicular_part(d, d_b);
    offset_squared = offset.squaredNorm();
    offset_norm = std::sqrt(offset_squared);
  }
  Eigen::Vector3d n;
  if (offset_norm > detail::kCoincidentRelative * coordinates && offset_squared > detail::kNormalisableSquaredNorm) {
    n = offset * detail::inverse_of_root(offset_norm, offset_squared);
  } else {
    n = crossing_normal(a, b, plane_normal, cores_parallel);
  }
  const Eigen::Vector3d p_WA = closest.c1 + a.radius * n;
  const Eigen::Vector3d p_WB = closest.c2 - b.radius * n;
  return detail::make_result(core_distance - a.radius - b.radius, p_WA, p_WB, n);
}

}  // namespace clearance
