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

// Any cores, zero-length and parallel ones included (Ericson 5.1.9 as
// closest_points_segment_segment runs it).
SignedDistanceResult any_cores(const Capsule& a, const Capsule& b) noexcept {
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

// See signed_distance: offsets longer than this (1e-4 m)² keep their own
// direction.
constexpr double kUncorrectedSquared = 1e-8;

}  // namespace

SignedDistanceResult signed_distance(const Capsule& a, const Capsule& b) noexcept {
  const Eigen::Vector3d d_a = a.p_WQ - a.p_WP;
  const Eigen::Vector3d d_b = b.p_WQ - b.p_WP;
  const double length_a = d_a.squaredNorm();
  const double length_b = d_b.squaredNorm();
  const Eigen::Vector3d plane_normal = d_a.cross(d_b);
  const double sin2_scaled = plane_normal.squaredNorm();
  const double lengths_squared = length_a * length_b;
  // Cores of comparable length that are not parallel (the common case) take
  // the path below; the rest, any_cores.
  if (!(sin2_scaled > detail::kParallelSinSquared * lengths_squared && sin2_scaled > detail::kNormalisableSquaredNorm &&
        length_a > detail::kSquaredEpsilon * length_b && length_b > detail::kSquaredEpsilon * length_a)) {
    return any_cores(a, b);
  }
  // Ericson 5.1.9's general case, with s of the lines' closest points from
  // cross products as closest_points_segment_segment computes it (its
  // comment says why), and one reciprocal of |d_a × d_b|² that also serves
  // the projection onto the common normal below.
  const Eigen::Vector3d r = a.p_WP - b.p_WP;
  const double f = d_b.dot(r);
  const double c = d_a.dot(r);
  const double b_dot = d_a.dot(d_b);
  // The three reciprocals start together, off the chain of dependent steps
  // (the kernel is latency-bound).
  const double inv_sin2_scaled = 1.0 / sin2_scaled;
  const double inv_length_a = 1.0 / length_a;
  const double inv_length_b = 1.0 / length_b;
  double s = detail::clamp01((b.p_WP - a.p_WP).cross(d_b).dot(plane_normal) * inv_sin2_scaled);
  const double t_nom = b_dot * s + f;
  double t;
  if (t_nom < 0.0) {
    t = 0.0;
    s = detail::clamp01(-c * inv_length_a);
  } else if (t_nom > length_b) {
    t = 1.0;
    s = detail::clamp01((b_dot - c) * inv_length_a);
  } else {
    t = t_nom * inv_length_b;
  }
  const Eigen::Vector3d c_a = a.p_WP + s * d_a;
  const Eigen::Vector3d c_b = b.p_WP + t * d_b;
  const Eigen::Vector3d d = c_b - c_a;
  // Longer than 1e-4 m, d's direction is off by at most ε · 2e5 / 1e-4 = 2e-7
  // rad in the valid range (shapes.h), which sinks the witnesses by under
  // 2e-14 of a radius: d is the offset. Shorter, as in any_cores: the offset
  // is made perpendicular to each core at an interior point, so that the
  // witnesses stay on the surfaces; with both interior, the better of the
  // common normal (known to ε / sinθ) and d's own direction
  // (ε · coordinates / |d|).
  Eigen::Vector3d offset = d;
  double offset_squared = d.squaredNorm();
  if (offset_squared <= kUncorrectedSquared) {
    const bool interior_a = s > 0.0 && s < 1.0;
    const bool interior_b = t > 0.0 && t < 1.0;
    if (interior_a && interior_b) {
      const double coordinates = std::max({a.p_WP.cwiseAbs().maxCoeff(), a.p_WQ.cwiseAbs().maxCoeff(),
                                           b.p_WP.cwiseAbs().maxCoeff(), b.p_WQ.cwiseAbs().maxCoeff()});
      if (offset_squared * lengths_squared < sin2_scaled * coordinates * coordinates) {
        offset = (d.dot(plane_normal) * inv_sin2_scaled) * plane_normal;
      }
    } else if (interior_a) {
      offset = d - (d.dot(d_a) * inv_length_a) * d_a;
    } else if (interior_b) {
      offset = d - (d.dot(d_b) * inv_length_b) * d_b;
    }
    offset_squared = offset.squaredNorm();
  }
  // |offset| is the distance between the cores (what was dropped is
  // rounding): one square root.
  const double offset_norm = std::sqrt(offset_squared);
  Eigen::Vector3d n;
  if (detail::offset_gives_normal(offset_norm, offset_squared, a.p_WP, a.p_WQ, b.p_WP, b.p_WQ)) {
    n = offset * detail::inverse_of_root(offset_norm, offset_squared);
  } else {
    n = crossing_normal(a, b, plane_normal, false);
  }
  const Eigen::Vector3d p_WA = c_a + a.radius * n;
  const Eigen::Vector3d p_WB = c_b - b.radius * n;
  return detail::make_result(offset_norm - a.radius - b.radius, p_WA, p_WB, n);
}

}  // namespace clearance
