// Capsule–box signed distance; the algorithm and its degenerate
// configurations are documented in capsule_box.h.
#include "clearance/kernels/capsule_box.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/geometry_primitives.h"

namespace clearance {
namespace {

// The frame changes stay Eigen expressions (written element by element they
// measured ~50% slower, likely store-forwarding stalls); the rest works on the
// coordinates as plain doubles, the separating axes without arrays indexed
// by a run-time axis, and the choice of the deepest axis with selects.

// A separating-axis gap at or below this fraction of the coordinate scale is
// treated as touching (the frame change alone costs a few ulps of the scale,
// and below ~500 ulps the closest-point direction is noise): the distance
// error this makes is at most the gap itself, within the 1e-12 target.
constexpr double kTouchTolerance = detail::kCapsuleBoxTouchTolerance;

// The largest scale (below) in the valid range (shapes.h): a box-frame
// coordinate of the core is within |P − p_WBo| <= 2·√3·kMaxCoordinate, a
// half extent within kMaxShapeSize.
constexpr double kMaxScale = 4.0 * kMaxCoordinate;

// The normal's correction at an interior closest core point is accepted up
// to this times the scale: a few tens of ulps, what rounding of t* produces.
constexpr double kRoundingChange = 1e-13;

// ... and to this fraction of the gap: the legitimate tilt is ulp/gap, small
// unless the gap itself is within a few ulps.
constexpr double kMaxRelativeChange = 1e-2;

// A slab's crossings are computed only when the core's coordinate comes
// within this fraction of (|p_k| + |q_k| + h_k) of a bound: far above the
// rounding of p_k, q_k and d_k, so a skipped slab has no rounded crossing in
// (0, 1) either.
constexpr double kCrossingMargin = 1e-12;

// |d_k| <= this · |d|: the segment is parallel to face k and its whole
// clipped length touches; the witness chosen then is off the true support
// point by at most this · |d|.
constexpr double kParallelTolerance = 1e-13;

// (kParallelTolerance |d|)²: coordinate k of the core is parallel to face k
// when d_k² is at or below it.
inline double parallel_squared(const double d[3]) noexcept {
  return kParallelTolerance * kParallelTolerance * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

// |e_i × d|² <= this · |d|²: d is parallel to box axis i (angle < 1e-15 rad)
// and the cross axis is skipped; the face axes then bound the depth, too large
// by at most angle · |d|.
constexpr double kCrossAxisSquaredTolerance = detail::kSquaredEpsilon;

// A cross axis is also skipped when |e_i × d|² <= kNormalisableSquaredNorm:
// a subnormal square normalises it inexactly (kernels_fuzzer: a 5e-160 m core
// in a box gave |n| = 0.99913 and a depth 8.7 m off), and the face axes then
// bound the depth to within |e_i × d| <= 1e-100 m.
inline bool cross_axis_used(double uu, double dd) noexcept {
  return uu > kCrossAxisSquaredTolerance * dd && uu > detail::kNormalisableSquaredNorm;
}

inline double clamp_to(double x, double h) noexcept { return std::min(std::max(x, -h), h); }

// Shrinks [t0, t1] to the parameters t of p + t·d with |p + t·d| <= h (one
// slab of the Liang–Barsky clip). Leaves t0 > t1 when the range is empty.
inline void clip_to_slab(double p, double d, double h, double& t0, double& t1) noexcept {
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

// The answer in the box frame, moved to the world frame at the end; the
// capsule witness is then p_WB − distance·n_AB_W (s + r·n when separated,
// p_BB + depth·n when overlapping, up to rounding).
struct BoxFrameResult {
  double distance;
  double p_BB[3];
  double n_AB_B[3];
};

// The cyclic successors of axis i: (i, kNext[i], kNextNext[i]) is (x, y, z)
// up to rotation.
constexpr int kNext[3] = {1, 2, 0};
constexpr int kNextNext[3] = {2, 0, 1};

// g'(t)/2 = Σ_k d_k·(x_k − clamp_k(x_k)) at x = p + t·d.
inline double half_slope(const double p[3], const double d[3], const double h[3], double t) noexcept {
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double x = p[k] + t * d[k];
    sum += (x - clamp_to(x, h[k])) * d[k];
  }
  return sum;
}

// The root in (0, 1) of g'(t)/2 = Σ_k d_k·(x_k − clamp_k(x_k)), given
// g'(0) < 0 < g'(1). g' is linear between the at most 6 parameters where a
// coordinate crosses ±h_k: locate the piece by the sign of g' at the sorted
// crossings (g' is non-decreasing), then solve the linear equation on it.
// (A branch-free sorting network and binary search were tried: fewer
// mispredictions under callgrind's model, but slower on real hardware.)
inline double interior_minimiser(const double p[3], const double q[3], const double d[3], const double h[3]) noexcept {
  double cut[8];
  int count = 0;
  cut[count++] = 0.0;  // sorted crossings strictly inside (0, 1)
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) continue;
    // A slab whose bounds the core clearly does not reach on either side
    // has no crossing in (0, 1), and needs no division: the margin keeps
    // every rounded crossing that the division could put inside (0, 1).
    const double margin = kCrossingMargin * (std::abs(p[k]) + std::abs(q[k]) + h[k]);
    const double low = std::min(p[k], q[k]);
    const double high = std::max(p[k], q[k]);
    if ((low > h[k] + margin || high < -h[k] - margin) || (low > -h[k] + margin && high < h[k] - margin)) continue;
    const double inv = 1.0 / d[k];
    for (const double bound : {-h[k], h[k]}) {
      const double t = (bound - p[k]) * inv;
      if (!(t > 0.0 && t < 1.0)) continue;
      int m = count++;
      for (; m > 1 && cut[m - 1] > t; --m) cut[m] = cut[m - 1];
      cut[m] = t;
    }
  }
  cut[count++] = 1.0;
  // First piece [cut[m], cut[m + 1]] whose right end has g' >= 0.
  int m = 0;
  while (m + 2 < count && half_slope(p, d, h, cut[m + 1]) < 0.0) ++m;
  const double t_lo = cut[m];
  const double t_hi = cut[m + 1];
  const double t_mid = 0.5 * (t_lo + t_hi);
  // On the piece each coordinate is clamped to a fixed bound b_k or free:
  // g'/2 = Σ_clamped d_k (p_k + t d_k − b_k), zero at t below.
  double numerator = 0.0;
  double denominator = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double x_mid = p[k] + t_mid * d[k];
    const double bound = clamp_to(x_mid, h[k]);
    const double clamped = bound != x_mid ? 1.0 : 0.0;
    numerator += clamped * (d[k] * (bound - p[k]));
    denominator += clamped * (d[k] * d[k]);
  }
  return denominator > 0.0 ? std::clamp(numerator / denominator, t_lo, t_hi) : t_mid;
}

// The core P–Q (box frame) is separated from the box {|x| <= h}. Along the
// segment x(t) = p + t·d, g(t) = |x(t) − clamp(x(t))|² (Ericson 5.1.3) is
// convex and C¹, and g'(t)/2 = Σ_k d_k·(x_k − clamp_k(x_k)) is continuous
// and non-decreasing: its sign at the ends picks an end, else its root is
// found exactly (interior_minimiser). The closest points are s = x(t*) and
// b = clamp(s), so b − s lies in the box's normal cone at b by
// construction. Unlike segment–edge closest points this stays accurate for
// a core nearly parallel to an edge (flat g, but g(t*) well computed).
// Returns false only when the gap underflows to zero: the caller then takes
// the separating axis' normal (out.distance = −r and p_BB are set).
// The closest core points are not unique when the segment runs parallel
// (|d_k| <= kParallelTolerance · |d|) to every face it is outside of at
// x(t_star): g is then flat, to rounding, over the parameters where the other
// coordinates stay within their slabs, and a rounding-level tilt would move
// t_star to either end of that run. Returns true and the run's midpoint in
// t_mid in that case, so the witness stays put. The distance reported is
// still the minimum's; the witnesses there are off their surfaces by at most
// kParallelTolerance · |d|.
inline bool tied_run_midpoint(const double p[3], const double d[3], const double h[3], double t_star,
                              double* t_mid) noexcept {
  const double tie_sq = parallel_squared(d);
  double t0 = 0.0;
  double t1 = 1.0;
  bool flat_outside = false;
  for (int k = 0; k < 3; ++k) {
    const bool parallel = d[k] * d[k] <= tie_sq;
    const double excess = std::abs(p[k] + t_star * d[k]) - h[k];
    // A crossing coordinate at its bound (to rounding) ends the run there;
    // one clearly outside makes g curve at t_star: the minimiser is unique.
    if (!parallel && excess > kParallelTolerance * (std::abs(p[k]) + std::abs(d[k]) + h[k])) return false;
    const bool outside = excess > 0.0;
    if (parallel) {
      flat_outside = flat_outside || outside;
    } else {
      clip_to_slab(p[k], d[k], h[k], t0, t1);
    }
  }
  if (!flat_outside || !(t1 > t0)) return false;
  *t_mid = 0.5 * (t0 + t1);
  return true;
}

inline bool separated_core(const double p[3], const double q[3], const double d[3], const double h[3], double radius,
                           double max_change, BoxFrameResult& out) noexcept {
  const double slope_0 = half_slope(p, d, h, 0.0);
  double s[3];
  double e[3];
  double direction[3];
  double length_sq = 0.0;
  const bool interior = slope_0 < 0.0 && half_slope(p, d, h, 1.0) > 0.0;
  const double t_end = slope_0 < 0.0 ? 1.0 : 0.0;
  const double t_star = interior ? interior_minimiser(p, q, d, h) : t_end;
  double t_tied = 0.0;
  double tied_core_distance = -1.0;  // the minimum's, when the witness moves to the run's middle
  if (tied_run_midpoint(p, d, h, t_star, &t_tied)) {
    double min_sq = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double x = p[k] + t_star * d[k];
      min_sq += (clamp_to(x, h[k]) - x) * (clamp_to(x, h[k]) - x);
      s[k] = p[k] + t_tied * d[k];
      out.p_BB[k] = clamp_to(s[k], h[k]);
      e[k] = out.p_BB[k] - s[k];
      direction[k] = e[k];
      length_sq += e[k] * e[k];
    }
    tied_core_distance = std::sqrt(min_sq);
  } else if (interior) {
    for (int k = 0; k < 3; ++k) {
      s[k] = t_star == 1.0 ? q[k] : p[k] + t_star * d[k];
      out.p_BB[k] = clamp_to(s[k], h[k]);
      e[k] = out.p_BB[k] - s[k];
      direction[k] = e[k];
    }
    const double ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    length_sq = ee;
    // e = b − s is exactly zero in the unclamped coordinates, so its
    // direction already lies in the box's normal cone at b. At an interior
    // core point the normal must also be perpendicular to d; rounding of t*
    // (~ulp) tilts e by ~ulp/|e|, a large angle when the core nearly
    // touches, so d's part in the clamped coordinates is projected out: the
    // normal then meets both optimality conditions and p_WA stays on the
    // capsule. Skipped when a coordinate sits exactly on its bound with
    // d_k != 0 (that face's multiplier balances e·d; e is right as is) or
    // when the change exceeds rounding (no interior optimum at this point).
    if (t_star > 0.0 && t_star < 1.0) {
      double w[3];
      bool on_bound = false;
      for (int k = 0; k < 3; ++k) {
        w[k] = e[k] == 0.0 ? 0.0 : d[k];
        on_bound = on_bound || (e[k] == 0.0 && d[k] != 0.0 && std::abs(s[k]) == h[k]);
      }
      const double ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
      if (!on_bound && ww > 0.0) {
        // Kept only while it is a rounding-sized tilt that leaves every
        // component's sign (so the normal cone at b): a core nearly parallel
        // to the feature makes w tiny and the correction meaningless.
        const double f = (e[0] * w[0] + e[1] * w[1] + e[2] * w[2]) / ww;
        double change_sq = 0.0;
        double projected[3];
        bool same_signs = true;
        for (int k = 0; k < 3; ++k) {
          const double change = f * w[k];
          change_sq += change * change;
          projected[k] = e[k] - change;
          same_signs = same_signs && projected[k] * e[k] >= 0.0;
        }
        // min(max_change, kMaxRelativeChange |e|)², without the square root.
        const double limit_sq = std::min(max_change * max_change, kMaxRelativeChange * kMaxRelativeChange * ee);
        if (change_sq <= limit_sq && same_signs) {
          length_sq = 0.0;
          for (int k = 0; k < 3; ++k) {
            direction[k] = projected[k];
            length_sq += projected[k] * projected[k];
          }
        }
      }
    }
  } else {
    // g' >= 0 at P: t* = 0; g' <= 0 at Q: t* = 1.
    const double* end = slope_0 < 0.0 ? q : p;
    for (int k = 0; k < 3; ++k) {
      s[k] = end[k];
      out.p_BB[k] = clamp_to(s[k], h[k]);
      e[k] = out.p_BB[k] - s[k];
      direction[k] = e[k];
      length_sq += e[k] * e[k];
    }
  }
  const double length = std::sqrt(length_sq);
  // Only an underflowing gap reaches zero here (the axis test left a gap
  // above the touch tolerance); its separating axis then gives the normal.
  if (!(length > 0.0)) {
    out.distance = -radius;
    return false;
  }
  const double inv = 1.0 / length;
  double core_distance = 0.0;
  for (int k = 0; k < 3; ++k) {
    out.n_AB_B[k] = direction[k] * inv;
    core_distance += e[k] * out.n_AB_B[k];
  }
  out.distance = (tied_core_distance >= 0.0 ? tied_core_distance : core_distance) - radius;
  return true;
}

// Unit normal n_AB_B of the first separating axis (faces x, y, z, then
// e_x × d, e_y × d, e_z × d), pointing −u when moving B along −u clears it
// (`lo` the smaller side). Only for a gap that underflowed to zero.
void separating_axis_normal(const double p[3], const double q[3], const double d[3], const double h[3], double touch,
                            double n[3]) noexcept {
  n[0] = n[1] = n[2] = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = h[k] - std::min(p[k], q[k]);
    const double hi = h[k] + std::max(p[k], q[k]);
    if (std::min(lo, hi) < -touch) {
      n[k] = lo < hi ? -1.0 : 1.0;
      return;
    }
  }
  const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  for (int i = 0; i < 3; ++i) {
    const int j = kNext[i];
    const int l = kNextNext[i];
    const double u_j = -d[l];
    const double u_l = d[j];
    const double uu = u_j * u_j + u_l * u_l;
    if (!cross_axis_used(uu, dd)) continue;
    const double support = h[j] * std::abs(u_j) + h[l] * std::abs(u_l);
    const double pu = p[j] * u_j + p[l] * u_l;
    const double qu = q[j] * u_j + q[l] * u_l;
    const double lo = support - std::min(pu, qu);
    const double hi = support + std::max(pu, qu);
    const double gap = std::min(lo, hi);
    if (gap < 0.0 && gap * gap > touch * touch * uu) {
      const double f = (lo < hi ? -1.0 : 1.0) / std::sqrt(uu);
      n[j] = f * u_j;
      n[l] = f * u_l;
      return;
    }
  }
}

// The box-frame answer moved to the world frame; the capsule witness is
// p_WB − distance·n_AB_W (see BoxFrameResult).
SignedDistanceResult in_world(const Eigen::Isometry3d& X_WB, const BoxFrameResult& out) noexcept {
  const auto R_WB = X_WB.linear();
  const auto p_WBo = X_WB.translation();
  SignedDistanceResult result;
  result.distance = out.distance;
  result.p_WB = R_WB * Eigen::Vector3d(out.p_BB[0], out.p_BB[1], out.p_BB[2]) + p_WBo;
  result.n_AB_W = R_WB * Eigen::Vector3d(out.n_AB_B[0], out.n_AB_B[1], out.n_AB_B[2]);
  result.p_WA = result.p_WB - out.distance * result.n_AB_W;
  return result;
}

// The common case, answered without separated_core's general machinery: the
// core is separated by a face axis, its closest point is an end (g'(0) >= 0
// or g'(1) <= 0, in step 2's terms) off the box, and no coordinate of the
// core is parallel to a face (tied_run_midpoint's case). Returns false
// otherwise (`out` then holds nothing of use).
inline bool separated_at_an_end(const double p[3], const double q[3], const double d[3], const double h[3],
                                double radius, BoxFrameResult& out) noexcept {
  const double slope_0 = half_slope(p, d, h, 0.0);
  const bool at_q = slope_0 < 0.0;
  if (at_q && half_slope(p, d, h, 1.0) > 0.0) return false;
  const double tie_sq = parallel_squared(d);
  if (!(d[0] * d[0] > tie_sq && d[1] * d[1] > tie_sq && d[2] * d[2] > tie_sq)) return false;
  const double* end = at_q ? q : p;
  double e[3];
  double length_sq = 0.0;
  for (int k = 0; k < 3; ++k) {
    out.p_BB[k] = clamp_to(end[k], h[k]);
    e[k] = out.p_BB[k] - end[k];
    length_sq += e[k] * e[k];
  }
  if (!(length_sq > detail::kNormalisableSquaredNorm)) return false;
  const double length = std::sqrt(length_sq);
  // The reciprocal beside the square root, not after it: the kernel is
  // latency-bound, and |e| itself is the core distance.
  const double inv = detail::inverse_of_root(length, length_sq);
  for (int k = 0; k < 3; ++k) out.n_AB_B[k] = e[k] * inv;
  out.distance = length - radius;
  return true;
}

}  // namespace

SignedDistanceResult signed_distance(const Capsule& a, const Box& b) noexcept {
  // Blocks of the pose, not copies (binding linear() to a Matrix3d
  // reference copied it).
  const auto R_WB = b.X_WB.linear();
  const auto p_WBo = b.X_WB.translation();
  const double r = a.radius;
  // The segment in B; p, q, d, h name the coordinates below.
  const Eigen::Vector3d p_B = R_WB.transpose() * (a.p_WP - p_WBo);
  const Eigen::Vector3d q_B = R_WB.transpose() * (a.p_WQ - p_WBo);
  const Eigen::Vector3d d_B = q_B - p_B;
  const double* p = p_B.data();
  const double* q = q_B.data();
  const double* d = d_B.data();
  const double* h = b.half_extents.data();

  // Separating axes of segment and box (Ericson 4.4.2, 5.2.1). For an
  // axis u, lo = h_B(u) − min_core(u·x) is how far B must move along −u, and
  // hi = h_B(u) + max_core(u·x) how far along +u, to clear the core. The
  // Minkowski difference box ⊕ (−core) is a zonotope whose facet normals all
  // lie among the 3 face axes and the 3 axes e_i × d, so when no axis
  // separates, min over these axes of min(lo, hi) is the core's depth. All
  // axes are tested without branching on which one separates (only the rare
  // underflow fallback needs to know, and recomputes it).
  double lo[6];
  double hi[6];
  double face_gap = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    lo[k] = h[k] - std::min(p[k], q[k]);
    hi[k] = h[k] + std::max(p[k], q[k]);
    face_gap = std::min(face_gap, std::min(lo[k], hi[k]));
  }
  // A face gap beyond the largest touch tolerance separates whatever the
  // scale, so the common case is answered before the scale is found.
  BoxFrameResult out;
  if (face_gap < -kTouchTolerance * kMaxScale && separated_at_an_end(p, q, d, h, r, out)) {
    return in_world(b.X_WB, out);
  }
  const double scale = std::max(std::max(p_B.cwiseAbs().maxCoeff(), q_B.cwiseAbs().maxCoeff()),
                                std::max(b.half_extents.maxCoeff(), p_WBo.cwiseAbs().maxCoeff()));
  const double touch = kTouchTolerance * scale;
  bool separated = face_gap < -touch;
  // Cross axes e_i × d from components (no cancellation): e_x × d =
  // (0, −d_z, d_y), e_y × d = (d_z, 0, −d_x), e_z × d = (−d_y, d_x, 0), i.e.
  // u_j = −d_l, u_l = d_j for the cyclic (i, j, l). The gaps are not yet
  // normalised: the test lo < −touch·|u| is done squared. norm_sq = 0 marks
  // an axis skipped (d along e_i).
  double norm_sq[3] = {0.0, 0.0, 0.0};
  if (!separated) {
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    for (int i = 0; i < 3; ++i) {
      const int j = kNext[i];
      const int l = kNextNext[i];
      const double u_j = -d[l];
      const double u_l = d[j];
      const double uu = u_j * u_j + u_l * u_l;
      const bool used = cross_axis_used(uu, dd);
      norm_sq[i] = used ? uu : 0.0;
      const double support = h[j] * std::abs(u_j) + h[l] * std::abs(u_l);
      const double pu = p[j] * u_j + p[l] * u_l;
      const double qu = q[j] * u_j + q[l] * u_l;
      lo[3 + i] = support - std::min(pu, qu);
      hi[3 + i] = support + std::max(pu, qu);
      const double gap = std::min(lo[3 + i], hi[3 + i]);
      separated = separated || (used && gap < 0.0 && gap * gap > touch * touch * uu);
    }
  }

  if (separated) {
    if (!separated_core(p, q, d, h, r, kRoundingChange * scale, out)) {
      separating_axis_normal(p, q, d, h, touch, out.n_AB_B);
    }
  } else {
    // Core touches or crosses the box. Ties: lowest axis index first (faces
    // x, y, z, then e_x × d, e_y × d, e_z × d), lo before hi. A cross axis
    // must beat the best face by the touch tolerance: one that is a face
    // axis up to rounding (d in a coordinate plane) has no edge contact.
    // code = 2·axis + (1 for the hi side); the selects compile to cmov/min.
    int code = 0;
    double best_overlap = lo[0];
    for (int k = 0; k < 3; ++k) {
      const bool take_lo = lo[k] < best_overlap;
      code = take_lo ? 2 * k : code;
      best_overlap = take_lo ? lo[k] : best_overlap;
      const bool take_hi = hi[k] < best_overlap;
      code = take_hi ? 2 * k + 1 : code;
      best_overlap = take_hi ? hi[k] : best_overlap;
    }
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    double inv_norm[3];
    for (int i = 0; i < 3; ++i) {
      inv_norm[i] = 1.0 / std::sqrt(norm_sq[i] > 0.0 ? norm_sq[i] : 1.0);
      const int k = 3 + i;
      const double o_lo = norm_sq[i] > 0.0 ? lo[k] * inv_norm[i] : kInfinity;
      const double o_hi = norm_sq[i] > 0.0 ? hi[k] * inv_norm[i] : kInfinity;
      const double margin = code < 6 ? touch : 0.0;
      const bool take_lo = o_lo + margin < best_overlap;
      code = take_lo ? 2 * k : code;
      best_overlap = take_lo ? o_lo : best_overlap;
      const bool take_hi = o_hi + (code == 2 * k ? 0.0 : margin) < best_overlap;
      code = take_hi ? 2 * k + 1 : code;
      best_overlap = take_hi ? o_hi : best_overlap;
    }
    const int best = code >> 1;
    const double depth = r + best_overlap;
    const double sign = (code & 1) != 0 ? 1.0 : -1.0;
    double* n = out.n_AB_B;
    double* box_point = out.p_BB;
    n[0] = n[1] = n[2] = 0.0;
    // Deepest points: a core point s of the core's support set along n with
    // s − overlap·n on the box's support set along −n (it exists: the
    // closest boundary point of the zonotope lies on the minimising facet).
    if (best < 3) {
      // Box support set along −n: the face x_k = −sign·h_k.
      const int k = best;
      const int j = kNext[k];
      const int l = kNextNext[k];
      n[k] = sign;
      // Core points over the face (its bounds widened by the touch tolerance,
      // so a core lying in a bounding plane up to rounding counts as over
      // it): t in [t0, t1]. Not parallel to the face: the support point along
      // n is the core's endpoint on n's side, moved into [t0, t1] when
      // rounding or a near-tie with an edge axis left it just off the face
      // (the clip is skipped when that endpoint is over the face: it cannot
      // move it). Parallel: the whole core is support; the middle of
      // [t0, t1] is taken. Touching at a corner or edge makes the range a
      // point, and rounding can leave t0 just above t1: the middle of the
      // two, kept in [0, 1].
      double t = sign * d[k] > 0.0 ? 1.0 : 0.0;
      const double* end = t == 1.0 ? q : p;
      const bool parallel = d[k] * d[k] <= parallel_squared(d);
      const bool end_over_face = std::abs(end[j]) <= h[j] + touch && std::abs(end[l]) <= h[l] + touch;
      for (int c = 0; c < 3; ++c) box_point[c] = end[c];
      if (parallel || !end_over_face) {
        double t0 = 0.0;
        double t1 = 1.0;
        clip_to_slab(p[j], d[j], h[j] + touch, t0, t1);
        clip_to_slab(p[l], d[l], h[l] + touch, t0, t1);
        if (parallel) {
          t = 0.5 * (std::min(t0, 1.0) + std::max(t1, 0.0));
        } else if (t0 <= t1) {
          t = std::clamp(t, t0, t1);
        }
        for (int c = 0; c < 3; ++c) box_point[c] = t == 1.0 ? q[c] : p[c] + t * d[c];
      }
      box_point[k] = -sign * h[k];
      box_point[j] = clamp_to(box_point[j], h[j]);
      box_point[l] = clamp_to(box_point[l], h[l]);
    } else {
      // Core perpendicular to n, all of it support; box support set along
      // −n: the edge parallel to e_i at x_j = −sgn(n_j)·h_j, x_l likewise.
      // The core shifted by −overlap·n crosses that edge: t solves
      // (p + t·d − overlap·n)_jl = edge_jl, by least squares in (j, l)
      // (better conditioned than general segment–segment closest points
      // when the core is nearly parallel to the edge).
      const int i = best - 3;
      const int j = kNext[i];
      const int l = kNextNext[i];
      n[j] = sign * -d[l] * inv_norm[i];
      n[l] = sign * d[j] * inv_norm[i];
      const double c_j = n[j] > 0.0 ? -h[j] : h[j];
      const double c_l = n[l] > 0.0 ? -h[l] : h[l];
      const double a_j = p[j] - best_overlap * n[j] - c_j;
      const double a_l = p[l] - best_overlap * n[l] - c_l;
      const double ww = d[j] * d[j] + d[l] * d[l];  // > 0: d is not along e_i
      const double t = detail::clamp01(-(a_j * d[j] + a_l * d[l]) / ww);
      box_point[i] = clamp_to(p[i] + t * d[i], h[i]);
      box_point[j] = c_j;
      box_point[l] = c_l;
    }
    out.distance = -depth;
  }

  // p_WB = R_WB p_BB + p_WBo, n_AB_W = R_WB n_AB_B, p_WA = p_WB − distance·n:
  // one frame change fewer, and the invariant holds by construction.
  return in_world(b.X_WB, out);
}

}  // namespace clearance
