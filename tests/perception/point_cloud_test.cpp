// PointCloud against a brute-force loop over every point with our kernels
// (signed_distance(shape, Sphere{p, r})), written here independently of the
// tree: the least distance to 1e-12 m, the returned point's own distance equal
// to it (the index may differ on ties only), the same witnesses as the kernel
// gives for that point, and exactly the brute-force set for for_each_within.
#include "clearance/perception/point_cloud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "support/allocation_counter.h"
#include "support/expect_throw_naming.h"

namespace clearance {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The brief's exactness requirement (m); scenes here are at most ~100 m.
constexpr double kTolerance = 1e-12;

using Points = std::vector<Eigen::Vector3d>;

struct NamedCloud {
  std::string name;
  Points points;
  double radius;
};

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Points uniform_points(std::mt19937_64& rng, std::size_t n, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  Points p(n);
  for (auto& x : p) x = {u(rng), u(rng), u(rng)};
  return p;
}

Points clustered_points(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::normal_distribution<double> g(0.0, 0.05);
  Points centres(12);
  for (auto& c : centres) c = {u(rng), u(rng), u(rng)};
  Points p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = centres[i % centres.size()] + Eigen::Vector3d(g(rng), g(rng), g(rng));
  return p;
}

/// A floor scan: points exactly on z = 0 on a regular-ish grid with jitter in
/// x and y (many ties in z).
Points floor_points(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  Points p(n);
  for (auto& x : p) x = {u(rng), u(rng), 0.0};
  return p;
}

/// Every point four times (exact ties).
Points duplicated_points(std::mt19937_64& rng, std::size_t n) {
  const Points base = uniform_points(rng, n / 4, 1.5);
  Points p;
  for (int copy = 0; copy < 4; ++copy) p.insert(p.end(), base.begin(), base.end());
  return p;
}

std::vector<NamedCloud> named_clouds() {
  std::mt19937_64 rng(20261217);
  std::vector<NamedCloud> clouds;
  clouds.push_back({"uniform r=0", uniform_points(rng, 3000, 2.0), 0.0});
  clouds.push_back({"uniform r=0.03", uniform_points(rng, 3000, 2.0), 0.03});
  clouds.push_back({"clustered r=0.01", clustered_points(rng, 4000), 0.01});
  clouds.push_back({"floor r=0", floor_points(rng, 4000), 0.0});
  clouds.push_back({"floor r=0.02", floor_points(rng, 2500), 0.02});
  clouds.push_back({"duplicated r=0.05", duplicated_points(rng, 2000), 0.05});
  clouds.push_back({"tiny n=5 r=0.1", uniform_points(rng, 5, 1.0), 0.1});
  clouds.push_back({"single point r=0", uniform_points(rng, 1, 1.0), 0.0});
  return clouds;
}

/// Query shapes of every type, near the cloud (penetrating and nearby) and
/// far from it. `spread` places their centres.
std::vector<Shape> query_shapes(std::mt19937_64& rng, double spread, int per_type) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::uniform_real_distribution<double> size(0.0, 0.4);
  std::vector<Shape> shapes;
  for (int i = 0; i < per_type; ++i) {
    const Eigen::Vector3d c(u(rng), u(rng), u(rng));
    shapes.emplace_back(Sphere(c, size(rng)));
    const Eigen::Vector3d half_axis = random_rotation(rng).col(0) * size(rng);
    shapes.emplace_back(Capsule(c - half_axis, c + half_axis, 0.5 * size(rng)));
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = random_rotation(rng);
    X.translation() = c;
    shapes.emplace_back(Box(X, Eigen::Vector3d(size(rng), size(rng), size(rng))));
    shapes.emplace_back(Halfspace(random_rotation(rng).col(2), u(rng)));
  }
  // Degenerate sizes: a point sphere, a zero-length capsule, a flat box.
  shapes.emplace_back(Sphere(Eigen::Vector3d(u(rng), u(rng), u(rng)), 0.0));
  const Eigen::Vector3d c(u(rng), u(rng), u(rng));
  shapes.emplace_back(Capsule(c, c, 0.1));
  shapes.emplace_back(Box(Eigen::Isometry3d(Eigen::Translation3d(c)), Eigen::Vector3d(0.3, 0.2, 0.0)));
  return shapes;
}

SignedDistanceResult brute_distance(const Shape& shape, const Eigen::Vector3d& p, double r) {
  return signed_distance(shape, Shape(Sphere(p, r)));
}

struct BruteClosest {
  bool found = false;
  std::size_t index = 0;
  double distance = kInf;
};

/// The brute-force oracle: every finite in-range input point, in input order.
BruteClosest brute_closest(const Points& points, double r, const Shape& shape, double bound) {
  BruteClosest best;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite() || points[i].cwiseAbs().maxCoeff() > kMaxCoordinate) continue;
    const double d = brute_distance(shape, points[i], r).distance;
    if (d < best.distance) best = {true, i, d};
  }
  if (!(best.distance < bound)) best.found = false;
  return best;
}

std::vector<std::size_t> brute_within(const Points& points, double r, const Shape& shape, double max_distance) {
  std::vector<std::size_t> within;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite() || points[i].cwiseAbs().maxCoeff() > kMaxCoordinate) continue;
    if (brute_distance(shape, points[i], r).distance <= max_distance) within.push_back(i);
  }
  return within;
}

void expect_same_closest(const PointCloud& cloud, const Points& points, const Shape& shape, double bound) {
  const BruteClosest expected = brute_closest(points, cloud.radius(), shape, bound);
  PointHit hit;
  const bool found = cloud.closest(shape, bound, &hit);
  ASSERT_EQ(found, expected.found) << shape_name(shape) << " bound " << bound << " brute " << expected.distance;
  if (!found) return;
  EXPECT_NEAR(hit.result.distance, expected.distance, kTolerance) << shape_name(shape);
  ASSERT_LT(hit.index, points.size());
  // A different index only on a tie: the returned point is as close.
  const SignedDistanceResult own = brute_distance(shape, points[hit.index], cloud.radius());
  EXPECT_NEAR(own.distance, expected.distance, kTolerance) << shape_name(shape) << " index " << hit.index;
  // The kernel's own answer for that point, witnesses included.
  EXPECT_NEAR(hit.result.distance, own.distance, kTolerance);
  EXPECT_LE((hit.result.p_WA - own.p_WA).norm(), kTolerance);
  EXPECT_LE((hit.result.p_WB - own.p_WB).norm(), kTolerance);
  EXPECT_LE((hit.result.n_AB_W - own.n_AB_W).norm(), kTolerance);
}

TEST(PointCloud, ClosestMatchesBruteForce) {
  std::mt19937_64 rng(7);
  for (const NamedCloud& c : named_clouds()) {
    SCOPED_TRACE("cloud " + c.name);
    PointCloud cloud;
    cloud.build(c.points, c.radius);
    ASSERT_EQ(cloud.size(), c.points.size());
    // Inside the cloud (penetrating, negative distances), near it, far away.
    for (double spread : {1.0, 3.0, 40.0}) {
      for (const Shape& shape : query_shapes(rng, spread, 12)) expect_same_closest(cloud, c.points, shape, kInf);
    }
  }
}

TEST(PointCloud, BoundPrunes) {
  std::mt19937_64 rng(8);
  for (const NamedCloud& c : named_clouds()) {
    SCOPED_TRACE("cloud " + c.name);
    PointCloud cloud;
    cloud.build(c.points, c.radius);
    for (const Shape& shape : query_shapes(rng, 2.5, 6)) {
      const double least = brute_closest(c.points, c.radius, shape, kInf).distance;
      PointHit hit;
      hit.index = 12345;
      // A bound at or below the least distance excludes everything and leaves
      // the hit untouched.
      EXPECT_FALSE(cloud.closest(shape, least - 0.1, &hit)) << shape_name(shape);
      EXPECT_FALSE(cloud.closest(shape, least - 1e-9, &hit)) << shape_name(shape);
      EXPECT_FALSE(cloud.closest(shape, -kInf, &hit)) << shape_name(shape);
      EXPECT_FALSE(cloud.closest(shape, kNaN, &hit)) << shape_name(shape);
      EXPECT_EQ(hit.index, 12345u);
      // A bound just above it finds the same answer as an unbounded query.
      expect_same_closest(cloud, c.points, shape, least + 1e-9);
      expect_same_closest(cloud, c.points, shape, least + 0.05);
    }
  }
}

TEST(PointCloud, ForEachWithinMatchesBruteForce) {
  std::mt19937_64 rng(9);
  for (const NamedCloud& c : named_clouds()) {
    SCOPED_TRACE("cloud " + c.name);
    PointCloud cloud;
    cloud.build(c.points, c.radius);
    for (const Shape& shape : query_shapes(rng, 2.0, 5)) {
      const double least = brute_closest(c.points, c.radius, shape, kInf).distance;
      for (double max_distance : {least - 0.01, least, least + 0.02, least + 0.3, -0.05, 0.0}) {
        const std::vector<std::size_t> expected = brute_within(c.points, c.radius, shape, max_distance);
        std::vector<std::size_t> got;
        cloud.for_each_within(shape, max_distance, [&](const PointHit& hit) {
          got.push_back(hit.index);
          EXPECT_LE(hit.result.distance, max_distance);
          EXPECT_EQ(hit.result.distance, brute_distance(shape, c.points[hit.index], c.radius).distance);
        });
        std::sort(got.begin(), got.end());
        EXPECT_EQ(got, expected) << shape_name(shape) << " max_distance " << max_distance;
      }
    }
  }
}

TEST(PointCloud, NonFiniteAndOutOfRangePointsAreDroppedAndCounted) {
  std::mt19937_64 rng(10);
  Points points = uniform_points(rng, 500, 1.0);
  points[3].x() = kNaN;
  points[10].y() = kInf;
  points[11].z() = -kInf;
  points[200] = Eigen::Vector3d(0.0, 2e5, 0.0);  // beyond kMaxCoordinate
  points[499] = Eigen::Vector3d::Constant(kNaN);
  PointCloud cloud;
  cloud.build(points, 0.01);
  EXPECT_EQ(cloud.dropped_points(), 5u);
  EXPECT_EQ(cloud.size(), 495u);
  EXPECT_EQ(cloud.input_size(), 500u);
  for (std::size_t i : {3, 10, 11, 200, 499}) EXPECT_TRUE(cloud.point(i).array().isNaN().all()) << i;
  for (std::size_t i : {0, 4, 12, 498}) EXPECT_EQ(cloud.point(i), points[i]) << i;
  // Indices keep counting the dropped points.
  std::mt19937_64 shapes_rng(11);
  for (const Shape& shape : query_shapes(shapes_rng, 1.5, 5)) expect_same_closest(cloud, points, shape, kInf);
  // Nothing but dropped points: a valid, empty cloud.
  cloud.build(Points(7, Eigen::Vector3d::Constant(kNaN)), 0.0);
  EXPECT_EQ(cloud.size(), 0u);
  EXPECT_EQ(cloud.dropped_points(), 7u);
}

TEST(PointCloud, EmptyCloudIsNoObstacle) {
  PointCloud cloud;
  PointHit hit;
  EXPECT_FALSE(cloud.closest(Shape(Sphere(Eigen::Vector3d::Zero(), 1.0)), kInf, &hit));
  cloud.build(nullptr, 0, 0.1);
  EXPECT_EQ(cloud.size(), 0u);
  EXPECT_FALSE(cloud.closest(Shape(Halfspace(Eigen::Vector3d::UnitZ(), 0.0)), kInf, &hit));
  int calls = 0;
  cloud.for_each_within(Shape(Sphere(Eigen::Vector3d::Zero(), 1.0)), kInf, [&](const PointHit&) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_FALSE(cloud.bounds().lower.x() <= cloud.bounds().upper.x());
}

TEST(PointCloud, SensorFrameEqualsTransformedWorldInput) {
  std::mt19937_64 rng(12);
  const Points p_S = clustered_points(rng, 3000);
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.linear() = random_rotation(rng);
  X_WS.translation() = Eigen::Vector3d(1.5, -0.7, 0.9);
  Points p_W;
  for (const auto& p : p_S) p_W.push_back(X_WS * p);
  PointCloud from_sensor;
  from_sensor.build(p_S, X_WS, 0.02);
  PointCloud from_world;
  from_world.build(p_W, 0.02);
  ASSERT_EQ(from_sensor.size(), from_world.size());
  for (std::size_t i = 0; i < p_S.size(); ++i) EXPECT_LE((from_sensor.point(i) - p_W[i]).norm(), 1e-14);
  for (const Shape& shape : query_shapes(rng, 3.0, 10)) {
    PointHit a;
    PointHit b;
    ASSERT_TRUE(from_sensor.closest(shape, kInf, &a));
    ASSERT_TRUE(from_world.closest(shape, kInf, &b));
    EXPECT_NEAR(a.result.distance, b.result.distance, kTolerance) << shape_name(shape);
    expect_same_closest(from_sensor, p_W, shape, kInf);
  }
}

TEST(PointCloud, InputFormsAgree) {
  std::mt19937_64 rng(13);
  const Points points = uniform_points(rng, 1000, 2.0);
  PointCloud::PointMatrix matrix(points.size(), 3);
  for (std::size_t i = 0; i < points.size(); ++i) matrix.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  PointCloud from_vector;
  from_vector.build(points, X_WS, 0.01);
  PointCloud from_pointer;
  from_pointer.build(matrix.data(), points.size(), X_WS, 0.01);
  PointCloud from_matrix;
  from_matrix.build(matrix, X_WS, 0.01);
  PointCloud from_matrix_world;
  from_matrix_world.build(matrix, 0.01);
  PointCloud from_pointer_world;
  from_pointer_world.build(matrix.data(), points.size(), 0.01);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(from_vector.point(i), from_pointer.point(i));
    EXPECT_EQ(from_vector.point(i), from_matrix.point(i));
    EXPECT_EQ(from_matrix_world.point(i), points[i]);
    EXPECT_EQ(from_pointer_world.point(i), points[i]);
  }
}

TEST(PointCloud, BoundsHoldEverySphere) {
  std::mt19937_64 rng(14);
  const Points points = clustered_points(rng, 2000);
  PointCloud cloud;
  cloud.build(points, 0.05);
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(kInf);
  Eigen::Vector3d upper = Eigen::Vector3d::Constant(-kInf);
  for (const auto& p : points) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  EXPECT_EQ(cloud.bounds().lower, (lower.array() - 0.05).matrix());
  EXPECT_EQ(cloud.bounds().upper, (upper.array() + 0.05).matrix());
}

TEST(PointCloud, SetupErrorsNameTheField) {
  using testing::expect_throw_naming;
  const Points points(3, Eigen::Vector3d::Zero());
  PointCloud cloud;
  expect_throw_naming<std::invalid_argument>([&] { cloud.build(points, -0.1); }, {"radius", "-0.1"});
  expect_throw_naming<std::invalid_argument>([&] { cloud.build(points, kNaN); }, {"radius"});
  expect_throw_naming<std::invalid_argument>([&] { cloud.build(points, kInf); }, {"radius"});
  expect_throw_naming<std::invalid_argument>([&] { cloud.build(points, 2e4); }, {"radius"});
  Eigen::Isometry3d scaled = Eigen::Isometry3d::Identity();
  scaled.linear() *= 1.001;
  expect_throw_naming<std::invalid_argument>([&] { cloud.build(points, scaled, 0.0); }, {"X_WS"});
  Eigen::Isometry3d mirrored = Eigen::Isometry3d::Identity();
  mirrored.linear()(2, 2) = -1.0;
  expect_throw_naming<std::invalid_argument>([&] { cloud.build(points, mirrored, 0.0); }, {"X_WS"});
  Eigen::Isometry3d non_finite = Eigen::Isometry3d::Identity();
  non_finite.translation().x() = kNaN;
  expect_throw_naming<std::invalid_argument>([&] { cloud.build(points, non_finite, 0.0); }, {"X_WS"});
  expect_throw_naming<std::invalid_argument>([&] { cloud.build(nullptr, 60'000'000, 0.0); },
                                             {"count", "60000000"});
  expect_throw_naming<std::invalid_argument>([&] { cloud.reserve(PointCloud::kMaxPoints + 1); }, {"count"});
  // A failed build leaves the cloud empty.
  cloud.build(points, 0.0);
  EXPECT_THROW(cloud.build(points, -1.0), std::invalid_argument);
  EXPECT_EQ(cloud.size(), 0u);
}

TEST(PointCloud, RebuildWithinReserveAndQueriesAllocateNothing) {
  std::mt19937_64 rng(15);
  const Points big = uniform_points(rng, 20000, 3.0);
  const Points small = floor_points(rng, 5000);
  Points with_nan = clustered_points(rng, 20000);
  with_nan[17].x() = kNaN;
  const std::vector<Shape> shapes = query_shapes(rng, 3.0, 5);
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  PointCloud cloud;
  cloud.reserve(20000);
  double sum = 0.0;
  std::size_t within = 0;
  testing::g_allocations = 0;
  testing::g_counting = true;
  cloud.build(big, 0.01);
  cloud.build(small, X_WS, 0.0);
  cloud.build(with_nan, 0.02);
  cloud.build(big.front().data(), big.size(), 0.01);
  for (const Shape& shape : shapes) {
    PointHit hit;
    if (cloud.closest(shape, kInf, &hit)) sum += hit.result.distance;
    cloud.for_each_within(shape, 0.2, [&](const PointHit& h) {
      ++within;
      sum += h.result.distance;
    });
  }
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(within, 0u);
  // A larger input than reserved grows the buffers (and still works).
  const Points bigger = uniform_points(rng, 30000, 3.0);
  testing::g_allocations = 0;
  testing::g_counting = true;
  cloud.build(bigger, 0.01);
  testing::g_counting = false;
  EXPECT_GT(testing::g_allocations.load(), 0);
  expect_same_closest(cloud, bigger, shapes.front(), kInf);
}

TEST(PointCloud, SwapExchangesClouds) {
  std::mt19937_64 rng(16);
  const Points a_points = uniform_points(rng, 100, 1.0);
  const Points b_points = uniform_points(rng, 300, 1.0);
  PointCloud a;
  a.build(a_points, 0.1);
  PointCloud b;
  b.build(b_points, 0.0);
  swap(a, b);
  EXPECT_EQ(a.size(), 300u);
  EXPECT_EQ(b.size(), 100u);
  EXPECT_EQ(a.radius(), 0.0);
  EXPECT_EQ(b.radius(), 0.1);
  expect_same_closest(a, b_points, Shape(Sphere(Eigen::Vector3d::Zero(), 0.2)), kInf);
}

}  // namespace
}  // namespace clearance
