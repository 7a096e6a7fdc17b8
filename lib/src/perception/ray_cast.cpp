#include "clearance/perception/ray_cast.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "clearance/kernels/signed_distance.h"

namespace clearance {
namespace {

/// Squared lengths below this are too small to normalise (their squares
/// approach the subnormal range); the kernels use the same threshold.
constexpr double kNormalisableSquaredNorm = 1e-200;

RayHit hit_at(const Ray& ray, double t, const Eigen::Vector3d& n_W) noexcept {
  RayHit h;
  h.hit = true;
  h.distance = t;
  h.p_WH = ray.at(t);
  h.n_W = n_W;
  return h;
}

/// The answer for an origin inside the shape or on its surface: distance 0,
/// the outward normal of the surface point nearest the origin (the kernel's
/// n_AB_W points from the origin's point sphere into the shape's side).
template <class S>
RayHit origin_inside(const S& shape, const Ray& ray, double max_range) noexcept {
  if (!(0.0 <= max_range)) return {};
  Sphere origin;
  origin.p_WC = round_tiny_to_zero(ray.p_WO);  // as the constructor would (shapes.h)
  const SignedDistanceResult r = signed_distance(origin, shape);
  return hit_at(ray, 0.0, -r.n_AB_W);
}

/// Ray against the ball of radius r at centre c, for an origin known to be
/// outside it (|m| > r, m = p_WO − c, |m| passed as m_norm).
///   |m + t d|² = r²  ⇔  t² + 2 b t + c = 0,  b = m · d,  c = |m|² − r².
/// The discriminant b² − c equals r² − |e|², e = m − b d the offset of the
/// ray's closest approach, which keeps its accuracy for grazing rays; the
/// nearer root is c / (−b + √(b² − c)), free of cancellation for b < 0.
RayHit cast_outside_ball(const Eigen::Vector3d& c_W, double radius, const Eigen::Vector3d& m, double m_norm,
                         const Ray& ray, double max_range) noexcept {
  const double b = m.dot(ray.d_W);
  if (!(b < 0.0)) return {};  // moving away from (or tangent at infinity to) the ball
  const Eigen::Vector3d e = m - b * ray.d_W;
  const double discriminant = radius * radius - e.squaredNorm();
  if (!(discriminant >= 0.0)) return {};
  const double c = (m_norm - radius) * (m_norm + radius);
  const double t = c / (-b + std::sqrt(discriminant));
  if (!(t <= max_range)) return {};
  RayHit h = hit_at(ray, t, -ray.d_W);
  const Eigen::Vector3d radial = h.p_WH - c_W;
  // A zero radius (a point) has no normal of its own: it faces the ray.
  if (radial.squaredNorm() > kNormalisableSquaredNorm) h.n_W = radial.normalized();
  return h;
}

RayHit cast_ball(const Eigen::Vector3d& c_W, double radius, const Ray& ray, double max_range) noexcept {
  const Eigen::Vector3d m = ray.p_WO - c_W;
  const double m_norm = m.norm();
  if (m_norm <= radius) {
    if (!(0.0 <= max_range)) return {};
    const Eigen::Vector3d n =
        m_norm * m_norm > kNormalisableSquaredNorm ? Eigen::Vector3d(m / m_norm) : Eigen::Vector3d(-ray.d_W);
    return hit_at(ray, 0.0, n);
  }
  return cast_outside_ball(c_W, radius, m, m_norm, ray, max_range);
}

}  // namespace

RayHit ray_cast(const Sphere& sphere, const Ray& ray, double max_range) noexcept {
  return cast_ball(sphere.p_WC, sphere.radius, ray, max_range);
}

RayHit ray_cast(const Capsule& capsule, const Ray& ray, double max_range) noexcept {
  const Eigen::Vector3d a = capsule.p_WQ - capsule.p_WP;
  const double length_squared = a.squaredNorm();
  if (!(length_squared > kNormalisableSquaredNorm)) return cast_ball(capsule.p_WP, capsule.radius, ray, max_range);
  const double r = capsule.radius;
  const Eigen::Vector3d m = ray.p_WO - capsule.p_WP;
  // Inside: the origin within r of the core (Ericson 5.1.2's clamp).
  const double s_origin = std::min(1.0, std::max(0.0, m.dot(a) / length_squared));
  if ((m - s_origin * a).squaredNorm() <= r * r) return origin_inside(capsule, ray, max_range);

  // The infinite cylinder, in the plane perpendicular to the unit axis u:
  //   |m⊥ + t d⊥|² = r²  ⇔  A t² + 2 B t + C = 0,
  //   A = |d⊥|², B = m⊥ · d⊥, C = |m⊥|² − r²,
  // with B² − A C = A (r² − |e|²), e = m⊥ − (B / A) d⊥ the closest approach.
  const double length = std::sqrt(length_squared);
  const Eigen::Vector3d u = a / length;
  const double m_axial = m.dot(u);
  const double d_axial = ray.d_W.dot(u);
  const Eigen::Vector3d m_perp = m - m_axial * u;
  const Eigen::Vector3d d_perp = ray.d_W - d_axial * u;
  const double m_perp_norm = m_perp.norm();
  const double C = (m_perp_norm - r) * (m_perp_norm + r);
  // Inside the infinite cylinder but outside the capsule: beyond an end of
  // the core, where only that end's sphere can be met first.
  if (C <= 0.0) {
    // Beside the core to rounding: on the cylinder's surface.
    if (m_axial >= 0.0 && m_axial <= length) return origin_inside(capsule, ray, max_range);
    return m_axial < 0.0 ? cast_ball(capsule.p_WP, r, ray, max_range) : cast_ball(capsule.p_WQ, r, ray, max_range);
  }
  const double A = d_perp.squaredNorm();
  const double B = m_perp.dot(d_perp);
  // Outside the cylinder and not approaching its axis: no entry, and the
  // capsule lies inside the cylinder.
  if (!(B < 0.0) || !(A > kNormalisableSquaredNorm)) return {};
  const Eigen::Vector3d e = m_perp - (B / A) * d_perp;
  const double gap = r * r - e.squaredNorm();
  if (!(gap >= 0.0)) return {};
  const double t = C / (-B + std::sqrt(A * gap));
  const double s = m_axial + t * d_axial;
  if (s < 0.0) return cast_ball(capsule.p_WP, r, ray, max_range);
  if (s > length) return cast_ball(capsule.p_WQ, r, ray, max_range);
  if (!(t <= max_range)) return {};
  RayHit h = hit_at(ray, t, -ray.d_W);
  const Eigen::Vector3d radial = m_perp + t * d_perp;
  if (radial.squaredNorm() > kNormalisableSquaredNorm) h.n_W = radial.normalized();
  return h;
}

RayHit ray_cast(const Box& box, const Ray& ray, double max_range) noexcept {
  const Eigen::Matrix3d& R_WB = box.X_WB.linear();
  const Eigen::Vector3d& half = box.half_extents;
  const Eigen::Vector3d o_B = R_WB.transpose() * (ray.p_WO - box.X_WB.translation());
  const Eigen::Vector3d d_B = R_WB.transpose() * ray.d_W;
  if ((o_B.cwiseAbs().array() <= half.array()).all()) return origin_inside(box, ray, max_range);

  // Slabs (Ericson 5.3.3): the ray is inside slab i for t in [near_i, far_i];
  // it is inside the box from the last entry to the first exit.
  double entry = -std::numeric_limits<double>::infinity();
  double exit = max_range;
  Eigen::Vector3d near;
  for (int i = 0; i < 3; ++i) {
    if (d_B[i] == 0.0) {
      // Parallel to the slab: inside it for every t, or never.
      if (std::abs(o_B[i]) > half[i]) return {};
      near[i] = -std::numeric_limits<double>::infinity();
      continue;
    }
    const double t_low = (-half[i] - o_B[i]) / d_B[i];
    const double t_high = (half[i] - o_B[i]) / d_B[i];
    near[i] = std::min(t_low, t_high);
    entry = std::max(entry, near[i]);
    exit = std::min(exit, std::max(t_low, t_high));
  }
  // The origin lies outside some slab, so a hit has entry >= 0; exit < entry
  // is a miss, and exit < 0 (behind the origin) gives entry > exit as well.
  if (!(entry <= exit) || !(entry >= 0.0)) return {};
  // Normal: the faces whose slabs the ray enters last, against the ray.
  Eigen::Vector3d n_B = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (near[i] == entry) n_B[i] = d_B[i] > 0.0 ? -1.0 : 1.0;
  }
  return hit_at(ray, entry, R_WB * n_B.normalized());
}

RayHit ray_cast(const Halfspace& halfspace, const Ray& ray, double max_range) noexcept {
  const double height = halfspace.n_W.dot(ray.p_WO) - halfspace.offset;
  if (height <= 0.0) {
    if (!(0.0 <= max_range)) return {};
    return hit_at(ray, 0.0, halfspace.n_W);
  }
  const double rate = halfspace.n_W.dot(ray.d_W);
  if (!(rate < 0.0)) return {};
  const double t = height / -rate;
  if (!(t <= max_range)) return {};
  return hit_at(ray, t, halfspace.n_W);
}

RayHit ray_cast(const Shape& shape, const Ray& ray, double max_range) noexcept {
  return std::visit([&](const auto& s) { return ray_cast(s, ray, max_range); }, shape);
}

RayHit ray_cast_first(const Shape* shapes, std::size_t count, const Ray& ray, double max_range,
                      std::size_t* shape_index) noexcept {
  RayHit best;
  std::size_t best_index = 0;
  double bound = max_range;
  for (std::size_t i = 0; i < count; ++i) {
    const RayHit h = ray_cast(shapes[i], ray, bound);
    if (h.hit && (!best.hit || h.distance < best.distance)) {
      best = h;
      best_index = i;
      bound = h.distance;
    }
  }
  if (best.hit && shape_index != nullptr) *shape_index = best_index;
  return best;
}

}  // namespace clearance
