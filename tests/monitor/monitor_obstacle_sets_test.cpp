// Obstacle sets in the monitor (point clouds and shape sets, attached by
// pointer) against the monitor oracle (support/monitor_oracle.h: its own
// kinematics and pair list, every element against every obstacle with the
// kernels): a cloud's points enter the oracle as spheres of the cloud's
// radius, a shape set's shapes as they are, next to the primitive obstacles.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/monitor.h"
#include "clearance/monitor/shape_set.h"
#include "clearance/perception/point_cloud.h"
#include "clearance/perception/self_filter.h"
#include "clearance/robot/urdf_loader.h"
#include "support/allocation_counter.h"
#include "support/expect_throw_naming.h"
#include "support/monitor_oracle.h"
#include "support/monitor_scenes.h"
#include "support/robot_configurations.h"

namespace clearance {
namespace {

constexpr double kTolerance = 1e-12;

RobotModel robot() { return load_urdf(std::string(CLEARANCE_PROJECT_DIR) + "/robots/mobile_manipulator.urdf"); }

/// Points uniform in a box around the robot, some inside its links.
std::vector<Eigen::Vector3d> room_points(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> x(-1.6, 1.6);
  std::uniform_real_distribution<double> z(0.0, 1.9);
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(n));
  for (auto& v : p) v = {x(rng), x(rng), z(rng)};
  return p;
}

/// Axis-aligned cubes (an OctoMap's voxels) and a floor half-space.
std::vector<Shape> voxel_scene(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> x(-1.5, 1.5);
  std::uniform_real_distribution<double> z(0.1, 1.8);
  std::uniform_int_distribution<int> level(0, 2);
  std::vector<Shape> out;
  for (int i = 0; i < n; ++i) {
    const double half = 0.025 * (1 << level(rng));
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(x(rng), x(rng), z(rng));
    out.push_back(Box(X, Eigen::Vector3d::Constant(half)));
  }
  out.push_back(Halfspace(Eigen::Vector3d::UnitZ(), -0.02));
  return out;
}

struct Scene {
  std::vector<Shape> primitives;
  std::vector<Eigen::Vector3d> points;
  double radius = 0.01;
  std::vector<Shape> set_shapes;
  /// Every obstacle the oracle sees: primitives, then the points, then the set's shapes.
  std::vector<Shape> all() const {
    std::vector<Shape> out = primitives;
    for (const auto& p : points) out.push_back(Sphere(p, radius));
    out.insert(out.end(), set_shapes.begin(), set_shapes.end());
    return out;
  }
};

/// The distance the monitor's pair should have, recomputed from its bodies.
double recomputed(const Monitor& m, const MonitorPair& pair) {
  const Shape& a = m.element_shape(pair.a.link, pair.a.element);
  switch (pair.b.kind) {
    case BodyKind::kLink:
      return signed_distance(a, m.element_shape(pair.b.link, pair.b.element)).distance;
    case BodyKind::kObstacle:
      return signed_distance(a, m.obstacle(pair.b.obstacle)).distance;
    case BodyKind::kSetElement:
      if (const PointCloud* cloud = m.point_cloud(pair.b.obstacle_set)) {
        return signed_distance(a, Sphere(cloud->point(pair.b.set_element), cloud->radius())).distance;
      }
      return signed_distance(a, m.shape_set(pair.b.obstacle_set)->shape(pair.b.set_element)).distance;
    case BodyKind::kNone:
      break;
  }
  return std::nan("");
}

TEST(MonitorObstacleSets, EveryQueryMatchesTheOracle) {
  Monitor m(robot());
  const std::vector<int> arms = testing::arms_by_prefix(m.model(), testing::mobile_manipulator_arm_prefixes());
  std::mt19937_64 rng(12);
  Scene scene;
  for (int i = 0; i < 5; ++i) scene.primitives.push_back(testing::random_obstacle(rng, Eigen::Vector3d(0, 0, 0.8), 1.5));
  scene.points = room_points(rng, 3000);
  scene.set_shapes = voxel_scene(rng, 60);
  for (const Shape& s : scene.primitives) m.add_obstacle(s);
  PointCloud cloud;
  cloud.build(scene.points, scene.radius);
  ShapeSet voxels;
  voxels.build(scene.set_shapes);
  const int camera = m.add_obstacle_set("camera");
  const int map = m.add_obstacle_set("map");
  ASSERT_TRUE(m.attach_point_cloud(camera, &cloud));
  ASSERT_TRUE(m.attach_shape_set(map, &voxels));
  const std::vector<Shape> all = scene.all();

  std::vector<MonitorPair> per_link;
  std::vector<MonitorPair> near;
  DistanceMatrices matrices;
  int set_winners = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Eigen::VectorXd q = testing::random_q(m.model(), rng);
    const BasePose base{0.2 * (trial % 3) - 0.2, 0.1 * (trial % 2), 0.3 * trial};
    m.update_checked(q, base);
    const auto distances =
        testing::oracle_distances(m.model(), arms, q, testing::oracle_base_pose(base.x, base.y, base.yaw), all);
    const auto expected = testing::oracle_minimums(distances);
    const ClassMinimums got = m.closest_by_class();
    for (int c = 0; c < kNumPairClasses; ++c) {
      const MonitorPair& pair = got[static_cast<std::size_t>(c)];
      EXPECT_NEAR(pair.distance(), expected[static_cast<std::size_t>(c)], kTolerance)
          << "trial " << trial << " class " << pair_class_name(static_cast<PairClass>(c));
      if (pair.found()) {
        EXPECT_NEAR(recomputed(m, pair), pair.distance(), kTolerance) << m.body_name(pair.b);
      }
      set_winners += pair.b.kind == BodyKind::kSetElement;
    }
    double overall = expected[0];
    for (double d : expected) overall = std::min(overall, d);
    EXPECT_NEAR(m.closest().distance(), overall, kTolerance) << "trial " << trial;

    m.closest_per_link(per_link);
    const std::vector<double> link_expected = testing::oracle_per_link_minimums(m.model(), distances);
    for (int l = 0; l < m.model().num_links(); ++l) {
      const double e = link_expected[static_cast<std::size_t>(l)];
      const MonitorPair& pair = per_link[static_cast<std::size_t>(l)];
      if (std::isinf(e)) {
        EXPECT_FALSE(pair.found()) << "link " << l;
      } else {
        EXPECT_NEAR(pair.distance(), e, kTolerance) << "trial " << trial << " link " << l;
      }
    }

    constexpr double kRange = 0.05;
    std::size_t within_expected = 0;
    for (const auto& d : distances) within_expected += d.distance <= kRange;
    EXPECT_EQ(m.pairs_within(kRange, near), within_expected) << "trial " << trial;
    for (const MonitorPair& pair : near) EXPECT_NEAR(recomputed(m, pair), pair.distance(), kTolerance);

    // Matrices: the cloud's and the set's columns are their nearest element.
    m.distance_matrices(matrices);
    ASSERT_EQ(matrices.link_obstacle.cols(), static_cast<Eigen::Index>(scene.primitives.size()) + 2);
    const std::size_t first_point = scene.primitives.size();
    const std::size_t first_shape = first_point + scene.points.size();
    for (int l = 0; l < m.model().num_links(); ++l) {
      double to_cloud = std::numeric_limits<double>::infinity();
      double to_map = std::numeric_limits<double>::infinity();
      for (const auto& d : distances) {
        if (d.link_a != l || d.link_b >= 0 || d.obstacle < static_cast<int>(first_point)) continue;
        double& column = static_cast<std::size_t>(d.obstacle) < first_shape ? to_cloud : to_map;
        column = std::min(column, d.distance);
      }
      const Eigen::Index p = static_cast<Eigen::Index>(scene.primitives.size());
      if (std::isinf(to_cloud)) {
        EXPECT_TRUE(std::isinf(matrices.link_obstacle(l, p)));
      } else {
        EXPECT_NEAR(matrices.link_obstacle(l, p), to_cloud, kTolerance) << "link " << l;
        EXPECT_NEAR(matrices.link_obstacle(l, p + 1), to_map, kTolerance) << "link " << l;
      }
    }
  }
  // The scene is dense enough that the sets, not only the primitives, win.
  EXPECT_GT(set_winners, 0);
}

TEST(MonitorObstacleSets, BodiesNameTheSetAndTheElement) {
  Monitor m(robot());
  const std::vector<Eigen::Vector3d> points = {{5.0, 5.0, 5.0}, {0.0, 0.0, 3.0}, {9.0, 0.0, 0.0}};
  PointCloud cloud;
  cloud.build(points, 0.0);
  const int set = m.add_obstacle_set("head_camera");
  m.attach_point_cloud(set, &cloud);
  // Nothing else is near: the point above the robot is the arms' and the
  // base's nearest obstacle.
  const MonitorPair arm = m.closest(PairClass::kArmObstacle);
  ASSERT_EQ(arm.b.kind, BodyKind::kSetElement);
  EXPECT_EQ(arm.b.obstacle_set, set);
  EXPECT_EQ(arm.b.set_element, 1u);
  EXPECT_EQ(m.body_name(arm.b), "point 1 of obstacle set 'head_camera'");
  EXPECT_TRUE(arm.result.p_WB.isApprox(points[1], 1e-15));

  ShapeSet shapes;
  shapes.build({Sphere(Eigen::Vector3d(9, 9, 9), 0.1), Sphere(Eigen::Vector3d(0, 0, 2.9), 0.1)});
  m.attach_shape_set(set, &shapes);
  const MonitorPair again = m.closest(PairClass::kArmObstacle);
  EXPECT_EQ(again.b.set_element, 1u);
  EXPECT_EQ(m.body_name(again.b), "shape 1 of obstacle set 'head_camera'");
  // The centre moved 0.1 m (the distance to it changes by at most that) and
  // gained a 0.1 m radius.
  EXPECT_GE(again.distance(), arm.distance() - 0.2 - 1e-12);
  EXPECT_LE(again.distance(), arm.distance() - 0.1 + 1e-12);
  EXPECT_NEAR(again.distance(), recomputed(m, again), kTolerance);

  m.attach_point_cloud(set, nullptr);
  EXPECT_FALSE(m.closest(PairClass::kArmObstacle).found());
  EXPECT_EQ(m.point_cloud(set), nullptr);
  EXPECT_EQ(m.shape_set(set), nullptr);
}

TEST(MonitorObstacleSets, SetupErrorsAndEmptySets) {
  Monitor m(robot());
  testing::expect_throw_naming<std::invalid_argument>([&] { m.add_obstacle_set(""); }, {"name", "empty"});
  m.add_obstacle_set("a");
  testing::expect_throw_naming<std::invalid_argument>([&] { m.add_obstacle_set("a"); }, {"'a'", "already"});
  testing::expect_throw_naming<std::invalid_argument>([&] { m.obstacle_set_name(1); }, {"obstacle set 1"});
  PointCloud empty;
  EXPECT_FALSE(m.attach_point_cloud(1, &empty));
  EXPECT_FALSE(m.attach_point_cloud(-1, &empty));
  EXPECT_TRUE(m.attach_point_cloud(0, &empty));
  EXPECT_FALSE(m.closest(PairClass::kArmObstacle).found());
  EXPECT_FALSE(m.closest(PairClass::kBaseObstacle).found());
  ShapeSet none;
  none.build({});
  EXPECT_TRUE(m.attach_shape_set(0, &none));
  EXPECT_FALSE(m.closest(PairClass::kArmObstacle).found());
  std::vector<MonitorPair> near;
  m.pairs_within(10.0, near);
  EXPECT_FALSE(near.empty());
  for (const MonitorPair& p : near) EXPECT_NE(p.b.kind, BodyKind::kSetElement);
}

TEST(MonitorObstacleSets, QueriesWithAttachedSetsAllocateNothing) {
  Monitor m(robot());
  std::mt19937_64 rng(3);
  const std::vector<Eigen::Vector3d> points = room_points(rng, 20000);
  PointCloud clouds[2];
  for (PointCloud& c : clouds) c.reserve(points.size());
  ShapeSet voxels;
  voxels.build(voxel_scene(rng, 200));
  const int camera = m.add_obstacle_set("camera");
  const int map = m.add_obstacle_set("map");
  m.attach_shape_set(map, &voxels);
  std::vector<Eigen::VectorXd> configurations;
  for (int i = 0; i < 20; ++i) configurations.push_back(testing::random_q(m.model(), rng));
  std::vector<MonitorPair> per_link;
  std::vector<MonitorPair> near;
  near.reserve(1 << 16);
  DistanceMatrices matrices;
  clouds[0].build(points, 0.01);
  m.attach_point_cloud(camera, &clouds[0]);
  m.closest_per_link(per_link);
  m.distance_matrices(matrices);
  double sink = 0.0;
  testing::g_allocations = 0;
  testing::g_counting = true;
  for (std::size_t i = 0; i < configurations.size(); ++i) {
    // A new frame every few cycles, rebuilt into the other reserved cloud.
    if (i % 5 == 4) {
      PointCloud& next = clouds[(i / 5 + 1) % 2];
      next.build(points.data()->data(), points.size() - i, 0.01);
      m.attach_point_cloud(camera, &next);
    }
    sink += static_cast<double>(m.update(configurations[i], BasePose{0.01 * static_cast<double>(i), 0.0, 0.1}));
    sink += m.closest().distance();
    for (const MonitorPair& p : m.closest_by_class()) sink += p.found();
    m.closest_per_link(per_link);
    sink += static_cast<double>(m.pairs_within(0.02, near, Monitor::OutCapacity::kFixed));
    m.distance_matrices(matrices);
  }
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// Self-filtering against a brute-force loop over the element shapes: a
// point is removed iff some element comes within the padding of it.
TEST(MonitorObstacleSets, FilterRobotPointsIsTheBruteForce) {
  Monitor m(robot());
  std::mt19937_64 rng(21);
  m.update_checked(testing::random_q(m.model(), rng), BasePose{0.3, -0.2, 0.5});
  std::vector<Eigen::Vector3d> points = room_points(rng, 5000);
  points.push_back(Eigen::Vector3d::Constant(std::nan("")));
  constexpr double kPadding = 0.03;
  std::vector<Eigen::Vector3d> expected;
  for (const Eigen::Vector3d& p : points) {
    bool near = false;
    if (p.allFinite()) {
      for (const Shape& s : m.element_shapes()) near = near || signed_distance(Sphere(p, 0.0), s).distance <= kPadding;
    }
    if (!near) expected.push_back(p);
  }
  ASSERT_LT(expected.size(), points.size());  // the robot does stand among the points
  SelfFilter filter;
  filter.reserve(m.element_shapes().size());
  std::vector<Eigen::Vector3d> kept = points;
  testing::g_allocations = 0;
  testing::g_counting = true;
  const std::size_t removed = m.filter_robot_points(filter, &kept, kPadding);
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_EQ(removed, points.size() - expected.size());
  ASSERT_EQ(kept.size(), expected.size());
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) EXPECT_EQ(kept[i], expected[i]) << i;
  EXPECT_FALSE(kept.back().allFinite());  // the NaN point is kept (the cloud drops it)
  testing::expect_throw_naming<std::invalid_argument>([&] { m.filter_robot_points(filter, &kept, -1.0); },
                                                      {"padding"});
}

}  // namespace
}  // namespace clearance
