// The monitor against hand-derived scenes and against checking every pair.

#include "clearance/monitor/monitor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <thread>
#include <tuple>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/robot/urdf_loader.h"
#include "clearance/validation/large_robot.h"
#include "support/expect_throw_naming.h"
#include "support/monitor_answers.h"
#include "support/monitor_oracle.h"
#include "support/monitor_scenes.h"
#include "support/robot_configurations.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
using testing::expect_throw_naming;
using testing::random_obstacle;
using testing::same_answer;

constexpr double kPi = 3.14159265358979323846;
// Hand-derived distances go through a few rotations and square roots.
constexpr double kHandTol = 1e-12;
// The oracle places the shapes by its own forward kinematics: the same poses
// up to rounding in a chain of about ten transforms, metres from the origin.
constexpr double kOracleTol = 1e-10;

std::string robot_path(const std::string& file) { return std::string(CLEARANCE_PROJECT_DIR) + "/robots/" + file; }

Link make_link(const std::string& name, int parent_joint, std::vector<Shape> shapes) {
  Link link;
  link.name = name;
  link.parent_joint = parent_joint;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    CollisionElement e;
    e.name = name + "/collision_" + std::to_string(i);
    e.shape_L = shapes[i];
    link.collisions.push_back(e);
  }
  return link;
}

Joint revolute(const std::string& name, int parent, int child, const Vector3d& origin, const Vector3d& axis) {
  Joint j;
  j.name = name;
  j.type = JointType::kRevolute;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ.translation() = origin;
  j.axis_J = axis;
  j.limits = {-3.0, 3.0, 1.0};
  return j;
}

// A 1 x 1 x 0.2 m box base (centre at the root origin) carrying arm "a"
// (two capsule links, radii 5 and 4 cm) at y = +0.3 and arm "b" (one link)
// at y = -0.3. Joint a_1 and b_1 turn about z, a_2 about x at the top of
// a_link1; at q = 0 everything points up (+z).
RobotModel two_arm_model() {
  const Capsule up_05(Vector3d::Zero(), Vector3d(0, 0, 0.5), 0.05);
  std::vector<Link> links = {
      make_link("base", -1, {Box(Eigen::Isometry3d::Identity(), Vector3d(0.5, 0.5, 0.1))}),
      make_link("a_link1", 0, {up_05}),
      make_link("a_link2", 1, {Capsule(Vector3d::Zero(), Vector3d(0, 0, 0.4), 0.04)}),
      make_link("b_link1", 2, {up_05}),
  };
  std::vector<Joint> joints = {
      revolute("a_1", 0, 1, Vector3d(0, 0.3, 0.1), Vector3d::UnitZ()),
      revolute("a_2", 1, 2, Vector3d(0, 0, 0.5), Vector3d::UnitX()),
      revolute("b_1", 0, 3, Vector3d(0, -0.3, 0.1), Vector3d::UnitZ()),
  };
  return RobotModel("two_arms", links, joints);
}

// Its arms are chains of 2 and 1 movable joints: found automatically once
// the rule accepts chains that short.
MonitorOptions short_arms() {
  MonitorOptions options;
  options.min_arm_joints = 1;
  return options;
}

TEST(Monitor, GroupsAndPairsOfHandModel) {
  const Monitor m(two_arm_model(), short_arms());
  ASSERT_EQ(m.arm_names(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(m.arm_of_link(0), -1);
  EXPECT_EQ(m.arm_of_link(1), 0);
  EXPECT_EQ(m.arm_of_link(2), 0);
  EXPECT_EQ(m.arm_of_link(3), 1);
  EXPECT_EQ(m.base_links(), std::vector<int>{0});
  // Adjacent pairs (base-a_link1, a_link1-a_link2, base-b_link1) are skipped.
  const std::vector<std::pair<int, int>> expected = {{0, 2}, {1, 3}, {2, 3}};
  EXPECT_EQ(m.checked_link_pairs(), expected);
}

TEST(Monitor, HandModelDistancesAtZero) {
  Monitor m(two_arm_model(), short_arms());
  // At q = 0: a_link1 is the segment x = 0, y = 0.3, z in [0.1, 0.6];
  // a_link2 z in [0.6, 1.0]; b_link1 y = -0.3, z in [0.1, 0.6]; base top z = 0.1.
  const ObstacleHandle ball = m.add_obstacle(Sphere(Vector3d(0, 0.3, 1.2), 0.1));
  const ObstacleHandle floor = m.add_obstacle(Halfspace(Vector3d::UnitZ(), -0.15));
  const ClassMinimums c = m.closest_by_class();

  EXPECT_FALSE(c[static_cast<int>(PairClass::kSelf)].found());
  EXPECT_EQ(c[static_cast<int>(PairClass::kSelf)].distance(), std::numeric_limits<double>::infinity());

  // Parallel cores 0.6 apart, radii 0.05 + 0.05.
  const MonitorPair& arm_arm = c[static_cast<int>(PairClass::kArmArm)];
  EXPECT_NEAR(arm_arm.distance(), 0.5, kHandTol);
  EXPECT_EQ(arm_arm.a.link, 1);
  EXPECT_EQ(arm_arm.b.link, 3);

  // a_link2's lower end (z = 0.6, radius 0.04) above the base top (z = 0.1).
  const MonitorPair& arm_base = c[static_cast<int>(PairClass::kArmBase)];
  EXPECT_NEAR(arm_base.distance(), 0.46, kHandTol);
  EXPECT_EQ(arm_base.a.link, 2);
  EXPECT_EQ(arm_base.b.link, 0);
  EXPECT_TRUE(arm_base.result.p_WA.isApprox(Vector3d(0, 0.3, 0.56), kHandTol));
  EXPECT_TRUE(arm_base.result.n_AB_W.isApprox(Vector3d(0, 0, -1), kHandTol));

  // Ball centre 0.2 above a_link2's top end: 0.2 - 0.04 - 0.1.
  const MonitorPair& arm_obstacle = c[static_cast<int>(PairClass::kArmObstacle)];
  EXPECT_NEAR(arm_obstacle.distance(), 0.06, kHandTol);
  EXPECT_EQ(arm_obstacle.a.link, 2);
  EXPECT_EQ(arm_obstacle.b.kind, BodyKind::kObstacle);
  EXPECT_EQ(arm_obstacle.b.obstacle, ball);
  EXPECT_TRUE(arm_obstacle.result.p_WB.isApprox(Vector3d(0, 0.3, 1.1), kHandTol));

  // Base bottom z = -0.1 above the floor plane z = -0.15.
  const MonitorPair& base_obstacle = c[static_cast<int>(PairClass::kBaseObstacle)];
  EXPECT_NEAR(base_obstacle.distance(), 0.05, kHandTol);
  EXPECT_EQ(base_obstacle.b.obstacle, floor);

  const MonitorPair overall = m.closest();
  EXPECT_NEAR(overall.distance(), 0.05, kHandTol);
  EXPECT_EQ(overall.pair_class, PairClass::kBaseObstacle);

  // Per link: base to the floor; a_link1's bottom (z = 0.05) 0.2 above the
  // floor (ball 0.45, b_link1 0.5); a_link2 the ball; b_link1 the floor.
  std::vector<MonitorPair> per_link;
  m.closest_per_link(per_link);
  ASSERT_EQ(per_link.size(), 4u);
  const double expected_per_link[] = {0.05, 0.2, 0.06, 0.2};
  for (int l = 0; l < 4; ++l) {
    EXPECT_NEAR(per_link[l].distance(), expected_per_link[l], kHandTol) << l;
    EXPECT_EQ(per_link[l].a.link, l);
  }

  std::vector<MonitorPair> near;
  m.pairs_within(0.21, near);
  std::set<std::tuple<int, int, int>> got;  // (link a, link b or -1, obstacle id or -1)
  for (const MonitorPair& p : near) got.insert({p.a.link, p.b.link, p.b.obstacle.id});
  const std::set<std::tuple<int, int, int>> want = {
      {0, -1, floor.id}, {1, -1, floor.id}, {2, -1, ball.id}, {3, -1, floor.id}};
  EXPECT_EQ(got, want);

  DistanceMatrices mat;
  m.distance_matrices(mat);
  ASSERT_EQ(mat.link_obstacle.rows(), 4);
  ASSERT_EQ(mat.link_obstacle.cols(), 2);
  EXPECT_NEAR(mat.link_obstacle(2, 0), 0.06, kHandTol);
  EXPECT_NEAR(mat.link_obstacle(1, 1), 0.2, kHandTol);
  EXPECT_NEAR(mat.link_link(1, 3), 0.5, kHandTol);
  EXPECT_NEAR(mat.link_link(3, 2), 0.6 - 0.09, kHandTol);                   // core ends side by side at z = 0.6
  EXPECT_EQ(mat.link_link(0, 1), std::numeric_limits<double>::infinity());  // adjacent: skipped
  ASSERT_EQ(mat.base_obstacle.rows(), 1);
  EXPECT_NEAR(mat.base_obstacle(0, 1), 0.05, kHandTol);
}

// pairs_within with a fixed capacity (the real-time mode): out never grows,
// keeps the closest pairs and the return value reports the truncation. Balls
// of radius 0.1 stacked above a_link2's top end (0, 0.3, 1.0), radius 0.04,
// at gaps 0.01 i (i = 1..20) from it; every other pair is beyond 0.21.
TEST(Monitor, PairsWithinFixedCapacityKeepsTheClosest) {
  Monitor m(two_arm_model(), short_arms());
  for (int k = 0; k < 20; ++k) {
    const int i = (k * 7) % 20 + 1;  // the gaps in a scrambled order
    m.add_obstacle(Sphere(Vector3d(0, 0.3, 1.0 + 0.04 + 0.1 + 0.01 * i), 0.1));
  }
  std::vector<MonitorPair> all;
  EXPECT_EQ(m.pairs_within(0.21, all), 20u);
  EXPECT_EQ(all.size(), 20u);

  for (std::size_t room : {0u, 1u, 5u, 20u, 32u}) {
    SCOPED_TRACE("capacity " + std::to_string(room));
    std::vector<MonitorPair> out;
    out.reserve(room);
    const std::size_t capacity = out.capacity();
    const MonitorPair* data = out.data();
    EXPECT_EQ(m.pairs_within(0.21, out, Monitor::OutCapacity::kFixed), 20u);
    EXPECT_EQ(out.capacity(), capacity);  // never grown: nothing allocated
    EXPECT_EQ(out.data(), data);
    ASSERT_EQ(out.size(), std::min<std::size_t>(capacity, 20));
    std::vector<double> gaps;
    for (const MonitorPair& p : out) {
      EXPECT_EQ(p.a.link, 2);
      EXPECT_EQ(p.b.kind, BodyKind::kObstacle);
      gaps.push_back(p.distance());
    }
    std::sort(gaps.begin(), gaps.end());
    for (std::size_t k = 0; k < gaps.size(); ++k) EXPECT_NEAR(gaps[k], 0.01 * (k + 1), kHandTol) << k;
  }
}

TEST(Monitor, HandModelMovesWithJointsAndBase) {
  Monitor m(two_arm_model(), short_arms());
  // a_2 = +90 deg about x turns a_link2 from +z to -y: the segment y in
  // [-0.1, 0.3] at z = 0.6, whose end is 0.2 from b_link1's top (0, -0.3, 0.6).
  Eigen::Vector3d q(0.0, kPi / 2, 0.0);
  ASSERT_EQ(m.update(q, BasePose{}), KinematicsStatus::kOk);
  EXPECT_NEAR(m.closest(PairClass::kArmArm).distance(), 0.2 - 0.09, kHandTol);
  EXPECT_EQ(m.closest(PairClass::kArmArm).a.link, 2);
  // b_link1's closest is that pair seen from its side: a is b_link1, the
  // normal points from it to a_link2 (+y).
  std::vector<MonitorPair> per_link;
  m.closest_per_link(per_link);
  EXPECT_EQ(per_link[3].a.link, 3);
  EXPECT_EQ(per_link[3].b.link, 2);
  EXPECT_NEAR(per_link[3].distance(), 0.11, kHandTol);
  EXPECT_TRUE(per_link[3].result.n_AB_W.isApprox(Vector3d::UnitY(), kHandTol));

  // The base at (2, -1) turned by yaw 90 deg: a sphere 0.3 in front of the
  // base's +x face (world +y) is 0.3 - 0.1 from it.
  m.add_obstacle(Sphere(Vector3d(2.0, -1.0 + 0.5 + 0.3, 0.0), 0.1));
  ASSERT_EQ(m.update(q, BasePose{2.0, -1.0, kPi / 2}), KinematicsStatus::kOk);
  const MonitorPair base = m.closest(PairClass::kBaseObstacle);
  EXPECT_NEAR(base.distance(), 0.2, kHandTol);
  EXPECT_TRUE(base.result.n_AB_W.isApprox(Vector3d::UnitY(), kHandTol));
}

// The grouping of dual_arm_box.urdf as its link names state it.
const std::vector<std::string> kDualArmPrefixes = {"left_", "right_"};

// The monitor's link pairs and classes, as (a, b, class) with a < b.
std::set<std::tuple<int, int, PairClass>> monitor_link_pairs(const Monitor& m) {
  std::set<std::tuple<int, int, PairClass>> out;
  for (const RobotElementPair& p : m.robot_element_pairs()) {
    out.insert({std::min(p.a.link, p.b.link), std::max(p.a.link, p.b.link), p.pair_class});
  }
  return out;
}

std::set<std::tuple<int, int, PairClass>> oracle_link_pair_set(const std::vector<testing::OracleLinkPair>& pairs) {
  std::set<std::tuple<int, int, PairClass>> out;
  for (const testing::OracleLinkPair& p : pairs) out.insert({p.link_a, p.link_b, p.pair_class});
  return out;
}

TEST(Monitor, MobileManipulatorGroupsAndPairs) {
  const Monitor m(load_urdf(robot_path("dual_arm_box.urdf")));
  ASSERT_EQ(m.arm_names(), (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(m.base_links(), std::vector<int>{0});
  const std::vector<int> arms = testing::arms_by_prefix(m.model(), kDualArmPrefixes);
  for (int l = 0; l < m.model().num_links(); ++l) EXPECT_EQ(m.arm_of_link(l), arms[l]) << m.model().links()[l].name;
  // The oracle's pairs against the hand count: each arm: 8 links with
  // geometry in a chain, C(8, 2) - 7 adjacent = 21 pairs; arm-arm 8 x 8
  // less the two arm bases (both fixed to base_link, one rigid body) and
  // each arm base against the other arm's shoulder (joined through the
  // fixed mounts: adjacent); arm-base: base_link against the 6 links per
  // arm beyond the shoulder.
  const auto oracle = testing::oracle_link_pairs(m.model(), arms);
  const auto per_class = testing::oracle_pair_counts(oracle);
  EXPECT_EQ(per_class[static_cast<int>(PairClass::kSelf)], 42);
  EXPECT_EQ(per_class[static_cast<int>(PairClass::kArmArm)], 61);
  EXPECT_EQ(per_class[static_cast<int>(PairClass::kArmBase)], 12);
  // The monitor's pairs and classes are the oracle's, one element per link here.
  EXPECT_EQ(monitor_link_pairs(m), oracle_link_pair_set(oracle));
  EXPECT_EQ(m.num_robot_pairs(), 42 + 61 + 12);
  const int left_base = m.model().link_index("left_base_link");
  const int right_base = m.model().link_index("right_base_link");
  const auto pairs = m.checked_link_pairs();
  EXPECT_EQ(std::count(pairs.begin(), pairs.end(), std::make_pair(left_base, right_base)), 0);
  EXPECT_EQ(m.body_name(m.closest().a).rfind("link ", 0), 0u);

  // With adjacent pairs kept: the 7 chain neighbours per arm, each arm base
  // against the other shoulder, and base_link against both shoulders.
  MonitorOptions all;
  all.check_adjacent_links = true;
  const Monitor with_adjacent(load_urdf(robot_path("dual_arm_box.urdf")), all);
  const auto oracle_all = testing::oracle_link_pairs(with_adjacent.model(), arms, true);
  const auto all_per_class = testing::oracle_pair_counts(oracle_all);
  EXPECT_EQ(all_per_class[static_cast<int>(PairClass::kSelf)], 42 + 14);
  EXPECT_EQ(all_per_class[static_cast<int>(PairClass::kArmArm)], 61 + 2);
  EXPECT_EQ(all_per_class[static_cast<int>(PairClass::kArmBase)], 12 + 2);
  EXPECT_EQ(monitor_link_pairs(with_adjacent), oracle_link_pair_set(oracle_all));
}

// The hand model's pairs through the oracle: the hand-stated list of
// GroupsAndPairsOfHandModel, and all six with adjacent pairs kept.
TEST(Monitor, OracleAgreesOnHandModel) {
  const RobotModel model = two_arm_model();
  const std::vector<int> arms = testing::arms_by_prefix(model, {"a_", "b_"});
  EXPECT_EQ(arms, (std::vector<int>{-1, 0, 0, 1}));
  std::vector<std::pair<int, int>> got;
  for (const auto& p : testing::oracle_link_pairs(model, arms)) got.push_back({p.link_a, p.link_b});
  EXPECT_EQ(got, (std::vector<std::pair<int, int>>{{0, 2}, {1, 3}, {2, 3}}));
  EXPECT_EQ(testing::oracle_link_pairs(model, arms, true).size(), 6u);
  // Its distances at q = 0 are HandModelDistancesAtZero's hand values.
  const std::vector<Shape> obstacles = {Sphere(Vector3d(0, 0.3, 1.2), 0.1), Halfspace(Vector3d::UnitZ(), -0.15)};
  const auto best =
      testing::oracle_minimums(model, arms, Eigen::Vector3d::Zero(), Eigen::Isometry3d::Identity(), obstacles);
  EXPECT_EQ(best[static_cast<int>(PairClass::kSelf)], std::numeric_limits<double>::infinity());
  EXPECT_NEAR(best[static_cast<int>(PairClass::kArmArm)], 0.5, kHandTol);
  EXPECT_NEAR(best[static_cast<int>(PairClass::kArmBase)], 0.46, kHandTol);
  EXPECT_NEAR(best[static_cast<int>(PairClass::kArmObstacle)], 0.06, kHandTol);
  EXPECT_NEAR(best[static_cast<int>(PairClass::kBaseObstacle)], 0.05, kHandTol);
  // a_2 = +90 deg about x and the base at (2, -1), yaw 90 deg
  // (HandModelMovesWithJointsAndBase): a_link2's end 0.2 from b_link1's top.
  const auto moved = testing::oracle_minimums(model, arms, Eigen::Vector3d(0.0, kPi / 2, 0.0),
                                              testing::oracle_base_pose(2.0, -1.0, kPi / 2), {});
  EXPECT_NEAR(moved[static_cast<int>(PairClass::kArmArm)], 0.2 - 0.09, kHandTol);
}

// Two 30-link capsule arms: thousands of pairs, tested by blocks of
// elements with the batched box gaps (closest_robot_pair), against the
// oracle's every pair; each answer names elements of its class (the arm's
// first in an arm-base pair) whose own distance it is.
TEST(Monitor, GeneratedLargeRobotAgreesWithOracle) {
  validation::LargeRobotOptions options;
  options.arm_links = 30;
  options.joint_limit = 0.8;  // curled enough for the arms to come close
  testing::TempDir dir;
  const RobotModel model = load_urdf(dir.write("large.urdf", validation::large_robot_urdf(options)));
  const std::vector<int> arms = testing::arms_by_prefix(model, {"left_", "right_"});
  Monitor monitor(model);
  ASSERT_GT(monitor.num_robot_pairs(), 1500);
  std::vector<Shape> obstacles = {Sphere(Vector3d(0.3, 0.4, 1.2), 0.1), Sphere(Vector3d(-0.2, -0.5, 1.0), 0.05)};
  std::mt19937_64 rng(20261218);
  // More element groups than a leaf tests one by one (batched group boxes).
  for (int i = 0; i < 40; ++i) obstacles.push_back(random_obstacle(rng, Vector3d(0, 0, 1.0), 1.0));
  for (const Shape& o : obstacles) monitor.add_obstacle(o);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::VectorXd q = testing::random_q(model, rng);
    ASSERT_EQ(monitor.update(q, BasePose{}), KinematicsStatus::kOk);
    const auto expected = testing::oracle_minimums(model, arms, q, Eigen::Isometry3d::Identity(), obstacles);
    for (int c = 0; c < kNumPairClasses; ++c) {
      const double got = monitor.closest(static_cast<PairClass>(c)).distance();
      const double want = expected[static_cast<std::size_t>(c)];
      if (std::isinf(want)) {
        EXPECT_TRUE(std::isinf(got)) << "trial " << trial << " class " << c;
      } else {
        EXPECT_NEAR(got, want, 1e-12) << "trial " << trial << " class " << c;
      }
      const MonitorPair pair = monitor.closest(static_cast<PairClass>(c));
      if (!pair.found() || pair.b.kind != BodyKind::kLink) continue;
      const int arm_a = monitor.arm_of_link(pair.a.link), arm_b = monitor.arm_of_link(pair.b.link);
      if (c == static_cast<int>(PairClass::kArmBase)) {
        EXPECT_TRUE(arm_a >= 0 && arm_b < 0) << "trial " << trial;
      } else if (c == static_cast<int>(PairClass::kArmArm)) {
        EXPECT_TRUE(arm_a >= 0 && arm_b >= 0 && arm_a != arm_b) << "trial " << trial;
      } else {
        EXPECT_EQ(arm_a, arm_b) << "trial " << trial;
      }
      const double own = signed_distance(monitor.element_shape(pair.a.link, pair.a.element),
                                         monitor.element_shape(pair.b.link, pair.b.element))
                             .distance;
      EXPECT_EQ(own, pair.distance()) << "trial " << trial << " class " << c;
    }
  }
}

// Arms of 1,100 links each: more element groups (550) than an obstacle
// leaf lists on its stack, so the leaves test the groups pass by pass; the
// obstacle classes against every element-obstacle pair, and a robot class
// against every robot pair.
TEST(Monitor, HugeRobotAgreesWithEveryPair) {
  validation::LargeRobotOptions options;
  options.arm_links = 1100;
  options.joint_limit = 0.05;
  testing::TempDir dir;
  Monitor monitor(load_urdf(dir.write("huge.urdf", validation::large_robot_urdf(options))));
  std::mt19937_64 rng(20261223);
  std::vector<Shape> obstacles;
  for (int i = 0; i < 30; ++i) obstacles.push_back(random_obstacle(rng, Vector3d(0, 0, 1.0), 2.0));
  for (const Shape& o : obstacles) monitor.add_obstacle(o);
  for (int trial = 0; trial < 2; ++trial) {
    ASSERT_EQ(monitor.update(testing::random_q(monitor.model(), rng), BasePose{0.1 * trial, 0.0, 0.2}),
              KinematicsStatus::kOk);
    std::array<double, kNumPairClasses> want;
    want.fill(std::numeric_limits<double>::infinity());
    const std::vector<Shape>& shapes = monitor.element_shapes();
    int e = 0;
    for (int l = 0; l < monitor.model().num_links(); ++l) {
      for (std::size_t k = 0; k < monitor.model().links()[static_cast<std::size_t>(l)].collisions.size(); ++k, ++e) {
        const PairClass c = monitor.arm_of_link(l) >= 0 ? PairClass::kArmObstacle : PairClass::kBaseObstacle;
        for (const Shape& o : obstacles) {
          double& w = want[static_cast<std::size_t>(c)];
          w = std::min(w, signed_distance(shapes[static_cast<std::size_t>(e)], o).distance);
        }
      }
    }
    for (const RobotElementPair& p : monitor.robot_element_pairs()) {
      if (p.pair_class != PairClass::kArmArm) continue;
      double& w = want[static_cast<std::size_t>(PairClass::kArmArm)];
      w = std::min(
          w, signed_distance(monitor.element_shape(p.a.link, p.a.element), monitor.element_shape(p.b.link, p.b.element))
                 .distance);
    }
    for (const PairClass c : {PairClass::kArmObstacle, PairClass::kBaseObstacle, PairClass::kArmArm}) {
      EXPECT_EQ(monitor.closest(c).distance(), want[static_cast<std::size_t>(c)])
          << "trial " << trial << " " << pair_class_name(c);
    }
  }
}

TEST(Monitor, ExplicitArms) {
  MonitorOptions options;
  options.arms = {{"only_a2", "a_link2"}};
  const Monitor m(two_arm_model(), options);
  EXPECT_EQ(m.arm_names(), std::vector<std::string>{"only_a2"});
  EXPECT_EQ(m.arm_of_link(1), -1);
  EXPECT_EQ(m.arm_of_link(2), 0);
  EXPECT_EQ(m.base_links(), (std::vector<int>{0, 1, 3}));
}

TEST(Monitor, BadInputIsNamed) {
  using Err = std::invalid_argument;
  expect_throw_naming<Err>(
      [] {
        Monitor(two_arm_model(), MonitorOptions{{{"x", "no_such_link"}}});
      },
      {"arm 'x'", "no_such_link"});
  expect_throw_naming<Err>([] { Monitor(two_arm_model(), MonitorOptions{{{"x", "base"}}}); }, {"root"});
  expect_throw_naming<Err>(
      [] {
        Monitor(two_arm_model(), MonitorOptions{{{"x", "a_link1"}, {"y", "a_link2"}}});
      },
      {"arm 'y'", "a_link2", "also in arm 'x'"});
  expect_throw_naming<Err>(
      [] {
        Monitor(two_arm_model(), MonitorOptions{{{"x", "a_link1"}, {"x", "b_link1"}}});
      },
      {"arm 'x'", "twice"});

  Monitor m(two_arm_model(), short_arms());
  const Eigen::Vector3d good(0.1, 0.2, 0.3);
  ASSERT_EQ(m.update(good, BasePose{}), KinematicsStatus::kOk);
  const Eigen::Isometry3d before = m.state().X_WL[2];
  EXPECT_EQ(m.update(Eigen::VectorXd::Zero(2), BasePose{}), KinematicsStatus::kWrongJointCount);
  EXPECT_EQ(m.update(Eigen::Vector3d(0, NAN, 0), BasePose{}), KinematicsStatus::kNonFiniteJoint);
  EXPECT_EQ(m.update(good, BasePose{0, INFINITY, 0}), KinematicsStatus::kNonFinitePose);
  EXPECT_TRUE(m.state().X_WL[2].isApprox(before, 0.0));  // nothing changed
  expect_throw_naming<Err>([&] { m.update_checked(Eigen::VectorXd::Zero(2), BasePose{}); }, {"q has 2", "3"});
  expect_throw_naming<Err>([&] { m.update_checked(Eigen::Vector3d(0, NAN, 0), BasePose{}); }, {"q[1]", "a_2"});
  expect_throw_naming<Err>([&] { m.update_checked(good, BasePose{NAN, 0, 0}); }, {"base pose"});

  Sphere bad;
  bad.radius = -1.0;
  expect_throw_naming<Err>([&] { m.add_obstacle(bad); }, {"obstacle", "radius"});
  EXPECT_EQ(m.num_obstacles(), 0);
  const ObstacleHandle h = m.add_obstacle(Sphere(Vector3d(1, 1, 1), 0.1));
  expect_throw_naming<Err>([&] { m.move_obstacle(h, bad); }, {"obstacle 0", "radius"});
  m.remove_obstacle(h);
  expect_throw_naming<Err>([&] { m.remove_obstacle(h); }, {"obstacle 0", "does not exist"});
  expect_throw_naming<Err>([&] { m.obstacle(ObstacleHandle{}); }, {"obstacle -1"});
}

// Random scenes: every query equals checking every pair, including after
// obstacles move, change type, and are removed. The pairs, grouping, link
// poses and element shapes come from the oracle (support/monitor_oracle.h),
// the obstacles from the test's own record of what it added.
TEST(Monitor, BroadPhaseEqualsEveryPair) {
  const double scale = std::getenv("CLEARANCE_TEST_SCALE") ? std::atof(std::getenv("CLEARANCE_TEST_SCALE")) : 1.0;
  const int scenes = std::max(10, static_cast<int>(150 * scale));
  Monitor m(load_urdf(robot_path("dual_arm_box.urdf")));
  const std::vector<int> arms = testing::arms_by_prefix(m.model(), kDualArmPrefixes);
  std::mt19937_64 rng(7);
  std::vector<MonitorPair> per_link;
  std::vector<MonitorPair> near;
  long compared = 0;
  for (int scene = 0; scene < scenes; ++scene) {
    SCOPED_TRACE("scene " + std::to_string(scene));
    m.clear_obstacles();
    std::map<int, Shape> added;  // by handle id: what the monitor was given
    auto add = [&](const Shape& s) { added[m.add_obstacle(s).id] = s; };
    auto move = [&](ObstacleHandle h, const Shape& s) {
      m.move_obstacle(h, s);
      added[h.id] = s;
    };
    const int count = std::uniform_int_distribution<int>(0, 400)(rng);
    const Vector3d centre(0, 0, 0.7);
    for (int i = 0; i < count; ++i) add(random_obstacle(rng, centre, 1.2));
    if (scene % 3 == 0) add(Halfspace(Vector3d(0.1, 0, 1), -0.05));
    // Move a third, remove a fifth, turn one into a half-space and back.
    const std::vector<ObstacleHandle> handles = m.obstacle_handles();
    for (std::size_t i = 0; i < handles.size(); ++i) {
      if (i % 3 == 0) move(handles[i], random_obstacle(rng, centre, 1.2));
      if (i % 5 == 1) {
        m.remove_obstacle(handles[i]);
        added.erase(handles[i].id);
      }
    }
    if (m.num_obstacles() > 2) {
      const ObstacleHandle h = m.obstacle_handles()[1];
      move(h, Halfspace(Vector3d(0, 1, 0), -2.0));
      if (scene % 2 == 0) move(h, random_obstacle(rng, centre, 1.2));
    }
    const Eigen::VectorXd q = testing::random_q(m.model(), rng);
    const BasePose base{0.1 * scene, -0.05 * scene, 0.3 * scene};
    ASSERT_EQ(m.update(q, base), KinematicsStatus::kOk);
    std::vector<Shape> obstacles;
    for (const auto& [id, s] : added) obstacles.push_back(s);
    ASSERT_EQ(static_cast<int>(obstacles.size()), m.num_obstacles());

    const auto oracle =
        testing::oracle_distances(m.model(), arms, q, testing::oracle_base_pose(base.x, base.y, base.yaw), obstacles);
    const auto brute = testing::oracle_minimums(oracle);
    const ClassMinimums got = m.closest_by_class();
    double overall = std::numeric_limits<double>::infinity();
    for (int c = 0; c < kNumPairClasses; ++c) {
      const double want = brute[static_cast<std::size_t>(c)];
      const double have = got[static_cast<std::size_t>(c)].distance();
      if (std::isfinite(want)) {
        EXPECT_NEAR(have, want, kOracleTol) << pair_class_name(static_cast<PairClass>(c));
      } else {
        EXPECT_EQ(have, want) << pair_class_name(static_cast<PairClass>(c));
      }
      EXPECT_EQ(got[static_cast<std::size_t>(c)].found(), std::isfinite(want));
      overall = std::min(overall, want);
    }
    EXPECT_NEAR(m.closest().distance(), overall, kOracleTol);

    // Per link and within a range, against the oracle's every pair.
    const std::vector<double> want_per_link = testing::oracle_per_link_minimums(m.model(), oracle);
    m.closest_per_link(per_link);
    for (int l = 0; l < m.model().num_links(); ++l) {
      const double want = want_per_link[static_cast<std::size_t>(l)];
      const MonitorPair& have = per_link[static_cast<std::size_t>(l)];
      if (std::isfinite(want)) {
        EXPECT_NEAR(have.distance(), want, kOracleTol) << m.model().links()[l].name;
      } else {
        EXPECT_FALSE(have.found()) << m.model().links()[l].name;
      }
      if (have.found()) {
        EXPECT_EQ(have.a.link, l);
      }
    }
    for (double range : {-0.01, 0.0, 0.05, 0.3}) {
      m.pairs_within(range, near);
      // Pairs within the tolerance of the range may fall either side.
      long surely = 0, maybe = 0;
      for (const testing::OracleDistance& d : oracle) {
        surely += d.distance <= range - kOracleTol;
        maybe += d.distance <= range + kOracleTol;
      }
      EXPECT_GE(static_cast<long>(near.size()), surely) << "range " << range;
      EXPECT_LE(static_cast<long>(near.size()), maybe) << "range " << range;
      for (const MonitorPair& p : near) EXPECT_LE(p.distance(), range);
      compared += surely;
    }
  }
  std::cout << "scenes " << scenes << ", pairs in ranges compared " << compared << "\n";
}

// Each minimum query starts from its class's last answer: a monitor queried
// all along gives exactly the answers of one never queried before, through
// small and large motions and obstacles moved, removed and added (their
// slots shift).
TEST(Monitor, AnswersDoNotDependOnEarlierQueries) {
  validation::LargeRobotOptions large;
  large.arm_links = 20;
  large.joint_limit = 0.8;
  testing::TempDir dir;
  for (const std::string& path :
       {robot_path("dual_arm_box.urdf"), dir.write("large.urdf", validation::large_robot_urdf(large))}) {
    SCOPED_TRACE(path);
    Monitor warm(load_urdf(path));
    Monitor twin = warm;  // the same edits and updates, never queried
    std::mt19937_64 rng(20261222);
    const Vector3d centre(0, 0, 0.7);
    for (int i = 0; i < 150; ++i) {
      const Shape s = random_obstacle(rng, centre, 1.2);
      warm.add_obstacle(s);
      twin.add_obstacle(s);
    }
    warm.add_obstacle(Halfspace(Vector3d::UnitZ(), -0.02));
    twin.add_obstacle(Halfspace(Vector3d::UnitZ(), -0.02));
    Eigen::VectorXd q = testing::random_q(warm.model(), rng);
    std::normal_distribution<double> step(0.0, 0.02);
    for (int cycle = 0; cycle < 120; ++cycle) {
      SCOPED_TRACE("cycle " + std::to_string(cycle));
      if (cycle % 10 == 0) {
        q = testing::random_q(warm.model(), rng);
      } else {
        for (int i = 0; i < q.size(); ++i) q[i] += step(rng);
      }
      const BasePose base{0.01 * cycle, 0.0, 0.02 * cycle};
      ASSERT_EQ(warm.update(q, base), KinematicsStatus::kOk);
      ASSERT_EQ(twin.update(q, base), KinematicsStatus::kOk);
      if (cycle % 7 == 3) {
        const ObstacleHandle gone = warm.obstacle_handles()[static_cast<std::size_t>(cycle) % 5];
        warm.remove_obstacle(gone);
        twin.remove_obstacle(gone);
        const Shape s = random_obstacle(rng, centre, 1.2);
        warm.add_obstacle(s);
        twin.add_obstacle(s);
      }
      if (cycle % 5 == 1) {
        const ObstacleHandle moved = warm.obstacle_handles()[static_cast<std::size_t>(cycle) % 11];
        const Shape s = random_obstacle(rng, centre, 1.2);
        warm.move_obstacle(moved, s);
        twin.move_obstacle(moved, s);
      }
      const Monitor cold = twin;
      const ClassMinimums got = warm.closest_by_class();
      const ClassMinimums want = cold.closest_by_class();
      for (int c = 0; c < kNumPairClasses; ++c) {
        EXPECT_TRUE(same_answer(got[static_cast<std::size_t>(c)], want[static_cast<std::size_t>(c)]))
            << pair_class_name(static_cast<PairClass>(c)) << ": " << got[static_cast<std::size_t>(c)].distance()
            << " against " << want[static_cast<std::size_t>(c)].distance();
      }
      EXPECT_TRUE(same_answer(warm.closest(), Monitor(twin).closest()));
    }
  }
}

// Queries on a const monitor from several threads give the single-thread answers.
TEST(Monitor, ConcurrentQueries) {
  Monitor m(load_urdf(robot_path("dual_arm_box.urdf")));
  std::mt19937_64 rng(11);
  for (int i = 0; i < 500; ++i) m.add_obstacle(random_obstacle(rng, Vector3d(0, 0, 0.7), 1.2));
  m.add_obstacle(Halfspace(Vector3d::UnitZ(), -0.01));
  m.update_checked(testing::random_q(m.model(), rng), BasePose{0.2, 0.1, 0.4});
  const Monitor& shared = m;
  const ClassMinimums want = shared.closest_by_class();
  std::vector<MonitorPair> want_links;
  shared.closest_per_link(want_links);
  std::vector<MonitorPair> want_near;
  shared.pairs_within(0.1, want_near);
  const double want_overall = shared.closest().distance();
  double least_class = std::numeric_limits<double>::infinity();
  for (const MonitorPair& p : want) least_class = std::min(least_class, p.distance());
  EXPECT_EQ(want_overall, least_class);  // the overall minimum is the least class minimum

  constexpr int kThreads = 4;
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      std::vector<MonitorPair> links;
      std::vector<MonitorPair> near;
      for (int it = 0; it < 200; ++it) {
        const ClassMinimums got = shared.closest_by_class();
        for (int c = 0; c < kNumPairClasses; ++c) {
          mismatches[t] += got[static_cast<std::size_t>(c)].distance() != want[static_cast<std::size_t>(c)].distance();
        }
        shared.closest_per_link(links);
        for (std::size_t l = 0; l < links.size(); ++l) mismatches[t] += links[l].distance() != want_links[l].distance();
        shared.pairs_within(0.1, near);
        mismatches[t] += near.size() != want_near.size();
        mismatches[t] += shared.closest().distance() != want_overall;
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

}  // namespace
}  // namespace clearance
