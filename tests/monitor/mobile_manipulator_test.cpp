// The default robot, robots/mobile_manipulator.urdf with its generated SRDF:
// its body grouping, a home pose free of collisions and of self pairs that
// sit close but never move, and an SRDF that is what collision-matrix makes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/monitor.h"
#include "clearance/robot/collision_matrix.h"
#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"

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
  for (const char* link : {"base_footprint", "base_link", "torso_link", "head_pan_link", "head_tilt_link",
                           "left_wheel_link", "right_wheel_link", "left_suspension_link", "front_caster_wheel_link",
                           "rear_caster_swivel_link"}) {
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
