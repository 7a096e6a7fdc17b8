// Box–box signed distance: separating axes, then pruned closest features
// (Ericson, Real-Time Collision Detection, 4.4.1 and 5.1.9); see box_box.h
// for the contract and the degenerate configurations.
#include "clearance/kernels/box_box.h"

#include <cmath>
#include <limits>

#include "kernels/geometry_primitives.h"

namespace clearance {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// An edge cross axis e_i × c_j is skipped only when its squared length is
// this small: the division by its length is then unsafe. Its components are
// entries of R, so any larger length is accurate (no cancellation), and a
// skipped axis is parallel to within 1e-100 rad, where the face axes give the
// depth to within 1e-100 · extent.
constexpr double kMinEdgeAxisSquaredNorm = 1e-200;

// Boxes whose best separation is within this fraction of the scene scale are
// handled as touching (separating-axis answer): below it the closest-point
// direction is rounding noise. The distance is then off by at most ~2x this.
constexpr double kContactTolerance = 1e-13;

// An edge cross axis must beat the best face axis by this fraction of the
// scale to win: a face-edge tie (an edge of B lying flat on a face of A) is
// then answered by the face, whose witness clipping handles the tie.
constexpr double kAxisTieTolerance = 1e-13;

// A box axis within this cosine of perpendicular to the contact normal makes
// the support set extend along it (edge or face, not a vertex). Rotations
// composed in double are off by ~1e-16, so aligned boxes stay aligned.
constexpr double kSupportTie = 1e-13;

// A clipped contact polygon with twice-area below this fraction of its
// squared bounding size is a segment or a point: its bounding-box centre is
// used instead of the area centroid.
constexpr double kDegenerateArea = 1e-10;

enum class AxisKind { kFaceA, kFaceB, kEdge };

struct BestAxis {
  double overlap = std::numeric_limits<double>::infinity();
  AxisKind kind = AxisKind::kFaceA;
  int i = 0;
  int j = 0;
  Vector3d n_A = Vector3d::UnitX();  // unit, from A to B, in A's frame
};

inline int next(int k) { return k == 2 ? 0 : k + 1; }
inline int prev(int k) { return k == 0 ? 2 : k - 1; }
inline double sign_of(double x) { return x < 0.0 ? -1.0 : 1.0; }

// Clips the segment p + s d, s in [0, 1], to the rectangle [lo, hi]
// (Liang–Barsky) and returns the midpoint of what is left. An empty clip
// (only by rounding: the features touch) gives the clamp of the middle of the
// crossing interval.
Vector2d clip_segment_midpoint(const Vector2d& p, const Vector2d& d, const Vector2d& lo,
                               const Vector2d& hi) noexcept {
  double s0 = 0.0;
  double s1 = 1.0;
  for (int k = 0; k < 2; ++k) {
    if (d[k] != 0.0) {
      double a = (lo[k] - p[k]) / d[k];
      double b = (hi[k] - p[k]) / d[k];
      if (a > b) std::swap(a, b);
      s0 = std::max(s0, a);
      s1 = std::min(s1, b);
    }
  }
  const double s = detail::clamp01(0.5 * (s0 + s1));
  return (p + s * d).cwiseMax(lo).cwiseMin(hi);
}

// Sutherland–Hodgman clip of a convex quad against the rectangle [lo, hi]
// (fixed arrays: each of the 4 half-planes adds at most one vertex), then the
// area centroid of the result, or its bounding-box centre when it is a
// segment or a point. Returns false if nothing is left (rounding only).
bool clip_quad_centroid(const Vector2d (&quad)[4], const Vector2d& lo, const Vector2d& hi,
                        Vector2d* centroid) noexcept {
  Vector2d buffer_a[8];
  Vector2d buffer_b[8];
  Vector2d* in = buffer_a;
  Vector2d* out = buffer_b;
  int count = 4;
  for (int k = 0; k < 4; ++k) in[k] = quad[k];
  for (int plane = 0; plane < 4 && count > 0; ++plane) {
    const int axis = plane / 2;
    const bool upper = (plane % 2) == 1;
    const double bound = upper ? hi[axis] : lo[axis];
    // inside(x) <=> x[axis] <= bound (upper) or >= bound (lower).
    auto depth = [&](const Vector2d& x) { return upper ? bound - x[axis] : x[axis] - bound; };
    int out_count = 0;
    for (int k = 0; k < count; ++k) {
      const Vector2d& p = in[k];
      const Vector2d& q = in[(k + 1) % count];
      const double dp = depth(p);
      const double dq = depth(q);
      if (dp >= 0.0) out[out_count++] = p;
      if ((dp >= 0.0) != (dq >= 0.0)) {
        const double s = dp / (dp - dq);
        Vector2d x = p + s * (q - p);
        x[axis] = bound;
        out[out_count++] = x;
      }
    }
    count = out_count;
    std::swap(in, out);
  }
  if (count == 0) return false;
  Vector2d box_lo = in[0];
  Vector2d box_hi = in[0];
  double area2 = 0.0;
  Vector2d moment = Vector2d::Zero();
  for (int k = 0; k < count; ++k) {
    const Vector2d& p = in[k];
    const Vector2d& q = in[(k + 1) % count];
    box_lo = box_lo.cwiseMin(p);
    box_hi = box_hi.cwiseMax(p);
    const double cross = p.x() * q.y() - q.x() * p.y();
    area2 += cross;
    moment += cross * (p + q);
  }
  const double size = (box_hi - box_lo).sum();
  if (std::abs(area2) > kDegenerateArea * size * size) {
    *centroid = moment / (3.0 * area2);
  } else {
    *centroid = 0.5 * (box_lo + box_hi);
  }
  return true;
}

// Contact point, in the reference box's frame, on the reference face with
// outward normal m = sign · e_axis, once the incident box (centre p_ri and
// rotation R_ri in the reference frame, half extents h_inc) has been moved
// along m until the two touch. The incident support set along −m is a
// vertex, an edge or a face; its projection onto the face plane is clipped
// to the face rectangle and the centre of the overlap is taken.
Vector3d face_contact(const Vector3d& h_ref, int axis, double sign, const Matrix3d& R_ri,
                      const Vector3d& p_ri, const Vector3d& h_inc) noexcept {
  const int u = next(axis);
  const int v = prev(axis);
  Vector3d centre = p_ri;
  Vector2d free_dirs[2];
  int free_count = 0;
  for (int k = 0; k < 3; ++k) {
    if (h_inc[k] == 0.0) continue;
    const double g = -sign * R_ri(axis, k);  // incident axis k along −m
    const Vector3d offset = R_ri.col(k) * h_inc[k];
    if (std::abs(g) <= kSupportTie && free_count < 2) {
      free_dirs[free_count++] = Vector2d(offset[u], offset[v]);
    } else {
      centre += g > 0.0 ? offset : Vector3d(-offset);
    }
  }
  const Vector2d c(centre[u], centre[v]);
  const Vector2d hi(h_ref[u], h_ref[v]);
  const Vector2d lo = -hi;
  Vector2d q = c.cwiseMax(lo).cwiseMin(hi);
  if (free_count == 1) {
    q = clip_segment_midpoint(c - free_dirs[0], 2.0 * free_dirs[0], lo, hi);
  } else if (free_count == 2) {
    const Vector2d quad[4] = {c + free_dirs[0] + free_dirs[1], c - free_dirs[0] + free_dirs[1],
                              c - free_dirs[0] - free_dirs[1], c + free_dirs[0] - free_dirs[1]};
    Vector2d centroid;
    if (clip_quad_centroid(quad, lo, hi, &centroid)) q = centroid;
  }
  Vector3d out;
  out[axis] = sign * h_ref[axis];
  out[u] = q.x();
  out[v] = q.y();
  return out;
}

}  // namespace

SignedDistanceResult signed_distance(const Box& box_a, const Box& box_b) noexcept {
  // Everything below is in A's frame: B's axes are the columns of R and its
  // centre is t.
  const Matrix3d R_WA = box_a.X_WB.linear();
  const Vector3d p_WAo = box_a.X_WB.translation();
  const Matrix3d R = R_WA.transpose() * box_b.X_WB.linear();
  const Vector3d t = R_WA.transpose() * (box_b.X_WB.translation() - p_WAo);
  const Vector3d& a = box_a.half_extents;
  const Vector3d& b = box_b.half_extents;
  const Matrix3d abs_R = R.cwiseAbs();
  const double scale = a.sum() + b.sum() + t.cwiseAbs().sum();
  const double contact_gap = kContactTolerance * scale;

  // --- 1. Separating axes. overlap(u) = h_A(u) + h_B(u) − |t · u| is how far
  // B must move along ±u to clear A; it is negative when u separates.
  BestAxis best;
  // front_a[i][s]: B reaches the plane of A's face (i, s = 0: −, 1: +), i.e.
  // the support of B along that face normal is at least the face offset.
  bool front_a[3][2];
  bool front_b[3][2];
  for (int i = 0; i < 3; ++i) {
    const double r_b = b.dot(abs_R.row(i));
    const double overlap = a[i] + r_b - std::abs(t[i]);
    front_a[i][1] = t[i] + r_b >= a[i];
    front_a[i][0] = -t[i] + r_b >= a[i];
    if (overlap < best.overlap) {
      best.overlap = overlap;
      best.kind = AxisKind::kFaceA;
      best.i = i;
      best.n_A = Vector3d::Unit(i) * sign_of(t[i]);
    }
  }
  const Vector3d t_B = R.transpose() * t;  // B's centre on B's axes
  for (int j = 0; j < 3; ++j) {
    const double r_a = a.dot(abs_R.col(j));
    const double overlap = b[j] + r_a - std::abs(t_B[j]);
    front_b[j][1] = -t_B[j] + r_a >= b[j];
    front_b[j][0] = t_B[j] + r_a >= b[j];
    if (overlap < best.overlap) {
      best.overlap = overlap;
      best.kind = AxisKind::kFaceB;
      best.j = j;
      best.n_A = R.col(j) * sign_of(t_B[j]);
    }
  }
  if (-best.overlap <= contact_gap) {
    // u = e_i × c_j has components 0, −R(i2, j), R(i1, j): no cancellation.
    // u · c_j = 0 exactly; u · c_k for the other two k is computed directly,
    // so h_A, h_B and t · u all belong to the same (computed) direction.
    const double face_best = best.overlap;
    for (int i = 0; i < 3; ++i) {
      const int i1 = next(i);
      const int i2 = prev(i);
      for (int j = 0; j < 3; ++j) {
        const double u1 = -R(i2, j);
        const double u2 = R(i1, j);
        const double norm_sq = u1 * u1 + u2 * u2;
        if (norm_sq <= kMinEdgeAxisSquaredNorm) continue;
        const int j1 = next(j);
        const int j2 = prev(j);
        const double h_a = a[i1] * std::abs(u1) + a[i2] * std::abs(u2);
        const double h_b = b[j1] * std::abs(u1 * R(i1, j1) + u2 * R(i2, j1)) +
                           b[j2] * std::abs(u1 * R(i1, j2) + u2 * R(i2, j2));
        const double t_u = u1 * t[i1] + u2 * t[i2];
        const double inv_norm = 1.0 / std::sqrt(norm_sq);
        const double overlap = (h_a + h_b - std::abs(t_u)) * inv_norm;
        if (overlap < best.overlap && overlap < face_best - kAxisTieTolerance * scale) {
          best.overlap = overlap;
          best.kind = AxisKind::kEdge;
          best.i = i;
          best.j = j;
          best.n_A = Vector3d::Zero();
          best.n_A[i1] = u1 * inv_norm * sign_of(t_u);
          best.n_A[i2] = u2 * inv_norm * sign_of(t_u);
        }
      }
    }
  }

  SignedDistanceResult result;
  Vector3d q_A;  // witness on A, A's frame
  Vector3d q_B;  // witness on B, A's frame
  Vector3d n_A = best.n_A;

  if (-best.overlap > contact_gap) {
    // --- 2. Separated: least distance over A's vertices vs B, B's vertices
    // vs A, and edge pairs, keeping only features whose faces B (resp. A)
    // reaches. Why this keeps the optimum: let p_A, p_B be a closest pair and
    // d = p_B − p_A. d lies in A's normal cone at p_A, which is spanned by
    // the normals n_f of the faces f through p_A; these are orthogonal, so
    // d = Σ λ_f n_f with λ_f = n_f · d >= 0, hence n_f · p_B >= n_f · p_A =
    // offset_f: B reaches every face through p_A, and so the vertex or edge
    // of A carrying p_A is kept (for a zero half extent the two coincident
    // faces ±e_i include one with n_f · d >= 0, so one copy is kept). Same for
    // B. The least distance is realised by a vertex against the other box or
    // by two edges, so the pruned minimum is exact.
    double best_sq = std::numeric_limits<double>::infinity();
    for (int v = 0; v < 8; ++v) {
      const int s0 = v & 1;
      const int s1 = (v >> 1) & 1;
      const int s2 = (v >> 2) & 1;
      if (front_a[0][s0] && front_a[1][s1] && front_a[2][s2]) {
        const Vector3d p(s0 ? a[0] : -a[0], s1 ? a[1] : -a[1], s2 ? a[2] : -a[2]);
        const Vector3d p_B = R.transpose() * (p - t);
        const Vector3d c = detail::clamp_to_box(p_B, b);
        const double d_sq = (p_B - c).squaredNorm();
        if (d_sq < best_sq) {
          best_sq = d_sq;
          q_A = p;
          q_B = t + R * c;
        }
      }
      if (front_b[0][s0] && front_b[1][s1] && front_b[2][s2]) {
        const Vector3d w_B(s0 ? b[0] : -b[0], s1 ? b[1] : -b[1], s2 ? b[2] : -b[2]);
        const Vector3d w = t + R * w_B;
        const Vector3d c = detail::clamp_to_box(w, a);
        const double d_sq = (w - c).squaredNorm();
        if (d_sq < best_sq) {
          best_sq = d_sq;
          q_A = c;
          q_B = w;
        }
      }
    }
    // Kept edges as endpoint pairs in A's frame. A zero-length edge is a
    // vertex, already covered.
    Vector3d edges_a[12][2];
    Vector3d edges_b[12][2];
    int count_a = 0;
    int count_b = 0;
    for (int k = 0; k < 3; ++k) {
      const int k1 = next(k);
      const int k2 = prev(k);
      for (int s = 0; s < 4; ++s) {
        const int s1 = s & 1;
        const int s2 = (s >> 1) & 1;
        if (a[k] > 0.0 && front_a[k1][s1] && front_a[k2][s2]) {
          Vector3d p;
          p[k1] = s1 ? a[k1] : -a[k1];
          p[k2] = s2 ? a[k2] : -a[k2];
          p[k] = -a[k];
          edges_a[count_a][0] = p;
          p[k] = a[k];
          edges_a[count_a][1] = p;
          ++count_a;
        }
        if (b[k] > 0.0 && front_b[k1][s1] && front_b[k2][s2]) {
          const Vector3d mid =
              t + R.col(k1) * (s1 ? b[k1] : -b[k1]) + R.col(k2) * (s2 ? b[k2] : -b[k2]);
          const Vector3d half = R.col(k) * b[k];
          edges_b[count_b][0] = mid - half;
          edges_b[count_b][1] = mid + half;
          ++count_b;
        }
      }
    }
    for (int ea = 0; ea < count_a; ++ea) {
      for (int eb = 0; eb < count_b; ++eb) {
        const detail::SegmentSegmentClosest closest = detail::closest_points_segment_segment(
            edges_a[ea][0], edges_a[ea][1], edges_b[eb][0], edges_b[eb][1]);
        if (closest.squared_distance < best_sq) {
          best_sq = closest.squared_distance;
          q_A = closest.c1;
          q_B = closest.c2;
        }
      }
    }
    const Vector3d diff = q_B - q_A;
    const double distance = diff.norm();
    result.distance = distance;
    // distance >= the separation > contact_gap, far above rounding; the
    // fallback only guards the division.
    if (distance > 0.0) n_A = diff / distance;
  } else {
    // --- 3. Overlapping or touching: depth = least overlap (the facets of
    // A ⊕ (−B) have exactly these normals), B moves by depth · n to touch.
    // Witnesses: the support sets of A along n and of B along −n meet once B
    // has moved; a point of the meeting is taken (centre of the clipped
    // polygon or segment for face contacts, the crossing for two edges).
    const double depth = best.overlap;
    result.distance = 0.0 - depth;  // no −0
    switch (best.kind) {
      case AxisKind::kFaceA: {
        const double sign = n_A[best.i];
        q_A = face_contact(a, best.i, sign, R, t, b);
        q_B = q_A - depth * n_A;
        break;
      }
      case AxisKind::kFaceB: {
        // Reference B: its face toward A has outward normal −n.
        const double sign = -sign_of(t_B[best.j]);
        const Vector3d q_ref = face_contact(b, best.j, sign, R.transpose(), -t_B, a);
        q_B = t + R * q_ref;
        q_A = q_B + depth * n_A;
        break;
      }
      case AxisKind::kEdge: {
        const int i = best.i;
        const int j = best.j;
        Vector3d p = Vector3d::Zero();
        p[next(i)] = n_A[next(i)] >= 0.0 ? a[next(i)] : -a[next(i)];
        p[prev(i)] = n_A[prev(i)] >= 0.0 ? a[prev(i)] : -a[prev(i)];
        Vector3d p_lo = p;
        Vector3d p_hi = p;
        p_lo[i] = -a[i];
        p_hi[i] = a[i];
        Vector3d mid = t;
        for (const int k : {next(j), prev(j)}) {
          mid += R.col(k) * (R.col(k).dot(n_A) <= 0.0 ? b[k] : -b[k]);
        }
        const Vector3d half = R.col(j) * b[j];
        const detail::SegmentSegmentClosest closest =
            detail::closest_points_segment_segment(p_lo, p_hi, mid - half, mid + half);
        // The crossing is ill-conditioned along nearly parallel edges, but
        // only along them: q_B stays on B's edge line to rounding.
        q_A = closest.c1;
        q_B = q_A - depth * n_A;
        break;
      }
    }
  }

  result.p_WA = R_WA * q_A + p_WAo;
  result.p_WB = R_WA * q_B + p_WAo;
  result.n_AB_W = R_WA * n_A;
  return result;
}

}  // namespace clearance
