// The default robot, robots/mobile_manipulator.urdf with its generated SRDF:
// its body grouping, a home pose free of collisions and of self pairs that
// sit close but never move, and an SRDF that is what collision-matrix makes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/monitor.h"
#include "clearance/robot/collision_matrix.h"
#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"
#include "support/monitor_oracle.h"
#include "support/monitor_scenes.h"

namespace clearance {
namespace {

const std::string kRobots = std::string(CLEARANCE_PROJECT_DIR) + "/robots/";
constexpr double kPi = 3.14159265358979323846;

RobotModel default_robot() {
  return apply_srdf(load_urdf(kRobots + "mobile_manipulator.urdf"), kRobots + "mobile_manipulator.srdf",
                    SrdfOptions{true});
}

std::set<std::string> link_names(const Monitor& m, const std::vector<int>& links) {
  std::set<std::string> out;
  for (int l : links) out.insert(m.model().links()[static_cast<std::size_t>(l)].name);
  return out;
}

TEST(MobileManipulator, TwoArmsAndTheBaseSide) {
  const Monitor m(default_robot());
  ASSERT_EQ(m.arm_names(), (std::vector<std::string>{"left", "right"}));
  const std::set<std::string> base = link_names(m, m.base_links());
  for (const char* link :
       {"base_footprint", "base_link", "torso_link", "head_pan_link", "head_tilt_link", "left_wheel_link",
        "right_wheel_link", "left_suspension_link", "front_caster_wheel_link", "rear_caster_swivel_link"}) {
    EXPECT_TRUE(base.count(link)) << link;
  }
  for (const char* side : {"left", "right"}) {
    for (const char* link : {"_base_link", "_shoulder_link", "_bracelet_link", "_end_effector_link"}) {
      const int l = m.model().link_index(side + std::string(link));
      EXPECT_EQ(m.arm_of_link(l), std::string(side) == "left" ? 0 : 1) << side << link;
    }
  }
  // Torso, head and wheel joints are in q like any other, found by name.
  EXPECT_EQ(m.model().num_positions(), 14 + 1 + 2 + 2 + 2 + 4);
  EXPECT_GE(m.model().position_index("torso_lift_joint"), 0);
  EXPECT_GE(m.model().position_index("head_tilt_joint"), 0);
}

// Random configurations within the limits, continuous joints in [-pi, pi).
Eigen::VectorXd random_q(const RobotModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.num_positions());
  for (int i = 0; i < model.num_positions(); ++i) {
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits;
    std::uniform_real_distribution<double> u(std::isfinite(lim.lower) ? lim.lower : -kPi,
                                             std::isfinite(lim.upper) ? lim.upper : kPi);
    q[i] = u(rng);
  }
  return q;
}

TEST(MobileManipulator, HomeHasNoCollisionAndNoFrozenNearPair) {
  Monitor m(default_robot());
  ASSERT_EQ(m.update(m.model().home_configuration(), BasePose{}), KinematicsStatus::kOk);
  for (const MonitorPair& p : m.closest_by_class()) {
    if (p.found()) {
      EXPECT_GT(p.distance(), 0.0) << pair_class_name(p.pair_class);
    }
  }
  std::vector<MonitorPair> near;
  m.pairs_within(0.05, near);
  // Every robot pair within 5 cm at home must move: its distance changes
  // over random configurations (a pair that never changes is pure noise in
  // the controllers' pushes).
  std::vector<double> lo(near.size(), std::numeric_limits<double>::infinity()), hi(near.size(), -lo[0]);
  std::mt19937_64 rng(3);
  for (int s = 0; s < 200; ++s) {
    ASSERT_EQ(m.update(random_q(m.model(), rng), BasePose{}), KinematicsStatus::kOk);
    for (std::size_t i = 0; i < near.size(); ++i) {
      const double d = signed_distance(m.element_shape(near[i].a.link, near[i].a.element),
                                       m.element_shape(near[i].b.link, near[i].b.element))
                           .distance;
      lo[i] = std::min(lo[i], d);
      hi[i] = std::max(hi[i], d);
    }
  }
  for (std::size_t i = 0; i < near.size(); ++i) {
    if (near[i].b.kind != BodyKind::kLink) continue;
    EXPECT_GT(hi[i] - lo[i], 1e-3) << m.body_name(near[i].a) << " - " << m.body_name(near[i].b);
  }
}

// The arms as the URDF's link names state them: each arm's base link to its
// end effector (robots/README.md); the wheels and suspensions, though named
// left_ and right_, are the base's.
// The pair list from the oracle (support/monitor_oracle.h), which re-derives
// rigid bodies and adjacency from the joints: 24 links with geometry make
// C(24, 2) = 276 pairs, 32 of them adjacent and 106 more disabled as Never
// by the SRDF, 138 left; collision-matrix, a separate implementation, gave
// the same split (robots/README.md: self 17, arm_arm 58, arm_base 63).
TEST(MobileManipulator, PairsAreTheOraclesWithTheSrdf) {
  const Monitor m(default_robot());
  const RobotModel& model = m.model();
  const std::vector<int> arms = testing::arms_by_prefix(model, testing::mobile_manipulator_arm_prefixes());
  for (int l = 0; l < model.num_links(); ++l) {
    EXPECT_EQ(m.arm_of_link(l), arms[static_cast<std::size_t>(l)]) << model.links()[static_cast<std::size_t>(l)].name;
  }
  int with_geometry = 0;
  for (const Link& link : model.links()) with_geometry += !link.collisions.empty();
  EXPECT_EQ(with_geometry, 24);
  EXPECT_EQ(testing::oracle_adjacent_pairs(model).size(), 32u);
  // The SRDF's 138 entries: its 32 Adjacent ones and 106 Never.
  EXPECT_EQ(model.extra_disabled_pairs().size(), 138u);
  const auto oracle = testing::oracle_link_pairs(model, arms);
  EXPECT_EQ(oracle.size(), 138u);
  const auto per_class = testing::oracle_pair_counts(oracle);
  EXPECT_EQ(per_class[static_cast<int>(PairClass::kSelf)], 17);
  EXPECT_EQ(per_class[static_cast<int>(PairClass::kArmArm)], 58);
  EXPECT_EQ(per_class[static_cast<int>(PairClass::kArmBase)], 63);

  std::set<std::tuple<int, int, PairClass>> want, got;
  for (const auto& p : oracle) {
    const auto& la = model.links()[static_cast<std::size_t>(p.link_a)].collisions;
    const auto& lb = model.links()[static_cast<std::size_t>(p.link_b)].collisions;
    for (std::size_t ea = 0; ea < la.size(); ++ea) {
      for (std::size_t eb = 0; eb < lb.size(); ++eb) {
        want.insert({p.link_a * 100 + static_cast<int>(ea), p.link_b * 100 + static_cast<int>(eb), p.pair_class});
      }
    }
  }
  for (const RobotElementPair& p : m.robot_element_pairs()) {
    const int a = p.a.link * 100 + p.a.element;
    const int b = p.b.link * 100 + p.b.element;
    got.insert({std::min(a, b), std::max(a, b), p.pair_class});
  }
  EXPECT_EQ(static_cast<std::size_t>(m.num_robot_pairs()), got.size());
  EXPECT_EQ(got, want);
}

// Random configurations, base poses and obstacles: the monitor's class
// minimums are the oracle's (own kinematics, own element placement, own pairs).
TEST(MobileManipulator, ClassMinimumsAreTheOracles) {
  // The oracle's shapes differ from the monitor's by rounding in their poses.
  constexpr double kOracleTol = 1e-10;
  Monitor m(default_robot());
  const std::vector<int> arms = testing::arms_by_prefix(m.model(), testing::mobile_manipulator_arm_prefixes());
  std::mt19937_64 rng(5);
  for (int scene = 0; scene < 40; ++scene) {
    SCOPED_TRACE("scene " + std::to_string(scene));
    m.clear_obstacles();
    std::vector<Shape> obstacles;
    for (int i = 0; i < 30; ++i) {
      obstacles.push_back(testing::random_obstacle(rng, Eigen::Vector3d(0.3 * scene, 0, 0.8), 1.0));
      m.add_obstacle(obstacles.back());
    }
    const Eigen::VectorXd q = random_q(m.model(), rng);
    const BasePose base{0.3 * scene, 0.1, 0.7 * scene};
    ASSERT_EQ(m.update(q, base), KinematicsStatus::kOk);
    const auto want =
        testing::oracle_minimums(m.model(), arms, q, testing::oracle_base_pose(base.x, base.y, base.yaw), obstacles);
    const ClassMinimums got = m.closest_by_class();
    for (int c = 0; c < kNumPairClasses; ++c) {
      EXPECT_NEAR(got[static_cast<std::size_t>(c)].distance(), want[static_cast<std::size_t>(c)], kOracleTol)
          << pair_class_name(static_cast<PairClass>(c));
    }
  }
}

TEST(MobileManipulator, SrdfIsWhatCollisionMatrixGenerates) {
  // The command in robots/README.md: 10,000 samples, seed 1.
  const RobotModel bare = load_urdf(kRobots + "mobile_manipulator.urdf");
  const CollisionMatrix matrix = compute_collision_matrix(bare, CollisionMatrixOptions{});
  std::set<std::pair<std::string, std::string>> generated, committed;
  for (const LinkPairStatistics& p : matrix.pairs) {
    if (p.disabled) {
      generated.insert({bare.links()[static_cast<std::size_t>(p.link_a)].name,
                        bare.links()[static_cast<std::size_t>(p.link_b)].name});
    }
  }
  for (const DisabledCollision& d : read_srdf_disabled_collisions(kRobots + "mobile_manipulator.srdf")) {
    committed.insert({d.link1, d.link2});
  }
  EXPECT_EQ(generated, committed);
  EXPECT_EQ(matrix.count(DisableReason::kDefault), 0);  // nothing collides at home
}

}  // namespace
}  // namespace clearance
