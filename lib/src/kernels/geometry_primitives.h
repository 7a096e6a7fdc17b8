#pragma once
// Small closest-point primitives shared by the kernels (internal header).
// All inline, allocation-free, noexcept.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance::detail {

/// A squared length below this (relative to the squared scale involved) is
/// treated as zero: it is at the level of double rounding of the inputs.
constexpr double kSquaredEpsilon = 1e-30;

/// Squared norms below this are too small to normalise accurately (their
/// squares approach the subnormal range); such vectors count as zero.
constexpr double kNormalisableSquaredNorm = 1e-200;

/// Directions closer than sin²θ = this are treated as parallel where their
/// cross product would give a normal: its direction is then known only to
/// about 1e-16 / sinθ radians, and below sinθ = 1e-8 the perpendicular of
/// either direction is the better answer.
constexpr double kParallelSinSquared = 1e-16;

/// Capsule–box separating-axis gaps at or below this fraction of the
/// coordinate scale count as touching (capsule_box.cpp says why; the batched
/// kernel, batch.cpp, applies the same rule).
constexpr double kCapsuleBoxTouchTolerance = 1e-13;

/// A length below this fraction of the magnitude of the coordinates that
/// produced it is rounding noise: points that close count as coincident.
constexpr double kCoincidentRelative = 1e-14;

/// Squared lengths above this are never coincident in the valid range
/// (coordinates within ±kMaxCoordinate, shapes.h): a kernel tests them
/// against kCoincidentRelative · coordinates only below it, which saves
/// finding the largest coordinate on the common path.
constexpr double kNeverCoincidentSquared =
    (kCoincidentRelative * kMaxCoordinate) * (kCoincidentRelative * kMaxCoordinate);

/// Whether a closest-point offset of squared length `offset_squared` and
/// length `offset_norm` is long enough to give a normal: above the rounding
/// of the coordinates that produced it (the largest magnitude among the
/// points, computed only when needed) and normalisable.
template <class... Points>
inline bool offset_gives_normal(double offset_norm, double offset_squared, const Points&... points) noexcept {
  if (offset_squared > kNeverCoincidentSquared) return true;
  const double coordinates = std::max({points.cwiseAbs().maxCoeff()...});
  return offset_norm > kCoincidentRelative * coordinates && offset_squared > kNormalisableSquaredNorm;
}

/// v with its component along `axis` removed (axis non-zero): exactly the
/// direction a closest-point offset must have at a segment's interior point,
/// free of the rounding left along the axis.
inline Eigen::Vector3d perpendicular_part(const Eigen::Vector3d& v, const Eigen::Vector3d& axis) noexcept {
  return v - (v.dot(axis) / axis.squaredNorm()) * axis;
}

/// v / |v| if v is long enough to normalise accurately, else `fallback`.
inline Eigen::Vector3d normalized_or(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) noexcept {
  const double squared_norm = v.squaredNorm();
  return squared_norm > kNormalisableSquaredNorm ? Eigen::Vector3d(v / std::sqrt(squared_norm)) : fallback;
}

/// 1 / root for root = sqrt(squared) (squared > kNormalisableSquaredNorm and
/// finite): the division of 1 by `squared` runs beside the square root
/// instead of after it, and one reciprocal serves every component. Within
/// 2 ulps of 1 / root.
inline double inverse_of_root(double root, double squared) noexcept { return root * (1.0 / squared); }

/// The result from values computed beforehand: stored as the last step, the
/// compiler need not reload inputs that the result might alias, and no field
/// is written twice (first NaN).
inline SignedDistanceResult make_result(double distance, const Eigen::Vector3d& p_WA, const Eigen::Vector3d& p_WB,
                                        const Eigen::Vector3d& n_AB_W) noexcept {
  SignedDistanceResult r;
  r.distance = distance;
  r.p_WA = p_WA;
  r.p_WB = p_WB;
  r.n_AB_W = n_AB_W;
  return r;
}

inline double clamp01(double t) noexcept { return std::min(1.0, std::max(0.0, t)); }

/// A fixed unit vector perpendicular to `v` (any non-zero v): the cross
/// product with the world axis least aligned with v. Deterministic, so
/// degenerate answers are reproducible.
inline Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& v) noexcept {
  const Eigen::Vector3d a = v.cwiseAbs();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  if (a.x() <= a.y() && a.x() <= a.z()) {
    axis.x() = 1.0;
  } else if (a.y() <= a.z()) {
    axis.y() = 1.0;
  } else {
    axis.z() = 1.0;
  }
  // v scaled by its largest component first: the direction is the same, and
  // a tiny v (1e-161 m, whose squares are subnormal) normalises to unit
  // length too (kernels_fuzzer found |n| = 1.0001 without it).
  const double largest = a.maxCoeff();
  if (!(largest > 0.0)) return Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d n = (v / largest).cross(axis);
  const double norm = n.norm();
  return norm > 0.0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::UnitZ();
}

/// Parameter t in [0, 1] of the point of segment p + t (q − p) closest to x
/// (Ericson 5.1.2). A zero-length segment gives t = 0.
inline double closest_parameter_on_segment(const Eigen::Vector3d& x, const Eigen::Vector3d& p,
                                           const Eigen::Vector3d& q) noexcept {
  const Eigen::Vector3d d = q - p;
  const double dd = d.squaredNorm();
  if (dd <= 0.0) return 0.0;
  return clamp01((x - p).dot(d) / dd);
}

/// Closest points c1 = p1 + s d1 and c2 = p2 + t d2 of segments p1–q1 and
/// p2–q2 (Ericson 5.1.9), robust for zero-length and parallel segments.
/// Returns |c1 − c2|².
struct SegmentSegmentClosest {
  double s;
  double t;
  Eigen::Vector3d c1;
  Eigen::Vector3d c2;
  double squared_distance;
  /// Byproducts callers reuse: d1 × d2 (zero if a segment is a point), |d1|², |d2|².
  Eigen::Vector3d d1_cross_d2;
  double d1_squared;
  double d2_squared;
};

[[gnu::always_inline]] inline SegmentSegmentClosest closest_points_segment_segment(const Eigen::Vector3d& p1,
                                                                                   const Eigen::Vector3d& q1,
                                                                                   const Eigen::Vector3d& p2,
                                                                                   const Eigen::Vector3d& q2) noexcept {
  const Eigen::Vector3d d1 = q1 - p1;
  const Eigen::Vector3d d2 = q2 - p2;
  const Eigen::Vector3d r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  double s = 0.0;
  double t = 0.0;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  // A segment shorter than 1e-15 of the other acts as its start point (the
  // answer moves by less than rounding): with a length of 1e-161 m its
  // products with the other are subnormal, and the general branch below
  // kept the other's parameter at 0 (kernels_fuzzer: a capsule-capsule
  // distance 2.4e-5 m off).
  const bool point1 = a <= kSquaredEpsilon * e;
  const bool point2 = e <= kSquaredEpsilon * a;
  if ((a <= 0.0 && e <= 0.0) || (point1 && point2)) {
    // Both points.
  } else if (a <= 0.0 || point1) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= 0.0 || point2) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      // s of the lines' closest points: ((p2 − p1) × d2) · n / |n|² with
      // n = d1 × d2. Ericson writes it (b f − c e) / (a e − b²), the same
      // by Lagrange's identity, but those products cancel to an error of
      // ε / sin²θ for nearly parallel segments; the cross products keep it to
      // ε / sinθ, the conditioning of the problem itself. A zero |n| (parallel
      // segments) leaves s = 0, and t is solved for from it.
      n = d1.cross(d2);
      const double denom = n.squaredNorm();
      if (denom > kSquaredEpsilon * a * e) s = clamp01((p2 - p1).cross(d2).dot(n) / denom);
      // t from s; if it leaves [0, 1], clamp it and recompute s.
      const double t_nom = b * s + f;
      if (t_nom < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t_nom > e) {
        t = 1.0;
        s = clamp01((b - c) / a);
      } else {
        t = t_nom / e;
      }
    }
  }
  SegmentSegmentClosest out{s, t, p1 + s * d1, p2 + t * d2, 0.0, n, a, e};
  out.squared_distance = (out.c1 - out.c2).squaredNorm();
  return out;
}

/// Closest point of the box {|x_i| <= h_i} (box frame) to x_B: a clamp.
inline Eigen::Vector3d clamp_to_box(const Eigen::Vector3d& x_B, const Eigen::Vector3d& h) noexcept {
  return x_B.cwiseMax(-h).cwiseMin(h);
}

}  // namespace clearance::detail
