// Adjacency as MoveIt means it, and the monitor's automatic arm rule on the
// body layouts of ROS robots, each against a hand-derived answer.

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "clearance/monitor/monitor.h"
#include "support/expect_throw_naming.h"
#include "support/monitor_oracle.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
using testing::expect_throw_naming;

// One link of a hand-written tree, in depth-first order: its parent (by
// name), the joint joining them and whether it carries geometry (a small
// sphere at its origin).
struct Spec {
  std::string name;
  std::string parent;  // empty for the root
  JointType type = JointType::kRevolute;
  bool geometry = true;
};

RobotModel build(const std::vector<Spec>& specs) {
  std::vector<Link> links;
  std::vector<Joint> joints;
  for (const Spec& s : specs) {
    Link link;
    link.name = s.name;
    link.parent_joint = static_cast<int>(links.size()) - 1;
    if (s.geometry) {
      CollisionElement e;
      e.name = s.name;
      e.shape_L = Sphere(Vector3d::Zero(), 0.01);
      link.collisions.push_back(e);
    }
    if (!s.parent.empty()) {
      Joint j;
      j.name = s.name + "_joint";
      j.type = s.type;
      for (std::size_t i = 0; i < links.size(); ++i) {
        if (links[i].name == s.parent) j.parent_link = static_cast<int>(i);
      }
      j.child_link = static_cast<int>(links.size());
      j.X_PJ.translation() = Vector3d(0.1, 0.0, 0.0);  // spheres 10 cm apart, never touching at q = 0
      j.axis_J = Vector3d::UnitZ();
      j.limits = {-1.0, 1.0, 1.0};
      joints.push_back(j);
    }
    links.push_back(link);
  }
  return RobotModel("hand_written", links, joints);
}

bool adjacent(const RobotModel& m, const std::string& a, const std::string& b) {
  return m.is_adjacent(m.link_index(a), m.link_index(b));
}

// The monitor oracle's adjacency (support/monitor_oracle.h), held to the same
// hand answers so that the oracle the broad-phase tests use is checked too.
bool oracle_adjacent(const RobotModel& m, const std::string& a, const std::string& b) {
  const int i = m.link_index(a);
  const int j = m.link_index(b);
  return testing::oracle_adjacent_pairs(m).count({std::min(i, j), std::max(i, j)}) > 0;
}

constexpr JointType kFixed = JointType::kFixed;
constexpr JointType kPrismatic = JointType::kPrismatic;
constexpr JointType kContinuous = JointType::kContinuous;
constexpr JointType kRevolute = JointType::kRevolute;

TEST(Adjacency, ThroughLinksWithoutGeometryAndFixedJoints) {
  const RobotModel m = build({
      {"base", ""},
      {"suspension", "base", kPrismatic, false},
      {"wheel", "suspension", kContinuous},
      {"plate", "base", kFixed},
      {"column", "plate", kRevolute},
      {"hub", "base", kRevolute, false},
      {"blade_a", "hub", kRevolute},
      {"blade_b", "hub", kRevolute},
      {"bare_1", "base", kRevolute, false},
      {"bare_2", "bare_1", kRevolute, false},
      {"tip", "bare_2", kRevolute},
      {"upper", "base", kRevolute},
      {"lower", "upper", kRevolute},
  });
  EXPECT_TRUE(adjacent(m, "base", "wheel"));       // through a bare suspension link
  EXPECT_TRUE(adjacent(m, "base", "plate"));       // welded
  EXPECT_TRUE(adjacent(m, "base", "column"));      // through the fixed joint
  EXPECT_TRUE(adjacent(m, "plate", "column"));     // parent and child
  EXPECT_TRUE(adjacent(m, "blade_a", "blade_b"));  // siblings through a bare hub
  EXPECT_TRUE(adjacent(m, "base", "blade_a"));
  EXPECT_TRUE(adjacent(m, "base", "tip"));  // through two bare links
  EXPECT_TRUE(adjacent(m, "base", "upper"));
  EXPECT_TRUE(adjacent(m, "upper", "lower"));
  EXPECT_FALSE(adjacent(m, "base", "lower"));  // upper carries geometry between them
  EXPECT_FALSE(adjacent(m, "wheel", "column"));
  EXPECT_FALSE(adjacent(m, "upper", "blade_a"));
  // Every neighbour of the bare hub becomes adjacent to every other, the
  // base's other neighbours included (MoveIt bridges a bare link's
  // neighbours, not the whole robot).
  EXPECT_FALSE(adjacent(m, "wheel", "blade_a"));
  // The oracle on the same answers.
  EXPECT_TRUE(oracle_adjacent(m, "base", "wheel"));
  EXPECT_TRUE(oracle_adjacent(m, "base", "plate"));
  EXPECT_TRUE(oracle_adjacent(m, "base", "column"));
  EXPECT_TRUE(oracle_adjacent(m, "plate", "column"));
  EXPECT_TRUE(oracle_adjacent(m, "blade_a", "blade_b"));
  EXPECT_TRUE(oracle_adjacent(m, "base", "blade_a"));
  EXPECT_TRUE(oracle_adjacent(m, "base", "tip"));
  EXPECT_TRUE(oracle_adjacent(m, "base", "upper"));
  EXPECT_TRUE(oracle_adjacent(m, "upper", "lower"));
  EXPECT_FALSE(oracle_adjacent(m, "base", "lower"));
  EXPECT_FALSE(oracle_adjacent(m, "wheel", "column"));
  EXPECT_FALSE(oracle_adjacent(m, "upper", "blade_a"));
  EXPECT_FALSE(oracle_adjacent(m, "wheel", "blade_a"));
  EXPECT_EQ(m.rigid_body_of(m.link_index("plate")), m.link_index("base"));
  EXPECT_EQ(m.rigid_body_of(m.link_index("column")), m.link_index("column"));
  const std::vector<int> bodies = testing::oracle_rigid_bodies(m);
  EXPECT_EQ(bodies[static_cast<std::size_t>(m.link_index("plate"))], m.link_index("base"));
  EXPECT_EQ(bodies[static_cast<std::size_t>(m.link_index("column"))], m.link_index("column"));
}

// A ROS mobile manipulator: base_footprint root welded to base_link, two
// drive wheels on bare suspension links, a caster (swivel + wheel), a lidar
// spinning on its own joint, a torso lift carrying both 7-joint arms (each
// with a two-finger gripper) and a pan-tilt head.
std::vector<Spec> ros_layout() {
  std::vector<Spec> s = {
      {"base_footprint", "", kFixed, false},
      {"base_link", "base_footprint", kFixed},
      {"left_suspension", "base_link", kPrismatic, false},
      {"left_wheel", "left_suspension", kContinuous},
      {"right_suspension", "base_link", kPrismatic, false},
      {"right_wheel", "right_suspension", kContinuous},
      {"caster_swivel", "base_link", kContinuous},
      {"caster_wheel", "caster_swivel", kContinuous},
      {"lidar", "base_link", kContinuous},
      {"torso_link", "base_link", kPrismatic},
  };
  for (const std::string side : {"left", "right"}) {
    s.push_back({side + "_arm_mount", "torso_link", kFixed});
    std::string parent = side + "_arm_mount";
    for (int i = 1; i <= 7; ++i) {
      const std::string name = side + "_link_" + std::to_string(i);
      s.push_back({name, parent, kRevolute});
      parent = name;
    }
    s.push_back({side + "_finger_a", parent, kPrismatic});
    s.push_back({side + "_finger_b", parent, kPrismatic});
  }
  s.push_back({"head_pan", "torso_link", kRevolute});
  s.push_back({"head_tilt", "head_pan", kRevolute});
  return s;
}

TEST(BodyGrouping, RosMobileManipulator) {
  const Monitor m(build(ros_layout()));
  ASSERT_EQ(m.arm_names(), (std::vector<std::string>{"left", "right"}));
  const RobotModel& model = m.model();
  std::set<std::string> base;
  for (int l : m.base_links()) base.insert(model.links()[static_cast<std::size_t>(l)].name);
  EXPECT_EQ(base, (std::set<std::string>{"base_footprint", "base_link", "left_suspension", "left_wheel",
                                         "right_suspension", "right_wheel", "caster_swivel", "caster_wheel", "lidar",
                                         "torso_link", "head_pan", "head_tilt"}));
  for (const std::string side : {"left", "right"}) {
    const int arm = side == "left" ? 0 : 1;
    for (const std::string link : {"_arm_mount", "_link_1", "_link_7", "_finger_a", "_finger_b"}) {
      EXPECT_EQ(m.arm_of_link(model.link_index(side + link)), arm) << side + link;
    }
  }
}

// The ROS layout's grouping as its names state it, and its pairs by the
// oracle (bare suspensions, a welded footprint, fixed arm mounts).
TEST(BodyGrouping, RosMobileManipulatorPairsAreTheOracles) {
  const Monitor m(build(ros_layout()));
  const std::vector<int> arms =
      testing::arms_by_prefix(m.model(), {"left_arm_|left_link_|left_finger_", "right_arm_|right_link_|right_finger_"});
  for (int l = 0; l < m.model().num_links(); ++l) {
    EXPECT_EQ(m.arm_of_link(l), arms[static_cast<std::size_t>(l)])
        << m.model().links()[static_cast<std::size_t>(l)].name;
  }
  std::set<std::tuple<int, int, PairClass>> want, got;
  for (const auto& p : testing::oracle_link_pairs(m.model(), arms)) want.insert({p.link_a, p.link_b, p.pair_class});
  for (const RobotElementPair& p : m.robot_element_pairs()) {
    got.insert({std::min(p.a.link, p.b.link), std::max(p.a.link, p.b.link), p.pair_class});
  }
  EXPECT_EQ(got, want);
}

TEST(BodyGrouping, SingleArmOnItsBase) {
  std::vector<Spec> s = {{"base", ""}};
  std::string parent = "base";
  for (int i = 1; i <= 6; ++i) {
    s.push_back({"l" + std::to_string(i), parent, kRevolute});
    parent = "l" + std::to_string(i);
  }
  const Monitor m(build(s));
  ASSERT_EQ(m.arm_names().size(), 1u);
  EXPECT_EQ(m.arm_names()[0], "l1");  // no common prefix ending at '_': the top link names it
  EXPECT_EQ(m.base_links(), std::vector<int>{0});
}

TEST(BodyGrouping, HeadAndWheelsAloneMakeNoArm) {
  const Monitor m(
      build({{"base", ""}, {"pan", "base", kRevolute}, {"tilt", "pan", kRevolute}, {"wheel", "base", kContinuous}}));
  EXPECT_TRUE(m.arm_names().empty());
  EXPECT_EQ(m.base_links().size(), 4u);
}

TEST(BodyGrouping, UndecidableLayoutThrowsNamingTheLinks) {
  // A 3-joint waist carrying two arms: as long as an arm itself.
  std::vector<Spec> s = {{"pelvis", ""}, {"waist_1", "pelvis"}, {"waist_2", "waist_1"}, {"chest", "waist_2"}};
  for (const std::string side : {"left", "right"}) {
    std::string parent = "chest";
    for (int i = 1; i <= 4; ++i) {
      s.push_back({side + "_" + std::to_string(i), parent, kRevolute});
      parent = side + "_" + std::to_string(i);
    }
  }
  expect_throw_naming<std::invalid_argument>(
      [&] { Monitor(build(s)); },
      {"'waist_1'", "'chest'", "'left_1'", "'right_1'", "MonitorOptions::arms", "--arm NAME=ROOT_LINK"});
  // Said explicitly, it loads.
  MonitorOptions options;
  options.arms = {{"left", "left_1"}, {"right", "right_1"}};
  const Monitor m(build(s), options);
  EXPECT_EQ(m.arm_names(), (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(m.arm_of_link(m.model().link_index("chest")), -1);
}

TEST(BodyGrouping, AdjacentPairsCheckedOnlyWhenAsked) {
  const std::vector<Spec> s = {{"base", ""}, {"a", "base"}, {"b", "a"}, {"c", "b"}};
  const Monitor skipped(build(s));
  // Links of a chain: base-b, base-c, a-c are the only non-adjacent pairs.
  EXPECT_EQ(skipped.checked_link_pairs().size(), 3u);
  MonitorOptions options;
  options.check_adjacent_links = true;
  const Monitor all(build(s), options);
  EXPECT_EQ(all.checked_link_pairs().size(), 6u);
  // The oracle: the same counts, and the monitor's very pairs.
  const std::vector<int> one_arm = testing::arms_by_prefix(skipped.model(), {"a|b|c"});
  auto link_pairs = [](const std::vector<testing::OracleLinkPair>& pairs) {
    std::vector<std::pair<int, int>> out;
    for (const auto& p : pairs) out.push_back({p.link_a, p.link_b});
    return out;
  };
  EXPECT_EQ(link_pairs(testing::oracle_link_pairs(skipped.model(), one_arm)),
            (std::vector<std::pair<int, int>>{{0, 2}, {0, 3}, {1, 3}}));
  EXPECT_EQ(link_pairs(testing::oracle_link_pairs(skipped.model(), one_arm)), skipped.checked_link_pairs());
  EXPECT_EQ(link_pairs(testing::oracle_link_pairs(all.model(), one_arm, true)), all.checked_link_pairs());
}

}  // namespace
}  // namespace clearance
