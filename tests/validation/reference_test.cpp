// Tests of the exact reference. Expected values are hand-derived (algebra in
// the comments); random configurations are checked against certificates that
// use only the support function and point signed distance, which are one-line
// formulas:
//   sd(A,B) = max over unit u of -(h_A(u) + h_B(-u))           (1)
// so sd >= -(h_A(u) + h_B(-u)) for every u, with equality at u = n_AB; and
// when separated, witnesses inside the shapes with |p_B - p_A| = sd prove sd
// is not too large either.

#include "clearance/validation/reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearance::validation {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;

// Exact algebra vs long-double evaluation of double inputs: inputs such as a
// 45° rotation are rounded to 1e-16, so agreement is a few 1e-16 at unit scale.
constexpr long double kHandTol = 4e-15L;
// Internal consistency of the reference itself (long double, unit scale).
constexpr long double kSelfTol = 1e-15L;
// After translating shapes by double vectors the inputs are rounded again.
constexpr long double kTranslateTol = 1e-13L;

const long double kSqrt2 = std::sqrt(2.0L);
const long double kSqrt3 = std::sqrt(3.0L);

Vec3L L(double x, double y, double z) { return Vec3L(x, y, z); }

Box make_box(const Vector3d& centre, const Vector3d& half, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = centre;
  return Box(X, half);
}

Eigen::Matrix3d rot(double angle, const Vector3d& axis) { return AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

Shape translate(const Shape& s, const Vector3d& t) {
  Shape out = s;
  if (auto* x = std::get_if<Sphere>(&out)) x->p_WC += t;
  if (auto* x = std::get_if<Capsule>(&out)) {
    x->p_WP += t;
    x->p_WQ += t;
  }
  if (auto* x = std::get_if<Box>(&out)) x->X_WB.translation() += t;
  if (auto* x = std::get_if<Halfspace>(&out)) x->offset += x->n_W.dot(t);
  return out;
}

long double overlap(const Shape& a, const Shape& b, const Vec3L& u) {
  return reference_support(a, u) + reference_support(b, -u);
}

// Fibonacci sphere: n roughly uniform unit directions.
std::vector<Vec3L> sample_directions(int n) {
  std::vector<Vec3L> dirs;
  const long double golden = 3.0L - std::sqrt(5.0L);
  const long double pi = std::acos(-1.0L);
  for (int i = 0; i < n; ++i) {
    const long double z = 1.0L - (2.0L * i + 1.0L) / n;
    const long double rho = std::sqrt(1.0L - z * z);
    const long double phi = golden * pi * i;
    dirs.emplace_back(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  return dirs;
}

// Invariants every answer keeps, for (a, b) and (b, a).
void check_invariants(const std::string& name, const Shape& a, const Shape& b) {
  SCOPED_TRACE(name);
  const ReferenceResult r = reference_signed_distance(a, b);
  ASSERT_TRUE(std::isfinite(r.distance));
  EXPECT_NEAR(r.n_AB_W.norm(), 1.0L, kSelfTol);
  EXPECT_LE((r.p_WB - r.p_WA - r.distance * r.n_AB_W).norm(), kSelfTol);
  EXPECT_NEAR(reference_point_signed_distance(a, r.p_WA), 0.0L, kSelfTol);
  EXPECT_NEAR(reference_point_signed_distance(b, r.p_WB), 0.0L, kSelfTol);
  // (1) attained at u = n (for a half-space the support is finite only there).
  EXPECT_NEAR(-overlap(a, b, r.n_AB_W), r.distance, kSelfTol);
  if (r.distance > 0) {
    EXPECT_NEAR((r.p_WB - r.p_WA).norm(), r.distance, kSelfTol);
  }

  const ReferenceResult s = reference_signed_distance(b, a);
  EXPECT_NEAR(s.distance, r.distance, kSelfTol);
}

// (1) as a lower bound over sampled directions: separated shapes are at least
// as far apart as any projected gap, and penetrating ones no deeper than any
// projected overlap.
void check_sampled_bound(const std::string& name, const Shape& a, const Shape& b, const std::vector<Vec3L>& dirs) {
  SCOPED_TRACE(name);
  const long double sd = reference_signed_distance(a, b).distance;
  long double best = -std::numeric_limits<long double>::infinity();
  for (const Vec3L& u : dirs) best = std::max(best, -overlap(a, b, u));
  EXPECT_GE(sd, best - kSelfTol);
}

// Moving B along n_AB by delta >= 0 changes sd by exactly delta: by (1),
// sd' = max_u [-(h_A(u) + h_B(-u)) + delta u·n] <= sd + delta, with equality at
// u = n. Checks that n is an optimal direction, in both states.
void check_translation(const std::string& name, const Shape& a, const Shape& b) {
  SCOPED_TRACE(name);
  const ReferenceResult r = reference_signed_distance(a, b);
  const Vector3d n = r.n_AB_W.cast<double>();
  std::vector<double> deltas = {0.25, 0.5 * std::fabs(static_cast<double>(r.distance))};
  if (r.distance < 0) deltas.push_back(-static_cast<double>(r.distance));  // to touching
  for (const double delta : deltas) {
    const long double moved = reference_signed_distance(a, translate(b, delta * n)).distance;
    EXPECT_NEAR(moved, r.distance + delta, kTranslateTol) << "delta " << delta;
  }
}

struct Case {
  std::string name;
  Shape a, b;
  long double distance;
  Vec3L n_AB_W;  // zero: not checked (degenerate, any admissible normal)
};

void run_cases(const std::vector<Case>& cases) {
  const std::vector<Vec3L> dirs = sample_directions(400);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const ReferenceResult r = reference_signed_distance(c.a, c.b);
    EXPECT_NEAR(r.distance, c.distance, kHandTol);
    if (c.n_AB_W.squaredNorm() > 0) {
      EXPECT_LE((r.n_AB_W - c.n_AB_W.normalized()).norm(), kHandTol);
    }
    const ReferenceResult s = reference_signed_distance(c.b, c.a);
    EXPECT_NEAR(s.distance, c.distance, kHandTol);
    if (c.n_AB_W.squaredNorm() > 0) {
      EXPECT_LE((s.n_AB_W + c.n_AB_W.normalized()).norm(), kHandTol);
    }
    check_invariants(c.name, c.a, c.b);
    check_sampled_bound(c.name, c.a, c.b, dirs);
    check_translation(c.name, c.a, c.b);
  }
}

const Vec3L kAnyNormal = Vec3L::Zero();

TEST(ReferenceSphereSphere, HandCases) {
  run_cases({
      // |c_B - c_A| = 5, radii 1 + 1.5.
      {"separated_345", Sphere({0, 0, 0}, 1), Sphere({3, 4, 0}, 1.5), 2.5L, L(0.6, 0.8, 0)},
      {"penetrating", Sphere({0, 0, 0}, 1), Sphere({1, 0, 0}, 1), -1.0L, L(1, 0, 0)},
      {"touching", Sphere({0, 0, 0}, 1), Sphere({0, 0, 3}, 2), 0.0L, L(0, 0, 1)},
      // Coincident centres: depth = sum of radii, any normal (+x documented).
      {"coincident", Sphere({1, 2, 3}, 0.5), Sphere({1, 2, 3}, 0.25), -0.75L, kAnyNormal},
      {"points", Sphere({0, 0, 0}, 0), Sphere({1, 2, 2}, 0), 3.0L, L(1, 2, 2)},
      {"coincident_points", Sphere({1, 1, 1}, 0), Sphere({1, 1, 1}, 0), 0.0L, kAnyNormal},
  });
  const ReferenceResult r = reference_signed_distance(Sphere({1, 2, 3}, 0.5), Sphere({1, 2, 3}, 0.25));
  EXPECT_LE((r.n_AB_W - L(1, 0, 0)).norm(), kHandTol);
}

TEST(ReferenceSphereCapsule, HandCases) {
  const Capsule x_axis({-1, 0, 0}, {1, 0, 0}, 0.5);
  run_cases({
      // Foot of the perpendicular (0.3, 0, 0): core distance 2.
      {"beside", Sphere({0.3, 2, 0}, 0.5), x_axis, 1.0L, L(0, -1, 0)},
      // Beyond the end: |(4,4,0) - (1,0,0)| = 5.
      {"beyond_end", Sphere({4, 4, 0}, 1), x_axis, 3.5L, L(-3, -4, 0)},
      // Core distance 0.5 < 0.5 + 0.5.
      {"penetrating", Sphere({0.5, 0.5, 0}, 0.5), x_axis, -0.5L, L(0, -1, 0)},
      // Centre on the axis: depth = sum of radii, any normal perpendicular to x.
      {"centre_on_axis", Sphere({0.2, 0, 0}, 0.3), x_axis, -0.8L, kAnyNormal},
      {"centre_at_end", Sphere({1, 0, 0}, 0.3), x_axis, -0.8L, kAnyNormal},
      // Zero-length capsule is a sphere.
      {"point_capsule", Sphere({0, 0, 0}, 1), Capsule({0, 3, 4}, {0, 3, 4}, 1), 3.0L, L(0, 0.6, 0.8)},
  });
  // Centre on the axis: the normal must be perpendicular to it.
  const ReferenceResult r = reference_signed_distance(Sphere({0.2, 0, 0}, 0.3), x_axis);
  EXPECT_NEAR(r.n_AB_W.x(), 0.0L, kHandTol);
}

TEST(ReferenceSphereBox, HandCases) {
  const Box box = make_box({0, 0, 0}, {1, 2, 3});
  const Box rotated = make_box({0, 0, 0}, {1, 1, 1}, rot(M_PI / 4, Vector3d::UnitZ()));
  run_cases({
      {"face", Sphere({3, 0, 0}, 1), box, 1.0L, L(-1, 0, 0)},
      // Clamp (2,3,4) -> corner (1,2,3): gap (1,1,1).
      {"corner", Sphere({2, 3, 4}, 0.5), box, kSqrt3 - 0.5L, L(-1, -1, -1)},
      {"edge", Sphere({2, 3, 0}, 0.5), box, kSqrt2 - 0.5L, L(-1, -1, 0)},
      {"penetrating_centre_outside", Sphere({1.5, 0, 0}, 1), box, -0.5L, L(-1, 0, 0)},
      // Centre inside: face distances 0.5, 2, 3; depth = r + 0.5 and the box
      // leaves through its +x face, so B moves along -x.
      {"centre_inside", Sphere({0.5, 0, 0}, 0.25), box, -0.75L, L(-1, 0, 0)},
      {"centre_at_centre_of_cube", Sphere({0, 0, 0.5}, 0.1), make_box({0, 0, 0}, {1, 1, 1}), -0.6L, L(0, 0, -1)},
      {"point_on_corner", Sphere({1, 2, 3}, 0), box, 0.0L, kAnyNormal},
      {"point_on_edge", Sphere({1, 2, 0}, 0), box, 0.0L, kAnyNormal},
      {"sphere_on_edge", Sphere({1, 2, 0}, 0.5), box, -0.5L, kAnyNormal},
      // Rotated 45° about z: the corner at (sqrt2, 0, 0) is closest to (2, 0, 0).
      {"rotated_corner", Sphere({2, 0, 0}, 0), rotated, 2.0L - kSqrt2, L(-1, 0, 0)},
      // Zero half extents: the box is the point at its centre.
      {"point_box", Sphere({0, 0, 2}, 1), make_box({0, 0, 0}, {0, 0, 0}), 1.0L, L(0, 0, -1)},
      // Flat box (rectangle z = 0) 0.1 below the centre: depth r - 0.1, the
      // rectangle leaving downwards.
      {"flat_box", Sphere({0, 0, 0.1}, 0.5), make_box({0, 0, 0}, {1, 1, 0}), -0.4L, L(0, 0, -1)},
      // Centre in the rectangle: depth r + 0 along ±z.
      {"flat_box_centre_in", Sphere({0, 0, 0}, 0.5), make_box({0, 0, 0}, {1, 1, 0}), -0.5L, kAnyNormal},
  });
}

TEST(ReferenceSphereHalfspace, HandCases) {
  const Halfspace floor(Vector3d::UnitZ(), 0);
  run_cases({
      {"above", Sphere({1, 2, 3}, 1), floor, 2.0L, L(0, 0, -1)},
      {"penetrating", Sphere({1, 2, 0.25}, 1), floor, -0.75L, L(0, 0, -1)},
      {"centre_below", Sphere({0, 0, -2}, 1), floor, -3.0L, L(0, 0, -1)},
      // Unnormalised normal (1,1,0): plane x + y = 0; (1,1,0) is sqrt2 away.
      {"tilted", Sphere({1, 1, 0}, 0), Halfspace({1, 1, 0}, 0), kSqrt2, L(-1, -1, 0)},
      {"offset", Sphere({0, 0, 5}, 0.5), Halfspace(Vector3d::UnitZ(), 2), 2.5L, L(0, 0, -1)},
  });
  const ReferenceResult r = reference_signed_distance(Sphere({1, 2, 3}, 1), floor);
  EXPECT_LE((r.p_WA - L(1, 2, 2)).norm(), kHandTol);
  EXPECT_LE((r.p_WB - L(1, 2, 0)).norm(), kHandTol);
}

TEST(ReferenceCapsuleCapsule, HandCases) {
  run_cases({
      {"parallel_separated", Capsule({0, 0, 0}, {2, 0, 0}, 0.5), Capsule({1, 3, 0}, {5, 3, 0}, 0.5), 2.0L,
       L(0, 1, 0)},
      {"skew", Capsule({-1, 0, 0}, {1, 0, 0}, 0.5), Capsule({0, -1, 2}, {0, 1, 2}, 0.5), 1.0L, L(0, 0, 1)},
      {"skew_penetrating", Capsule({-1, 0, 0}, {1, 0, 0}, 0.5), Capsule({0, -1, 0.5}, {0, 1, 0.5}, 0.5), -0.5L,
       L(0, 0, 1)},
      // Closest endpoints (1,0,0) and (4,4,0).
      {"end_to_end", Capsule({0, 0, 0}, {1, 0, 0}, 0.5), Capsule({4, 4, 0}, {4, 8, 0}, 1), 3.5L, L(3, 4, 0)},
      // End (0,0,0)... T: end of B at distance 1 above the middle of A.
      {"t_shape", Capsule({-1, 0, 0}, {1, 0, 0}, 0.25), Capsule({0, 0, 1}, {0, 0, 3}, 0.25), 0.5L, L(0, 0, 1)},
      // Crossing axes: the Minkowski difference of the cores is a flat
      // parallelogram through the origin, so the depth is r_A + r_B along ±z.
      {"crossing", Capsule({-1, 0, 0}, {1, 0, 0}, 0.3), Capsule({0, -1, 0}, {0, 1, 0}, 0.2), -0.5L, kAnyNormal},
      // Collinear overlapping axes: depth r_A + r_B, normal perpendicular to x.
      {"collinear_overlap", Capsule({0, 0, 0}, {2, 0, 0}, 0.5), Capsule({1, 0, 0}, {3, 0, 0}, 0.5), -1.0L,
       kAnyNormal},
      // Collinear, disjoint: gap 1 between ends.
      {"collinear_gap", Capsule({0, 0, 0}, {2, 0, 0}, 0.25), Capsule({3, 0, 0}, {5, 0, 0}, 0.25), 0.5L,
       L(1, 0, 0)},
      {"identical", Capsule({0, 0, 0}, {1, 1, 1}, 0.5), Capsule({0, 0, 0}, {1, 1, 1}, 0.5), -1.0L, kAnyNormal},
      // Nearly parallel (1e-9 rad): B passes straight over A's middle at
      // height 1, so the distance is 1 at (1,0,0)-(1,0,1); det of the 2x2 is
      // ~1e-17 of its entries. The normal is checked below, looser.
      {"near_parallel_skew", Capsule({0, 0, 0}, {2, 0, 0}, 0.25), Capsule({0, -1e-9, 1}, {2, 1e-9, 1}, 0.25), 0.5L,
       kAnyNormal},
      // Nearly parallel, B's start (0.5, 1, 0) closest: distance 1.
      {"near_parallel_end", Capsule({0, 0, 0}, {2, 0, 0}, 0.25), Capsule({0.5, 1, 0}, {1.5, 1 + 1e-9, 0}, 0.25),
       0.5L, L(0, 1, 0)},
      // Anti-parallel, offset in y by 1 and overlapping in x.
      {"antiparallel", Capsule({0, 0, 0}, {2, 0, 0}, 0.25), Capsule({3, 1, 0}, {1, 1, 0}, 0.25), 0.5L,
       L(0, 1, 0)},
  });
  const ReferenceResult crossing =
      reference_signed_distance(Capsule({-1, 0, 0}, {1, 0, 0}, 0.3), Capsule({0, -1, 0}, {0, 1, 0}, 0.2));
  EXPECT_NEAR(std::fabs(crossing.n_AB_W.z()), 1.0L, kHandTol);
  // Near-parallel axes: the closest points slide along the valley by up to
  // eps_long / det ~ 1e-11, tilting the normal by as much (the distance is
  // second-order and stays exact); 1e-9 is the conditioning of the input.
  constexpr long double kNearParallelNormalTol = 1e-9L;
  const ReferenceResult near_parallel =
      reference_signed_distance(Capsule({0, 0, 0}, {2, 0, 0}, 0.25), Capsule({0, -1e-9, 1}, {2, 1e-9, 1}, 0.25));
  EXPECT_LE((near_parallel.n_AB_W - L(0, 0, 1)).norm(), kNearParallelNormalTol);
  const ReferenceResult collinear =
      reference_signed_distance(Capsule({0, 0, 0}, {2, 0, 0}, 0.5), Capsule({1, 0, 0}, {3, 0, 0}, 0.5));
  EXPECT_NEAR(collinear.n_AB_W.x(), 0.0L, kHandTol);
}

TEST(ReferenceCapsuleBox, HandCases) {
  const Box cube = make_box({0, 0, 0}, {1, 1, 1});
  run_cases({
      {"parallel_above_face", Capsule({-3, 0, 2}, {3, 0, 2}, 0.5), cube, 0.5L, L(0, 0, -1)},
      // Axis on the line x + y = 3 (z = 0): the edge x = y = 1 is 1/sqrt2 away,
      // the closest point (1.5, 1.5, 0) being inside the segment, where both x
      // and y are outside their slabs.
      {"diagonal_to_edge", Capsule({3, 0, 0}, {0, 3, 0}, 0.25), cube, 1.0L / kSqrt2 - 0.25L, L(-1, -1, 0)},
      // Parallel to the edge x = 1, y = 1: gap (1, 2) in x, y.
      {"parallel_to_edge", Capsule({2, 3, -5}, {2, 3, 5}, 0.5), cube, std::sqrt(5.0L) - 0.5L, L(-1, -2, 0)},
      // The axis end is nearest: (3,0,0) to the face x = 1.
      {"end_to_face", Capsule({3, 0, 0}, {6, 1, 0}, 0.5), cube, 1.5L, L(-1, 0, 0)},
      // Core (y = 0.2) pierces the cube: it leaves fastest through y = 1:
      // core depth 1 - 0.2 = 0.8, plus r = 0.1, the box moving along -y.
      {"through_box", Capsule({-5, 0.2, 0}, {5, 0.2, 0}, 0.1), cube, -0.9L, L(0, -1, 0)},
      // Core end 0.5 inside the +x face: core depth 1 - 0.5, box moves along -x.
      {"end_inside", Capsule({0.5, 0, 0}, {5, 0, 0}, 0.1), cube, -0.6L, L(-1, 0, 0)},
      // Whole core inside, near the -z face (distance 0.3).
      {"core_inside", Capsule({-0.2, 0, -0.7}, {0.2, 0, -0.7}, 0.1), cube, -0.4L, L(0, 0, 1)},
      // Core distance 0.3 < r.
      {"penetrating_outside", Capsule({-3, 0, 1.3}, {3, 0, 1.3}, 0.5), cube, -0.2L, L(0, 0, -1)},
      // Zero-length capsule is a sphere; zero-extent box is a point.
      {"point_capsule", Capsule({0, 0, 3}, {0, 0, 3}, 1), cube, 1.0L, L(0, 0, -1)},
      {"point_box", Capsule({-1, 1, 0}, {1, 1, 0}, 0.5), make_box({0, 0, 0}, {0, 0, 0}), 0.5L, L(0, -1, 0)},
      // Core pierces a flat box (rectangle z = 0): the crossing is a single
      // point of the axis; the rectangle leaves fastest downwards (1 < 2).
      {"pierces_flat_box", Capsule({0, 0, -1}, {0, 0, 2}, 0.1), make_box({0, 0, 0}, {2, 2, 0}), -1.1L,
       L(0, 0, -1)},
      // Axis along the cube edge x = y = 1: touching cores, depth r.
      {"axis_on_edge", Capsule({1, 1, -3}, {1, 1, 3}, 0.25), cube, -0.25L, kAnyNormal},
  });
}

TEST(ReferenceCapsuleHalfspace, HandCases) {
  const Halfspace floor(Vector3d::UnitZ(), 0);
  run_cases({
      {"above", Capsule({0, 0, 1}, {1, 0, 3}, 0.5), floor, 0.5L, L(0, 0, -1)},
      {"through", Capsule({0, 0, -1}, {0, 0, 2}, 0.2), floor, -1.2L, L(0, 0, -1)},
      {"parallel", Capsule({0, 0, 1}, {2, 0, 1}, 0.5), floor, 0.5L, L(0, 0, -1)},
      {"point_capsule", Capsule({0, 0, 1}, {0, 0, 1}, 0.5), floor, 0.5L, L(0, 0, -1)},
  });
  // Parallel axis: the documented witness is the middle of the axis.
  const ReferenceResult r = reference_signed_distance(Capsule({0, 0, 1}, {2, 0, 1}, 0.5), floor);
  EXPECT_LE((r.p_WA - L(1, 0, 0.5)).norm(), kHandTol);
}

TEST(ReferenceBoxBox, HandCases) {
  const Box cube = make_box({0, 0, 0}, {1, 1, 1});
  const Eigen::Matrix3d Rz = rot(M_PI / 4, Vector3d::UnitZ());
  const Eigen::Matrix3d Ry = rot(M_PI / 4, Vector3d::UnitY());
  // Rotation taking (1,1,1)/sqrt3 to -x: a vertex of B points at A.
  const Eigen::Matrix3d R_vertex =
      rot(std::acos(-1.0 / std::sqrt(3.0)), Vector3d(1, 1, 1).cross(-Vector3d::UnitX()));
  const double c_edge = 4.0;
  run_cases({
      {"face_face", cube, make_box({3, 0.5, 0}, {1, 1, 1}), 1.0L, L(1, 0, 0)},
      {"touching", cube, make_box({2, 0.5, 0.5}, {1, 1, 1}), 0.0L, L(1, 0, 0)},
      // A's edge along z at x = sqrt2, B's edge along y at x = c - sqrt2.
      {"edge_edge", make_box({0, 0, 0}, {1, 1, 1}, Rz), make_box({c_edge, 0, 0}, {1, 1, 1}, Ry),
       c_edge - 2 * kSqrt2, L(1, 0, 0)},
      // B's vertex at x = 5 - sqrt3 against A's face x = 1.
      {"vertex_face", cube, make_box({5, 0, 0}, {1, 1, 1}, R_vertex), 4.0L - kSqrt3, L(1, 0, 0)},
      // Overlap along x is 2 - 1.5, along y 2 - 0.2, along z 2.
      {"face_penetrating", cube, make_box({1.5, 0.2, 0}, {1, 1, 1}), -0.5L, L(1, 0, 0)},
      // B nested in A: moving B by +2x puts it at x in [2, 3].
      {"nested", make_box({0, 0, 0}, {2, 2, 2}), make_box({0.5, 0, 0}, {0.5, 0.5, 0.5}), -2.0L, L(1, 0, 0)},
      // A pencil through a sheet: no vertex of either is inside the other and
      // no edges meet, yet they overlap; the cheapest exit is +x (2 - 1.5 + 0.1).
      {"pencil_through_sheet", make_box({0, 0, 0}, {2, 2, 0.05}), make_box({1.5, 0, 0}, {0.1, 0.1, 3}), -0.6L,
       L(1, 0, 0)},
      // Crossing edges of the edge_edge pair, 0.1 deep: the axis is the edge
      // cross product z × y (= -x, sign chosen from A to B: +x).
      {"edge_edge_penetrating", make_box({0, 0, 0}, {1, 1, 1}, Rz),
       make_box({2 * std::sqrt(2.0) - 0.1, 0, 0}, {1, 1, 1}, Ry), -0.1L, L(1, 0, 0)},
      // Zero extents.
      {"points", make_box({0, 0, 0}, {0, 0, 0}), make_box({1, 2, 2}, {0, 0, 0}), 3.0L, L(1, 2, 2)},
      {"coplanar_rectangles", make_box({0, 0, 0}, {1, 1, 0}), make_box({0.5, 0, 0}, {1, 1, 0}), 0.0L,
       kAnyNormal},
      {"segment_boxes_crossing", make_box({0, 0, 0}, {1, 0, 0}), make_box({0, 0, 0}, {0, 1, 0}), 0.0L,
       kAnyNormal},
      {"rectangle_above_cube", cube, make_box({0, 0, 1.5}, {2, 2, 0}, Rz), 0.5L, L(0, 0, 1)},
      {"identical", cube, cube, -2.0L, kAnyNormal},
  });
}

TEST(ReferenceBoxHalfspace, HandCases) {
  const Halfspace floor(Vector3d::UnitZ(), 0);
  run_cases({
      {"above", make_box({0, 0, 5}, {1, 2, 3}), floor, 2.0L, L(0, 0, -1)},
      // Rotated 45° about x: lowest point at 5 - (2 + 3)/sqrt2.
      {"rotated", make_box({0, 0, 5}, {1, 2, 3}, rot(M_PI / 4, Vector3d::UnitX())), floor, 5.0L - 5.0L / kSqrt2,
       L(0, 0, -1)},
      {"penetrating", make_box({0, 0, 1}, {1, 2, 3}), floor, -2.0L, L(0, 0, -1)},
      {"point_box", make_box({0, 0, 1}, {0, 0, 0}), floor, 1.0L, L(0, 0, -1)},
  });
  // Face parallel to the plane: the witness is the centre of the bottom face.
  const ReferenceResult r = reference_signed_distance(make_box({0, 0, 5}, {1, 2, 3}), floor);
  EXPECT_LE((r.p_WA - L(0, 0, 2)).norm(), kHandTol);
  EXPECT_LE((r.p_WB - L(0, 0, 0)).norm(), kHandTol);
}

TEST(ReferenceHalfspaceHalfspace, Throws) {
  EXPECT_THROW(reference_signed_distance(Halfspace(), Halfspace()), std::invalid_argument);
}

TEST(ReferencePointSignedDistance, HandCases) {
  const Box box = make_box({1, 0, 0}, {1, 2, 3});
  EXPECT_NEAR(reference_point_signed_distance(box, L(4, 0, 0)), 2.0L, kHandTol);
  EXPECT_NEAR(reference_point_signed_distance(box, L(3, 3, 4)), kSqrt3, kHandTol);
  EXPECT_NEAR(reference_point_signed_distance(box, L(1.5, 0, 0)), -0.5L, kHandTol);
  EXPECT_NEAR(reference_point_signed_distance(box, L(2, 2, 3)), 0.0L, kHandTol);
  EXPECT_NEAR(reference_point_signed_distance(Sphere({0, 0, 0}, 1), L(0, 3, 4)), 4.0L, kHandTol);
  EXPECT_NEAR(reference_point_signed_distance(Sphere({0, 0, 0}, 1), L(0, 0, 0)), -1.0L, kHandTol);
  const Capsule capsule({0, 0, 0}, {2, 0, 0}, 0.5);
  EXPECT_NEAR(reference_point_signed_distance(capsule, L(1, 1, 0)), 0.5L, kHandTol);
  EXPECT_NEAR(reference_point_signed_distance(capsule, L(5, 4, 0)), 4.5L, kHandTol);
  EXPECT_NEAR(reference_point_signed_distance(capsule, L(1, 0, 0)), -0.5L, kHandTol);
  EXPECT_NEAR(reference_point_signed_distance(Halfspace({0, 0, 2}, 1), L(7, 7, 3)), 2.0L, kHandTol);
}

TEST(ReferenceSupport, HandCases) {
  EXPECT_NEAR(reference_support(Sphere({1, 2, 3}, 0.5), L(0, 0, 2)), 2 * 3 + 0.5L * 2, kHandTol);
  EXPECT_NEAR(reference_support(Capsule({0, 0, 0}, {1, 2, 0}, 0.5), L(1, 1, 0)), 3 + 0.5L * kSqrt2, kHandTol);
  EXPECT_NEAR(reference_support(make_box({1, 0, 0}, {1, 2, 3}), L(1, -1, 1)), 1 + 1 + 2 + 3, kHandTol);
  const Halfspace floor(Vector3d::UnitZ(), 2);
  EXPECT_NEAR(reference_support(floor, L(0, 0, 3)), 6.0L, kHandTol);
  EXPECT_EQ(reference_support(floor, L(0, 0, -1)), std::numeric_limits<long double>::infinity());
  EXPECT_EQ(reference_support(floor, L(0.1, 0, 1)), std::numeric_limits<long double>::infinity());
}

// Random shapes of every kind, every ordered pair: invariants, the sampled
// bound (1), and the translation identity.
Shape random_shape(int kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> coord(-1.0, 1.0), pos(0.0, 1.0);
  const auto vec = [&] { return Vector3d(coord(rng), coord(rng), coord(rng)); };
  const auto maybe_zero = [&](double x) { return pos(rng) < 0.15 ? 0.0 : x; };
  switch (kind) {
    case 0:
      return Sphere(vec(), maybe_zero(pos(rng)));
    case 1: {
      const Vector3d p = vec();
      return Capsule(p, pos(rng) < 0.1 ? p : vec(), maybe_zero(0.5 * pos(rng)));
    }
    case 2: {
      const Eigen::Quaterniond q(Eigen::Vector4d(coord(rng), coord(rng), coord(rng), coord(rng)).normalized());
      return make_box(vec(), Vector3d(maybe_zero(pos(rng)), maybe_zero(pos(rng)), maybe_zero(pos(rng))),
                      q.toRotationMatrix());
    }
    default:
      return Halfspace(vec(), 0.5 * coord(rng));
  }
}

TEST(ReferenceRandom, CertificatesAllPairs) {
  std::mt19937 rng(20240611);
  const std::vector<Vec3L> dirs = sample_directions(300);
  const char* names[] = {"sphere", "capsule", "box", "halfspace"};
  for (int ka = 0; ka < 4; ++ka) {
    for (int kb = ka; kb < 4; ++kb) {
      if (ka == 3 && kb == 3) continue;
      int separated = 0, penetrating = 0;
      for (int i = 0; i < 150; ++i) {
        const Shape a = random_shape(ka, rng), b = random_shape(kb, rng);
        const std::string name = std::string(names[ka]) + "_" + names[kb] + "_" + std::to_string(i);
        check_invariants(name, a, b);
        check_sampled_bound(name, a, b, dirs);
        check_translation(name, a, b);
        (reference_signed_distance(a, b).distance > 0 ? separated : penetrating)++;
      }
      // Both states are exercised for every pair.
      EXPECT_GT(separated, 10) << names[ka] << "_" << names[kb];
      EXPECT_GT(penetrating, 10) << names[ka] << "_" << names[kb];
    }
  }
}

// Separated box pairs: an independent, cruder minimum over a fine grid of
// points on A's surface, each against B with the point distance. The grid
// minimum is an upper bound within grid spacing of the true distance.
TEST(ReferenceRandom, BoxBoxSeparatedAgainstSurfaceGrid) {
  std::mt19937 rng(7);
  constexpr int kGrid = 40;  // points per face edge; spacing 2h/40
  int checked = 0;
  for (int i = 0; i < 40; ++i) {
    const Shape a = random_shape(2, rng);
    const Shape b = translate(random_shape(2, rng), Vector3d(2.5, 0, 0));
    const long double d = reference_signed_distance(a, b).distance;
    if (!(d > 0)) continue;
    const Box& box = std::get<Box>(a);
    long double grid_min = std::numeric_limits<long double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
      for (const double side : {-1.0, 1.0}) {
        for (int u = 0; u <= kGrid; ++u) {
          for (int v = 0; v <= kGrid; ++v) {
            Vector3d x_B;
            x_B[axis] = side;
            x_B[(axis + 1) % 3] = -1.0 + 2.0 * u / kGrid;
            x_B[(axis + 2) % 3] = -1.0 + 2.0 * v / kGrid;
            const Vector3d p = box.X_WB * box.half_extents.cwiseProduct(x_B).eval();
            grid_min = std::min(grid_min, reference_point_signed_distance(b, p.cast<long double>()));
          }
        }
      }
    }
    // Grid spacing is at most 2/40 per direction: the grid point nearest the
    // true witness is within sqrt2 * 0.05 of it.
    EXPECT_GE(grid_min, d - kSelfTol) << i;
    EXPECT_LE(grid_min, d + kSqrt2 * 0.05L) << i;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

}  // namespace
}  // namespace clearance::validation
