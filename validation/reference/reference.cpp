// Exact reference for signed distance; see reference.h for the method.
// Deliberately independent of lib/src/kernels: only the shape types are
// shared. Everything is long double and brute force; speed is not a goal.

#include "clearance/validation/reference.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <variant>

namespace clearance::validation {
namespace {

using Mat3L = Eigen::Matrix<long double, 3, 3>;

constexpr long double kInf = std::numeric_limits<long double>::infinity();

// Polar-decomposition iterations R <- (R + R^-T)/2 that take a rotation valid
// to 1e-9 (the Box contract) to orthonormal in long double: convergence is
// quadratic, 1e-9 -> 1e-18 -> 1e-36.
constexpr int kPolarIterations = 4;

Vec3L to_long(const Eigen::Vector3d& v) { return v.cast<long double>(); }

long double clamp01(long double t) { return std::min(1.0L, std::max(0.0L, t)); }

// ---------------------------------------------------------------------------
// Cores. Every shape is a convex core dilated by a radius.
//   point:   {p}
//   segment: {p + s (q - p) : s in [0,1]}, q != p
//   box:     {c + R x : |x_i| <= h_i}, R orthonormal (columns = axes)
// ---------------------------------------------------------------------------
enum class CoreKind { kPoint, kSegment, kBox };

struct Core {
  CoreKind kind = CoreKind::kPoint;
  Vec3L p = Vec3L::Zero();  // point; segment start
  Vec3L q = Vec3L::Zero();  // segment end
  Vec3L c = Vec3L::Zero();  // box centre
  Mat3L R = Mat3L::Identity();
  Vec3L h = Vec3L::Zero();  // box half extents
  long double radius = 0.0L;
};

Core make_core(const Sphere& s) {
  Core k;
  k.kind = CoreKind::kPoint;
  k.p = to_long(s.p_WC);
  k.radius = s.radius;
  return k;
}

Core make_core(const Capsule& s) {
  Core k;
  k.p = to_long(s.p_WP);
  k.q = to_long(s.p_WQ);
  k.kind = (k.p == k.q) ? CoreKind::kPoint : CoreKind::kSegment;
  k.radius = s.radius;
  return k;
}

Core make_core(const Box& s) {
  Core k;
  k.kind = CoreKind::kBox;
  k.c = to_long(s.X_WB.translation());
  Mat3L R = s.X_WB.linear().cast<long double>();
  for (int i = 0; i < kPolarIterations; ++i) R = 0.5L * (R + R.inverse().transpose());
  k.R = R;
  k.h = to_long(s.half_extents);
  return k;
}

Core translated(Core k, const Vec3L& t) {
  k.p += t;
  k.q += t;
  k.c += t;
  return k;
}

// h_K(u) = max over x in K of u · x, for the core only (no radius).
long double core_support(const Core& k, const Vec3L& u) {
  switch (k.kind) {
    case CoreKind::kPoint:
      return u.dot(k.p);
    case CoreKind::kSegment:
      return std::max(u.dot(k.p), u.dot(k.q));
    case CoreKind::kBox: {
      long double s = u.dot(k.c);
      for (int i = 0; i < 3; ++i) s += k.h[i] * std::fabs(u.dot(k.R.col(i)));
      return s;
    }
  }
  return kInf;
}

// A point of the core attaining core_support(k, u); on ties the centre of the
// supporting face (sign 0), so the choice is symmetric.
Vec3L core_support_point(const Core& k, const Vec3L& u) {
  switch (k.kind) {
    case CoreKind::kPoint:
      return k.p;
    case CoreKind::kSegment: {
      const long double up = u.dot(k.p), uq = u.dot(k.q);
      if (up > uq) return k.p;
      if (uq > up) return k.q;
      return 0.5L * (k.p + k.q);
    }
    case CoreKind::kBox: {
      Vec3L x = k.c;
      for (int i = 0; i < 3; ++i) {
        const long double ui = u.dot(k.R.col(i));
        const long double sign = ui > 0 ? 1.0L : (ui < 0 ? -1.0L : 0.0L);
        x += sign * k.h[i] * k.R.col(i);
      }
      return x;
    }
  }
  return k.p;
}

// Unit directions generating the core (segment axis; all three box axes, even
// those of zero extent: a zero-extent axis is still a facet normal of a flat
// box's Minkowski difference).
void append_core_directions(const Core& k, std::array<Vec3L, 6>& dirs, int& n) {
  switch (k.kind) {
    case CoreKind::kPoint:
      return;
    case CoreKind::kSegment:
      dirs[n++] = (k.q - k.p).normalized();
      return;
    case CoreKind::kBox:
      for (int i = 0; i < 3; ++i) dirs[n++] = k.R.col(i);
      return;
  }
}

// ---------------------------------------------------------------------------
// Closest points between cores (exact when the cores are disjoint).
// ---------------------------------------------------------------------------
struct Closest {
  long double distance = kInf;
  Vec3L x_A = Vec3L::Zero();
  Vec3L x_B = Vec3L::Zero();
};

void keep_if_closer(Closest& best, const Closest& c) {
  if (c.distance < best.distance) best = c;
}

Closest swap_closest(Closest c) {
  std::swap(c.x_A, c.x_B);
  return c;
}

// Orthogonal projection of x on the segment: the parameter minimising the
// 1-D convex quadratic |p + t d - x|^2, clamped to [0,1], is its minimiser.
Closest point_segment(const Vec3L& x, const Vec3L& p, const Vec3L& q) {
  const Vec3L d = q - p;
  const long double dd = d.squaredNorm();
  const long double t = dd > 0 ? clamp01((x - p).dot(d) / dd) : 0.0L;
  Closest r;
  r.x_A = x;
  r.x_B = p + t * d;
  r.distance = (r.x_B - x).norm();
  return r;
}

// Point x against box k: clamp in the box frame.
Closest point_box(const Vec3L& x, const Core& k) {
  const Vec3L x_B = k.R.transpose() * (x - k.c);
  const Vec3L y_B = x_B.cwiseMax(-k.h).cwiseMin(k.h);
  Closest r;
  r.x_A = x;
  r.x_B = k.c + k.R * y_B;
  r.distance = (x_B - y_B).norm();
  return r;
}

// Segment–segment by enumeration over the (s,t) square of the convex
// F(s,t) = |p1 + s d1 - p2 - t d2|^2: its minimum is either the interior
// stationary point, or lies on an edge of the square. An edge fixes one
// parameter at 0 or 1, i.e. an endpoint of one segment against the other
// segment, which point_segment minimises exactly. Stationary point, with
// n = d1 × d2: s = ((p2 - p1) × d2) · n / |n|^2 (Ericson's (b e - c d) /
// (a c - b^2) is the same by Lagrange's identity, but a c - b^2 cancels to
// nothing for nearly parallel segments, even in long double, and then loses
// the interior minimum). s is known only to ε / sin θ along the nearly common
// direction, where F is flat, so t is not solved for independently: it is
// the projection of p1 + s d1 on segment 2, which keeps the pair's distance
// accurate. Every candidate is a pair of points of the two segments, so none
// can undercut the true minimum. Parallel segments have a minimiser on an edge.
Closest segment_segment(const Vec3L& p1, const Vec3L& q1, const Vec3L& p2, const Vec3L& q2) {
  Closest best;
  keep_if_closer(best, point_segment(p1, p2, q2));
  keep_if_closer(best, point_segment(q1, p2, q2));
  keep_if_closer(best, swap_closest(point_segment(p2, p1, q1)));
  keep_if_closer(best, swap_closest(point_segment(q2, p1, q1)));

  const Vec3L d1 = q1 - p1, d2 = q2 - p2;
  const Vec3L n = d1.cross(d2);
  const long double nn = n.squaredNorm();
  if (nn > 0) {
    const long double s = (p2 - p1).cross(d2).dot(n) / nn;
    if (s >= 0 && s <= 1) keep_if_closer(best, point_segment(p1 + s * d1, p2, q2));
  }
  return best;
}

// Segment–box. In the box frame, with x(t) = p + t d, the squared distance
//   f(t) = sum_i g_i(x_i(t)),  g_i(x) = (x - h_i)^2 if x > h_i,
//                                       (x + h_i)^2 if x < -h_i, else 0,
// is convex and C^1 and a single quadratic on each interval between the
// crossings of the six slab planes x_i = ±h_i. On a piece with active set
// {i : x_i outside, with offset a_i = p_i ∓ h_i}, f = sum (a_i + t d_i)^2 is
// minimised at t* = -sum a_i d_i / sum d_i^2 clamped to the piece. The global
// minimiser is one of the t* or a piece end, so trying all is exact. Each
// candidate is evaluated with the true f (a wrongly classified sliver piece
// can only give an upper bound, never a false minimum).
Closest segment_box(const Vec3L& p, const Vec3L& q, const Core& k) {
  const Vec3L p_B = k.R.transpose() * (p - k.c);
  const Vec3L q_B = k.R.transpose() * (q - k.c);
  const Vec3L d_B = q_B - p_B;

  std::array<long double, 8> breaks{};
  int n = 0;
  breaks[n++] = 0.0L;
  breaks[n++] = 1.0L;
  for (int i = 0; i < 3; ++i) {
    if (d_B[i] == 0) continue;
    for (const long double plane : {-k.h[i], k.h[i]}) {
      const long double t = (plane - p_B[i]) / d_B[i];
      if (t > 0 && t < 1) breaks[n++] = t;
    }
  }
  // Insertion sort: at most 8 entries (std::sort trips a GCC 12 -Warray-bounds
  // false positive on this small array).
  for (int j = 1; j < n; ++j)
    for (int m = j; m > 0 && breaks[m - 1] > breaks[m]; --m) std::swap(breaks[m - 1], breaks[m]);

  Closest best;
  const auto consider = [&](long double t) {
    const Vec3L x_B = p_B + t * d_B;
    const Vec3L y_B = x_B.cwiseMax(-k.h).cwiseMin(k.h);
    const long double dist = (x_B - y_B).norm();
    if (dist < best.distance) {
      best.distance = dist;
      best.x_A = p + t * (q - p);
      best.x_B = k.c + k.R * y_B;
    }
  };
  for (int j = 0; j < n; ++j) consider(breaks[j]);
  for (int j = 0; j + 1 < n; ++j) {
    const long double t0 = breaks[j], t1 = breaks[j + 1];
    if (!(t1 > t0)) continue;
    const Vec3L x_mid = p_B + (0.5L * (t0 + t1)) * d_B;
    long double num = 0, den = 0;
    for (int i = 0; i < 3; ++i) {
      long double a_i;
      if (x_mid[i] > k.h[i]) {
        a_i = p_B[i] - k.h[i];
      } else if (x_mid[i] < -k.h[i]) {
        a_i = p_B[i] + k.h[i];
      } else {
        continue;
      }
      num -= a_i * d_B[i];
      den += d_B[i] * d_B[i];
    }
    if (den > 0) consider(std::min(t1, std::max(t0, num / den)));
  }
  return best;
}

Vec3L box_vertex(const Core& k, int signs) {
  Vec3L x = k.c;
  for (int i = 0; i < 3; ++i) x += ((signs >> i) & 1 ? 1.0L : -1.0L) * k.h[i] * k.R.col(i);
  return x;
}

// The 12 edges as vertex pairs differing in one sign bit.
template <typename F>
void for_each_box_edge(const Core& k, F&& f) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int signs = 0; signs < 8; ++signs) {
      if ((signs >> axis) & 1) continue;
      f(box_vertex(k, signs), box_vertex(k, signs | (1 << axis)));
    }
  }
}

// Box–box for disjoint boxes: the closest pair of two convex polytopes can be
// chosen vertex–face or edge–edge, so the 16 vertex–box and 144 edge–edge
// distances contain the minimum. (Not valid for intersecting boxes: a pencil
// through a sheet has no such feature at distance 0; the separating-axis test
// in cores_signed_distance decides that case.)
Closest box_box(const Core& a, const Core& b) {
  Closest best;
  for (int v = 0; v < 8; ++v) {
    keep_if_closer(best, point_box(box_vertex(a, v), b));
    keep_if_closer(best, swap_closest(point_box(box_vertex(b, v), a)));
  }
  for_each_box_edge(a, [&](const Vec3L& p1, const Vec3L& q1) {
    for_each_box_edge(b,
                      [&](const Vec3L& p2, const Vec3L& q2) { keep_if_closer(best, segment_segment(p1, q1, p2, q2)); });
  });
  return best;
}

Closest closest_cores(const Core& a, const Core& b) {
  using K = CoreKind;
  if (a.kind > b.kind) return swap_closest(closest_cores(b, a));
  if (a.kind == K::kPoint) {
    if (b.kind == K::kPoint) {
      Closest r;
      r.x_A = a.p;
      r.x_B = b.p;
      r.distance = (b.p - a.p).norm();
      return r;
    }
    if (b.kind == K::kSegment) return point_segment(a.p, b.p, b.q);
    return point_box(a.p, b);
  }
  if (a.kind == K::kSegment) {
    if (b.kind == K::kSegment) return segment_segment(a.p, a.q, b.p, b.q);
    return segment_box(a.p, a.q, b);
  }
  return box_box(a, b);
}

// ---------------------------------------------------------------------------
// Penetration of cores: depth = min over unit u of h_A(u) + h_B(-u).
// ---------------------------------------------------------------------------
struct Axis {
  long double overlap = kInf;  // h_A(u) + h_B(-u)
  Vec3L u = Vec3L::UnitX();    // from A to B: translating B by overlap · u separates
};

// h_A(u) + h_B(-u) = h_{A-B}(u) is the support function of the Minkowski
// difference, and -min over unit u of h_{A-B}(u) is the signed distance from
// the origin to A-B. Every core here is a zonotope (sum of segments along its
// directions), so A-B is one too: when full-dimensional its facet normals are
// cross products of two of its generator directions, which attain the
// minimum; when flat (segment–segment: a parallelogram; point–segment; two
// points) and through the origin (the cores intersect), the minimum 0 is
// attained by any normal of its span, which is a
// cross product of two directions or of one direction with a world axis, or
// any world axis. Extra candidates are harmless: each unit u gives an upper
// bound, so the enumeration minimum is exact.
// a·b − c·d with one rounding (Kahan's difference of products through fma):
// the cross product of nearly parallel directions is short, and a plain
// long-double cross product's absolute rounding (~1e-19) would turn its
// direction by 1e-19 / |u| rad, the overlap along it by that times the
// scale (1e-11 m for edges parallel to 1e-9 rad).
long double difference_of_products(long double a, long double b, long double c, long double d) {
  const long double w = c * d;
  const long double e = std::fma(-c, d, w);
  const long double f = std::fma(a, b, -w);
  return f + e;
}

Vec3L accurate_cross(const Vec3L& x, const Vec3L& y) {
  return Vec3L(difference_of_products(x[1], y[2], x[2], y[1]), difference_of_products(x[2], y[0], x[0], y[2]),
               difference_of_products(x[0], y[1], x[1], y[0]));
}

Axis min_overlap_axis(const Core& a, const Core& b) {
  std::array<Vec3L, 6> dirs;
  int n = 0;
  append_core_directions(a, dirs, n);
  append_core_directions(b, dirs, n);

  Axis best;
  const auto consider = [&](const Vec3L& v) {
    const long double norm = v.norm();
    if (!(norm > std::numeric_limits<long double>::min())) return;  // parallel pair
    const Vec3L u = v / norm;
    for (const long double sign : {1.0L, -1.0L}) {
      const Vec3L su = sign * u;
      const long double overlap = core_support(a, su) + core_support(b, -su);
      if (overlap < best.overlap) {
        best.overlap = overlap;
        best.u = su;
      }
    }
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) consider(accurate_cross(dirs[i], dirs[j]));
  for (int i = 0; i < n; ++i) consider(dirs[i]);
  for (int i = 0; i < n; ++i)
    for (int w = 0; w < 3; ++w) consider(dirs[i].cross(Vec3L::Unit(w)));
  for (int w = 0; w < 3; ++w) consider(Vec3L::Unit(w));
  return best;
}

ReferenceResult swapped(const ReferenceResult& r) { return ReferenceResult{r.distance, r.p_WB, r.p_WA, -r.n_AB_W}; }

// Signed distance of the dilated cores: for convex K and a ball B_r,
// h_{K+B_r}(u) = h_K(u) + r for unit u, so sd(A,B) = sd(core_A, core_B) - r_A - r_B
// in both states.
ReferenceResult cores_signed_distance(const Core& a, const Core& b) {
  const long double radii = a.radius + b.radius;
  const Closest cp = closest_cores(a, b);
  // Separating-axis test over the complete candidate set, exact for these
  // zonotope cores: a positive minimum overlap means the Minkowski difference
  // holds the origin in its interior. It decides the state where closest
  // features cannot: intersecting boxes (a pencil through a sheet has no
  // feature pair at distance 0), and a segment piercing a flat box, whose
  // single crossing point rounds to a distance of 1e-17 instead of 0. A
  // non-positive minimum leaves the closest-feature distance exact (a flat
  // difference through the origin, e.g. crossing segments, has depth 0).
  const Axis axis = min_overlap_axis(a, b);
  const bool cores_intersect = axis.overlap > 0 || !(cp.distance > 0);

  ReferenceResult r;
  if (!cores_intersect) {
    r.n_AB_W = (cp.x_B - cp.x_A) / cp.distance;
    r.distance = cp.distance - radii;
    r.p_WA = cp.x_A + a.radius * r.n_AB_W;
    r.p_WB = cp.x_B - b.radius * r.n_AB_W;
    return r;
  }
  // The cores intersect, so the true overlap is >= 0; clamp rounding.
  const long double depth = std::max(0.0L, axis.overlap);
  r.n_AB_W = axis.u;
  r.distance = -depth - radii;
  // Witnesses: translate core B by depth · u so the cores touch, take the
  // touching points, and move B's back.
  const Vec3L shift = depth * axis.u;
  const Closest touch = closest_cores(a, translated(b, shift));
  r.p_WA = touch.x_A + a.radius * axis.u;
  r.p_WB = touch.x_B - shift - b.radius * axis.u;
  return r;
}

struct HalfspaceL {
  Vec3L n;  // unit outward normal
  long double offset;
};

HalfspaceL make_halfspace(const Halfspace& s) {
  HalfspaceL h;
  h.n = to_long(s.n_W);
  h.n /= h.n.norm();  // unit in long double; the offset stays a distance along it
  h.offset = s.offset;
  return h;
}

// A = core shape, B = half-space {n · x <= offset}. The signed distance is
// min over x in A of n · x - offset = -h_A(-n) - offset (also when
// penetrating: the deepest point of A is the one with the least n · x), and
// the normal from A into B is -n.
ReferenceResult core_halfspace(const Core& a, const HalfspaceL& hs) {
  ReferenceResult r;
  r.n_AB_W = -hs.n;
  r.distance = -core_support(a, -hs.n) - a.radius - hs.offset;
  r.p_WA = core_support_point(a, -hs.n) - a.radius * hs.n;
  r.p_WB = r.p_WA - r.distance * hs.n;  // projection on the plane
  return r;
}

Core core_of(const Shape& s) {
  return std::visit(
      [](const auto& x) -> Core {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Halfspace>) {
          throw std::logic_error("reference: core_of(halfspace)");
        } else {
          return make_core(x);
        }
      },
      s);
}

}  // namespace

ReferenceResult reference_signed_distance(const Shape& a, const Shape& b) {
  validate(a);
  validate(b);
  const bool a_half = std::holds_alternative<Halfspace>(a);
  const bool b_half = std::holds_alternative<Halfspace>(b);
  if (a_half && b_half) {
    throw std::invalid_argument("reference_signed_distance: halfspace–halfspace has no finite signed distance");
  }
  if (b_half) return core_halfspace(core_of(a), make_halfspace(std::get<Halfspace>(b)));
  if (a_half) return swapped(core_halfspace(core_of(b), make_halfspace(std::get<Halfspace>(a))));
  return cores_signed_distance(core_of(a), core_of(b));
}

long double reference_point_signed_distance(const Shape& s, const Vec3L& p_W) {
  validate(s);
  if (const auto* hs = std::get_if<Halfspace>(&s)) {
    const HalfspaceL h = make_halfspace(*hs);
    return h.n.dot(p_W) - h.offset;
  }
  const Core k = core_of(s);
  switch (k.kind) {
    case CoreKind::kPoint:
      return (p_W - k.p).norm() - k.radius;
    case CoreKind::kSegment:
      return point_segment(p_W, k.p, k.q).distance - k.radius;
    case CoreKind::kBox: {
      const Vec3L x_B = k.R.transpose() * (p_W - k.c);
      const Vec3L y_B = x_B.cwiseMax(-k.h).cwiseMin(k.h);
      if (x_B != y_B) return (x_B - y_B).norm();
      // Inside (or on the surface): minus the distance to the nearest face.
      return -(k.h - x_B.cwiseAbs()).minCoeff();
    }
  }
  return kInf;
}

long double reference_support(const Shape& s, const Vec3L& u) {
  validate(s);
  if (const auto* hs = std::get_if<Halfspace>(&s)) {
    const HalfspaceL h = make_halfspace(*hs);
    const long double along = u.dot(h.n);
    const long double across = u.cross(h.n).norm();
    if (across <= kHalfspaceParallelTolerance * u.norm() && along >= 0) return along * h.offset;
    return kInf;
  }
  const Core k = core_of(s);
  return core_support(k, u) + k.radius * u.norm();
}

}  // namespace clearance::validation
