// Batched kernels (batch.h). Highway's foreach_target re-includes this file
// once per instruction set; the code between HWY_BEFORE_NAMESPACE and
// HWY_AFTER_NAMESPACE is compiled for each, the rest (HWY_ONCE) once.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/batch.cpp"
// The order matters: foreach_target, highway, then the math functions.
// clang-format off
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>
// clang-format on

#ifndef CLEARANCE_BATCH_ONCE_
#define CLEARANCE_BATCH_ONCE_

#include "clearance/kernels/batch.h"

#include <cpuid.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <limits>
#include <utility>

#include "clearance/kernels/signed_distance.h"
#include "kernels/geometry_primitives.h"

namespace clearance::batch_detail {

/// Raw inputs of one vector loop. A shape "broadcast" has one value per
/// field; a batch has a column per field, indexed from `begin`.
struct SphereSoA {
  const double* x;
  const double* y;
  const double* z;
  const double* r;
};
struct CapsuleSoA {
  const double* c[7];
};
struct BoxValues {
  double R[9];  // row-major R_WB
  double t[3];  // p_WB
  double h[3];  // half extents
};
struct BoxSoA {
  const double* c[15];  // BoxColumns' columns
};

/// Box i of the columns, the values as stored (not the validating
/// constructor): BoxColumns::operator[] and the portable capsule-box loop.
inline void read_box(const BoxSoA& b, std::size_t i, Box& box) noexcept {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) box.X_WB.matrix()(r, c) = b.c[3 * r + c][i];
    box.X_WB.matrix()(r, 3) = b.c[9 + r][i];
    box.half_extents[r] = b.c[12 + r][i];
  }
}

}  // namespace clearance::batch_detail

#endif  // CLEARANCE_BATCH_ONCE_

HWY_BEFORE_NAMESPACE();
namespace clearance::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace bd = clearance::batch_detail;

using D = hn::ScalableTag<double>;
using V = decltype(hn::Zero(D()));
using M = decltype(hn::Eq(V(), V()));
using DI = hn::RebindToSigned<D>;
using VI = decltype(hn::Zero(DI()));

struct V3 {
  V x, y, z;
};

HWY_INLINE V3 Sub3(const V3& a, const V3& b) { return {hn::Sub(a.x, b.x), hn::Sub(a.y, b.y), hn::Sub(a.z, b.z)}; }
HWY_INLINE V3 Add3(const V3& a, const V3& b) { return {hn::Add(a.x, b.x), hn::Add(a.y, b.y), hn::Add(a.z, b.z)}; }
HWY_INLINE V3 Scale3(const V& s, const V3& a) { return {hn::Mul(s, a.x), hn::Mul(s, a.y), hn::Mul(s, a.z)}; }
HWY_INLINE V Dot3(const V3& a, const V3& b) {
  return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z));
}
HWY_INLINE V3 Cross3(const V3& a, const V3& b) {
  return {hn::Sub(hn::Mul(a.y, b.z), hn::Mul(a.z, b.y)), hn::Sub(hn::Mul(a.z, b.x), hn::Mul(a.x, b.z)),
          hn::Sub(hn::Mul(a.x, b.y), hn::Mul(a.y, b.x))};
}
HWY_INLINE V Clamp01(const V& t) { return hn::Min(hn::Set(D(), 1.0), hn::Max(hn::Zero(D()), t)); }
// num / den where den > 0, else `otherwise`: the divisor of masked-off lanes
// is replaced by 1 so that no lane divides by zero.
HWY_INLINE V DivIfPositive(const V& num, const V& den, const V& otherwise) {
  const M positive = hn::Gt(den, hn::Zero(D()));
  return hn::IfThenElse(positive, hn::Div(num, hn::IfThenElse(positive, den, hn::Set(D(), 1.0))), otherwise);
}

HWY_INLINE V3 Broadcast3(double x, double y, double z) {
  const D d;
  return {hn::Set(d, x), hn::Set(d, y), hn::Set(d, z)};
}
HWY_INLINE V3 Load3(const double* x, const double* y, const double* z, std::size_t i) {
  const D d;
  return {hn::LoadU(d, x + i), hn::LoadU(d, y + i), hn::LoadU(d, z + i)};
}

// ---- lane formulas, mirroring the scalar kernels ----

// Squared distance from x to segment p + t d, t in [0, 1], with dd = |d|^2
// (closest_parameter_on_segment: a zero-length segment gives t = 0).
HWY_INLINE V SegmentPointSquared(const V3& x, const V3& p, const V3& d, const V& dd) {
  const V t = Clamp01(DivIfPositive(Dot3(Sub3(x, p), d), dd, hn::Zero(D())));
  const V3 offset = Sub3(Add3(p, Scale3(t, d)), x);
  return Dot3(offset, offset);
}

// |c1 - c2|^2 of the closest points of segments p1 + s d1 and p2 + t d2
// (closest_points_segment_segment, its branches as masks).
HWY_INLINE V SegmentSegmentSquared(const V3& p1, const V3& q1, const V3& p2, const V3& q2) {
  const D d;
  const V zero = hn::Zero(d);
  const V one = hn::Set(d, 1.0);
  const V eps = hn::Set(d, detail::kSquaredEpsilon);
  const V3 d1 = Sub3(q1, p1);
  const V3 d2 = Sub3(q2, p2);
  const V3 r = Sub3(p1, p2);
  const V a = Dot3(d1, d1);
  const V e = Dot3(d2, d2);
  const V f = Dot3(d2, r);
  const V c = Dot3(d1, r);
  const V b = Dot3(d1, d2);
  const M point1 = hn::Le(a, hn::Mul(eps, e));
  const M point2 = hn::Le(e, hn::Mul(eps, a));
  const M a_zero = hn::Le(a, zero);
  const M e_zero = hn::Le(e, zero);
  const M both = hn::Or(hn::And(a_zero, e_zero), hn::And(point1, point2));
  const M only1 = hn::AndNot(both, hn::Or(a_zero, point1));
  const M only2 = hn::AndNot(hn::Or(both, only1), hn::Or(e_zero, point2));
  // General case.
  const V3 n = Cross3(d1, d2);
  const V denom = Dot3(n, n);
  const M solvable = hn::Gt(denom, hn::Mul(hn::Mul(eps, a), e));
  const V s_lines = hn::IfThenElse(
      solvable, Clamp01(DivIfPositive(Dot3(Cross3(Sub3(p2, p1), d2), n), hn::IfThenElse(solvable, denom, zero), zero)),
      zero);
  const V t_nom = hn::Add(hn::Mul(b, s_lines), f);
  const M below = hn::Lt(t_nom, zero);
  const M above = hn::AndNot(below, hn::Gt(t_nom, e));
  const V s_at_t0 = Clamp01(DivIfPositive(hn::Neg(c), a, zero));
  const V s_at_t1 = Clamp01(DivIfPositive(hn::Sub(b, c), a, zero));
  V s = hn::IfThenElse(below, s_at_t0, hn::IfThenElse(above, s_at_t1, s_lines));
  V t = hn::IfThenElse(below, zero, hn::IfThenElse(above, one, DivIfPositive(t_nom, e, zero)));
  // Degenerate cases override.
  s = hn::IfThenElse(only2, s_at_t0, s);
  t = hn::IfThenElse(only2, zero, t);
  s = hn::IfThenZeroElse(hn::Or(both, only1), s);
  t = hn::IfThenElse(only1, Clamp01(DivIfPositive(f, e, zero)), t);
  t = hn::IfThenZeroElse(both, t);
  const V3 offset = Sub3(Add3(p1, Scale3(s, d1)), Add3(p2, Scale3(t, d2)));
  return Dot3(offset, offset);
}

// Signed distance from a box (rotation R row-major, translation, half
// extents) to point x: Ericson 5.1.3 outside, minus the nearest face's
// depth inside (sphere_box's two branches).
HWY_INLINE V BoxPointSigned(const bd::BoxValues& box, const V3& x) {
  const D d;
  const V3 rel = Sub3(x, Broadcast3(box.t[0], box.t[1], box.t[2]));
  // p_B = R^T rel: component k is column k of R dotted with rel.
  V excess[3];
  for (int k = 0; k < 3; ++k) {
    const V3 axis = Broadcast3(box.R[k], box.R[3 + k], box.R[6 + k]);
    excess[k] = hn::Sub(hn::Abs(Dot3(axis, rel)), hn::Set(d, box.h[k]));
  }
  const V zero = hn::Zero(d);
  const V3 out{hn::Max(excess[0], zero), hn::Max(excess[1], zero), hn::Max(excess[2], zero)};
  const V outside = hn::Sqrt(Dot3(out, out));
  const V largest = hn::Max(hn::Max(excess[0], excess[1]), excess[2]);
  return hn::IfThenElse(hn::Gt(largest, zero), outside, largest);
}

HWY_INLINE V Median3(const V& a, const V& b, const V& c) { return hn::Max(hn::Min(a, b), hn::Min(hn::Max(a, b), c)); }

// x − clamp(x, −h, h): the part of one box-frame coordinate outside the box.
HWY_INLINE V Excess(const V& x, const V& minus_h, const V& h) { return hn::Sub(x, hn::Min(hn::Max(x, minus_h), h)); }

// |d_k| at or below this: the core is taken as parallel to slab k (x_k moves
// by under 1e-200 m over t in [0, 1], adding nothing to f') and its kinks
// are made up with divisor 1, so no lane divides by (nearly) zero and every
// kink stays finite for coordinates below 1e100 m.
constexpr double kSlabParallel = 1e-200;

// A core distance at or below this fraction of the bound on the scale
// below has its separating axes checked as capsule_box.cpp does: above
// sqrt(3) times its touch tolerance (a gap shows on some axis at 1/sqrt(3)
// or more of its length), so every core the scalar kernel may see as
// meeting the box is checked, and only rounding-level gaps besides.
constexpr double kCheckAxesBelow = 1e-12;

// For lanes whose core is within kCheckAxesBelow of the box: capsule_box.cpp's
// separating-axis step. When no axis of the 3 faces and the 3 cross axes
// e_i × d separates the core by more than its touch tolerance, the capsule's
// distance is −(r + least overlap), else the separated one (distance).
HWY_INLINE V CoreMeetsBoxDistance(const V* p, const V* dir, const V* h, const V3& o, const V& r, const V& distance) {
  const D d;
  const V zero = hn::Zero(d);
  V q[3];
  V scale = hn::Max(hn::Max(hn::Abs(o.x), hn::Abs(o.y)), hn::Abs(o.z));
  for (int k = 0; k < 3; ++k) {
    q[k] = hn::Add(p[k], dir[k]);
    scale = hn::Max(scale, hn::Max(h[k], hn::Max(hn::Abs(p[k]), hn::Abs(q[k]))));
  }
  const V touch = hn::Mul(hn::Set(d, detail::kCapsuleBoxTouchTolerance), scale);
  // Faces: B moves by lo along −e_k or hi along +e_k to clear the core.
  V face = hn::Set(d, std::numeric_limits<double>::infinity());
  for (int k = 0; k < 3; ++k) {
    const V lo = hn::Sub(h[k], hn::Min(p[k], q[k]));
    const V hi = hn::Add(h[k], hn::Max(p[k], q[k]));
    face = hn::Min(face, hn::Min(lo, hi));
  }
  M separated = hn::Lt(face, hn::Neg(touch));
  // Cross axes u = e_i × d: u_j = −d_l, u_l = d_j; skipped where d is along
  // e_i (or |u|² would lose digits), as in capsule_box.cpp.
  const V dd = Dot3(V3{dir[0], dir[1], dir[2]}, V3{dir[0], dir[1], dir[2]});
  V cross = hn::Set(d, std::numeric_limits<double>::infinity());
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const int l = (i + 2) % 3;
    const V uu = hn::MulAdd(dir[l], dir[l], hn::Mul(dir[j], dir[j]));
    const M used = hn::And(hn::Gt(uu, hn::Mul(hn::Set(d, detail::kSquaredEpsilon), dd)),
                           hn::Gt(uu, hn::Set(d, detail::kNormalisableSquaredNorm)));
    const V support = hn::MulAdd(h[j], hn::Abs(dir[l]), hn::Mul(h[l], hn::Abs(dir[j])));
    const V pu = hn::Sub(hn::Mul(p[l], dir[j]), hn::Mul(p[j], dir[l]));
    const V qu = hn::Sub(hn::Mul(q[l], dir[j]), hn::Mul(q[j], dir[l]));
    const V gap = hn::Min(hn::Sub(support, hn::Min(pu, qu)), hn::Add(support, hn::Max(pu, qu)));
    const M apart = hn::And(hn::Lt(gap, zero), hn::Gt(hn::Mul(gap, gap), hn::Mul(hn::Mul(touch, touch), uu)));
    separated = hn::Or(separated, hn::And(used, apart));
    const V normalised = hn::Div(gap, hn::Sqrt(hn::IfThenElse(used, uu, hn::Set(d, 1.0))));
    cross = hn::Min(cross, hn::IfThenElse(used, normalised, hn::Set(d, std::numeric_limits<double>::infinity())));
  }
  // A cross axis wins only by more than the touch tolerance (capsule_box.h).
  const V overlap = hn::IfThenElse(hn::Lt(hn::Add(cross, touch), face), cross, face);
  return hn::IfThenElse(separated, distance, hn::Neg(hn::Add(r, overlap)));
}

// Capsule against oriented boxes; the method and its error are stated at
// batch_distances(Capsule, BoxColumns) in batch.h.
struct CapsuleBoxes {
  V3 p_WP, d_W;  // core start and Q − P
  V r;
  V extent;  // max(|P|, |Q|) (Euclidean)
  bd::BoxSoA b;

  // The core in the box frame, p = R^T (P − o), d = R^T (Q − P) (column k
  // of R dotted with a vector gives coordinate k), and the half extents h,
  // from the boxes' columns: column(k) reads column k's lanes (loads or
  // gathers; the same arithmetic either way).
  template <class Column>
  HWY_INLINE void BoxFrame(const Column& column, V3& o, V* p, V* dir, V* h) const {
    o = V3{column(9), column(10), column(11)};
    const V3 rel_p = Sub3(p_WP, o);
    for (int k = 0; k < 3; ++k) {
      const V3 axis{column(k), column(3 + k), column(6 + k)};
      p[k] = hn::MulAdd(axis.z, rel_p.z, hn::MulAdd(axis.y, rel_p.y, hn::Mul(axis.x, rel_p.x)));
      dir[k] = hn::MulAdd(axis.z, d_W.z, hn::MulAdd(axis.y, d_W.y, hn::Mul(axis.x, d_W.x)));
      h[k] = column(12 + k);
    }
  }

  // The vectors at i, i + N, ..., i + (U − 1) N into out[0 .. U): each step
  // is written for all U at once, so their chains of dependent steps overlap.
  // near[v] marks the lanes whose core is within kCheckAxesBelow of the box:
  // their out is the separated formula's, and Near() gives their distance.
  template <int U>
  HWY_INLINE void Lanes(std::size_t i0, V* HWY_RESTRICT out, M* HWY_RESTRICT near) const {
    const D d;
    const std::size_t N = hn::Lanes(d);
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0);
    V p[U][3], dir[U][3], h[U][3], minus_h[U][3], scale[U];
    for (int v = 0; v < U; ++v) {
      const std::size_t i = i0 + static_cast<std::size_t>(v) * N;
      V3 o;
      BoxFrame([&](int k) { return hn::LoadU(d, b.c[k] + i); }, o, p[v], dir[v], h[v]);
      for (int k = 0; k < 3; ++k) minus_h[v][k] = hn::Neg(h[v][k]);
      // At least capsule_box.h's scale max(|p|, |q|, h, |p_WB|) (|p| <= |P|
      // + |o|), and at most ~10 times it; cheaper than the scale itself.
      scale[v] = hn::Add(hn::Add(hn::Add(extent, hn::Add(h[v][0], h[v][1])), hn::Add(h[v][2], hn::Abs(o.x))),
                         hn::Add(hn::Abs(o.y), hn::Abs(o.z)));
    }
    // On the whole line x(t), t real, each coordinate's share of f'/2,
    // d_k (x_k − clamp_k), is < 0 before its entering kink w_k, 0 up to its
    // leaving kink u_k, > 0 after (w_k, u_k: the two (±h_k − p_k) / d_k). So
    // f' <= 0 at U = min u and >= 0 at W = max w: the line's minimiser lies
    // between them, where the only kinks are the third coordinate's (the one
    // leaving first enters before U, the one entering last leaves after W),
    // the medians of the w and of the u. Their f' signs pick the piece.
    // Everything is clamped to [0, 1]: the minimiser over [0, 1] of a convex
    // f is the line's, clamped. A coordinate with d_k ~ 0 adds nothing to f'
    // anywhere, so its made-up kinks (divisor 1) break none of this: the
    // argument needs only w_k <= u_k, and a point evaluated is just a point.
    V enter[U][3], leave[U][3];
    for (int v = 0; v < U; ++v) {
      for (int k = 0; k < 3; ++k) {
        const M crosses = hn::Gt(hn::Abs(dir[v][k]), hn::Set(d, kSlabParallel));
        const V inverse = hn::Div(one, hn::IfThenElse(crosses, dir[v][k], one));
        const V c0 = hn::Mul(hn::Sub(h[v][k], p[v][k]), inverse);
        const V c1 = hn::Mul(hn::Sub(minus_h[v][k], p[v][k]), inverse);
        enter[v][k] = hn::Min(c0, c1);
        leave[v][k] = hn::Max(c0, c1);
      }
    }
    V t_lo[U], t_hi[U], kinks[U][2];
    for (int v = 0; v < U; ++v) {
      const V first_leaving = hn::Min(hn::Min(leave[v][0], leave[v][1]), leave[v][2]);
      const V last_entering = hn::Max(hn::Max(enter[v][0], enter[v][1]), enter[v][2]);
      // (U >= W: the line crosses the box, f = 0 between; any point of it does.)
      t_lo[v] = hn::Min(hn::Max(hn::Min(first_leaving, last_entering), zero), one);
      t_hi[v] = hn::Min(hn::Max(hn::Max(first_leaving, last_entering), zero), one);
      kinks[v][0] = hn::Min(hn::Max(Median3(enter[v][0], enter[v][1], enter[v][2]), t_lo[v]), t_hi[v]);
      kinks[v][1] = hn::Min(hn::Max(Median3(leave[v][0], leave[v][1], leave[v][2]), t_lo[v]), t_hi[v]);
    }
    for (int n = 0; n < 2; ++n) {
      for (int v = 0; v < U; ++v) {
        const V c = kinks[v][n];
        V slope = zero;
        for (int k = 0; k < 3; ++k) {
          slope = hn::MulAdd(dir[v][k], Excess(hn::MulAdd(c, dir[v][k], p[v][k]), minus_h[v][k], h[v][k]), slope);
        }
        const M falling = hn::Lt(slope, zero);
        t_lo[v] = hn::IfThenElse(falling, hn::Max(t_lo[v], c), t_lo[v]);
        t_hi[v] = hn::IfThenElse(falling, t_hi[v], hn::Min(t_hi[v], c));
      }
    }
    // On the piece coordinate k is free or clamped to a fixed bound b_k, so
    // f'/2 = Σ_clamped d_k (p_k + t d_k − b_k) is linear: its root is
    // t_mid − (f'/2)(t_mid) / den, den = Σ_clamped d_k² (no clamped
    // coordinate: f = 0 on the piece, any point does). The free coordinates'
    // x_k − clamp_k is exactly 0 at t_mid, so only the clamped ones round.
    V t_star[U];
    for (int v = 0; v < U; ++v) {
      const V t_mid = hn::Mul(hn::Set(d, 0.5), hn::Add(t_lo[v], t_hi[v]));
      V slope = zero;
      V den = zero;
      for (int k = 0; k < 3; ++k) {
        const V e = Excess(hn::MulAdd(t_mid, dir[v][k], p[v][k]), minus_h[v][k], h[v][k]);
        slope = hn::MulAdd(dir[v][k], e, slope);
        const V clamped_dir = hn::IfThenZeroElse(hn::Eq(e, zero), dir[v][k]);
        den = hn::MulAdd(clamped_dir, clamped_dir, den);
      }
      // den below the least normal double (clamped d_k ~ 1e-154 or less): f is
      // flat on the piece to ~1e-300, and the clamps below keep t on it.
      const V step = hn::Div(slope, hn::Max(den, hn::Set(d, std::numeric_limits<double>::min())));
      t_star[v] = hn::Min(hn::Max(hn::Sub(t_mid, step), t_lo[v]), t_hi[v]);
    }
    for (int v = 0; v < U; ++v) {
      V squared = zero;
      for (int k = 0; k < 3; ++k) {
        const V e = Excess(hn::MulAdd(t_star[v], dir[v][k], p[v][k]), minus_h[v][k], h[v][k]);
        squared = hn::MulAdd(e, e, squared);
      }
      const V core = hn::Sqrt(squared);
      out[v] = hn::Sub(core, r);
      near[v] = hn::Le(core, hn::Mul(hn::Set(d, kCheckAxesBelow), scale[v]));
    }
  }

  // The distances of the boxes at offsets `index` from `begin` whose cores
  // Lanes() found near, given its values for them: capsule_box.cpp's
  // separating-axis step on the same box-frame values, gathered.
  HWY_INLINE V Near(std::size_t begin, const VI& index, const V& separated_distance) const {
    const D d;
    V3 o;
    V p[3], dir[3], h[3];
    BoxFrame([&](int k) { return hn::GatherIndex(d, b.c[k] + begin, index); }, o, p, dir, h);
    return CoreMeetsBoxDistance(p, dir, h, o, r, separated_distance);
  }
};

// ---- loops ----

// Evaluates lane(i) for i = begin, begin + N, ... < end and stores the
// first end - begin results to out; the last vector may read past end (the
// columns' padding) but stores only its valid lanes.
template <class Lane>
HWY_INLINE void ForEachVector(std::size_t begin, std::size_t end, double* HWY_RESTRICT out, const Lane& lane) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  std::size_t i = begin;
  for (; i + N <= end; i += N) hn::StoreU(lane(i), d, out + (i - begin));
  if (i < end) {
    HWY_ALIGN double tail[HWY_MAX_BYTES / sizeof(double)];
    hn::Store(lane(i), d, tail);
    std::copy(tail, tail + (end - i), out + (i - begin));
  }
}

// Running minimum over vectors of lanes at consecutive indices from begin,
// with the index that holds it. Lanes past end are excluded; strict < keeps
// the first of equal values.
class ArgMinState {
 public:
  ArgMinState(std::size_t begin, std::size_t end)
      : best_(hn::Set(D(), std::numeric_limits<double>::infinity())),
        best_index_(hn::Set(D(), static_cast<double>(begin))),
        step_(hn::Set(D(), static_cast<double>(hn::Lanes(D())))),
        last_(hn::Set(D(), static_cast<double>(end))),
        index_(hn::Iota(D(), static_cast<double>(begin))),
        begin_(begin),
        end_(end) {}
  HWY_INLINE void Take(const V& value) {
    const M better = hn::And(hn::Lt(value, best_), hn::Lt(index_, last_));
    best_ = hn::IfThenElse(better, value, best_);
    best_index_ = hn::IfThenElse(better, index_, best_index_);
    index_ = hn::Add(index_, step_);
  }
  // Among lanes holding the minimum, the smallest index. NaN-free inputs
  // always find a winner; an all-NaN range falls back to begin.
  HWY_INLINE std::size_t Result() const {
    const D d;
    const V lowest = hn::MinOfLanes(d, best_);
    const V candidates = hn::IfThenElse(hn::Eq(best_, lowest), best_index_, last_);
    const double winner = hn::GetLane(hn::MinOfLanes(d, candidates));
    return winner < static_cast<double>(end_) ? static_cast<std::size_t>(winner) : begin_;
  }

 private:
  V best_, best_index_, step_, last_, index_;
  std::size_t begin_, end_;
};

// Index of the smallest lane(i) over [begin, end) (the lowest index among
// ties), or end for an empty range.
template <class Lane>
HWY_INLINE std::size_t ArgMin(std::size_t begin, std::size_t end, const Lane& lane) {
  if (begin >= end) return end;
  ArgMinState state(begin, end);
  for (std::size_t i = begin; i < end; i += hn::Lanes(D())) state.Take(lane(i));
  return state.Result();
}

// ---- lane functors per pair ----

struct SphereSpheres {
  V3 c;
  V r;
  bd::SphereSoA b;
  HWY_INLINE V operator()(std::size_t i) const {
    const D d;
    const V3 offset = Sub3(Load3(b.x, b.y, b.z, i), c);
    return hn::Sub(hn::Sub(hn::Sqrt(Dot3(offset, offset)), r), hn::LoadU(d, b.r + i));
  }
};

struct CapsuleSpheres {
  V3 p, dir;
  V dd, r;
  bd::SphereSoA b;
  HWY_INLINE V operator()(std::size_t i) const {
    const D d;
    const V squared = SegmentPointSquared(Load3(b.x, b.y, b.z, i), p, dir, dd);
    return hn::Sub(hn::Sub(hn::Sqrt(squared), r), hn::LoadU(d, b.r + i));
  }
};

struct BoxSpheres {
  const bd::BoxValues* box;
  bd::SphereSoA b;
  HWY_INLINE V operator()(std::size_t i) const {
    const D d;
    return hn::Sub(BoxPointSigned(*box, Load3(b.x, b.y, b.z, i)), hn::LoadU(d, b.r + i));
  }
};

struct CapsuleCapsules {
  V3 p, q;
  V r;
  bd::CapsuleSoA b;
  HWY_INLINE V operator()(std::size_t i) const {
    const D d;
    const V3 p2 = Load3(b.c[0], b.c[1], b.c[2], i);
    const V3 q2 = Load3(b.c[3], b.c[4], b.c[5], i);
    return hn::Sub(hn::Sub(hn::Sqrt(SegmentSegmentSquared(p, q, p2, q2)), r), hn::LoadU(d, b.c[6] + i));
  }
};

struct CapsuleCapsulePairs {
  bd::CapsuleSoA a, b;
  HWY_INLINE V operator()(std::size_t i) const {
    const D d;
    const V3 p1 = Load3(a.c[0], a.c[1], a.c[2], i);
    const V3 q1 = Load3(a.c[3], a.c[4], a.c[5], i);
    const V3 p2 = Load3(b.c[0], b.c[1], b.c[2], i);
    const V3 q2 = Load3(b.c[3], b.c[4], b.c[5], i);
    const V radii = hn::Add(hn::LoadU(d, a.c[6] + i), hn::LoadU(d, b.c[6] + i));
    return hn::Sub(hn::Sqrt(SegmentSegmentSquared(p1, q1, p2, q2)), radii);
  }
};

struct CapsuleSpherePairs {
  bd::CapsuleSoA a;
  bd::SphereSoA b;
  HWY_INLINE V operator()(std::size_t i) const {
    const D d;
    const V3 p = Load3(a.c[0], a.c[1], a.c[2], i);
    const V3 dir = Sub3(Load3(a.c[3], a.c[4], a.c[5], i), p);
    const V squared = SegmentPointSquared(Load3(b.x, b.y, b.z, i), p, dir, Dot3(dir, dir));
    const V radii = hn::Add(hn::LoadU(d, a.c[6] + i), hn::LoadU(d, b.r + i));
    return hn::Sub(hn::Sqrt(squared), radii);
  }
};

struct BoxGaps {
  V lower[3], upper[3];
  const double* const* columns;
  HWY_INLINE V operator()(std::size_t i) const {
    const D d;
    const V zero = hn::Zero(d);
    V sum = zero;
    for (int k = 0; k < 3; ++k) {
      const V b_lower = hn::LoadU(d, columns[k] + i);
      const V b_upper = hn::LoadU(d, columns[3 + k] + i);
      // gap_squared: max(a.lower - b.upper, b.lower - a.upper, 0) per axis.
      const V g = hn::Max(hn::Max(hn::Sub(lower[k], b_upper), hn::Sub(b_lower, upper[k])), zero);
      sum = hn::Add(sum, hn::Mul(g, g));
    }
    return sum;
  }
};

SphereSpheres MakeLane(const Sphere& a, const bd::SphereSoA& b) {
  return {Broadcast3(a.p_WC.x(), a.p_WC.y(), a.p_WC.z()), hn::Set(D(), a.radius), b};
}
CapsuleSpheres MakeLane(const Capsule& a, const bd::SphereSoA& b) {
  const Eigen::Vector3d dir = a.p_WQ - a.p_WP;
  return {Broadcast3(a.p_WP.x(), a.p_WP.y(), a.p_WP.z()), Broadcast3(dir.x(), dir.y(), dir.z()),
          hn::Set(D(), dir.squaredNorm()), hn::Set(D(), a.radius), b};
}
BoxSpheres MakeLane(const bd::BoxValues& a, const bd::SphereSoA& b) { return {&a, b}; }
CapsuleCapsules MakeLane(const Capsule& a, const bd::CapsuleSoA& b) {
  return {Broadcast3(a.p_WP.x(), a.p_WP.y(), a.p_WP.z()), Broadcast3(a.p_WQ.x(), a.p_WQ.y(), a.p_WQ.z()),
          hn::Set(D(), a.radius), b};
}

CapsuleBoxes MakeCapsuleBoxes(const Capsule& a, const bd::BoxSoA& b) {
  const Eigen::Vector3d d_W = a.p_WQ - a.p_WP;
  return {Broadcast3(a.p_WP.x(), a.p_WP.y(), a.p_WP.z()), Broadcast3(d_W.x(), d_W.y(), d_W.z()), hn::Set(D(), a.radius),
          hn::Set(D(), std::max(a.p_WP.norm(), a.p_WQ.norm())), b};
}

// How many vectors the capsule-box loops take a step: the lane's chain of
// dependent steps is long (two divisions and a square root in series), so
// several are kept in flight (chosen by timing each target; AVX-512's state is
// twice as wide). The portable target loops over the scalar kernel instead.
#if HWY_TARGET == HWY_AVX3
[[maybe_unused]] constexpr int kCapsuleBoxUnroll = 2;
#else
[[maybe_unused]] constexpr int kCapsuleBoxUnroll = 4;
#endif

// batch_distances(Capsule, BoxColumns) with U vectors a step. The rare lanes
// whose core comes near its box (collisions) get their separating-axis step
// N at a time, on gathered columns, after each block of steps: a loop that
// ran it where they are found would run it for whole vectors, mostly on
// lanes that need none. The block's loop only records each step's near lanes
// as a bit mask (no call, nor stores to addresses that depend on the masks,
// in the loop: each measured slower).
template <int U>
HWY_INLINE void CapsuleBoxLoop(const CapsuleBoxes& lane, std::size_t begin, std::size_t end, double* HWY_RESTRICT out) {
  const D d;
  const DI di;
  const std::size_t N = hn::Lanes(d);
  const std::size_t step = U * N;  // at most 32 lanes, the bits of a mask
  constexpr std::size_t kBlockSteps = 16;
  std::uint32_t masks[kBlockSteps];
  HWY_ALIGN std::int64_t queue[kBlockSteps * 32];  // offsets from begin
  for (std::size_t block = begin; block < end; block += kBlockSteps * step) {
    const std::size_t block_end = std::min(end, block + kBlockSteps * step);
    std::size_t masked = 0;
    std::size_t i = block;
    for (; i + step <= block_end; i += step) {
      V values[U];
      M near[U];
      lane.template Lanes<U>(i, values, near);
      std::uint32_t bits = 0;
      for (int v = 0; v < U; ++v) {
        hn::StoreU(values[v], d, out + (i - begin) + static_cast<std::size_t>(v) * N);
        std::uint8_t vector_bits[8] = {};
        hn::StoreMaskBits(d, near[v], vector_bits);
        bits |= static_cast<std::uint32_t>(vector_bits[0]) << (static_cast<std::size_t>(v) * N);
      }
      masks[masked++] = bits;
    }
    if (i < block_end) {
      // The last step's vectors one at a time; lanes past end (the columns'
      // padding) are neither stored nor marked.
      std::uint32_t bits = 0;
      for (std::size_t shift = 0; i < block_end; i += N, shift += N) {
        V value;
        M near;
        lane.template Lanes<1>(i, &value, &near);
        const std::size_t valid = std::min(N, block_end - i);
        HWY_ALIGN double tail[HWY_MAX_BYTES / sizeof(double)];
        hn::Store(value, d, tail);
        std::copy(tail, tail + valid, out + (i - begin));
        std::uint8_t vector_bits[8] = {};
        hn::StoreMaskBits(d, hn::And(near, hn::FirstN(d, valid)), vector_bits);
        bits |= static_cast<std::uint32_t>(vector_bits[0]) << shift;
      }
      masks[masked++] = bits;
    }
    std::size_t queued = 0;
    for (std::size_t k = 0; k < masked; ++k) {
      for (std::uint32_t bits = masks[k]; bits != 0; bits &= bits - 1) {
        queue[queued++] =
            static_cast<std::int64_t>(block - begin + k * step + static_cast<std::size_t>(__builtin_ctz(bits)));
      }
    }
    for (std::size_t taken = 0; taken < queued; taken += N) {
      VI index = hn::LoadU(di, queue + taken);
      if (queued - taken < N) {
        // The last few: the rest of the vector repeats the first (same box,
        // same answer written twice).
        index = hn::IfThenElse(hn::FirstN(di, queued - taken), index, hn::Set(di, queue[taken]));
      }
      const V value = lane.Near(begin, index, hn::GatherIndex(d, out, index));
      hn::ScatterIndex(value, d, out, index);
    }
  }
}

// Running minimum of CapsuleBoxLoop's distances, a block at a time.
template <int U>
HWY_INLINE std::size_t CapsuleBoxArgMinLoop(const CapsuleBoxes& lane, std::size_t begin, std::size_t end) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  if (begin >= end) return end;
  constexpr std::size_t kBlock = 256;
  HWY_ALIGN double block[kBlock + HWY_MAX_BYTES / sizeof(double)];
  ArgMinState state(begin, end);
  for (std::size_t start = begin; start < end; start += kBlock) {
    const std::size_t n = std::min(kBlock, end - start);
    CapsuleBoxLoop<U>(lane, start, start + n, block);
    // The last vector's lanes past end are dropped by ArgMinState; set them.
    std::fill(block + n, block + n + N, std::numeric_limits<double>::infinity());
    for (std::size_t j = 0; j < n; j += N) state.Take(hn::Load(d, block + j));
  }
  return state.Result();
}

// ---- per-target entry points (exported below) ----

template <class A, class B>
void DistancesT(const A& a, const B& b, std::size_t begin, std::size_t end, double* out) {
  ForEachVector(begin, end, out, MakeLane(a, b));
}
template <class A, class B>
std::size_t ArgMinT(const A& a, const B& b, std::size_t begin, std::size_t end) {
  return ArgMin(begin, end, MakeLane(a, b));
}

void SphereSphereDistances(const Sphere& a, const bd::SphereSoA& b, std::size_t begin, std::size_t end, double* out) {
  DistancesT(a, b, begin, end, out);
}
void CapsuleSphereDistances(const Capsule& a, const bd::SphereSoA& b, std::size_t begin, std::size_t end, double* out) {
  DistancesT(a, b, begin, end, out);
}
void BoxSphereDistances(const bd::BoxValues& a, const bd::SphereSoA& b, std::size_t begin, std::size_t end,
                        double* out) {
  DistancesT(a, b, begin, end, out);
}
void CapsuleCapsuleDistances(const Capsule& a, const bd::CapsuleSoA& b, std::size_t begin, std::size_t end,
                             double* out) {
  DistancesT(a, b, begin, end, out);
}
std::size_t SphereSphereArgMin(const Sphere& a, const bd::SphereSoA& b, std::size_t begin, std::size_t end) {
  return ArgMinT(a, b, begin, end);
}
std::size_t CapsuleSphereArgMin(const Capsule& a, const bd::SphereSoA& b, std::size_t begin, std::size_t end) {
  return ArgMinT(a, b, begin, end);
}
std::size_t BoxSphereArgMin(const bd::BoxValues& a, const bd::SphereSoA& b, std::size_t begin, std::size_t end) {
  return ArgMinT(a, b, begin, end);
}
std::size_t CapsuleCapsuleArgMin(const Capsule& a, const bd::CapsuleSoA& b, std::size_t begin, std::size_t end) {
  return ArgMinT(a, b, begin, end);
}
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
// The portable targets emulate lanes (every Min and Max also tests for NaN),
// so the vector method costs more there than the scalar kernel, which they
// loop over instead: the answers are signed_distance()'s, bit for bit. Box
// i + 1 is written out before box i is measured: the kernel reads a box with
// wide loads, which stall on the narrow stores that built it while those are
// still in flight.
template <class Take>
void ForEachBox(const Capsule& a, const bd::BoxSoA& b, std::size_t begin, std::size_t end, const Take& take) {
  Box boxes[2];  // one array, so the stores to both complete before each call
  if (begin < end) bd::read_box(b, begin, boxes[0]);
  for (std::size_t i = begin; i < end; ++i) {
    if (i + 1 < end) bd::read_box(b, i + 1, boxes[(i + 1 - begin) & 1]);
    take(i, signed_distance(a, boxes[(i - begin) & 1]).distance);
  }
}
void CapsuleBoxDistances(const Capsule& a, const bd::BoxSoA& b, std::size_t begin, std::size_t end, double* out) {
  ForEachBox(a, b, begin, end, [&](std::size_t i, double distance) { out[i - begin] = distance; });
}
// ArgMinState's rule: strict < keeps the first of equal distances; NaNs never
// win, and an all-NaN range gives begin.
std::size_t CapsuleBoxArgMin(const Capsule& a, const bd::BoxSoA& b, std::size_t begin, std::size_t end) {
  if (begin >= end) return end;
  double best = std::numeric_limits<double>::infinity();
  std::size_t winner = begin;
  ForEachBox(a, b, begin, end, [&](std::size_t i, double distance) {
    if (distance < best) {
      best = distance;
      winner = i;
    }
  });
  return winner;
}
#else
void CapsuleBoxDistances(const Capsule& a, const bd::BoxSoA& b, std::size_t begin, std::size_t end, double* out) {
  CapsuleBoxLoop<kCapsuleBoxUnroll>(MakeCapsuleBoxes(a, b), begin, end, out);
}
std::size_t CapsuleBoxArgMin(const Capsule& a, const bd::BoxSoA& b, std::size_t begin, std::size_t end) {
  return CapsuleBoxArgMinLoop<kCapsuleBoxUnroll>(MakeCapsuleBoxes(a, b), begin, end);
}
#endif
void CapsuleCapsulePairDistances(const bd::CapsuleSoA& a, const bd::CapsuleSoA& b, std::size_t n, double* out) {
  ForEachVector(0, n, out, CapsuleCapsulePairs{a, b});
}
void CapsuleSpherePairDistances(const bd::CapsuleSoA& a, const bd::SphereSoA& b, std::size_t n, double* out) {
  ForEachVector(0, n, out, CapsuleSpherePairs{a, b});
}
BoxGaps MakeBoxGaps(const Aabb& box, const double* const* columns) {
  const D d;
  BoxGaps lane{};
  for (int k = 0; k < 3; ++k) {
    lane.lower[k] = hn::Set(d, box.lower[k]);
    lane.upper[k] = hn::Set(d, box.upper[k]);
  }
  lane.columns = columns;
  return lane;
}
void GapSquared(const Aabb& box, const double* const* columns, std::size_t begin, std::size_t end, double* out) {
  ForEachVector(begin, end, out, MakeBoxGaps(box, columns));
}
std::size_t GapsBelow(const Aabb& box, const double* const* columns, std::size_t begin, std::size_t end, double limit2,
                      double* HWY_RESTRICT gaps, std::uint16_t* HWY_RESTRICT candidates) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  const BoxGaps lane = MakeBoxGaps(box, columns);
  const V limit = hn::Set(d, limit2);
  std::size_t count = 0;
  for (std::size_t i = begin; i < end; i += N) {
    const V g2 = lane(i);
    // gaps holds whole vectors (batch.h): lanes past end are written, not listed.
    hn::StoreU(g2, d, gaps + (i - begin));
    std::uint8_t bits[8] = {};
    hn::StoreMaskBits(d, hn::Lt(g2, limit), bits);
    std::uint64_t mask = 0;
    std::memcpy(&mask, bits, sizeof bits);
    if (end - i < N) mask &= (std::uint64_t{1} << (end - i)) - 1;
    while (mask != 0) {
      candidates[count++] = static_cast<std::uint16_t>(i - begin + static_cast<std::size_t>(__builtin_ctzll(mask)));
      mask &= mask - 1;
    }
  }
  return count;
}
// Row r of `pairs` (bits 8 r to 8 r + 7) pairs box row_first + r with the
// boxes col_first to col_first + 7, tested N lanes at a time. The row's box
// is broadcast from the columns here: through MakeBoxGaps (not inlined) and
// an Aabb, LargeRobotLoop/clearance/100 ran 11.6-11.8 us instead of 7.8.
std::size_t BlockGapsBelow(const double* const* columns, std::size_t row_first, std::size_t col_first,
                           std::uint64_t pairs, double limit2, double* HWY_RESTRICT gaps,
                           std::uint8_t* HWY_RESTRICT codes) {
  const D d;
  constexpr std::size_t kRow = kPairBlock;
  const std::size_t N = std::min(hn::Lanes(d), kRow);
  const std::uint64_t lanes = (std::uint64_t{1} << N) - 1;
  const V limit = hn::Set(d, limit2);
  std::size_t count = 0;
  while (pairs != 0) {
    const std::size_t r = static_cast<std::size_t>(__builtin_ctzll(pairs)) / kRow;
    const std::uint64_t row = (pairs >> (kRow * r)) & 0xFFu;
    pairs &= ~(std::uint64_t{0xFF} << (kRow * r));
    BoxGaps lane;
    for (int k = 0; k < 3; ++k) {
      lane.lower[k] = hn::Set(d, columns[k][row_first + r]);
      lane.upper[k] = hn::Set(d, columns[3 + k][row_first + r]);
    }
    lane.columns = columns;
    for (std::size_t j = 0; j < kRow; j += N) {
      std::uint64_t bits = (row >> j) & lanes;
      if (bits == 0) continue;
      const V g2 = lane(col_first + j);
      std::uint8_t below[8] = {};
      hn::StoreMaskBits(d, hn::Lt(g2, limit), below);
      bits &= below[0];
      if (bits == 0) continue;
      HWY_ALIGN double values[HWY_MAX_BYTES / sizeof(double)];
      hn::Store(g2, d, values);
      do {
        const std::size_t lane_index = static_cast<std::size_t>(__builtin_ctzll(bits));
        bits &= bits - 1;
        codes[count] = static_cast<std::uint8_t>(kRow * r + j + lane_index);
        gaps[count++] = values[lane_index];
      } while (bits != 0);
    }
  }
  return count;
}

// Highway's Sin and Cos hold 3 ULP on [-kSinCosRange, kSinCosRange];
// lanes beyond take std::sin and std::cos. Below kSinCosTiny, sin x = x and
// cos x = 1 correctly rounded (x^2 / 2 < 2^-54), which Highway's Cos misses
// by an ULP: joints at zero give exact identities.
constexpr double kSinCosRange = 39000.0;
constexpr double kSinCosTiny = 1e-8;
void SinCos(const double* HWY_RESTRICT x, std::size_t n, double* HWY_RESTRICT sine, double* HWY_RESTRICT cosine) {
  const D d;
  const std::size_t N = hn::Lanes(d);
  HWY_ALIGN double in[HWY_MAX_BYTES / sizeof(double)];
  HWY_ALIGN double s[HWY_MAX_BYTES / sizeof(double)];
  HWY_ALIGN double c[HWY_MAX_BYTES / sizeof(double)];
  for (std::size_t i = 0; i < n; i += N) {
    const std::size_t valid = std::min(N, n - i);
    std::fill(in, in + N, 0.0);
    std::copy(x + i, x + i + valid, in);
    const V v = hn::Load(d, in);
    hn::Store(hn::Sin(d, v), d, s);
    hn::Store(hn::Cos(d, v), d, c);
    for (std::size_t k = 0; k < valid; ++k) {
      const double magnitude = std::abs(in[k]);
      if (magnitude < kSinCosTiny) {
        sine[i + k] = in[k];
        cosine[i + k] = 1.0;
      } else if (magnitude <= kSinCosRange) {
        sine[i + k] = s[k];
        cosine[i + k] = c[k];
      } else {
        sine[i + k] = std::sin(in[k]);
        cosine[i + k] = std::cos(in[k]);
      }
    }
  }
}

}  // namespace clearance::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

namespace clearance {

// ---- dispatch ----
// Our own, rather than HWY_DYNAMIC_DISPATCH: that needs libhwy.so, whose
// load-time initialiser executes RDTSCP, which valgrind 3.19 cannot run
// (every program linking it died with SIGILL under callgrind). The per-target
// code is header-only Highway; here cpuid picks the widest target whose
// instruction sets (Highway's HWY_TARGET_STR_* lists) the CPU and OS enable.

namespace {

namespace bd = batch_detail;

#if HWY_TARGETS & HWY_EMU128
namespace portable = N_EMU128;
constexpr const char* kPortableName = "EMU128";
#else
namespace portable = N_SCALAR;
constexpr const char* kPortableName = "SCALAR";
#endif

struct Table {
  const char* name;
  bool (*runs)();
  decltype(&portable::SphereSphereDistances) sphere_sphere;
  decltype(&portable::CapsuleSphereDistances) capsule_sphere;
  decltype(&portable::BoxSphereDistances) box_sphere;
  decltype(&portable::CapsuleCapsuleDistances) capsule_capsule;
  decltype(&portable::SphereSphereArgMin) sphere_sphere_min;
  decltype(&portable::CapsuleSphereArgMin) capsule_sphere_min;
  decltype(&portable::BoxSphereArgMin) box_sphere_min;
  decltype(&portable::CapsuleCapsuleArgMin) capsule_capsule_min;
  decltype(&portable::CapsuleBoxDistances) capsule_box;
  decltype(&portable::CapsuleBoxArgMin) capsule_box_min;
  decltype(&portable::CapsuleCapsulePairDistances) capsule_capsule_pairs;
  decltype(&portable::CapsuleSpherePairDistances) capsule_sphere_pairs;
  decltype(&portable::GapSquared) gap_squared;
  decltype(&portable::GapsBelow) gaps_below;
  decltype(&portable::BlockGapsBelow) block_gaps_below;
  decltype(&portable::SinCos) sin_cos;
};

#define CLEARANCE_BATCH_TABLE(NS, NAME, RUNS)                                                                         \
  Table {                                                                                                             \
    NAME, RUNS, &NS::SphereSphereDistances, &NS::CapsuleSphereDistances, &NS::BoxSphereDistances,                     \
        &NS::CapsuleCapsuleDistances, &NS::SphereSphereArgMin, &NS::CapsuleSphereArgMin, &NS::BoxSphereArgMin,        \
        &NS::CapsuleCapsuleArgMin, &NS::CapsuleBoxDistances, &NS::CapsuleBoxArgMin, &NS::CapsuleCapsulePairDistances, \
        &NS::CapsuleSpherePairDistances, &NS::GapSquared, &NS::GapsBelow, &NS::BlockGapsBelow, &NS::SinCos            \
  }

struct CpuFeatures {
  bool ssse3 = false, sse4 = false, avx2 = false, avx3 = false;
};

CpuFeatures detect() {
  CpuFeatures f;
#if defined(__x86_64__) || defined(__i386__)
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return f;
  const auto bit = [](unsigned r, int i) { return ((r >> i) & 1u) != 0; };
  f.ssse3 = bit(c, 9);
  // SSE4.1, SSE4.2, PCLMUL, AES.
  f.sse4 = f.ssse3 && bit(c, 19) && bit(c, 20) && bit(c, 1) && bit(c, 25);
  const bool osxsave = bit(c, 27);
  const bool avx = bit(c, 28), fma = bit(c, 12), f16c = bit(c, 29);
  unsigned xcr0 = 0;
  if (osxsave) {
    unsigned xcr0_high = 0;
    __asm__ volatile("xgetbv" : "=a"(xcr0), "=d"(xcr0_high) : "c"(0));
  }
  unsigned a7 = 0, b7 = 0, c7 = 0, d7 = 0;
  if (__get_cpuid_max(0, nullptr) >= 7) __cpuid_count(7, 0, a7, b7, c7, d7);
  // The OS saves the YMM (XCR0 bits 1-2) and ZMM and mask (bits 5-7) state.
  const bool ymm = (xcr0 & 0x6u) == 0x6u;
  const bool zmm = (xcr0 & 0xE6u) == 0xE6u;
  f.avx2 = f.sse4 && ymm && avx && fma && f16c && bit(b7, 3) && bit(b7, 5) && bit(b7, 8);  // BMI1, AVX2, BMI2
  f.avx3 = f.avx2 && zmm && bit(b7, 16) && bit(b7, 17) && bit(b7, 30) && bit(b7, 31);      // F, DQ, BW, VL
#endif
  return f;
}

const CpuFeatures& cpu() {
  static const CpuFeatures features = detect();
  return features;
}

bool always() { return true; }

// Widest first; the last always runs.
const Table kTables[] = {
#if HWY_TARGETS & HWY_AVX3
    CLEARANCE_BATCH_TABLE(N_AVX3, "AVX3", [] { return cpu().avx3; }),
#endif
#if HWY_TARGETS & HWY_AVX2
    CLEARANCE_BATCH_TABLE(N_AVX2, "AVX2", [] { return cpu().avx2; }),
#endif
#if HWY_TARGETS & HWY_SSE4
    CLEARANCE_BATCH_TABLE(N_SSE4, "SSE4", [] { return cpu().sse4; }),
#endif
#if HWY_TARGETS & HWY_SSSE3
    CLEARANCE_BATCH_TABLE(N_SSSE3, "SSSE3", [] { return cpu().ssse3; }),
#endif
    CLEARANCE_BATCH_TABLE(portable, kPortableName, always),
};

const Table* widest() {
  for (const Table& t : kTables) {
    if (t.runs()) return &t;
  }
  return &kTables[std::size(kTables) - 1];
}

std::atomic<const Table*> g_table{nullptr};

// The environment's CLEARANCE_BATCH_TARGET, if it names a target this CPU
// runs, else the widest.
const Table* initial() {
  const char* name = std::getenv("CLEARANCE_BATCH_TARGET");
  if (name != nullptr) {
    for (const Table& t : kTables) {
      if (t.runs() && std::strcmp(t.name, name) == 0) return &t;
    }
  }
  return widest();
}

const Table& table() {
  const Table* t = g_table.load(std::memory_order_acquire);
  if (t == nullptr) {
    t = initial();
    g_table.store(t, std::memory_order_release);
  }
  return *t;
}

bd::SphereSoA soa(const SphereColumns& s) { return {s.x(), s.y(), s.z(), s.radius()}; }
bd::CapsuleSoA soa(const CapsuleColumns& c) {
  bd::CapsuleSoA out{};
  for (int k = 0; k < 7; ++k) out.c[k] = c.column(k);
  return out;
}
// The six columns' pointers, as the box-gap loops take them.
std::array<const double*, 6> columns_of(const AabbColumns& b) noexcept {
  std::array<const double*, 6> columns;
  for (int k = 0; k < 6; ++k) columns[static_cast<std::size_t>(k)] = b.column(k);
  return columns;
}
bd::BoxSoA soa(const BoxColumns& b) {
  bd::BoxSoA out{};
  for (int k = 0; k < 15; ++k) out.c[k] = b.column(k);
  return out;
}
bd::BoxValues values(const Box& box) {
  bd::BoxValues out{};
  const Eigen::Matrix3d& R = box.X_WB.linear();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.R[3 * r + c] = R(r, c);
    out.t[r] = box.X_WB.translation()[r];
    out.h[r] = box.half_extents[r];
  }
  return out;
}

template <class A, class B>
BatchClosest closest_of(const A& a, const B& b, std::size_t begin, std::size_t end, std::size_t winner) {
  BatchClosest out;
  if (begin >= end) {
    out.result.distance = std::numeric_limits<double>::infinity();
    return out;
  }
  out.index = winner;
  out.result = signed_distance(a, b[winner]);
  return out;
}

}  // namespace

void SphereColumns::set(std::size_t i, const Sphere& s) noexcept {
  for (int k = 0; k < 3; ++k) at(k, i) = s.p_WC[k];
  at(3, i) = s.radius;
}

Sphere SphereColumns::operator[](std::size_t i) const noexcept {
  Sphere s;
  s.p_WC = Eigen::Vector3d(at(0, i), at(1, i), at(2, i));
  s.radius = at(3, i);
  return s;
}

void CapsuleColumns::set(std::size_t i, const Capsule& c) noexcept {
  for (int k = 0; k < 3; ++k) {
    at(k, i) = c.p_WP[k];
    at(3 + k, i) = c.p_WQ[k];
  }
  at(6, i) = c.radius;
}

Capsule CapsuleColumns::operator[](std::size_t i) const noexcept {
  Capsule c;
  c.p_WP = Eigen::Vector3d(at(0, i), at(1, i), at(2, i));
  c.p_WQ = Eigen::Vector3d(at(3, i), at(4, i), at(5, i));
  c.radius = at(6, i);
  return c;
}

void BoxColumns::set(std::size_t i, const Box& box) noexcept {
  const Eigen::Matrix3d& R = box.X_WB.linear();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) at(3 * r + c, i) = R(r, c);
    at(9 + r, i) = box.X_WB.translation()[r];
    at(12 + r, i) = box.half_extents[r];
  }
}

Box BoxColumns::operator[](std::size_t i) const noexcept {
  Box box;
  bd::read_box(soa(*this), i, box);
  return box;
}

void batch_distances(const Sphere& a, const SphereColumns& b, std::size_t begin, std::size_t end,
                     double* out) noexcept {
  table().sphere_sphere(a, soa(b), begin, end, out);
}
void batch_distances(const Capsule& a, const SphereColumns& b, std::size_t begin, std::size_t end,
                     double* out) noexcept {
  table().capsule_sphere(a, soa(b), begin, end, out);
}
void batch_distances(const Box& a, const SphereColumns& b, std::size_t begin, std::size_t end, double* out) noexcept {
  const bd::BoxValues box = values(a);
  table().box_sphere(box, soa(b), begin, end, out);
}
void batch_distances(const Capsule& a, const CapsuleColumns& b, std::size_t begin, std::size_t end,
                     double* out) noexcept {
  table().capsule_capsule(a, soa(b), begin, end, out);
}

void batch_distances(const Capsule& a, const BoxColumns& b, std::size_t begin, std::size_t end, double* out) noexcept {
  table().capsule_box(a, soa(b), begin, end, out);
}

void batch_pair_distances(const CapsuleColumns& a, const CapsuleColumns& b, std::size_t n, double* out) noexcept {
  table().capsule_capsule_pairs(soa(a), soa(b), n, out);
}
void batch_pair_distances(const CapsuleColumns& a, const SphereColumns& b, std::size_t n, double* out) noexcept {
  table().capsule_sphere_pairs(soa(a), soa(b), n, out);
}

BatchClosest batch_closest(const Sphere& a, const SphereColumns& b, std::size_t begin, std::size_t end) noexcept {
  return closest_of(a, b, begin, end, table().sphere_sphere_min(a, soa(b), begin, end));
}
BatchClosest batch_closest(const Capsule& a, const SphereColumns& b, std::size_t begin, std::size_t end) noexcept {
  return closest_of(a, b, begin, end, table().capsule_sphere_min(a, soa(b), begin, end));
}
BatchClosest batch_closest(const Box& a, const SphereColumns& b, std::size_t begin, std::size_t end) noexcept {
  const bd::BoxValues box = values(a);
  return closest_of(a, b, begin, end, table().box_sphere_min(box, soa(b), begin, end));
}
BatchClosest batch_closest(const Capsule& a, const CapsuleColumns& b, std::size_t begin, std::size_t end) noexcept {
  return closest_of(a, b, begin, end, table().capsule_capsule_min(a, soa(b), begin, end));
}

BatchClosest batch_closest(const Capsule& a, const BoxColumns& b, std::size_t begin, std::size_t end) noexcept {
  return closest_of(a, b, begin, end, table().capsule_box_min(a, soa(b), begin, end));
}

void batch_gap_squared(const Aabb& box, const AabbColumns& b, std::size_t begin, std::size_t end,
                       double* out) noexcept {
  table().gap_squared(box, columns_of(b).data(), begin, end, out);
}

std::size_t batch_gaps_below(const Aabb& box, const AabbColumns& b, std::size_t begin, std::size_t end, double limit2,
                             double* gaps, std::uint16_t* candidates) noexcept {
  return table().gaps_below(box, columns_of(b).data(), begin, end, limit2, gaps, candidates);
}

std::size_t batch_block_gaps_below(const AabbColumns& b, std::size_t row_first, std::size_t col_first,
                                   std::uint64_t pairs, double limit2, double* gaps, std::uint8_t* codes) noexcept {
  return table().block_gaps_below(columns_of(b).data(), row_first, col_first, pairs, limit2, gaps, codes);
}

void batch_sin_cos(const double* x, std::size_t n, double* sine, double* cosine) noexcept {
  table().sin_cos(x, n, sine, cosine);
}

const char* batch_target_name() noexcept { return table().name; }

std::vector<const char*> batch_targets() {
  std::vector<const char*> out;
  for (const Table& t : kTables) {
    if (t.runs()) out.push_back(t.name);
  }
  return out;
}

bool force_batch_target(const char* name) noexcept {
  if (name == nullptr) {
    g_table.store(widest(), std::memory_order_release);
    return true;
  }
  for (const Table& t : kTables) {
    if (t.runs() && std::strcmp(t.name, name) == 0) {
      g_table.store(&t, std::memory_order_release);
      return true;
    }
  }
  return false;
}

}  // namespace clearance

#endif  // HWY_ONCE
