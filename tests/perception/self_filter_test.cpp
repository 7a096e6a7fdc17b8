// SelfFilter against a brute-force loop over every shape with our kernels
// (signed_distance(Sphere{p, 0}, shape).distance <= padding), written here
// independently of the grid; points placed at padding ± 1e-6 m from a single
// shape along its outward normal (where the distance is known by hand for a
// convex shape) land on the side the construction says.
#include "clearance/perception/self_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "support/allocation_counter.h"
#include "support/expect_throw_naming.h"
#include "support/random_motion.h"

namespace clearance {
namespace {

using testing::expect_throw_naming;
using Points = std::vector<Eigen::Vector3d>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SignedDistanceResult point_to(const Shape& shape, const Eigen::Vector3d& p_W) {
  Sphere point;
  point.p_WC = p_W;
  return signed_distance(Shape(point), shape);
}

bool brute_force_near(const std::vector<Shape>& shapes, double padding, const Eigen::Vector3d& p_W) {
  for (const Shape& s : shapes) {
    if (point_to(s, p_W).distance <= padding) return true;
  }
  return false;
}

/// Robot-link-like shapes in a 2 m cube: spheres, capsules and boxes of 2 to
/// 30 cm, randomly oriented; `halfspaces` of them tilted half-spaces far
/// below.
std::vector<Shape> random_shapes(std::mt19937_64& rng, int count, int halfspaces = 0) {
  std::uniform_real_distribution<double> place(-1.0, 1.0);
  std::uniform_real_distribution<double> size(0.02, 0.3);
  std::vector<Shape> shapes;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d c(place(rng), place(rng), place(rng));
    const Eigen::Isometry3d X = testing::random_isometry(rng, 0.0);
    switch (i % 3) {
      case 0:
        shapes.emplace_back(Sphere(c, size(rng)));
        break;
      case 1: {
        const Eigen::Vector3d half = size(rng) * X.linear().col(0);
        shapes.emplace_back(Capsule(c - half, c + half, 0.5 * size(rng)));
        break;
      }
      default: {
        Eigen::Isometry3d pose = X;
        pose.translation() = c;
        shapes.emplace_back(Box(pose, {size(rng), size(rng), size(rng)}));
      }
    }
  }
  for (int i = 0; i < halfspaces; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(0.2 * place(rng), 0.2 * place(rng), 1.0);
    shapes.emplace_back(Halfspace(n, -1.3));
  }
  return shapes;
}

/// Points: uniform in a 3 m cube (most far from every shape), plus, for each
/// shape, points at padding ± 1e-6 m outside it along its outward normal.
/// `expected_single[i]` is the hand answer against that shape alone
/// (-1 for the uniform points).
Points test_points(std::mt19937_64& rng, const std::vector<Shape>& shapes, double padding, std::size_t uniform,
                   std::vector<int>* shape_of, std::vector<int>* expected_single) {
  std::uniform_real_distribution<double> place(-1.5, 1.5);
  Points p;
  for (std::size_t i = 0; i < uniform; ++i) {
    p.emplace_back(place(rng), place(rng), place(rng));
    shape_of->push_back(-1);
    expected_single->push_back(-1);
  }
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    for (int k = 0; k < 20; ++k) {
      const SignedDistanceResult r = point_to(shapes[s], Eigen::Vector3d(place(rng), place(rng), place(rng)));
      if (!(r.distance > 1e-3)) continue;  // outside, so the witness's normal is the surface's
      const Eigen::Vector3d outward = -r.n_AB_W;
      const double delta = k % 2 == 0 ? -1e-6 : 1e-6;
      p.push_back(r.p_WB + (padding + delta) * outward);
      shape_of->push_back(static_cast<int>(s));
      expected_single->push_back(delta < 0.0 ? 1 : 0);
    }
  }
  return p;
}

void expect_matches_brute_force(const std::vector<Shape>& shapes, double padding, std::uint64_t seed) {
  SCOPED_TRACE("padding " + std::to_string(padding) + ", " + std::to_string(shapes.size()) + " shapes");
  std::mt19937_64 rng(seed);
  std::vector<int> shape_of;
  std::vector<int> expected_single;
  const Points points = test_points(rng, shapes, padding, 4000, &shape_of, &expected_single);
  SelfFilter filter;
  filter.set_shapes(shapes, padding);
  std::vector<std::uint8_t> near(points.size());
  const std::size_t count = filter.mask(points.data(), points.size(), near.data());
  std::size_t expected_count = 0;
  int single_checked = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool expected = brute_force_near(shapes, padding, points[i]);
    expected_count += expected ? 1 : 0;
    ASSERT_EQ(near[i] == 1, expected) << "point " << i << " " << points[i].transpose();
    ASSERT_EQ(filter.is_near(points[i]), expected);
    if (shape_of[i] >= 0) {
      const std::vector<Shape> alone = {shapes[static_cast<std::size_t>(shape_of[i])]};
      EXPECT_EQ(brute_force_near(alone, padding, points[i]), expected_single[i] == 1) << "point " << i;
      if (expected_single[i] == 1) {
        EXPECT_TRUE(near[i]) << "point " << i;
        ++single_checked;
      }
    }
  }
  EXPECT_EQ(count, expected_count);
  EXPECT_GT(single_checked, static_cast<int>(shapes.size()) * 3);

  // remove_near keeps exactly the others, in order.
  Points kept = points;
  EXPECT_EQ(filter.remove_near(&kept), expected_count);
  Points expected_kept;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!near[i]) expected_kept.push_back(points[i]);
  }
  EXPECT_EQ(kept, expected_kept);
}

TEST(SelfFilter, MatchesBruteForce) {
  std::mt19937_64 rng(5);
  for (double padding : {0.0, 0.02, 0.1, 0.5}) {
    expect_matches_brute_force(random_shapes(rng, 60), padding, 11);
  }
}

TEST(SelfFilter, MatchesBruteForceWithHalfspacesAndManyShapes) {
  std::mt19937_64 rng(6);
  // 150 shapes: three 64-bit words a cell.
  expect_matches_brute_force(random_shapes(rng, 150, 2), 0.05, 12);
  // Only half-spaces: no grid.
  expect_matches_brute_force(random_shapes(rng, 0, 3), 0.05, 13);
}

TEST(SelfFilter, DegenerateSets) {
  // Empty: nothing is near.
  SelfFilter filter;
  EXPECT_FALSE(filter.is_near({0, 0, 0}));
  filter.set_shapes(nullptr, 0, 0.1);
  EXPECT_FALSE(filter.is_near({0, 0, 0}));
  // A point sphere with zero padding: only that point.
  filter.set_shapes({Sphere({0.25, -0.5, 1.0}, 0.0)}, 0.0);
  EXPECT_LE(static_cast<std::size_t>(filter.grid_dimensions().prod()), SelfFilter::kMaxCells);
  EXPECT_TRUE(filter.is_near({0.25, -0.5, 1.0}));
  EXPECT_FALSE(filter.is_near({0.25, -0.5, 1.0 + 1e-9}));
  // Shapes in one plane: a flat union box.
  const std::vector<Shape> flat = {Capsule({-1, 0, 0}, {1, 0, 0}, 0.0), Capsule({0, -1, 0}, {0, 1, 0}, 0.0)};
  filter.set_shapes(flat, 0.0);
  EXPECT_TRUE(filter.is_near({0.5, 0, 0}));
  EXPECT_TRUE(filter.is_near({0, -0.7, 0}));
  EXPECT_FALSE(filter.is_near({0.5, 0.5, 0}));
  EXPECT_FALSE(filter.is_near({0.5, 0, 1e-6}));
  // Non-finite points are never near.
  filter.set_shapes({Sphere({0, 0, 0}, 1.0), Halfspace({0, 0, 1}, 0.0)}, 0.1);
  EXPECT_FALSE(filter.is_near({kNaN, 0, 0}));
  EXPECT_FALSE(filter.is_near({0, 0, std::numeric_limits<double>::infinity()}));
  // Even one deep inside the half-space.
  EXPECT_FALSE(filter.is_near({0, 0, -std::numeric_limits<double>::infinity()}));
  EXPECT_TRUE(filter.is_near({5, 5, 0.05}));  // the half-space, far from the sphere
}

TEST(SelfFilter, OneShotForm) {
  Points points = {{0, 0, 0}, {0, 0, 1.05}, {0, 0, 1.2}, {3, 0, 0}};
  EXPECT_EQ(filter_points_near_shapes({Sphere({0, 0, 0}, 1.0)}, 0.1, &points), 2u);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0], Eigen::Vector3d(0, 0, 1.2));
  EXPECT_EQ(points[1], Eigen::Vector3d(3, 0, 0));
}

TEST(SelfFilter, PerFramePathAllocatesNothingAfterReserve) {
  std::mt19937_64 rng(8);
  const std::vector<Shape> a = random_shapes(rng, 60, 1);
  const std::vector<Shape> b = random_shapes(rng, 40);
  Points points(2000);
  std::uniform_real_distribution<double> place(-1.5, 1.5);
  for (auto& p : points) p = {place(rng), place(rng), place(rng)};
  std::vector<std::uint8_t> near(points.size());
  SelfFilter filter;
  filter.reserve(61);
  testing::g_allocations = 0;
  testing::g_counting = true;
  filter.set_shapes(a, 0.05);
  std::size_t n = filter.mask(points.data(), points.size(), near.data());
  filter.set_shapes(b, 0.02);
  n += filter.remove_near(&points);
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_GT(n, 0u);
}

TEST(SelfFilter, BadInputNamesTheField) {
  SelfFilter filter;
  const std::vector<Shape> one = {Sphere({0, 0, 0}, 1.0)};
  for (double padding : {-0.01, kNaN, std::numeric_limits<double>::infinity(), 2e4}) {
    expect_throw_naming<std::invalid_argument>([&] { filter.set_shapes(one, padding); }, {"SelfFilter", "padding"});
  }
  Sphere broken({0, 0, 0}, 1.0);
  broken.radius = -1.0;
  const std::vector<Shape> shapes = {Sphere({0, 0, 0}, 1.0), Sphere({1, 0, 0}, 1.0), broken};
  expect_throw_naming<std::invalid_argument>([&] { filter.set_shapes(shapes, 0.1); }, {"shape 2", "radius"});
  // A refused set leaves the filter empty.
  EXPECT_EQ(filter.shape_count(), 0u);
  EXPECT_FALSE(filter.is_near({0, 0, 0}));
}

}  // namespace
}  // namespace clearance
