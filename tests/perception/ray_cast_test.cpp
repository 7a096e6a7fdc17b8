// Ray casts against hand-derived configurations (replayed under random rigid
// motions), and random rays against an oracle built only from our exact
// signed-distance kernels: along a ray, a convex shape's signed distance is a
// convex function of t, so the ray meets the shape iff its minimum over
// [0, max_range] is <= 0 (golden-section search), and the first hit is the
// root of the decreasing part (bisection). The hit point's own signed
// distance must be 0 to 1e-12 of the scale, and points of the ray before it
// must lie outside.
#include "clearance/perception/ray_cast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "clearance/geometry/aabb.h"
#include "clearance/kernels/signed_distance.h"
#include "support/allocation_counter.h"
#include "support/random_motion.h"

namespace clearance {
namespace {

using testing::random_isometry;
using testing::transformed;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The header's accuracy claim: the hit point's signed distance, relative to
/// the scale.
constexpr double kOnSurfaceRelative = 1e-12;

/// Signed distance (m) of the point p_W to the shape, by our kernels.
double point_distance(const Shape& shape, const Eigen::Vector3d& p_W) {
  Sphere point;
  point.p_WC = p_W;
  return signed_distance(Shape(point), shape).distance;
}

/// Lengths the rounding of a cast scales with: the origin, the shape's
/// coordinates and sizes, and the distance travelled.
double scale_of(const Shape& shape, const Ray& ray, double t) {
  double s = ray.p_WO.cwiseAbs().maxCoeff() + std::abs(t) + 1.0;
  if (const auto* sp = std::get_if<Sphere>(&shape)) s += sp->p_WC.cwiseAbs().maxCoeff() + sp->radius;
  if (const auto* c = std::get_if<Capsule>(&shape)) {
    s += c->p_WP.cwiseAbs().maxCoeff() + c->p_WQ.cwiseAbs().maxCoeff() + c->radius;
  }
  if (const auto* b = std::get_if<Box>(&shape))
    s += b->X_WB.translation().cwiseAbs().maxCoeff() + b->half_extents.sum();
  if (const auto* h = std::get_if<Halfspace>(&shape)) s += std::abs(h->offset);
  return s;
}

Ray moved(const Ray& ray, const Eigen::Isometry3d& X) { return {X * ray.p_WO, X.linear() * ray.d_W}; }

struct RayCase {
  std::string name;
  Shape shape;
  Ray ray;
  double max_range;
  std::optional<double> distance;  ///< nullopt: a miss
  Eigen::Vector3d normal = Eigen::Vector3d::Constant(kNaN);
  /// A hit by a rounding's margin (a tangent ray, a hit at exactly
  /// max_range): a motion's rounding may turn it into a miss, so it is
  /// checked as written only.
  bool unmoved_only = false;
};

Eigen::Vector3d unit(double x, double y, double z) { return Eigen::Vector3d(x, y, z).normalized(); }

Box box_at(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = centre;
  return Box(X, half);
}

std::vector<RayCase> hand_cases() {
  const Sphere ball({5, 0, 0}, 1.0);
  const Capsule rod({0, 0, 0}, {0, 0, 2}, 0.5);
  const Box brick = box_at({0, 0, 0}, {1, 2, 3});
  const Halfspace floor({0, 0, 1}, 0.0);
  const double s30 = 0.5;
  const double c30 = std::sqrt(3.0) / 2.0;
  return {
      // Sphere: |(-5 + t, 0, 0)| = 1 at t = 4.
      {"sphere_head_on", ball, {{0, 0, 0}, {1, 0, 0}}, 10.0, 4.0, {-1, 0, 0}},
      // Offset 0.6: chord half-length 0.8, hit at x = 4.2, normal (-0.8, 0.6, 0).
      {"sphere_offset", ball, {{0, 0.6, 0}, {1, 0, 0}}, 10.0, 4.2, {-0.8, 0.6, 0}},
      // Offset exactly the radius: tangent at (5, 1, 0).
      {"sphere_tangent", ball, {{0, 1, 0}, {1, 0, 0}}, 10.0, 5.0, {0, 1, 0}, true},
      {"sphere_offset_past_radius", ball, {{0, 1.01, 0}, {1, 0, 0}}, 10.0, std::nullopt},
      {"sphere_behind", ball, {{0, 0, 0}, {-1, 0, 0}}, 10.0, std::nullopt},
      {"sphere_at_max_range", ball, {{0, 0, 0}, {1, 0, 0}}, 4.0, 4.0, {-1, 0, 0}, true},
      {"sphere_beyond_max_range", ball, {{0, 0, 0}, {1, 0, 0}}, 3.9, std::nullopt},
      // Inside, 0.5 from the centre along +y: the nearest surface point's
      // normal is +y, whatever the direction.
      {"sphere_origin_inside", ball, {{5, 0.5, 0}, {1, 0, 0}}, 10.0, 0.0, {0, 1, 0}},
      {"point_sphere_tangent", Sphere({3, 0, 0}, 0.0), {{0, 0, 0}, {1, 0, 0}}, 10.0, 3.0, {-1, 0, 0}, true},
      // Capsule: core z in [0, 2], radius 0.5.
      {"capsule_side", rod, {{3, 0, 1}, {-1, 0, 0}}, 10.0, 2.5, {1, 0, 0}},
      {"capsule_cap_along_axis", rod, {{0, 0, 5}, {0, 0, -1}}, 10.0, 2.5, {0, 0, 1}},
      // Below the core: the ball at P, x^2 + 0.2^2 = 0.25 at x = sqrt(0.21).
      {"capsule_end_ball_p",
       rod,
       {{3, 0, -0.2}, {-1, 0, 0}},
       10.0,
       3.0 - std::sqrt(0.21),
       unit(std::sqrt(0.21), 0, -0.2)},
      {"capsule_end_ball_q", rod, {{3, 0, 2.3}, {-1, 0, 0}}, 10.0, 3.0 - std::sqrt(0.16), unit(0.4, 0, 0.3)},
      // Parallel to the core inside the infinite cylinder: z = -sqrt(0.25 -
      // 0.09) = -0.4 on the ball at P.
      {"capsule_parallel_inside_cylinder", rod, {{0.3, 0, -3}, {0, 0, 1}}, 10.0, 2.6, {0.6, 0, -0.8}},
      {"capsule_parallel_outside_cylinder", rod, {{1, 0, -3}, {0, 0, 1}}, 10.0, std::nullopt},
      // Tangent to the cylinder at (0.5, 0, 1).
      {"capsule_tangent", rod, {{0.5, -3, 1}, {0, 1, 0}}, 10.0, 3.0, {1, 0, 0}, true},
      {"capsule_origin_inside", rod, {{0.2, 0, 1}, {0, 1, 0}}, 10.0, 0.0, {1, 0, 0}},
      {"capsule_zero_length", Capsule({0, 0, 0}, {0, 0, 0}, 1.0), {{0, -4, 0}, {0, 1, 0}}, 10.0, 3.0, {0, -1, 0}},
      // Diagonal (3 - 0.6 t, 0, 4 - 0.8 t): the side x = 0.5 at t = 25/6,
      // z = 2/3 within the core.
      {"capsule_diagonal_side", rod, {{3, 0, 4}, {-0.6, 0, -0.8}}, 10.0, 25.0 / 6.0, {1, 0, 0}},
      // Diagonal (3 - s, 0, 5 - s), s = t / sqrt(2): the cylinder at s = 2.5
      // lies above Q (z = 2.5), so the ball at Q: sqrt(2) (3 - s) = 0.5.
      {"capsule_diagonal_ball_q", rod, {{3, 0, 5}, unit(-1, 0, -1)}, 10.0, 3.0 * std::sqrt(2.0) - 0.5, unit(1, 0, 1)},
      // Box: half extents (1, 2, 3).
      {"box_face", brick, {{5, 0, 0}, {-1, 0, 0}}, 10.0, 4.0, {1, 0, 0}},
      {"box_corner", brick, {{2, 3, 4}, unit(-1, -1, -1)}, 10.0, std::sqrt(3.0), unit(1, 1, 1)},
      {"box_edge", brick, {{2, 3, 0}, unit(-1, -1, 0)}, 10.0, std::sqrt(2.0), unit(1, 1, 0)},
      {"box_parallel_outside_slab", brick, {{5, 2.5, 0}, {-1, 0, 0}}, 10.0, std::nullopt},
      // In the plane of the y face: within its slab, entering through x.
      {"box_tangent_on_face_plane", brick, {{5, 2, 0}, {-1, 0, 0}}, 10.0, 4.0, {1, 0, 0}, true},
      {"box_yawed", box_at({0, 0, 0}, {1, 2, 3}, M_PI / 2), {{5, 0, 0}, {-1, 0, 0}}, 10.0, 3.0, {1, 0, 0}},
      {"box_origin_inside", brick, {{0.9, 0, 0}, {0, 0, 1}}, 10.0, 0.0, {1, 0, 0}},
      {"box_flat", box_at({0, 0, 0}, {1, 1, 0}), {{0.2, 0.3, 2}, {0, 0, -1}}, 10.0, 2.0, {0, 0, 1}},
      {"box_missed", brick, {{5, 0, 0}, unit(-1, 2, 0)}, 10.0, std::nullopt},
      // Half-space z <= 0.
      {"halfspace_straight_down", floor, {{0, 0, 2}, {0, 0, -1}}, 10.0, 2.0, {0, 0, 1}},
      {"halfspace_slanted", floor, {{0, 0, 2}, {s30, 0, -c30}}, 10.0, 2.0 / c30, {0, 0, 1}},
      {"halfspace_parallel", floor, {{0, 0, 2}, {1, 0, 0}}, 10.0, std::nullopt},
      {"halfspace_upwards", floor, {{0, 0, 2}, {0, 0, 1}}, 10.0, std::nullopt},
      {"halfspace_origin_below", floor, {{0, 0, -1}, {0, 0, 1}}, 10.0, 0.0, {0, 0, 1}},
      {"halfspace_origin_inside_no_range", floor, {{0, 0, -1}, {0, 0, 1}}, 0.0, 0.0, {0, 0, 1}},
      {"halfspace_negative_range", floor, {{0, 0, -1}, {0, 0, 1}}, -1.0, std::nullopt},
      {"halfspace_nan_range", floor, {{0, 0, 2}, {0, 0, -1}}, kNaN, std::nullopt},
  };
}

TEST(RayCast, HandDerivedCasesUnderRigidMotions) {
  std::mt19937_64 rng(12);
  for (const RayCase& c : hand_cases()) {
    SCOPED_TRACE("case " + c.name);
    for (int m = 0; m <= 20; ++m) {
      const Eigen::Isometry3d X = m == 0 ? Eigen::Isometry3d::Identity() : random_isometry(rng, 3.0);
      const Shape shape = transformed(c.shape, X);
      const Ray ray = moved(c.ray, X);
      const RayHit h = ray_cast(shape, ray, c.max_range);
      if (!c.distance) {
        EXPECT_FALSE(h.hit) << "motion " << m << " distance " << h.distance;
        EXPECT_TRUE(std::isnan(h.distance));
        continue;
      }
      if (m > 0 && c.unmoved_only) continue;
      ASSERT_TRUE(h.hit) << "motion " << m;
      const double tol = 1e-12 * scale_of(shape, ray, *c.distance);
      EXPECT_NEAR(h.distance, *c.distance, tol) << "motion " << m;
      EXPECT_LE((h.p_WH - ray.at(h.distance)).norm(), tol);
      // On an edge or a corner the normal is a tie-break that a motion's
      // rounding breaks: checked unmoved only.
      const bool tie = c.name.find("edge") != std::string::npos || c.name.find("corner") != std::string::npos;
      if (!c.normal.hasNaN() && (m == 0 || !tie)) {
        EXPECT_LE((h.n_W - X.linear() * c.normal).norm(), 1e-9) << "motion " << m << " normal " << h.n_W.transpose();
      }
      EXPECT_NEAR(h.n_W.norm(), 1.0, 1e-12);
    }
  }
}

TEST(RayCast, FirstAmongShapesTakesTheNearestAndTheLowestIndexOnTies) {
  const std::vector<Shape> shapes = {Sphere({10, 0, 0}, 1.0), Sphere({5, 0, 0}, 1.0), Sphere({0, 5, 0}, 1.0),
                                     box_at({0, 5, 0}, {1, 1, 1})};
  std::size_t index = 99;
  RayHit h = ray_cast_first(shapes, {{0, 0, 0}, {1, 0, 0}}, 100.0, &index);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(index, 1u);
  EXPECT_DOUBLE_EQ(h.distance, 4.0);
  // Sphere 2 and box 3 both first touch at y = 4.
  h = ray_cast_first(shapes, {{0, 0, 0}, {0, 1, 0}}, 100.0, &index);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(index, 2u);
  EXPECT_DOUBLE_EQ(h.distance, 4.0);
  index = 99;
  h = ray_cast_first(shapes, {{0, 0, 0}, {0, 0, 1}}, 100.0, &index);
  EXPECT_FALSE(h.hit);
  EXPECT_EQ(index, 99u);
  EXPECT_FALSE(ray_cast_first(nullptr, 0, {{0, 0, 0}, {1, 0, 0}}, 100.0).hit);
}

// --- Random rays against the kernel oracle ----------------------------------

Shape random_shape(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> size(0.05, 1.5);
  std::uniform_real_distribution<double> place(-2.0, 2.0);
  const Eigen::Vector3d c(place(rng), place(rng), place(rng));
  const Eigen::Isometry3d X = random_isometry(rng, 0.0);
  switch (kind) {
    case 0:
      return Sphere(c, size(rng));
    case 1: {
      const Eigen::Vector3d half = size(rng) * X.linear().col(0);
      return Capsule(c - half, c + half, 0.5 * size(rng));
    }
    case 2: {
      Eigen::Isometry3d pose = X;
      pose.translation() = c;
      return Box(pose, {size(rng), size(rng), size(rng)});
    }
    default:
      return Halfspace(X.linear().col(2), place(rng));
  }
}

/// The kernels' view of a ray against a convex shape.
struct Oracle {
  bool hit;
  double distance;  ///< first root, when hit
  double least;     ///< minimum signed distance over [0, max_range]
};

Oracle oracle(const Shape& shape, const Ray& ray, double max_range) {
  const auto f = [&](double t) { return point_distance(shape, ray.at(t)); };
  if (f(0.0) <= 0.0) return {true, 0.0, f(0.0)};
  // Golden-section search for the minimum of the convex f on [0, max_range].
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = 0.0;
  double b = max_range;
  double x1 = b - g * (b - a);
  double x2 = a + g * (b - a);
  double f1 = f(x1);
  double f2 = f(x2);
  for (int i = 0; i < 200 && b - a > 1e-15 * max_range; ++i) {
    if (f1 <= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = f(x2);
    }
  }
  double t_min = 0.5 * (a + b);
  double least = f(t_min);
  if (f(max_range) < least) {
    t_min = max_range;
    least = f(max_range);
  }
  if (least > 0.0) return {false, kNaN, least};
  // f(0) > 0 >= f(t_min), f decreasing on [0, t_min]: bisect for the root.
  double lo = 0.0;
  double hi = t_min;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? lo : hi) = mid;
  }
  return {true, hi, least};
}

TEST(RayCast, RandomRaysAgreeWithTheKernelOracle) {
  std::mt19937_64 rng(20261217);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> place(-5.0, 5.0);
  constexpr double kMaxRange = 20.0;
  const char* names[] = {"sphere", "capsule", "box", "halfspace"};
  for (int kind = 0; kind < 4; ++kind) {
    SCOPED_TRACE(names[kind]);
    int hits = 0;
    int insides = 0;
    int checked = 0;
    for (int trial = 0; trial < 1500; ++trial) {
      const Shape shape = random_shape(rng, kind);
      Ray ray;
      ray.p_WO = {place(rng), place(rng), place(rng)};
      // A third of the origins start close to the shape, some inside it.
      if (trial % 3 == 1 && kind != 3) {
        const Aabb box = aabb_of(shape);
        ray.p_WO = 0.5 * (box.lower + box.upper) + 0.5 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      }
      // Half the rays aim at the shape's neighbourhood, so that many hit.
      Eigen::Vector3d d(normal(rng), normal(rng), normal(rng));
      if (trial % 2 == 0 && kind != 3) {
        const Aabb box = aabb_of(shape);
        d = 0.5 * (box.lower + box.upper) + 0.7 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) - ray.p_WO;
      }
      ray.d_W = d.normalized();
      const RayHit h = ray_cast(shape, ray, kMaxRange);
      const Oracle o = oracle(shape, ray, kMaxRange);
      const double scale = scale_of(shape, ray, h.hit ? h.distance : kMaxRange);
      // Near-tangent rays (the minimum within 1e-9 of the scale of 0) may
      // go either way.
      if (std::abs(o.least) <= 1e-9 * scale) continue;
      ++checked;
      ASSERT_EQ(h.hit, o.hit) << "trial " << trial << " least " << o.least << " cast " << h.distance;
      if (!h.hit) continue;
      ++hits;
      if (h.distance == 0.0) {
        ++insides;
        EXPECT_LE(point_distance(shape, ray.p_WO), 0.0);
        Sphere origin;
        origin.p_WC = ray.p_WO;
        EXPECT_LE((h.n_W + signed_distance(Shape(origin), shape).n_AB_W).norm(), 1e-12) << "trial " << trial;
        continue;
      }
      // On the surface, to 1e-12 of the scale.
      EXPECT_LE(std::abs(point_distance(shape, h.p_WH)), kOnSurfaceRelative * scale) << "trial " << trial;
      // The first hit: the oracle's root, and the ray outside before it.
      EXPECT_NEAR(h.distance, o.distance, 1e-6 * scale) << "trial " << trial;
      for (int k = 0; k < 50; ++k) {
        const double t = h.distance * k / 50.0;
        EXPECT_GT(point_distance(shape, ray.at(t)), 0.0) << "trial " << trial << " t " << t;
      }
      // The normal: the kernel's at the hit point (outward, unit).
      EXPECT_NEAR(h.n_W.norm(), 1.0, 1e-12);
      EXPECT_LT(h.n_W.dot(ray.d_W), 1e-9) << "the normal faces the ray, trial " << trial;
    }
    EXPECT_GT(checked, 1400);
    EXPECT_GT(hits, 300);
    EXPECT_GT(insides, 5);
  }
}

TEST(RayCast, CastsAllocateNothing) {
  std::mt19937_64 rng(3);
  std::vector<Shape> shapes;
  for (int i = 0; i < 40; ++i) shapes.push_back(random_shape(rng, i % 4));
  const Ray ray{{0.1, -6, 0.2}, Eigen::Vector3d(0.1, 1, 0.05).normalized()};
  double sum = 0.0;
  testing::g_allocations = 0;
  testing::g_counting = true;
  for (const Shape& s : shapes) sum += ray_cast(s, ray, kInf).hit ? 1.0 : 0.0;
  const RayHit first = ray_cast_first(shapes, ray, kInf);
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_GT(sum, 0.0);
  EXPECT_TRUE(first.hit);
}

}  // namespace
}  // namespace clearance
