// Box–box signed distance: separating axes, then pruned closest features
// (Ericson, Real-Time Collision Detection, 4.4.1 and 5.1.9); see box_box.h
// for the contract and the degenerate configurations.
#include "clearance/kernels/box_box.h"

#include <cmath>
#include <limits>
#include <type_traits>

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
// then answered by the face, whose witness clipping handles the tie. Kept
// small, so that a nearly tied edge axis that is truly deeper by more than
// rounding wins, and the face's witness (clipped onto the face) is never far
// off the other box: validation of 600,000 box pairs (3 seeds) gives witness
// errors up to 2.4e-12 of the scale at 1e-13, 6.5e-13 at 1e-14, 8.8e-13 at 3e-15.
constexpr double kAxisTieTolerance = 1e-14;

// A box axis within this cosine of perpendicular to the contact normal makes
// the support set extend along it (edge or face, not a vertex). Rotations
// composed in double are off by ~1e-16, so aligned boxes stay aligned.
constexpr double kSupportTie = 1e-13;

// In a face contact, an incident box axis along which the support set's two
// ends differ in height by at most this fraction of the scale also counts as
// tied (a face or edge resting on the face, tilted at rounding level): the
// witness is then the centre of the contact set, off the incident box's
// surface by at most twice this, instead of a clamped vertex that the axis
// tie rule (kAxisTieTolerance) can leave beside the reference face. Larger
// values trade that for the tied height (with kAxisTieTolerance at 1e-13,
// validation gave witness errors up to 1.4e-12 of the scale at 2.5e-13,
// 2.4e-12 at 1e-13, 7e-12 at 1e-12).
constexpr double kSupportTieHeight = 1e-13;

// A face counts as reached by the other box when the other's support along
// its normal is at least the face offset minus this fraction of the scale:
// flush faces (support = offset) must survive rounding, and keeping an extra
// feature only costs a candidate.
constexpr double kPruneSlack = 1e-12;

// A clipped contact polygon with twice-area below this fraction of its
// squared bounding size is a sliver: its fan weights carry rounding of
// relative size up to 1e-16 · scale / (this · size), which would move the
// area centroid along it, so the point of it nearest its bounding-box centre
// is used instead (see polygon_centre).
constexpr double kDegenerateArea = 1e-4;

// A guessed closest pair (p_A, p_B), u = p_B − p_A, is accepted when the
// support-function gap h_A(u) − u · p_A + h_B(−u) + u · p_B (zero exactly
// at the optimum) is at most this fraction of the scale times |u|: the true
// distance is then at least |u| − that fraction of the scale. At the optimum
// the computed gap is rounding, ~1e-16 · scale · |u|.
constexpr double kCertificateTolerance = 1e-13;

// Rounds of alternating projection tried before the full enumeration.
constexpr int kProjectionRounds = 3;

enum class AxisKind { kFaceA, kFaceB, kEdge };

struct BestAxis {
  double overlap = std::numeric_limits<double>::infinity();
  AxisKind kind = AxisKind::kFaceA;
  int i = 0;
  int j = 0;
  Vector3d n_A = Vector3d::UnitX();  // unit, from A to B, in A's frame
};

// Branch-free helpers (their arguments are data, so branches on them would
// mispredict): table lookups for the cyclic successor and predecessor.
constexpr int kNext[3] = {1, 2, 0};
constexpr int kPrev[3] = {2, 0, 1};
inline int next(int k) { return kNext[k]; }
inline int prev(int k) { return kPrev[k]; }
// −1 for x < 0, else +1 (so +1 for ±0: −0 + 0 = +0), by bit operations.
inline double sign_of(double x) { return std::copysign(1.0, x + 0.0); }
// x² for x >= 0, else −1: raw >= 0 is below x |u| iff raw² < signed_square(x) |u|².
inline double signed_square(double x) { return x < 0.0 ? -1.0 : x * x; }

// Edge axis (i, j), with raw overlap `raw` and |u|² = norm_sq (u not yet
// normalised), against the best axis so far: taken when its normalised
// overlap is below the threshold; the threshold follows it. The raw test
// first rejects, without a square root, an axis that cannot win.
[[gnu::always_inline]] inline void consider_edge_axis(int i, int j, double raw, double norm_sq, double& threshold,
                                                      double& threshold_sq, BestAxis& best,
                                                      double& best_inv_norm) noexcept {
  if ((raw >= 0.0) & (raw * raw >= threshold_sq * norm_sq)) return;
  if (norm_sq <= kMinEdgeAxisSquaredNorm) return;
  const double inv_norm = 1.0 / std::sqrt(norm_sq);
  const double overlap = raw * inv_norm;
  if (overlap < threshold) {
    threshold = overlap;
    threshold_sq = signed_square(overlap);
    best.overlap = overlap;
    best.kind = AxisKind::kEdge;
    best.i = i;
    best.j = j;
    best_inv_norm = inv_norm;
  }
}

// Clips the segment p + s d, s in [0, 1], to the rectangle [lo, hi]
// (Liang–Barsky) and returns the midpoint of what is left. An empty clip
// (only by rounding: the features touch) gives the clamp of the middle of the
// crossing interval.
Vector2d clip_segment_midpoint(const Vector2d& p, const Vector2d& d, const Vector2d& lo, const Vector2d& hi,
                               bool* nonempty) noexcept {
  double s0 = 0.0;
  double s1 = 1.0;
  for (int k = 0; k < 2; ++k) {
    if (d[k] != 0.0) {
      double a = (lo[k] - p[k]) / d[k];
      double b = (hi[k] - p[k]) / d[k];
      if (a > b) std::swap(a, b);
      s0 = std::max(s0, a);
      s1 = std::min(s1, b);
    } else if (p[k] < lo[k] || p[k] > hi[k]) {
      s1 = -1.0;  // parallel to this side and outside it: nothing left
    }
  }
  *nonempty = s0 <= s1;
  const double s = detail::clamp01(0.5 * (s0 + s1));
  return (p + s * d).cwiseMax(lo).cwiseMin(hi);
}

// The point of the segment p–q nearest x.
Vector2d closest_on_segment(const Vector2d& x, const Vector2d& p, const Vector2d& q) noexcept {
  const Vector2d d = q - p;
  const double dd = d.squaredNorm();
  return dd > 0.0 ? Vector2d(p + detail::clamp01((x - p).dot(d) / dd) * d) : p;
}

// The centre of a convex polygon (count >= 1 vertices, either orientation),
// which must lie in it whatever the rounding: the witness is put there.
// - Area centroid, as a convex combination of the centroids of the fan
//   triangles about vertex 0, weighted by their twice-areas clamped at zero
//   (computed from differences to vertex 0, so the absolute coordinates do
//   not cancel). Whatever the rounding of the weights, the result is inside.
// - A sliver (twice-area below kDegenerateArea · size², a segment or a point
//   up to rounding) has weights that are mostly rounding, which would let the
//   centroid slide along it: the point of the polygon nearest its
//   bounding-box centre is taken instead (the bounding box moves only by the
//   rounding of the vertices, and the sliver's width bounds the projection).
Vector2d polygon_centre(const Vector2d* poly, int count) noexcept {
  Vector2d box_lo = poly[0];
  Vector2d box_hi = poly[0];
  double area2 = 0.0;
  for (int k = 0; k < count; ++k) {
    box_lo = box_lo.cwiseMin(poly[k]);
    box_hi = box_hi.cwiseMax(poly[k]);
  }
  for (int k = 1; k + 1 < count; ++k) {
    const Vector2d d1 = poly[k] - poly[0];
    const Vector2d d2 = poly[k + 1] - poly[0];
    area2 += d1.x() * d2.y() - d2.x() * d1.y();
  }
  const double size = (box_hi - box_lo).sum();
  if (std::abs(area2) > kDegenerateArea * size * size) {
    const double orientation = sign_of(area2);
    double weight_sum = 0.0;
    Vector2d moment = Vector2d::Zero();
    for (int k = 1; k + 1 < count; ++k) {
      const Vector2d d1 = poly[k] - poly[0];
      const Vector2d d2 = poly[k + 1] - poly[0];
      const double w = std::max(0.0, orientation * (d1.x() * d2.y() - d2.x() * d1.y()));
      weight_sum += w;
      moment += w * (d1 + d2);
    }
    return poly[0] + moment / (3.0 * weight_sum);
  }
  const Vector2d box_centre = 0.5 * (box_lo + box_hi);
  // Inside (no edge has it strictly on its outer side) or not, the nearest
  // boundary point is within the sliver's width of it; inside, keep it.
  bool inside = true;
  for (int k = 0; k < count; ++k) {
    const Vector2d e = poly[(k + 1) % count] - poly[k];
    const Vector2d w = box_centre - poly[k];
    const double side = e.x() * w.y() - e.y() * w.x();
    if ((area2 >= 0.0 && side < 0.0) || (area2 <= 0.0 && side > 0.0)) inside = false;
  }
  if (inside && count >= 3) return box_centre;
  Vector2d best = poly[0];
  double best_sq = (box_centre - best).squaredNorm();
  for (int k = 0; k < count; ++k) {
    const Vector2d x = closest_on_segment(box_centre, poly[k], poly[(k + 1) % count]);
    const double d_sq = (box_centre - x).squaredNorm();
    if (d_sq < best_sq) {
      best_sq = d_sq;
      best = x;
    }
  }
  return best;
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
  *centroid = polygon_centre(in, count);
  return true;
}

// The point of the rectangle [lo, hi] nearest the convex quad, for a quad
// that misses it (or touches it only up to rounding): two disjoint convex
// polygons are closest at a vertex of one of them, so the candidates are the
// quad's vertices clamped to the rectangle and the rectangle's corners.
Vector2d rectangle_point_nearest_quad(const Vector2d (&quad)[4], const Vector2d& lo, const Vector2d& hi) noexcept {
  double best = std::numeric_limits<double>::infinity();
  Vector2d out = lo;
  for (const Vector2d& x : quad) {
    const Vector2d clamped = x.cwiseMax(lo).cwiseMin(hi);
    const double d2 = (x - clamped).squaredNorm();
    if (d2 < best) {
      best = d2;
      out = clamped;
    }
  }
  const Vector2d corners[4] = {lo, hi, Vector2d(lo.x(), hi.y()), Vector2d(hi.x(), lo.y())};
  for (const Vector2d& corner : corners) {
    for (int k = 0; k < 4; ++k) {
      const double d2 = (corner - closest_on_segment(corner, quad[k], quad[(k + 1) % 4])).squaredNorm();
      if (d2 < best) {
        best = d2;
        out = corner;
      }
    }
  }
  return out;
}

// Contact point, in the reference box's frame, on the reference face with
// outward normal m = sign · e_axis, once the incident box (centre p_ri and
// rotation R_ri in the reference frame, half extents h_inc) has been moved
// along m until the two touch. The incident support set along −m is a
// vertex, an edge or a face; its projection onto the face plane is clipped
// to the face rectangle and the centre of the overlap is taken.
//
// `feature` (optional) receives the incident support set's dimension (0
// vertex, 1 edge, 2 face) and `over_face` whether its projection meets the
// face; when both hold for a separated pair the face normal is the closest
// direction and the returned point is the centre of the closest set.
struct FaceContactInfo {
  int feature = 0;
  bool over_face = false;
};

Vector3d face_contact(const Vector3d& h_ref, int axis, double sign, const Matrix3d& R_ri, const Vector3d& p_ri,
                      const Vector3d& h_inc, FaceContactInfo* info = nullptr) noexcept {
  const int u = next(axis);
  const int v = prev(axis);
  Vector3d centre = p_ri;
  Vector2d free_dirs[2];
  int free_count = 0;
  const double tie_height = kSupportTieHeight * (h_ref.sum() + h_inc.sum() + p_ri.cwiseAbs().sum());
  for (int k = 0; k < 3; ++k) {
    if (h_inc[k] == 0.0) continue;
    const double g = -sign * R_ri(axis, k);  // incident axis k along −m
    const Vector3d offset = R_ri.col(k) * h_inc[k];
    if ((std::abs(g) <= kSupportTie || std::abs(g) * h_inc[k] <= tie_height) && free_count < 2) {
      free_dirs[free_count++] = Vector2d(offset[u], offset[v]);
    } else {
      centre += std::copysign(1.0, g) * offset;  // |g| > kSupportTie here (3 tied axes: impossible)
    }
  }
  const Vector2d c(centre[u], centre[v]);
  const Vector2d hi(h_ref[u], h_ref[v]);
  const Vector2d lo = -hi;
  Vector2d q = c.cwiseMax(lo).cwiseMin(hi);
  bool over_face = q == c;
  if (free_count == 1) {
    q = clip_segment_midpoint(c - free_dirs[0], 2.0 * free_dirs[0], lo, hi, &over_face);
  } else if (free_count == 2) {
    const Vector2d quad[4] = {c + free_dirs[0] + free_dirs[1], c - free_dirs[0] + free_dirs[1],
                              c - free_dirs[0] - free_dirs[1], c + free_dirs[0] - free_dirs[1]};
    Vector2d centroid;
    over_face = clip_quad_centroid(quad, lo, hi, &centroid);
    // An empty clip (a touch lost to rounding, e.g. a corner of the quad on
    // a degenerate face's edge): the nearest point, not the clamped centre
    // (kernels_fuzzer: a box's corner touching a 1e4 m segment got a
    // witness 2.61 m off the box).
    q = over_face ? centroid : rectangle_point_nearest_quad(quad, lo, hi);
  }
  if (info != nullptr) {
    info->feature = free_count;
    info->over_face = over_face;
  }
  Vector3d out;
  out[axis] = sign * h_ref[axis];
  out[u] = q.x();
  out[v] = q.y();
  return out;
}

// How deep the incident box, grown by `slack` on every side, reaches (along
// −m, m = sign · e_axis the reference face's outward normal) on the line
// through the reference-face point x along m, all in the reference frame:
// the largest λ with x − λ m in it; false when the line misses it. The
// slack keeps a line through an edge of a face nearly parallel to m inside:
// there λ's rounding is the position's over that face's tilt (kernels_fuzzer:
// 1e-15 m over 8.6e-9 gave 0 in one argument order, 3.7e-7 m in the other).
bool incident_depth_below(const Vector3d& x, int axis, double sign, const Matrix3d& R_ri, const Vector3d& p_ri,
                          const Vector3d& h_inc, double slack, double* depth) noexcept {
  const Vector3d y0 = R_ri.transpose() * (x - p_ri);
  const Vector3d dir = -sign * R_ri.row(axis).transpose();  // −m on the incident axes
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (dir[k] != 0.0) {
      double s0 = (-h_inc[k] - slack - y0[k]) / dir[k];
      double s1 = (h_inc[k] + slack - y0[k]) / dir[k];
      if (s0 > s1) std::swap(s0, s1);
      lo = std::max(lo, s0);
      hi = std::min(hi, s1);
    } else if (std::abs(y0[k]) > h_inc[k] + slack) {
      return false;
    }
  }
  *depth = hi;
  return lo <= hi;
}

// Contact of a face whose incident support set projects outside it: the
// witness pair is where the incident box reaches deepest over the face
// rectangle, not the support (whose height there is not reached: x − depth ·
// m beside the face leaves the incident box; kernels_fuzzer: a cube's corner
// beside a segment box, the cube tilted by 8.6e-9 rad, got a witness 1.35e-7
// m off the cube). The incident box's depth over the face plane is concave
// and piecewise linear, so its maximum over the rectangle is at a corner of
// the rectangle, a crossing of a side with an incident edge's projection, or
// an incident vertex over the face. That maximum is the depth along m to
// within the axis tie (kAxisTieTolerance: this face beat the true minimum by
// no more); the incident box is grown by kSupportTieHeight of the scale
// (see incident_depth_below), so the incident point is off it by at most
// that, and the depth high by about as much. Writes the face point and the incident point (reference frame);
// false if no candidate's line meets the incident box (rounding only).
bool deepest_incident_over_face(const Vector3d& h_ref, int axis, double sign, const Matrix3d& R_ri,
                                const Vector3d& p_ri, const Vector3d& h_inc, Vector3d* face_point,
                                Vector3d* incident_point) noexcept {
  const int u = next(axis);
  const int v = prev(axis);
  const Vector2d hi(h_ref[u], h_ref[v]);
  const Vector2d lo = -hi;
  const double slack = kSupportTieHeight * (h_ref.sum() + h_inc.sum() + p_ri.cwiseAbs().sum());
  Vector2d vertices[8];
  for (int s = 0; s < 8; ++s) {
    Vector3d x = p_ri;
    for (int k = 0; k < 3; ++k) x += R_ri.col(k) * (((s >> k) & 1) != 0 ? h_inc[k] : -h_inc[k]);
    vertices[s] = Vector2d(x[u], x[v]);
  }
  double best = -std::numeric_limits<double>::infinity();
  Vector2d best_q = Vector2d::Zero();
  const auto consider = [&](const Vector2d& q) {
    Vector3d x;
    x[axis] = sign * h_ref[axis];
    x[u] = q.x();
    x[v] = q.y();
    double depth = 0.0;
    if (incident_depth_below(x, axis, sign, R_ri, p_ri, h_inc, slack, &depth) && depth > best) {
      best = depth;
      best_q = q;
    }
  };
  consider(lo);
  consider(hi);
  consider(Vector2d(lo.x(), hi.y()));
  consider(Vector2d(hi.x(), lo.y()));
  for (int s = 0; s < 8; ++s) {
    if ((vertices[s].array() >= lo.array()).all() && (vertices[s].array() <= hi.array()).all()) {
      consider(vertices[s]);
    }
    for (int k = 0; k < 3; ++k) {
      if (((s >> k) & 1) != 0) continue;  // each edge once, from its lower end
      const Vector2d& p0 = vertices[s];
      const Vector2d& p1 = vertices[s | (1 << k)];
      for (int side = 0; side < 4; ++side) {
        const int c = side / 2;  // the side's fixed coordinate
        const double bound = (side % 2) != 0 ? hi[c] : lo[c];
        if (p0[c] == p1[c] || (p0[c] - bound) * (p1[c] - bound) > 0.0) continue;
        const double f = (bound - p0[c]) / (p1[c] - p0[c]);
        Vector2d q = p0 + f * (p1 - p0);
        q[c] = bound;
        if (q[1 - c] >= lo[1 - c] && q[1 - c] <= hi[1 - c]) consider(q);
      }
    }
  }
  if (!(best > -std::numeric_limits<double>::infinity())) return false;
  (*face_point)[axis] = sign * h_ref[axis];
  (*face_point)[u] = best_q.x();
  (*face_point)[v] = best_q.y();
  *incident_point = *face_point;
  (*incident_point)[axis] -= sign * best;
  return true;
}

// Edge cross axis u = e_i × c_j (c_j = column j of R, B's axis in A's
// frame): its components are 0, −R(i2, j), R(i1, j), entries of R, so there
// is no cancellation. u · c_j = 0 exactly and u · c_k for the other two k is
// computed directly, so h_A, h_B and t · u all belong to the same (computed)
// direction. Unnormalised here (the caller divides by |u| only when the axis
// can matter); i and j are template arguments so the 9 axes unroll.
struct EdgeAxis {
  double raw_overlap;  // |u| · (h_A(û) + h_B(û) − |t · û|)
  double norm_sq;      // |u|²
  double u1;           // u[i1]
  double u2;           // u[i2]
  double t_u;          // t · u
};

template <int i, int j>
[[gnu::always_inline]] inline EdgeAxis edge_axis(const Matrix3d& R, const Vector3d& t, const Vector3d& a,
                                                 const Vector3d& b) noexcept {
  constexpr int i1 = (i + 1) % 3;
  constexpr int i2 = (i + 2) % 3;
  constexpr int j1 = (j + 1) % 3;
  constexpr int j2 = (j + 2) % 3;
  EdgeAxis axis;
  axis.u1 = -R(i2, j);
  axis.u2 = R(i1, j);
  axis.norm_sq = axis.u1 * axis.u1 + axis.u2 * axis.u2;
  const double h_a = a[i1] * std::abs(axis.u1) + a[i2] * std::abs(axis.u2);
  const double h_b = b[j1] * std::abs(axis.u1 * R(i1, j1) + axis.u2 * R(i2, j1)) +
                     b[j2] * std::abs(axis.u1 * R(i1, j2) + axis.u2 * R(i2, j2));
  axis.t_u = axis.u1 * t[i1] + axis.u2 * t[i2];
  axis.raw_overlap = h_a + h_b - std::abs(axis.t_u);
  return axis;
}

// The unit axis, oriented from A to B, in A's frame.
inline Vector3d edge_normal(const EdgeAxis& axis, int i, double inv_norm) noexcept {
  Vector3d n = Vector3d::Zero();
  const double scale = inv_norm * sign_of(axis.t_u);
  n[next(i)] = axis.u1 * scale;
  n[prev(i)] = axis.u2 * scale;
  return n;
}

// The same unit axis e_i × c_j, oriented from A to B, from R and t directly
// (i, j known only at run time).
inline Vector3d edge_axis_normal(const Matrix3d& R, const Vector3d& t, int i, int j, double inv_norm) noexcept {
  const double t_u = R(next(i), j) * t[prev(i)] - R(prev(i), j) * t[next(i)];
  const double scale = inv_norm * sign_of(t_u);
  Vector3d n = Vector3d::Zero();
  n[next(i)] = -R(prev(i), j) * scale;
  n[prev(i)] = R(next(i), j) * scale;
  return n;
}

// Calls f(integral_constant<i>, integral_constant<j>) for the 9 edge axes.
template <typename F>
[[gnu::always_inline]] inline void for_each_edge_axis(F&& f) {
  using I0 = std::integral_constant<int, 0>;
  using I1 = std::integral_constant<int, 1>;
  using I2 = std::integral_constant<int, 2>;
  f(I0{}, I0{});
  f(I0{}, I1{});
  f(I0{}, I2{});
  f(I1{}, I0{});
  f(I1{}, I1{});
  f(I1{}, I2{});
  f(I2{}, I0{});
  f(I2{}, I1{});
  f(I2{}, I2{});
}

// All 9 edge axes at once, with the same values as edge_axis<i, j> bit for
// bit (same products, same order) but sharing the work: u · c_k for u =
// e_i × c_j is (c_j × c_k)[i], and c_j × c_k = −c_k × c_j, so the three
// cross products of B's axes give every h_B; t · u = (c_j × t)[i]. Entry
// (i, j) of each matrix belongs to axis e_i × c_j.
struct EdgeAxisTable {
  Matrix3d raw_overlap;  // |u| · overlap(û)
  Matrix3d norm_sq;      // |u|²
};

[[gnu::always_inline]] inline void edge_axis_table(const Matrix3d& R, const Matrix3d& abs_R, const Vector3d& t,
                                                   const Vector3d& a, const Vector3d& b,
                                                   EdgeAxisTable* table) noexcept {
  // cross_abs(i, k) = |(c_k × c_{k+1})[i]|.
  Matrix3d cross_abs;
  for_each_edge_axis([&](auto I, auto K) {
    constexpr int i = decltype(I)::value;
    constexpr int k = decltype(K)::value;
    constexpr int i1 = (i + 1) % 3;
    constexpr int i2 = (i + 2) % 3;
    constexpr int k1 = (k + 1) % 3;
    cross_abs(i, k) = std::abs(R(i1, k) * R(i2, k1) - R(i2, k) * R(i1, k1));
  });
  const Matrix3d R_sq = R.cwiseAbs2();
  for_each_edge_axis([&](auto I, auto J) {
    constexpr int i = decltype(I)::value;
    constexpr int j = decltype(J)::value;
    constexpr int i1 = (i + 1) % 3;
    constexpr int i2 = (i + 2) % 3;
    constexpr int j1 = (j + 1) % 3;
    constexpr int j2 = (j + 2) % 3;
    const double h_a = a[i1] * abs_R(i2, j) + a[i2] * abs_R(i1, j);
    const double h_b = b[j1] * cross_abs(i, j) + b[j2] * cross_abs(i, j2);
    const double t_u = R(i1, j) * t[i2] - R(i2, j) * t[i1];
    table->raw_overlap(i, j) = h_a + h_b - std::abs(t_u);
    table->norm_sq(i, j) = R_sq(i2, j) + R_sq(i1, j);
  });
}

// Closest points between A's edges along e_i in A's support set along n and
// B's edges along c_j in B's support set along −n (all in A's frame). A
// coordinate whose normal component is within kSupportTie of zero is a tie
// (the support set is a face): both edges are tried. Updates *best_sq, *q_A,
// *q_B when a pair is closer.
void support_edges_closest(const Matrix3d& R, const Vector3d& t, const Vector3d& a, const Vector3d& b, int i, int j,
                           const Vector3d& n_A, double* best_sq, Vector3d* q_A, Vector3d* q_B) noexcept {
  const int i1 = next(i);
  const int i2 = prev(i);
  const int j1 = next(j);
  const int j2 = prev(j);
  const double g1 = -R.col(j1).dot(n_A);  // B's axes along −n
  const double g2 = -R.col(j2).dot(n_A);
  for (int sa = 0; sa < 4; ++sa) {
    const double s1 = (sa & 1) ? -1.0 : 1.0;
    const double s2 = (sa & 2) ? -1.0 : 1.0;
    if (s1 < 0.0 && std::abs(n_A[i1]) > kSupportTie) continue;
    if (s2 < 0.0 && std::abs(n_A[i2]) > kSupportTie) continue;
    Vector3d p;
    p[i1] = s1 * sign_of(n_A[i1]) * a[i1];
    p[i2] = s2 * sign_of(n_A[i2]) * a[i2];
    p[i] = -a[i];
    const Vector3d p_lo = p;
    p[i] = a[i];
    for (int sb = 0; sb < 4; ++sb) {
      const double r1 = (sb & 1) ? -1.0 : 1.0;
      const double r2 = (sb & 2) ? -1.0 : 1.0;
      if (r1 < 0.0 && std::abs(g1) > kSupportTie) continue;
      if (r2 < 0.0 && std::abs(g2) > kSupportTie) continue;
      const Vector3d mid = t + R.col(j1) * (r1 * sign_of(g1) * b[j1]) + R.col(j2) * (r2 * sign_of(g2) * b[j2]);
      const Vector3d half = R.col(j) * b[j];
      const detail::SegmentSegmentClosest closest =
          detail::closest_points_segment_segment(p_lo, p, mid - half, mid + half);
      if (closest.squared_distance < *best_sq) {
        *best_sq = closest.squared_distance;
        *q_A = closest.c1;
        *q_B = closest.c2;
      }
    }
  }
}

// The support edges of an edge axis (A's along e_i in its support set
// along n, B's along c_j in its support set along −n) and the closest points
// of their lines, clamped to the edges; `interior` when no clamp was needed.
// Lines e_i and c_j (cos θ = R(i, j), sin² θ = |u|²): with w = p0 − m,
//   s = (cos θ (w · c_j) − w_i) / sin² θ,  τ = ((w · c_j) − cos θ w_i) / sin² θ.
// `usable` is false on a support tie (the support set is a face: two edges)
// or nearly parallel edges (ill-conditioned); callers then use
// support_edges_closest.
struct EdgeCrossing {
  bool usable = false;
  bool interior = false;
  Vector3d p_A;
  Vector3d p_B;
};

// Below this sin² θ the crossing formula loses more than ~1e-8 relative
// accuracy, and the robust segment–segment routine is used instead.
constexpr double kMinCrossingSinSquared = 1e-8;

inline EdgeCrossing support_edge_crossing(const Matrix3d& R, const Vector3d& t, const Vector3d& a, const Vector3d& b,
                                          int i, int j, const Vector3d& n_A, double sin_sq) noexcept {
  EdgeCrossing out;
  const int i1 = next(i);
  const int i2 = prev(i);
  const int j1 = next(j);
  const int j2 = prev(j);
  const double g1 = R.col(j1).dot(n_A);
  const double g2 = R.col(j2).dot(n_A);
  if (sin_sq < kMinCrossingSinSquared || std::abs(n_A[i1]) <= kSupportTie || std::abs(n_A[i2]) <= kSupportTie ||
      std::abs(g1) <= kSupportTie || std::abs(g2) <= kSupportTie) {
    return out;
  }
  out.usable = true;
  Vector3d p0;
  p0[i] = 0.0;
  p0[i1] = std::copysign(a[i1], n_A[i1]);  // the signs are nonzero here
  p0[i2] = std::copysign(a[i2], n_A[i2]);
  const Vector3d m = t - R.col(j1) * std::copysign(b[j1], g1) - R.col(j2) * std::copysign(b[j2], g2);
  const Vector3d w = p0 - m;
  const double w_c = w.dot(R.col(j));
  const double cos_t = R(i, j);
  double s = (cos_t * w_c - w[i]) / sin_sq;
  double tau = (w_c - cos_t * w[i]) / sin_sq;
  out.interior = (std::abs(s) <= a[i]) & (std::abs(tau) <= b[j]);
  s = std::min(a[i], std::max(-a[i], s));
  tau = std::min(b[j], std::max(-b[j], tau));
  out.p_A = p0;
  out.p_A[i] = s;
  out.p_B = m + tau * R.col(j);
  return out;
}

// --- Separated: guess a closest pair, certify it, else enumerate. ---------
//
// A pair p_A ∈ A, p_B ∈ B with u = p_B − p_A ≠ 0 is closest iff u·x <=
// u·p_A for all x in A and u·y >= u·p_B for all y in B (the KKT conditions),
// i.e. iff the gap h_A(u) − u·p_A + h_B(−u) + u·p_B vanishes; in general
// distance >= |u| − gap / |u| (the separation along u). In coordinates
// (v = R^T u, q = p_B in B's frame) the gap is Σ |u_i| a_i − u_i p_A_i +
// Σ |v_j| b_j + v_j q_j, each term >= 0, and its rounding is ~1e-16 · |u| ·
// scale. The pair is carried so that u and v are each other's rotations to
// relative rounding (never differences of far-apart points in one frame and
// a rotation of that in the other), so a true optimum gives a gap at that
// level even when |u| is small.
struct CandidatePair {
  Vector3d p_A;  // on A, A's frame
  Vector3d q;    // on B, B's frame
  Vector3d u;    // p_B − p_A, A's frame
  Vector3d v;    // the same, B's frame
};

// Closest point of A to the point q of B: a clamp. u keeps exact zeros
// where nothing was clamped.
inline void project_onto_a(const Matrix3d& R, const Vector3d& t, const Vector3d& a, CandidatePair* c) noexcept {
  const Vector3d p_B = t + R * c->q;
  c->p_A = detail::clamp_to_box(p_B, a);
  c->u = p_B - c->p_A;
  c->v = R.transpose() * c->u;
}

// Closest point of B to the point p_A of A, done in B's frame; v keeps
// exact zeros where nothing was clamped.
inline void project_onto_b(const Matrix3d& R, const Vector3d& t, const Vector3d& b, CandidatePair* c) noexcept {
  const Vector3d x = R.transpose() * (c->p_A - t);
  c->q = detail::clamp_to_box(x, b);
  c->v = c->q - x;
  c->u = R * c->v;
}

// gap <= tolerance · |u|: the distance is at least |u| − tolerance.
inline bool certified(const CandidatePair& c, const Vector3d& a, const Vector3d& b, double tolerance) noexcept {
  const double gap = (c.u.cwiseAbs().dot(a) - c.u.dot(c.p_A)) + (c.v.cwiseAbs().dot(b) + c.v.dot(c.q));
  const double u_sq = c.u.squaredNorm();
  return u_sq > 0.0 && (gap <= 0.0 || gap * gap <= tolerance * tolerance * u_sq);
}

// The closest pair by enumeration (used when no guess is certified): A's
// vertices clamped into B and B's into A, keeping only vertices whose three
// face planes the other box reaches, and the support edges of every cross
// axis separating by less than the best distance so far. Writes the pair in
// A's frame.
//
// Vertices: only those whose three faces B reaches (resp. A) are tried. This
// keeps the optimum: d = p_B − p_A lies in A's normal cone at p_A, spanned by
// the normals n_f of the faces f through p_A; these are orthogonal, so
// d = Σ λ_f n_f with λ_f = n_f · d >= 0, hence n_f · p_B >= n_f · p_A =
// offset_f: B reaches every face through p_A. (For a zero half extent the two
// coincident faces ±e_i include one with n_f · d >= 0, so one copy of the
// vertex is kept.) Same for B.
//
// Edge pairs: for each cross axis that separates by less than the best
// distance so far, only the edges in the support sets along ±u can be the
// pair, and only they are tried (both, on a tie). An edge pair whose closest
// point is an endpoint is a vertex case, already covered.
[[gnu::noinline]] void closest_by_enumeration(const Matrix3d& R, const Vector3d& t, const Vector3d& a,
                                              const Vector3d& b, double prune_slack, Vector3d* q_A,
                                              Vector3d* q_B) noexcept {
  // front_a[i][s]: B reaches the plane of A's face (i, s = 0: −, 1: +), i.e.
  // the support of B along that face normal is at least the face offset.
  const Matrix3d abs_R = R.cwiseAbs();
  const Vector3d t_B = R.transpose() * t;
  bool front_a[3][2];
  bool front_b[3][2];
  for (int i = 0; i < 3; ++i) {
    const double r_b = b.dot(abs_R.row(i));
    front_a[i][1] = t[i] + r_b >= a[i] - prune_slack;
    front_a[i][0] = -t[i] + r_b >= a[i] - prune_slack;
    const double r_a = a.dot(abs_R.col(i));
    front_b[i][1] = -t_B[i] + r_a >= b[i] - prune_slack;
    front_b[i][0] = t_B[i] + r_a >= b[i] - prune_slack;
  }
  double best_sq = std::numeric_limits<double>::infinity();
  auto try_vertices = [&](bool all) {
    for (int v = 0; v < 8; ++v) {
      const int s0 = v & 1;
      const int s1 = (v >> 1) & 1;
      const int s2 = (v >> 2) & 1;
      if (all || (front_a[0][s0] && front_a[1][s1] && front_a[2][s2])) {
        const Vector3d p(s0 ? a[0] : -a[0], s1 ? a[1] : -a[1], s2 ? a[2] : -a[2]);
        const Vector3d p_B = R.transpose() * (p - t);
        const Vector3d c = detail::clamp_to_box(p_B, b);
        const double d_sq = (p_B - c).squaredNorm();
        if (d_sq < best_sq) {
          best_sq = d_sq;
          *q_A = p;
          *q_B = t + R * c;
        }
      }
      if (all || (front_b[0][s0] && front_b[1][s1] && front_b[2][s2])) {
        const Vector3d w_B(s0 ? b[0] : -b[0], s1 ? b[1] : -b[1], s2 ? b[2] : -b[2]);
        const Vector3d w = t + R * w_B;
        const Vector3d c = detail::clamp_to_box(w, a);
        const double d_sq = (w - c).squaredNorm();
        if (d_sq < best_sq) {
          best_sq = d_sq;
          *q_A = c;
          *q_B = w;
        }
      }
    }
  };
  try_vertices(false);
  // Cross axes separating by less than the best distance so far (the
  // separation is a lower bound on the distance): sep² < best² ⇔ raw² <
  // best² |u|² (raw = −|u| sep < 0), no square root.
  for_each_edge_axis([&](auto I, auto J) {
    constexpr int i = decltype(I)::value;
    constexpr int j = decltype(J)::value;
    if (a[i] == 0.0 || b[j] == 0.0) return;  // a zero-length edge is a vertex
    const EdgeAxis axis = edge_axis<i, j>(R, t, a, b);
    const double raw = axis.raw_overlap;
    if (axis.norm_sq <= kMinEdgeAxisSquaredNorm || raw >= 0.0 || raw * raw >= best_sq * axis.norm_sq) {
      return;
    }
    const Vector3d n = edge_normal(axis, i, 1.0 / std::sqrt(axis.norm_sq));
    const EdgeCrossing crossing = support_edge_crossing(R, t, a, b, i, j, n, axis.norm_sq);
    if (!crossing.usable) {
      support_edges_closest(R, t, a, b, i, j, n, &best_sq, q_A, q_B);
    } else if (crossing.interior) {
      const double d_sq = (crossing.p_B - crossing.p_A).squaredNorm();
      if (d_sq < best_sq) {
        best_sq = d_sq;
        *q_A = crossing.p_A;
        *q_B = crossing.p_B;
      }
    }
  });
  // Guard only: the optimum is always among the candidates above, so
  // nothing found would mean a rounding accident; all vertices then.
  if (!(best_sq < std::numeric_limits<double>::infinity())) try_vertices(true);
}

// The closest pair of separated boxes, in A's frame; `best` is the most
// separating of the axes examined so far (separation −best.overlap > 0).
// Guesses, in order: (1) the support vertex of one box along the best axis,
// projected onto the other box, then one projection back and forth
// (alternating projection: the distance never grows, and it lands exactly on
// vertex–face, vertex–edge and vertex–vertex optima), each certified as
// above; (2) the crossing of the support edges of the most separating cross
// axis, when both crossing points are inside the edges: its length then
// equals that axis's separation, a lower bound, so it is optimal with no
// check; (3) a few more projection rounds. Else the full enumeration (~2% of
// random separated pairs; in the benchmark pool 59% stop at the first guess).
// The alternating projections' state: the pair, which projection comes
// next, the steps taken and whether the pair is certified.
struct Alternation {
  CandidatePair c;
  bool onto_b = false;
  int step = 0;
  bool found = false;
};

inline void alternate(const Matrix3d& R, const Vector3d& t, const Vector3d& a, const Vector3d& b, double tolerance,
                      int steps, Alternation* s) noexcept {
  for (; s->step < steps && !s->found; ++s->step, s->onto_b = !s->onto_b) {
    if (s->onto_b) {
      project_onto_b(R, t, b, &s->c);
    } else {
      project_onto_a(R, t, a, &s->c);
    }
    s->found = certified(s->c, a, b, tolerance);
  }
}

// closest_separated once its first guess and two alternation steps are not
// certified: the support edges of the most separating cross axis (unless
// `edges_tried`: the caller found they do not cross inside both), more
// projection rounds, else the enumeration.
[[gnu::noinline]] void closest_separated_rest(const Matrix3d& R, const Vector3d& t, const Vector3d& a,
                                              const Vector3d& b, const BestAxis& best, bool edges_examined,
                                              bool edges_tried, double scale, bool tied_support, Alternation* s,
                                              Vector3d* q_A, Vector3d* q_B, Vector3d* u_A) noexcept {
  if (!edges_tried) {
    // The most separating cross axis and its support edges.
    double sep = -best.overlap;
    int best_i = -1;
    int best_j = -1;
    Vector3d n_edge = best.n_A;
    double sin_sq = 0.0;
    if (edges_examined) {
      if (best.kind == AxisKind::kEdge) {
        best_i = best.i;
        best_j = best.j;
        sin_sq = R(next(best_i), best_j) * R(next(best_i), best_j) + R(prev(best_i), best_j) * R(prev(best_i), best_j);
      }
    } else {
      for_each_edge_axis([&](auto I, auto J) {
        constexpr int i = decltype(I)::value;
        constexpr int j = decltype(J)::value;
        if (a[i] == 0.0 || b[j] == 0.0) return;  // a zero-length edge is a vertex
        const EdgeAxis axis = edge_axis<i, j>(R, t, a, b);
        const double raw = axis.raw_overlap;
        // sep(u) = −raw / |u| > sep ⇔ raw < 0 and raw² > sep² |u|².
        if (axis.norm_sq <= kMinEdgeAxisSquaredNorm || raw >= 0.0 || raw * raw <= sep * sep * axis.norm_sq) {
          return;
        }
        const double inv_norm = 1.0 / std::sqrt(axis.norm_sq);
        sep = -raw * inv_norm;
        best_i = i;
        best_j = j;
        sin_sq = axis.norm_sq;
        n_edge = edge_normal(axis, i, inv_norm);
      });
    }
    if (best_i >= 0) {
      const EdgeCrossing crossing = support_edge_crossing(R, t, a, b, best_i, best_j, n_edge, sin_sq);
      if (crossing.usable && crossing.interior) {
        *q_A = crossing.p_A;
        *q_B = crossing.p_B;
        *u_A = crossing.p_B - crossing.p_A;
        return;
      }
    }
  }
  alternate(R, t, a, b, kCertificateTolerance * scale, 2 * kProjectionRounds, s);
  if (s->found) {
    // As in closest_separated.
    if (tied_support || s->step > 0) {
      project_onto_b(R, t, b, &s->c);
      project_onto_a(R, t, a, &s->c);
    }
    *q_A = s->c.p_A;
    *q_B = t + R * s->c.q;
    *u_A = s->c.u;
    return;
  }
  closest_by_enumeration(R, t, a, b, kPruneSlack * scale, q_A, q_B);
  *u_A = *q_B - *q_A;
}

void closest_separated(const Matrix3d& R, const Vector3d& t, const Vector3d& a, const Vector3d& b, const BestAxis& best,
                       bool edges_examined, double scale, Vector3d* q_A, Vector3d* q_B, Vector3d* u_A) noexcept {
  const double tolerance = kCertificateTolerance * scale;
  Alternation s;
  CandidatePair& c = s.c;
  // A support set wider than a vertex (an axis of the box perpendicular to
  // n to kSupportTie) makes the vertex an arbitrary end of it. The
  // certificate bounds the distance, not the witnesses: far apart, a witness
  // anywhere along a short edge passes it (a gap of about edge x distance
  // error), so such a guess gets one more projection each way (below, at
  // the end), which lands on the closest point of that edge or face.
  bool tied_support = false;
  if (best.kind == AxisKind::kFaceB) {
    // A's support vertex along n, onto B.
    for (int k = 0; k < 3; ++k) {
      c.p_A[k] = best.n_A[k] < 0.0 ? -a[k] : a[k];
      tied_support |= std::abs(best.n_A[k]) <= kSupportTie && a[k] > 0.0;
    }
    project_onto_b(R, t, b, &c);
  } else {
    // B's support vertex along −n, onto A.
    const Vector3d g = R.transpose() * best.n_A;
    for (int k = 0; k < 3; ++k) {
      c.q[k] = g[k] > 0.0 ? -b[k] : b[k];
      tied_support |= std::abs(g[k]) <= kSupportTie && b[k] > 0.0;
    }
    project_onto_a(R, t, a, &c);
  }
  s.found = certified(c, a, b, tolerance);
  // Alternate, starting with the projection not done first: a round or
  // two settles most vertex–edge and edge–vertex pairs.
  s.onto_b = best.kind != AxisKind::kFaceB;
  alternate(R, t, a, b, tolerance, 2, &s);
  if (!s.found) {
    closest_separated_rest(R, t, a, b, best, edges_examined, false, scale, tied_support, &s, q_A, q_B, u_A);
    return;
  }
  // A certified pair from a tied support set, or from the alternation
  // (whose last projection leaves the other point lagging): one more
  // projection onto B and back lands on the closest point of the edge or
  // face it lies on (kernels_fuzzer found witnesses 1.2e-7 m off along an
  // edge 4.9e-4 rad from parallel, the distance right).
  if (tied_support || s.step > 0) {
    project_onto_b(R, t, b, &c);
    project_onto_a(R, t, a, &c);
  }
  *q_A = c.p_A;
  *q_B = t + R * c.q;
  *u_A = c.u;  // free of the rounding of the far-apart witnesses
}

// Separated boxes whose best axis is a face and whose other box's support
// set along it is an edge or a face (parallel to that face within
// kSupportTie) lying over the face: the closest points are not unique, the
// distance is the face axis's separation, and the witnesses are the centre
// of the closest set (as for touching faces, so rounding-level tilts do not
// move them to a vertex). Returns false, touching nothing, otherwise.
bool separated_faces_parallel(const Matrix3d& R, const Vector3d& t, const Vector3d& t_B, const Vector3d& a,
                              const Vector3d& b, const BestAxis& best, Vector3d* q_A, Vector3d* q_B) noexcept {
  if (best.kind == AxisKind::kEdge) return false;
  // Cheap test first: some incident axis within kSupportTie of the face plane.
  const bool face_a = best.kind == AxisKind::kFaceA;
  const double tie_height = kSupportTieHeight * (a.sum() + b.sum() + t.cwiseAbs().sum());
  bool tied = false;
  for (int k = 0; k < 3; ++k) {
    const double g = face_a ? R(best.i, k) : R(k, best.j);
    tied |= std::abs(g) <= kSupportTie || std::abs(g) * (face_a ? b[k] : a[k]) <= tie_height;
  }
  if (!tied) return false;
  FaceContactInfo info;
  const double depth = best.overlap;  // negative: the separation
  if (face_a) {
    const Vector3d q = face_contact(a, best.i, best.n_A[best.i], R, t, b, &info);
    if (info.feature == 0 || !info.over_face) return false;
    *q_A = q;
    *q_B = q - depth * best.n_A;
  } else {
    const double sign = -sign_of(t_B[best.j]);
    const Vector3d q_ref = face_contact(b, best.j, sign, R.transpose(), -t_B, a, &info);
    if (info.feature == 0 || !info.over_face) return false;
    *q_B = t + R * q_ref;
    *q_A = *q_B + depth * best.n_A;
  }
  return true;
}

// Row k of M x as Eigen's 3x3 matrix-vector product sums it (rows 0 and 1
// in one packet, left to right; row 2 by its scalar reduction, p0 + (p1 +
// p2)), so that the scalar fast path reproduces the other paths bit for bit.
inline double row_times(const double (&m)[3][3], int k, const double (&x)[3]) noexcept {
  const double p0 = m[k][0] * x[0];
  const double p1 = m[k][1] * x[1];
  const double p2 = m[k][2] * x[2];
  return k < 2 ? (p0 + p1) + p2 : p0 + (p1 + p2);
}

// The witnesses and the normal moved to the world frame by A's pose X
// (Eigen's column-major 4x4 storage), summed as row_times sums R_WA x.
inline void write_world(const double* X, const double (&q_A)[3], const double (&q_B)[3], const double (&n_A)[3],
                        SignedDistanceResult* result) noexcept {
  for (int r = 0; r < 3; ++r) {
    const auto times = [&](const double(&x)[3]) {
      const double p0 = X[r] * x[0];
      const double p1 = X[4 + r] * x[1];
      const double p2 = X[8 + r] * x[2];
      return r < 2 ? (p0 + p1) + p2 : p0 + (p1 + p2);
    };
    result->p_WA[r] = times(q_A) + X[12 + r];
    result->p_WB[r] = times(q_B) + X[12 + r];
    result->n_AB_W[r] = times(n_A);
  }
}

// What the face axes leave for the other paths: B's pose in A's frame, the
// scale and the best face axis.
struct FacePass {
  Matrix3d R_WA;
  Vector3d p_WAo;
  Matrix3d R;
  Vector3d t;
  Matrix3d abs_R;
  Vector3d t_B;
  double scale;
  double contact_gap;
  BestAxis best;
};

// The cases signed_distance's scalar paths leave: separated along a face
// with a tied support set, separated along an edge axis, and the contacts
// that common_contact does not take. Out of line, so that the common cases
// stay short functions.
[[gnu::noinline]] SignedDistanceResult general_case(const FacePass& pass, const Vector3d& a,
                                                    const Vector3d& b) noexcept {
  const Matrix3d& R_WA = pass.R_WA;
  const Vector3d& p_WAo = pass.p_WAo;
  const Matrix3d& R = pass.R;
  const Vector3d& t = pass.t;
  const Matrix3d& abs_R = pass.abs_R;
  const Vector3d& t_B = pass.t_B;
  const double scale = pass.scale;
  const double contact_gap = pass.contact_gap;
  BestAxis best = pass.best;
  const bool edges_examined = -best.overlap <= contact_gap;
  EdgeAxisTable table;  // filled when edges_examined
  if (edges_examined) {
    // An edge axis must get below `threshold` to win. overlap = raw / |u|,
    // so when raw >= 0, raw² >= signed_square(threshold) |u|² rejects it
    // without a square root (the common case: edge axes rarely win); a
    // negative threshold gives −1, which rejects every raw >= 0.
    double threshold = best.overlap - kAxisTieTolerance * scale;
    edge_axis_table(R, abs_R, t, a, b, &table);
    double threshold_sq = signed_square(threshold);
    double best_inv_norm = 0.0;
    for_each_edge_axis([&](auto I, auto J) {
      constexpr int i = decltype(I)::value;
      constexpr int j = decltype(J)::value;
      const double norm_sq = table.norm_sq(i, j);
      const double raw = table.raw_overlap(i, j);
      consider_edge_axis(i, j, raw, norm_sq, threshold, threshold_sq, best, best_inv_norm);
    });
    if (best.kind == AxisKind::kEdge) {
      // The winner's unit normal, built once.
      best.n_A = edge_axis_normal(R, t, best.i, best.j, best_inv_norm);
    }
  }

  SignedDistanceResult result;
  result.distance = 0.0 - best.overlap;  // no −0; replaced on the separated path
  Vector3d q_A = Vector3d::Zero();       // witness on A, A's frame
  Vector3d q_B = Vector3d::Zero();       // witness on B, A's frame
  Vector3d n_A = best.n_A;

  if (-best.overlap > contact_gap && !separated_faces_parallel(R, t, t_B, a, b, best, &q_A, &q_B)) {
    // --- 2. Separated: the closest pair (guessed and certified, else
    // enumerated), see closest_separated.
    Vector3d diff;
    closest_separated(R, t, a, b, best, edges_examined, scale, &q_A, &q_B, &diff);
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
        FaceContactInfo info;
        q_A = face_contact(a, best.i, sign, R, t, b, &info);
        if (info.over_face || !deepest_incident_over_face(a, best.i, sign, R, t, b, &q_A, &q_B)) {
          q_B = q_A - depth * n_A;
        }
        break;
      }
      case AxisKind::kFaceB: {
        // Reference B: its face toward A has outward normal −n.
        const double sign = -sign_of(t_B[best.j]);
        FaceContactInfo info;
        const Matrix3d R_BA = R.transpose();
        Vector3d q_ref = face_contact(b, best.j, sign, R_BA, -t_B, a, &info);
        Vector3d incident;
        if (!info.over_face && deepest_incident_over_face(b, best.j, sign, R_BA, -t_B, a, &q_ref, &incident)) {
          q_B = t + R * q_ref;
          q_A = t + R * incident;
        } else {
          q_B = t + R * q_ref;
          q_A = q_B + depth * n_A;
        }
        break;
      }
      case AxisKind::kEdge: {
        const double sin_sq =
            R(next(best.i), best.j) * R(next(best.i), best.j) + R(prev(best.i), best.j) * R(prev(best.i), best.j);
        const EdgeCrossing crossing = support_edge_crossing(R, t, a, b, best.i, best.j, n_A, sin_sq);
        // A crossing outside an edge (the line's closest point clamped on
        // its own, not re-projected) is not on the other box: the robust
        // segment-segment routine then (kernels_fuzzer: a segment box
        // touching a cube tilted by 1.05e-8 rad at its corner got a witness
        // 5.35e-7 m off the cube, the crossing 3.8e-7 m beyond the edge's end).
        if (crossing.usable && crossing.interior) {
          q_A = crossing.p_A;
        } else {
          double best_sq = std::numeric_limits<double>::infinity();
          Vector3d c_B;
          support_edges_closest(R, t, a, b, best.i, best.j, n_A, &best_sq, &q_A, &c_B);
          // Support edges that miss each other sideways (c_B - q_A not along
          // n) do not touch once B has moved: at a touch, or when the edge
          // axes tie, the winner's edges can be the wrong pair
          // (kernels_fuzzer: a segment box against a cube tilted by 1.05e-8
          // rad near its corner, touching and 3.75 m deep, got witnesses up
          // to 1.9e-7 m off the cube). An axis within the tie whose edges
          // meet gives the contact; its normal goes with it (the distance
          // moves by at most the tie).
          const auto sideways_sq = [](const Vector3d& p, const Vector3d& q, const Vector3d& n) {
            const Vector3d d = q - p;
            return (d - d.dot(n) * n).squaredNorm();
          };
          double miss_sq = sideways_sq(q_A, c_B, n_A);
          if (miss_sq > contact_gap * contact_gap) {
            const double tie = best.overlap + kAxisTieTolerance * scale;
            for (int i = 0; i < 3; ++i) {
              for (int j = 0; j < 3; ++j) {
                const double norm_sq = table.norm_sq(i, j);
                if ((i == best.i && j == best.j) || norm_sq <= kMinEdgeAxisSquaredNorm) continue;
                const double inv_norm = 1.0 / std::sqrt(norm_sq);
                if (!(table.raw_overlap(i, j) * inv_norm <= tie)) continue;
                const Vector3d n = edge_axis_normal(R, t, i, j, inv_norm);
                double sq = std::numeric_limits<double>::infinity();
                Vector3d p;
                Vector3d q;
                support_edges_closest(R, t, a, b, i, j, n, &sq, &p, &q);
                const double miss = sideways_sq(p, q, n);
                if (miss < miss_sq) {
                  miss_sq = miss;
                  q_A = p;
                  n_A = n;
                }
              }
            }
          }
        }
        // The crossing is ill-conditioned along nearly parallel edges, but
        // only along them: q_B stays on B's edge line to rounding.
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

// support_edge_crossing on the scalars of signed_distance, in the same
// operation order: true when the crossing is usable and interior, with its
// points in p_A and p_B (untouched otherwise: the caller's alternation
// state may live there).
inline bool support_edges_cross(const double (&R)[3][3], const double (&t)[3], const double* a, const double* b, int i,
                                int j, const double (&n_A)[3], double sin_sq, double (&p_A)[3],
                                double (&p_B)[3]) noexcept {
  const int i1 = next(i);
  const int i2 = prev(i);
  const int j1 = next(j);
  const int j2 = prev(j);
  const double g1 = R[0][j1] * n_A[0] + R[1][j1] * n_A[1] + R[2][j1] * n_A[2];
  const double g2 = R[0][j2] * n_A[0] + R[1][j2] * n_A[1] + R[2][j2] * n_A[2];
  if (sin_sq < kMinCrossingSinSquared || std::abs(n_A[i1]) <= kSupportTie || std::abs(n_A[i2]) <= kSupportTie ||
      std::abs(g1) <= kSupportTie || std::abs(g2) <= kSupportTie) {
    return false;
  }
  double p0[3];
  p0[i] = 0.0;
  p0[i1] = std::copysign(a[i1], n_A[i1]);
  p0[i2] = std::copysign(a[i2], n_A[i2]);
  const double b1 = std::copysign(b[j1], g1);
  const double b2 = std::copysign(b[j2], g2);
  double m[3];
  double w[3];
  for (int k = 0; k < 3; ++k) {
    m[k] = t[k] - R[k][j1] * b1 - R[k][j2] * b2;
    w[k] = p0[k] - m[k];
  }
  const double w_c = w[0] * R[0][j] + w[1] * R[1][j] + w[2] * R[2][j];
  const double cos_t = R[i][j];
  const double s = (cos_t * w_c - w[i]) / sin_sq;
  const double tau = (w_c - cos_t * w[i]) / sin_sq;
  if (!((std::abs(s) <= a[i]) & (std::abs(tau) <= b[j]))) return false;
  for (int k = 0; k < 3; ++k) {
    p_A[k] = k == i ? s : p0[k];
    p_B[k] = m[k] + tau * R[k][j];
  }
  return true;
}

// face_contact with reference A (kRefA: p_ri = t, R_ri = R) or B (p_ri =
// −t_B, R_ri = R^T) when the incident support set is a vertex over the face,
// on the scalars and in the order of the Eigen code; then the witnesses and
// normal in A's frame as general_case sets them. False, for general_case,
// otherwise.
template <bool kRefA>
inline bool vertex_over_face(const double (&R)[3][3], const double (&t)[3], const double (&t_B)[3], const double* a,
                             const double* b, int axis, double depth, double (&q_A)[3], double (&q_B)[3],
                             double (&n_A)[3]) noexcept {
  const auto R_ri = [&](int r, int c) { return kRefA ? R[r][c] : R[c][r]; };
  const double face_sign = sign_of(kRefA ? t[axis] : t_B[axis]);
  const double sign = kRefA ? face_sign : -face_sign;  // the reference face's outward normal
  const double* h_ref = kRefA ? a : b;
  const double* h_inc = kRefA ? b : a;
  double centre[3];
  for (int r = 0; r < 3; ++r) centre[r] = kRefA ? t[r] : -t_B[r];
  const double tie_height = kSupportTieHeight * ((h_ref[0] + h_ref[1] + h_ref[2]) + (h_inc[0] + h_inc[1] + h_inc[2]) +
                                                 (std::abs(centre[0]) + std::abs(centre[1]) + std::abs(centre[2])));
  for (int k = 0; k < 3; ++k) {
    if (h_inc[k] == 0.0) continue;
    const double g = -sign * R_ri(axis, k);
    if (std::abs(g) <= kSupportTie || std::abs(g) * h_inc[k] <= tie_height) return false;  // an edge or a face
    const double s = std::copysign(1.0, g);
    for (int r = 0; r < 3; ++r) centre[r] += s * (R_ri(r, k) * h_inc[k]);
  }
  const int u = next(axis);
  const int v = prev(axis);
  if (!(std::abs(centre[u]) <= h_ref[u] && std::abs(centre[v]) <= h_ref[v])) return false;  // not over the face
  double q_ref[3];
  q_ref[axis] = sign * h_ref[axis];
  q_ref[u] = centre[u];
  q_ref[v] = centre[v];
  for (int k = 0; k < 3; ++k) {
    if (kRefA) {
      n_A[k] = k == axis ? face_sign : 0.0;
      q_A[k] = q_ref[k];
      q_B[k] = q_A[k] - depth * n_A[k];
    } else {
      n_A[k] = R[k][axis] * face_sign;
      q_B[k] = t[k] + row_times(R, k, q_ref);
      q_A[k] = q_B[k] + depth * n_A[k];
    }
  }
  return true;
}

// The contacts of overlapping or touching boxes in their common forms, on
// the scalars of signed_distance and in the operation order of the Eigen
// code in general_case, so that the answer is the same bit for bit: the 15
// axes as edge_axis_table and its selection, then a face axis whose other
// box has a single support vertex over the face (face_contact with no tied
// axis), or an edge axis whose support edges cross inside both
// (support_edge_crossing, usable and interior); separated along an edge
// axis, separated_along_edge. Returns false, writing nothing, for every
// other case (general_case answers it).
[[gnu::noinline]] void separated_along_edge(const double* X_WA, const double (&R)[3][3], const double (&t)[3],
                                            const double* a, const double* b, double scale, BestAxis best,
                                            double best_inv_norm, SignedDistanceResult* result) noexcept;

[[gnu::noinline]] bool common_contact(const double* X_WA, const double (&R)[3][3], const double (&abs_R)[3][3],
                                      const double (&t)[3], const double (&t_B)[3], const double* a, const double* b,
                                      double scale, BestAxis best, SignedDistanceResult* result) noexcept {
  // edge_axis_table.
  double cross_abs[3][3];  // |(c_k × c_{k+1})[i]|
  for_each_edge_axis([&](auto I, auto K) {
    constexpr int i = decltype(I)::value;
    constexpr int k = decltype(K)::value;
    constexpr int i1 = (i + 1) % 3;
    constexpr int i2 = (i + 2) % 3;
    constexpr int k1 = (k + 1) % 3;
    cross_abs[i][k] = std::abs(R[i1][k] * R[i2][k1] - R[i2][k] * R[i1][k1]);
  });
  double threshold = best.overlap - kAxisTieTolerance * scale;
  double threshold_sq = signed_square(threshold);
  double best_inv_norm = 0.0;
  for_each_edge_axis([&](auto I, auto J) {
    constexpr int i = decltype(I)::value;
    constexpr int j = decltype(J)::value;
    constexpr int i1 = (i + 1) % 3;
    constexpr int i2 = (i + 2) % 3;
    constexpr int j1 = (j + 1) % 3;
    constexpr int j2 = (j + 2) % 3;
    const double h_a = a[i1] * abs_R[i2][j] + a[i2] * abs_R[i1][j];
    const double h_b = b[j1] * cross_abs[i][j] + b[j2] * cross_abs[i][j2];
    const double t_u = R[i1][j] * t[i2] - R[i2][j] * t[i1];
    const double raw = h_a + h_b - std::abs(t_u);
    const double norm_sq = R[i2][j] * R[i2][j] + R[i1][j] * R[i1][j];
    consider_edge_axis(i, j, raw, norm_sq, threshold, threshold_sq, best, best_inv_norm);
  });
  const double depth = best.overlap;
  if (-depth > kContactTolerance * scale) {
    separated_along_edge(X_WA, R, t, a, b, scale, best, best_inv_norm, result);
    return true;
  }
  double q_A[3];
  double q_B[3];
  double n_A[3];
  if (best.kind == AxisKind::kEdge) {
    const int i = best.i;
    const int j = best.j;
    const int i1 = next(i);
    const int i2 = prev(i);
    // edge_axis_normal, then support_edge_crossing.
    const double t_u = R[i1][j] * t[i2] - R[i2][j] * t[i1];
    const double n_scale = best_inv_norm * sign_of(t_u);
    n_A[i] = 0.0;
    n_A[i1] = -R[i2][j] * n_scale;
    n_A[i2] = R[i1][j] * n_scale;
    const double sin_sq = R[i1][j] * R[i1][j] + R[i2][j] * R[i2][j];
    double p_B[3];
    if (!support_edges_cross(R, t, a, b, i, j, n_A, sin_sq, q_A, p_B)) return false;
    for (int k = 0; k < 3; ++k) q_B[k] = q_A[k] - depth * n_A[k];
  } else {
    const bool ok = best.kind == AxisKind::kFaceA
                        ? vertex_over_face<true>(R, t, t_B, a, b, best.i, depth, q_A, q_B, n_A)
                        : vertex_over_face<false>(R, t, t_B, a, b, best.j, depth, q_A, q_B, n_A);
    if (!ok) return false;
  }
  result->distance = 0.0 - depth;  // no −0
  write_world(X_WA, q_A, q_B, n_A, result);
  return true;
}

// Separated along an edge axis (the face axes left the pair near touching):
// what general_case does then, from common_contact's axis selection
// (separated_faces_parallel refuses edge axes, so closest_separated), on
// Eigen types.
void separated_along_edge(const double* X_WA, const double (&R)[3][3], const double (&t)[3], const double* a,
                          const double* b, double scale, BestAxis best, double best_inv_norm,
                          SignedDistanceResult* result) noexcept {
  Matrix3d R_m;
  Matrix3d R_WA;
  Vector3d t_m;
  Vector3d p_WAo;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      R_m(i, j) = R[i][j];
      R_WA(i, j) = X_WA[4 * j + i];
    }
    t_m[i] = t[i];
    p_WAo[i] = X_WA[12 + i];
  }
  const Vector3d a_m(a[0], a[1], a[2]);
  const Vector3d b_m(b[0], b[1], b[2]);
  best.n_A = edge_axis_normal(R_m, t_m, best.i, best.j, best_inv_norm);
  Vector3d q_A;
  Vector3d q_B;
  Vector3d diff;
  closest_separated(R_m, t_m, a_m, b_m, best, true, scale, &q_A, &q_B, &diff);
  const double distance = diff.norm();
  result->distance = distance;
  const Vector3d n_A = distance > 0.0 ? Vector3d(diff / distance) : best.n_A;
  result->p_WA = R_WA * q_A + p_WAo;
  result->p_WB = R_WA * q_B + p_WAo;
  result->n_AB_W = R_WA * n_A;
}

}  // namespace

SignedDistanceResult signed_distance(const Box& box_a, const Box& box_b) noexcept {
  // Everything below is in A's frame: B's axes are the columns of R and its
  // centre is t. Written on scalars, in the operation order of the Eigen
  // expressions the other paths use (dot products summed left to right), so
  // every path sees the same R, t and overlaps bit for bit. (Separated pairs
  // certified at the first guess took 68 ns with the Eigen code, 45 so.)
  const auto& X_A = box_a.X_WB.matrix();
  const auto& X_B = box_b.X_WB.matrix();
  const double* A = X_A.data();  // column-major 4x4: (r, c) at 4c + r
  const double* B = X_B.data();
  const double* a = box_a.half_extents.data();
  const double* b = box_b.half_extents.data();
  double R[3][3];
  double t[3];
  const double d[3] = {B[12] - A[12], B[13] - A[13], B[14] - A[14]};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      R[i][j] = A[4 * i] * B[4 * j] + A[4 * i + 1] * B[4 * j + 1] + A[4 * i + 2] * B[4 * j + 2];
    t[i] = A[4 * i] * d[0] + A[4 * i + 1] * d[1] + A[4 * i + 2] * d[2];
  }
  double abs_R[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) abs_R[i][j] = std::abs(R[i][j]);
  }
  const double scale = (a[0] + a[1] + a[2]) + (b[0] + b[1] + b[2]) + (std::abs(t[0]) + std::abs(t[1]) + std::abs(t[2]));
  const double contact_gap = kContactTolerance * scale;

  // --- 1. Separating axes. overlap(u) = h_A(u) + h_B(u) − |t · u| is how far
  // B must move along ±u to clear A; it is negative when u separates.
  // The minimum by selects, not branches (the winner is data: branches on it
  // mispredict); first wins on ties, and best.i / best.j end as the loops of
  // general_case leave them.
  double best_overlap = std::numeric_limits<double>::infinity();
  int best_i = 0;
  for (int i = 0; i < 3; ++i) {
    const double r_b = b[0] * abs_R[i][0] + (b[1] * abs_R[i][1] + b[2] * abs_R[i][2]);  // as Eigen's strided dot
    const double overlap = a[i] + r_b - std::abs(t[i]);
    const bool better = overlap < best_overlap;
    best_overlap = better ? overlap : best_overlap;
    best_i = better ? i : best_i;
  }
  double t_B[3];  // B's centre on B's axes
  int best_j = 0;
  bool face_b = false;
  for (int j = 0; j < 3; ++j) {
    t_B[j] = R[0][j] * t[0] + R[1][j] * t[1] + R[2][j] * t[2];
    const double r_a = a[0] * abs_R[0][j] + a[1] * abs_R[1][j] + a[2] * abs_R[2][j];
    const double overlap = b[j] + r_a - std::abs(t_B[j]);
    const bool better = overlap < best_overlap;
    best_overlap = better ? overlap : best_overlap;
    best_j = better ? j : best_j;
    face_b = face_b || better;
  }
  BestAxis best;
  best.overlap = best_overlap;
  best.kind = face_b ? AxisKind::kFaceB : AxisKind::kFaceA;
  best.i = best_i;
  best.j = best_j;
  const bool face_a = best.kind == AxisKind::kFaceA;
  const double face_sign = sign_of(face_a ? t[best.i] : t_B[best.j]);

  // Separated along the best face, beyond the contact tolerance, with the
  // other box's support along it a single vertex (no axis tied, as in
  // separated_faces_parallel's first test): the first guess of
  // closest_separated, the support vertex projected onto the face's box, is
  // certified for most such pairs and is then the answer, computed here as
  // project_onto_a / project_onto_b and certified() do.
  if (-best.overlap > contact_gap) {
    const double tie_height = kSupportTieHeight * scale;
    bool tied = false;
    for (int k = 0; k < 3; ++k) {
      const double g = face_a ? R[best.i][k] : R[k][best.j];
      tied |= std::abs(g) <= kSupportTie || std::abs(g) * (face_a ? b[k] : a[k]) <= tie_height;
    }
    if (!tied) {
      // The pair as in CandidatePair; p_B = t + R q is formed when needed.
      double p_A[3];
      double q[3];
      double u[3];
      double v[3];
      const auto onto_a = [&] {  // project_onto_a
        for (int k = 0; k < 3; ++k) {
          const double p_B = t[k] + row_times(R, k, q);
          p_A[k] = std::min(std::max(p_B, -a[k]), a[k]);
          u[k] = p_B - p_A[k];
        }
        for (int k = 0; k < 3; ++k) v[k] = R[0][k] * u[0] + R[1][k] * u[1] + R[2][k] * u[2];
      };
      const auto onto_b = [&] {  // project_onto_b
        const double w[3] = {p_A[0] - t[0], p_A[1] - t[1], p_A[2] - t[2]};
        for (int k = 0; k < 3; ++k) {
          const double x = R[0][k] * w[0] + R[1][k] * w[1] + R[2][k] * w[2];
          q[k] = std::min(std::max(x, -b[k]), b[k]);
          v[k] = q[k] - x;
        }
        for (int k = 0; k < 3; ++k) u[k] = row_times(R, k, v);
      };
      const double tolerance = kCertificateTolerance * scale;
      double u_sq = 0.0;
      const auto certified_now = [&] {  // certified()
        const double gap = ((std::abs(u[0]) * a[0] + std::abs(u[1]) * a[1] + std::abs(u[2]) * a[2]) -
                            (u[0] * p_A[0] + u[1] * p_A[1] + u[2] * p_A[2])) +
                           ((std::abs(v[0]) * b[0] + std::abs(v[1]) * b[1] + std::abs(v[2]) * b[2]) +
                            (v[0] * q[0] + v[1] * q[1] + v[2] * q[2]));
        u_sq = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        return u_sq > 0.0 && (gap <= 0.0 || gap * gap <= tolerance * tolerance * u_sq);
      };
      if (face_a) {
        // B's support vertex along −n, n = face_sign · e_i, onto A.
        for (int k = 0; k < 3; ++k) q[k] = R[best.i][k] * face_sign > 0.0 ? -b[k] : b[k];
        onto_a();
      } else {
        // A's support vertex along n = face_sign · c_j, onto B.
        for (int k = 0; k < 3; ++k) p_A[k] = R[k][best.j] * face_sign < 0.0 ? -a[k] : a[k];
        onto_b();
      }
      bool found = certified_now();
      // closest_separated's two alternation steps, then, once certified,
      // its extra projection each way after a step.
      bool next_onto_b = face_a;
      int step = 0;
      for (; step < 2 && !found; ++step, next_onto_b = !next_onto_b) {
        if (next_onto_b) {
          onto_b();
        } else {
          onto_a();
        }
        found = certified_now();
      }
      if (found) {
        if (step > 0) {
          onto_b();
          onto_a();
          u_sq = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        }
        double p_B[3];
        for (int k = 0; k < 3; ++k) p_B[k] = t[k] + row_times(R, k, q);
        SignedDistanceResult result;
        const double distance = std::sqrt(u_sq);
        result.distance = distance;
        // distance >= the separation > contact_gap, far above rounding.
        const double n[3] = {u[0] / distance, u[1] / distance, u[2] / distance};
        write_world(A, p_A, p_B, n, &result);
        return result;
      }
      // closest_separated_rest's first try: the support edges of the most
      // separating cross axis (edge_axis), when they cross inside both.
      double sep = -best.overlap;
      int best_i = -1;
      int best_j = -1;
      double sin_sq = 0.0;
      double n_edge[3];
      for_each_edge_axis([&](auto I, auto J) {
        constexpr int i = decltype(I)::value;
        constexpr int j = decltype(J)::value;
        constexpr int i1 = (i + 1) % 3;
        constexpr int i2 = (i + 2) % 3;
        constexpr int j1 = (j + 1) % 3;
        constexpr int j2 = (j + 2) % 3;
        if (a[i] == 0.0 || b[j] == 0.0) return;  // a zero-length edge is a vertex
        const double u1 = -R[i2][j];
        const double u2 = R[i1][j];
        const double norm_sq = u1 * u1 + u2 * u2;
        const double h_a = a[i1] * std::abs(u1) + a[i2] * std::abs(u2);
        const double h_b =
            b[j1] * std::abs(u1 * R[i1][j1] + u2 * R[i2][j1]) + b[j2] * std::abs(u1 * R[i1][j2] + u2 * R[i2][j2]);
        const double t_u = u1 * t[i1] + u2 * t[i2];
        const double raw = h_a + h_b - std::abs(t_u);
        if (norm_sq <= kMinEdgeAxisSquaredNorm || raw >= 0.0 || raw * raw <= sep * sep * norm_sq) return;
        const double inv_norm = 1.0 / std::sqrt(norm_sq);
        sep = -raw * inv_norm;
        best_i = i;
        best_j = j;
        sin_sq = norm_sq;
        const double n_scale = inv_norm * sign_of(t_u);  // edge_normal
        n_edge[i] = 0.0;
        n_edge[i1] = u1 * n_scale;
        n_edge[i2] = u2 * n_scale;
      });
      double p_B[3];
      if (best_i >= 0 && support_edges_cross(R, t, a, b, best_i, best_j, n_edge, sin_sq, p_A, p_B)) {
        for (int k = 0; k < 3; ++k) u[k] = p_B[k] - p_A[k];
        SignedDistanceResult result;
        const double distance = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        result.distance = distance;
        // distance >= the separation > contact_gap, far above rounding.
        const double n[3] = {u[0] / distance, u[1] / distance, u[2] / distance};
        write_world(A, p_A, p_B, n, &result);
        return result;
      }
      // Not certified yet: the rest of closest_separated, from this state.
      Matrix3d R_m;
      Vector3d t_m;
      Alternation s;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) R_m(i, j) = R[i][j];
        t_m[i] = t[i];
        s.c.p_A[i] = p_A[i];
        s.c.q[i] = q[i];
        s.c.u[i] = u[i];
        s.c.v[i] = v[i];
      }
      s.onto_b = next_onto_b;
      s.step = step;
      best.n_A = face_a ? Vector3d(Vector3d::Unit(best.i) * face_sign) : Vector3d(R_m.col(best.j) * face_sign);
      Vector3d q_A;
      Vector3d q_B;
      Vector3d diff;
      closest_separated_rest(R_m, t_m, box_a.half_extents, box_b.half_extents, best, false, true, scale, false, &s,
                             &q_A, &q_B, &diff);
      SignedDistanceResult result;
      const double distance = diff.norm();
      result.distance = distance;
      const Vector3d n_A = distance > 0.0 ? Vector3d(diff / distance) : best.n_A;
      const Matrix3d R_WA_m = box_a.X_WB.linear();
      result.p_WA = R_WA_m * q_A + box_a.X_WB.translation();
      result.p_WB = R_WA_m * q_B + box_a.X_WB.translation();
      result.n_AB_W = R_WA_m * n_A;
      return result;
    }
  }

  if (-best.overlap <= contact_gap) {
    SignedDistanceResult result;
    if (common_contact(A, R, abs_R, t, t_B, a, b, scale, best, &result)) return result;
  }

  FacePass pass;
  pass.R_WA = box_a.X_WB.linear();
  pass.p_WAo = box_a.X_WB.translation();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      pass.R(i, j) = R[i][j];
      pass.abs_R(i, j) = abs_R[i][j];
    }
    pass.t[i] = t[i];
    pass.t_B[i] = t_B[i];
  }
  pass.scale = scale;
  pass.contact_gap = contact_gap;
  // The best face's normal, built once.
  best.n_A = face_a ? Vector3d(Vector3d::Unit(best.i) * face_sign) : Vector3d(pass.R.col(best.j) * face_sign);
  pass.best = best;
  return general_case(pass, box_a.half_extents, box_b.half_extents);
}

}  // namespace clearance
