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
// rounding (the frame change alone costs a few ulps of the scale), so the core
// is treated as touching: the error this makes is at most the gap itself.
constexpr double kTouchTolerance = 1e-14;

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

// The core P–Q (box frame) is separated from the box {|x| <= h}: the exact
// segment–box distance is the least of the two endpoint clamps (Ericson 5.1.3)
// and the segment against the box edges (Ericson 5.1.9). If the closest box
// point b lies on an edge between faces with outward normals n_i, n_j, the
// closest core point s has s − b in the normal cone at b, whose members have
// non-negative components along n_i and n_j; so some core point lies on or in
// front of both face planes, and an edge failing that test can be skipped.
// If it lies inside a face, f(t) = dist(seg(t), box) (convex) is constant
// near its minimiser, so the minimum is also reached at an endpoint or where
// the closest point meets an edge: endpoint clamps and edges cover all cases.
BoxFrameResult separated_core(const Vector3d& p, const Vector3d& q, const Vector3d& h, double radius,
                              const Vector3d& fallback_n_AB_B) noexcept {
  Vector3d s = p;
  Vector3d b = detail::clamp_to_box(p, h);
  double best = (p - b).squaredNorm();
  {
    const Vector3d b_q = detail::clamp_to_box(q, h);
    const double sq = (q - b_q).squaredNorm();
    if (sq < best) {
      best = sq;
      s = q;
      b = b_q;
    }
  }
  if (p != q) {
    // front[k][0]: some core point has x_k <= -h_k; front[k][1]: x_k >= h_k.
    bool front[3][2];
    for (int k = 0; k < 3; ++k) {
      front[k][0] = std::min(p[k], q[k]) <= -h[k];
      front[k][1] = std::max(p[k], q[k]) >= h[k];
    }
    for (int i = 0; i < 3; ++i) {  // edges parallel to axis i
      const int j = (i + 1) % 3;
      const int l = (i + 2) % 3;
      for (int sj = 0; sj < 2; ++sj) {
        if (!front[j][sj]) continue;
        for (int sl = 0; sl < 2; ++sl) {
          if (!front[l][sl]) continue;
          Vector3d e0;
          e0[i] = -h[i];
          e0[j] = sj ? h[j] : -h[j];
          e0[l] = sl ? h[l] : -h[l];
          Vector3d e1 = e0;
          e1[i] = h[i];
          const detail::SegmentSegmentClosest c = detail::closest_points_segment_segment(p, q, e0, e1);
          if (c.squared_distance < best) {
            best = c.squared_distance;
            s = c.c1;
            b = c.c2;
          }
        }
      }
    }
  }
  const double core_distance = std::sqrt(best);
  // Only an underflowing gap reaches zero here (the axis test left a gap
  // above the touch tolerance); its separating axis then gives the normal.
  const Vector3d n = core_distance > 0.0 ? Vector3d((b - s) / core_distance) : fallback_n_AB_B;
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

  // Separating axes of segment and box (Ericson 5.2.1 / 4.4.2 style). For an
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
    out = separated_core(p, q, h, r, separating_lo ? Vector3d(-u) : u);
  } else {
    // Core touches or crosses the box. Ties: lowest axis index first (faces
    // x, y, z, then e_x × d, e_y × d, e_z × d), lo before hi.
    int best = 0;
    double best_overlap = lo[0];
    bool best_lo = true;
    for (int k = 0; k < 6; ++k) {
      if (norm_sq[k] == 0.0) continue;
      const double inv = k < 3 ? 1.0 : 1.0 / std::sqrt(norm_sq[k]);
      const double o_lo = lo[k] * inv;
      const double o_hi = hi[k] * inv;
      if (o_lo < best_overlap) {
        best = k;
        best_overlap = o_lo;
        best_lo = true;
      }
      if (o_hi < best_overlap) {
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
      double t = sign * d[k] > 0.0 ? 1.0 : 0.0;
      if (std::abs(d[k]) <= kParallelTolerance * std::sqrt(d.squaredNorm())) {
        // Core parallel to the face: all of it is support; take the middle of
        // the part over the face.
        double t0 = 0.0;
        double t1 = 1.0;
        clip_to_slab(p[j], d[j], h[j], t0, t1);
        clip_to_slab(p[l], d[l], h[l], t0, t1);
        if (t0 <= t1) t = 0.5 * (t0 + t1);
      }
      box_point = t == 1.0 ? q : Vector3d(p + t * d);
      box_point[k] = -sign * h[k];
      box_point[j] = std::clamp(box_point[j], -h[j], h[j]);
      box_point[l] = std::clamp(box_point[l], -h[l], h[l]);
    } else {
      // Core perpendicular to n, all of it support; box support set along
      // −n: the edge parallel to e_i with x_j = −sgn(n_j)·h_j. The shifted
      // core crosses that edge at one point, the pair's closest points.
      const int i = best - 3;
      const int j = (i + 1) % 3;
      const int l = (i + 2) % 3;
      Vector3d e0;
      e0[i] = -h[i];
      e0[j] = n[j] > 0.0 ? -h[j] : h[j];
      e0[l] = n[l] > 0.0 ? -h[l] : h[l];
      Vector3d e1 = e0;
      e1[i] = h[i];
      box_point = detail::closest_points_segment_segment(p, q, e0, e1).c2;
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
