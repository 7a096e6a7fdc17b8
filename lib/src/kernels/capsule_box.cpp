// Capsule–box signed distance; the algorithm and its degenerate
// configurations are documented in capsule_box.h.
#include "clearance/kernels/capsule_box.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/geometry_primitives.h"

namespace clearance {
namespace {

using Eigen::Vector3d;

// A separating-axis gap at or below this fraction of the coordinate scale is
// treated as touching (the frame change alone costs a few ulps of the scale,
// and below ~500 ulps the closest-point direction is noise): the distance
// error this makes is at most the gap itself, within the 1e-12 target.
constexpr double kTouchTolerance = 1e-13;

// The normal's correction at an interior closest core point is accepted up
// to this times the scale: a few tens of ulps, what rounding of t* produces.
constexpr double kRoundingChange = 1e-13;

// ... and to this fraction of the gap: the legitimate tilt is ulp/gap, small
// unless the gap itself is within a few ulps.
constexpr double kMaxRelativeChange = 1e-2;

// |d_k| <= this · |d|: the segment is parallel to face k and its whole
// clipped length touches; the witness chosen then is off the true support
// point by at most this · |d|.
constexpr double kParallelTolerance = 1e-13;

// |e_i × d|² <= this · |d|²: d is parallel to box axis i (angle < 1e-15 rad)
// and the cross axis is skipped; the face axes then bound the depth, too large
// by at most angle · |d|.
constexpr double kCrossAxisSquaredTolerance = detail::kSquaredEpsilon;

// Shrinks [t0, t1] to the parameters t of p + t·d with |p + t·d| <= h (one
// slab of the Liang–Barsky clip). Leaves t0 > t1 when the range is empty.
void clip_to_slab(double p, double d, double h, double& t0, double& t1) noexcept {
  if (d == 0.0) {
    if (std::abs(p) > h) {
      t0 = 1.0;
      t1 = 0.0;
    }
    return;
  }
  double ta = (-h - p) / d;
  double tb = (h - p) / d;
  if (ta > tb) std::swap(ta, tb);
  t0 = std::max(t0, ta);
  t1 = std::min(t1, tb);
}

// The answer in the box frame, moved to the world frame at the end.
struct BoxFrameResult {
  double distance;
  Vector3d p_BA;
  Vector3d p_BB;
  Vector3d n_AB_B;
};

// The core P–Q (box frame) is separated from the box {|x| <= h}. Along the
// segment x(t) = p + t·d, g(t) = |x(t) − clamp(x(t))|² (Ericson 5.1.3) is
// convex and C¹, and g'(t)/2 = Σ_k d_k·(x_k − clamp_k(x_k)) is continuous,
// non-decreasing and linear between the at most 6 parameters where a
// coordinate crosses ±h_k. Its root in [0, 1] (or the end where it keeps
// one sign) is found exactly: locate the piece by the sign of g' at the
// sorted crossings, then solve the linear equation on it. The closest points
// are s = x(t*) and b = clamp(s), so b − s lies in the box's normal cone at
// b by construction. Unlike segment–edge closest points this stays accurate
// for a core nearly parallel to an edge (flat g, but g(t*) well computed).
BoxFrameResult separated_core(const Vector3d& p, const Vector3d& q, const Vector3d& h, double radius,
                              double max_change, const Vector3d& fallback_n_AB_B) noexcept {
  const Vector3d d = q - p;
  auto half_slope = [&](double t) noexcept {
    const Vector3d x = p + t * d;
    return (x - detail::clamp_to_box(x, h)).dot(d);
  };
  double t_star = 0.0;
  if (half_slope(0.0) < 0.0) {
    if (half_slope(1.0) <= 0.0) {
      t_star = 1.0;
    } else {
      // Sorted crossings strictly inside (0, 1), bracketed by 0 and 1.
      double cut[8];
      int count = 0;
      cut[count++] = 0.0;
      for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) continue;
        for (const double bound : {-h[k], h[k]}) {
          const double t = (bound - p[k]) / d[k];
          if (!(t > 0.0 && t < 1.0)) continue;
          int m = count++;
          for (; m > 1 && cut[m - 1] > t; --m) cut[m] = cut[m - 1];
          cut[m] = t;
        }
      }
      cut[count++] = 1.0;
      // First piece [cut[m], cut[m + 1]] whose right end has g' >= 0; g'(0) < 0.
      int m = 0;
      while (m + 2 < count && half_slope(cut[m + 1]) < 0.0) ++m;
      const double t_lo = cut[m];
      const double t_hi = cut[m + 1];
      // On the piece each coordinate is clamped to a fixed bound c_k or free:
      // g'/2 = Σ_clamped d_k (p_k + t d_k − c_k), zero at t below.
      const Vector3d x_mid = p + (0.5 * (t_lo + t_hi)) * d;
      double numerator = 0.0;
      double denominator = 0.0;
      for (int k = 0; k < 3; ++k) {
        if (x_mid[k] > h[k]) {
          numerator += d[k] * (h[k] - p[k]);
          denominator += d[k] * d[k];
        } else if (x_mid[k] < -h[k]) {
          numerator += d[k] * (-h[k] - p[k]);
          denominator += d[k] * d[k];
        }
      }
      t_star = denominator > 0.0 ? std::clamp(numerator / denominator, t_lo, t_hi) : 0.5 * (t_lo + t_hi);
    }
  }
  const Vector3d s = t_star == 1.0 ? q : Vector3d(p + t_star * d);
  const Vector3d b = detail::clamp_to_box(s, h);
  // e = b − s is exactly zero in the unclamped coordinates, so its direction
  // already lies in the box's normal cone at b. At an interior core point
  // the normal must also be perpendicular to d; rounding of t* (~ulp) tilts
  // e by ~ulp/|e|, a large angle when the core nearly touches, so d's part in
  // the clamped coordinates is projected out: the normal then meets both
  // optimality conditions and p_WA = s + r·n stays on the capsule. Skipped
  // when a coordinate sits exactly on its bound with d_k != 0 (that face's
  // multiplier balances e·d; e is right as is) or when the change exceeds
  // rounding (no interior optimum at this point).
  const Vector3d e = b - s;
  Vector3d direction = e;
  if (t_star > 0.0 && t_star < 1.0) {
    Vector3d w = d;
    bool on_bound = false;
    for (int k = 0; k < 3; ++k) {
      if (e[k] != 0.0) continue;
      w[k] = 0.0;
      on_bound = on_bound || (d[k] != 0.0 && std::abs(s[k]) == h[k]);
    }
    const double ww = w.squaredNorm();
    if (!on_bound && ww > 0.0) {
      // Kept only while it is a rounding-sized tilt that leaves every
      // component's sign (so the normal cone at b): a core nearly parallel
      // to the feature makes w tiny and the correction meaningless.
      const Vector3d change = (e.dot(w) / ww) * w;
      const Vector3d projected = e - change;
      const double limit = std::min(max_change, kMaxRelativeChange * e.norm());
      if (change.squaredNorm() <= limit * limit && (projected.array() * e.array() >= 0.0).all()) {
        direction = projected;
      }
    }
  }
  const double length = direction.norm();
  // Only an underflowing gap reaches zero here (the axis test left a gap
  // above the touch tolerance); its separating axis then gives the normal.
  const Vector3d n = length > 0.0 ? Vector3d(direction / length) : fallback_n_AB_B;
  const double core_distance = length > 0.0 ? e.dot(n) : 0.0;
  return {core_distance - radius, s + radius * n, b, n};
}

}  // namespace

SignedDistanceResult signed_distance(const Capsule& a, const Box& b) noexcept {
  const Eigen::Matrix3d& R_WB = b.X_WB.linear();
  const Vector3d& p_WBo = b.X_WB.translation();
  const Vector3d p = R_WB.transpose() * (a.p_WP - p_WBo);
  const Vector3d q = R_WB.transpose() * (a.p_WQ - p_WBo);
  const Vector3d& h = b.half_extents;
  const double r = a.radius;
  const Vector3d d = q - p;

  const double scale =
      std::max({p.cwiseAbs().maxCoeff(), q.cwiseAbs().maxCoeff(), h.maxCoeff(), p_WBo.cwiseAbs().maxCoeff()});
  const double touch = kTouchTolerance * scale;

  // Separating axes of segment and box (Ericson 4.4.2, 5.2.1). For an
  // axis u, lo = h_B(u) − min_core(u·x) is how far B must move along −u, and
  // hi = h_B(u) + max_core(u·x) how far along +u, to clear the core. The
  // Minkowski difference box ⊕ (−core) is a zonotope whose facet normals all
  // lie among the 3 face axes and the 3 axes e_i × d, so when no axis
  // separates, min over these axes of min(lo, hi) is the core's depth.
  double lo[6] = {};
  double hi[6] = {};
  double norm_sq[6] = {1.0, 1.0, 1.0, 0.0, 0.0, 0.0};
  Vector3d axis[6] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ(),
                      Vector3d::Zero(),  Vector3d::Zero(),  Vector3d::Zero()};
  int separating = -1;
  bool separating_lo = false;
  for (int k = 0; k < 3; ++k) {
    lo[k] = h[k] - std::min(p[k], q[k]);
    hi[k] = h[k] + std::max(p[k], q[k]);
    if (separating < 0 && std::min(lo[k], hi[k]) < -touch) {
      separating = k;
      separating_lo = lo[k] < hi[k];
    }
  }
  if (separating < 0) {
    // e_i × d from components (no cancellation): e_x × d = (0, −d_z, d_y),
    // e_y × d = (d_z, 0, −d_x), e_z × d = (−d_y, d_x, 0). The gaps are not yet
    // normalised: the test lo < −touch·|u| is done squared.
    const double dd = d.squaredNorm();
    axis[3] = Vector3d(0.0, -d.z(), d.y());
    axis[4] = Vector3d(d.z(), 0.0, -d.x());
    axis[5] = Vector3d(-d.y(), d.x(), 0.0);
    for (int k = 3; k < 6; ++k) {
      norm_sq[k] = axis[k].squaredNorm();
      if (norm_sq[k] <= kCrossAxisSquaredTolerance * dd) {
        norm_sq[k] = 0.0;  // skipped
        continue;
      }
      const Vector3d& u = axis[k];
      const double support = h.dot(u.cwiseAbs());
      const double pu = p.dot(u);
      const double qu = q.dot(u);
      lo[k] = support - std::min(pu, qu);
      hi[k] = support + std::max(pu, qu);
      const double gap = std::min(lo[k], hi[k]);
      if (gap < 0.0 && gap * gap > touch * touch * norm_sq[k]) {
        separating = k;
        separating_lo = lo[k] < hi[k];
        break;
      }
    }
  }

  BoxFrameResult out;
  if (separating >= 0) {
    // Moving B along −u clears it when `lo` is the smaller side: then the box
    // lies on the −u side of the core and n_AB = −u.
    const Vector3d u = axis[separating] / std::sqrt(norm_sq[separating]);
    out = separated_core(p, q, h, r, kRoundingChange * scale, separating_lo ? Vector3d(-u) : u);
  } else {
    // Core touches or crosses the box. Ties: lowest axis index first (faces
    // x, y, z, then e_x × d, e_y × d, e_z × d), lo before hi. A cross axis
    // must beat the best face by the touch tolerance: one that is a face
    // axis up to rounding (d in a coordinate plane) has no edge contact.
    int best = 0;
    double best_overlap = lo[0];
    bool best_lo = true;
    for (int k = 0; k < 6; ++k) {
      if (norm_sq[k] == 0.0) continue;
      const double inv = k < 3 ? 1.0 : 1.0 / std::sqrt(norm_sq[k]);
      const double o_lo = lo[k] * inv;
      const double o_hi = hi[k] * inv;
      const double margin = k >= 3 && best < 3 ? touch : 0.0;
      if (o_lo + margin < best_overlap) {
        best = k;
        best_overlap = o_lo;
        best_lo = true;
      }
      if (o_hi + (best == k ? 0.0 : margin) < best_overlap) {
        best = k;
        best_overlap = o_hi;
        best_lo = false;
      }
    }
    const double depth = r + best_overlap;
    const double sign = best_lo ? -1.0 : 1.0;
    const Vector3d n = sign * axis[best] / (best < 3 ? 1.0 : std::sqrt(norm_sq[best]));
    // Deepest points: a core point s of the core's support set along n with
    // s − overlap·n on the box's support set along −n (it exists: the
    // closest boundary point of the zonotope lies on the minimising facet).
    Vector3d box_point;
    if (best < 3) {
      // Box support set along −n: the face x_k = −sign·h_k.
      const int k = best;
      const int j = (k + 1) % 3;
      const int l = (k + 2) % 3;
      // Core points over the face (its bounds widened by the touch tolerance,
      // so a core lying in a bounding plane up to rounding counts as over
      // it): t in [t0, t1]. Not parallel to the face: the support point along
      // n is the core's endpoint on n's side, moved into [t0, t1] when
      // rounding or a near-tie with an edge axis left it just off the face.
      // Parallel: the whole core is support; the middle of [t0, t1] is taken.
      // Touching at a corner or edge makes the range a point, and rounding
      // can leave t0 just above t1: the middle of the two, kept in [0, 1].
      double t0 = 0.0;
      double t1 = 1.0;
      clip_to_slab(p[j], d[j], h[j] + touch, t0, t1);
      clip_to_slab(p[l], d[l], h[l] + touch, t0, t1);
      double t = sign * d[k] > 0.0 ? 1.0 : 0.0;
      if (std::abs(d[k]) <= kParallelTolerance * std::sqrt(d.squaredNorm())) {
        t = 0.5 * (std::min(t0, 1.0) + std::max(t1, 0.0));
      } else if (t0 <= t1) {
        t = std::clamp(t, t0, t1);
      }
      box_point = t == 1.0 ? q : Vector3d(p + t * d);
      box_point[k] = -sign * h[k];
      box_point[j] = std::clamp(box_point[j], -h[j], h[j]);
      box_point[l] = std::clamp(box_point[l], -h[l], h[l]);
    } else {
      // Core perpendicular to n, all of it support; box support set along
      // −n: the edge parallel to e_i at x_j = −sgn(n_j)·h_j, x_l likewise.
      // The core shifted by −overlap·n crosses that edge: t solves
      // (p + t·d − overlap·n)_jl = edge_jl, by least squares in (j, l)
      // (better conditioned than general segment–segment closest points
      // when the core is nearly parallel to the edge).
      const int i = best - 3;
      const int j = (i + 1) % 3;
      const int l = (i + 2) % 3;
      const double c_j = n[j] > 0.0 ? -h[j] : h[j];
      const double c_l = n[l] > 0.0 ? -h[l] : h[l];
      const double a_j = p[j] - best_overlap * n[j] - c_j;
      const double a_l = p[l] - best_overlap * n[l] - c_l;
      const double ww = d[j] * d[j] + d[l] * d[l];  // > 0: d is not along e_i
      const double t = detail::clamp01(-(a_j * d[j] + a_l * d[l]) / ww);
      box_point[i] = std::clamp(p[i] + t * d[i], -h[i], h[i]);
      box_point[j] = c_j;
      box_point[l] = c_l;
    }
    out = {-depth, box_point + depth * n, box_point, n};
  }

  SignedDistanceResult result;
  result.distance = out.distance;
  result.p_WA = R_WB * out.p_BA + p_WBo;
  result.p_WB = R_WB * out.p_BB + p_WBo;
  result.n_AB_W = R_WB * out.n_AB_B;
  return result;
}

}  // namespace clearance
