// Collision-matrix generation on a hand-built robot whose pairs are
// designed to be adjacent, always, never, sometimes and at-home colliding,
// with the sometimes pair's collision rate derived by hand.

#include "clearance/robot/collision_matrix.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "clearance/robot/srdf.h"
#include "support/expect_throw_naming.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

Link link_with(const std::string& name, int parent_joint, std::vector<Shape> shapes) {
  Link link;
  link.name = name;
  link.parent_joint = parent_joint;
  for (const Shape& s : shapes) {
    CollisionElement e;
    e.name = name + "/" + std::to_string(link.collisions.size());
    e.shape_L = s;
    link.collisions.push_back(e);
  }
  return link;
}

Joint joint(const std::string& name, JointType type, int child, const Vector3d& origin, const Vector3d& axis,
            double lower, double upper) {
  Joint j;
  j.name = name;
  j.type = type;
  j.parent_link = 0;
  j.child_link = child;
  j.X_PJ.translation() = origin;
  j.axis_J = axis;
  j.limits = {lower, upper, 1.0};
  return j;
}

// Every joint hangs from the base (a small sphere at the origin):
//   a: prismatic along x in [-5, 5], a sphere r = 0.1 at (q_a, 0, 0);
//   b: revolute about x, two capsules r = 0.1 along x at distance 0.15 from
//      the axis, for |x| in [0.3, 6] (past a's reach): turning about x keeps them where they
//      are relative to a's line, so a-b collides exactly when a's centre is
//      within 0.2 of a capsule core: |q_a| > 0.3 - sqrt(0.2^2 - 0.15^2)
//      = 0.1677, a share 1 - 0.1677 / 5 = 0.966 of the samples (Always), but
//      not at home (q_a = 0: 0.335 - 0.2 apart);
//   c: revolute about z at (0, 5, 0), a sphere r = 0.1: at least 4.8 m from
//      a and 4.6 m from b (Never);
//   d: prismatic along z at (0.5, 0, 0) in [-1, 1], a sphere r = 0.1: a-d
//      collide when (q_a - 0.5)^2 + q_d^2 < 0.2^2, a disc of area 0.04 pi in
//      the 10 x 2 square: a share of 0.04 pi / 20 = 0.00628 (kept), not at home;
//   e: prismatic along x in [-1, 1], a sphere r = 0.1 at (q_e, 0, 0): on a
//      at home (Default).
RobotModel designed_robot() {
  const Sphere small(Vector3d::Zero(), 0.1);
  std::vector<Link> links = {
      link_with("base", -1, {Sphere(Vector3d::Zero(), 0.01)}),
      link_with("a", 0, {small}),
      link_with("b", 1,
                {Capsule(Vector3d(0.3, 0, 0.15), Vector3d(6, 0, 0.15), 0.1),
                 Capsule(Vector3d(-6, 0, 0.15), Vector3d(-0.3, 0, 0.15), 0.1)}),
      link_with("c", 2, {small}),
      link_with("d", 3, {small}),
      link_with("e", 4, {small}),
  };
  std::vector<Joint> joints = {
      joint("ja", JointType::kPrismatic, 1, Vector3d::Zero(), Vector3d::UnitX(), -5, 5),
      joint("jb", JointType::kRevolute, 2, Vector3d::Zero(), Vector3d::UnitX(), -kPi, kPi),
      joint("jc", JointType::kRevolute, 3, Vector3d(0, 5, 0), Vector3d::UnitZ(), -1, 1),
      joint("jd", JointType::kPrismatic, 4, Vector3d(0.5, 0, 0), Vector3d::UnitZ(), -1, 1),
      joint("je", JointType::kPrismatic, 5, Vector3d::Zero(), Vector3d::UnitX(), -1, 1),
  };
  return RobotModel("designed", links, joints);
}

const LinkPairStatistics& pair(const RobotModel& m, const CollisionMatrix& cm, const char* a, const char* b) {
  const int ia = m.link_index(a), ib = m.link_index(b);
  for (const LinkPairStatistics& p : cm.pairs) {
    if (p.link_a == std::min(ia, ib) && p.link_b == std::max(ia, ib)) return p;
  }
  throw std::logic_error(std::string("no pair ") + a + "-" + b);
}

TEST(CollisionMatrix, DesignedPairsGetTheirReasons) {
  const RobotModel m = designed_robot();
  CollisionMatrixOptions options;
  options.samples = 20000;
  const CollisionMatrix cm = compute_collision_matrix(m, options);
  EXPECT_EQ(cm.pairs.size(), 15u);  // C(6, 2): every link has geometry
  for (const char* child : {"a", "b", "c", "d", "e"}) {
    const LinkPairStatistics& p = pair(m, cm, "base", child);
    EXPECT_TRUE(p.disabled && p.reason == DisableReason::kAdjacent) << child;
  }
  const LinkPairStatistics& ab = pair(m, cm, "a", "b");
  EXPECT_TRUE(ab.disabled && ab.reason == DisableReason::kAlways);
  EXPECT_NEAR(ab.colliding_samples / 20000.0, 1.0 - (0.3 - std::sqrt(0.2 * 0.2 - 0.15 * 0.15)) / 5.0, 0.01);
  EXPECT_TRUE(pair(m, cm, "a", "c").disabled && pair(m, cm, "a", "c").reason == DisableReason::kNever);
  // sqrt(q_a^2 + 25) - 0.2, least near q_a = 0 (sampled to ~1e-3 m).
  EXPECT_GE(pair(m, cm, "a", "c").min_distance, 4.8 - 1e-12);
  EXPECT_LT(pair(m, cm, "a", "c").min_distance, 4.8 + 1e-3);
  const LinkPairStatistics& ad = pair(m, cm, "a", "d");
  EXPECT_FALSE(ad.disabled);
  // Binomial: mean n p = 125.7, standard deviation 11.2; five of them either side.
  const double p_ad = 0.04 * kPi / 20.0;
  EXPECT_NEAR(ad.colliding_samples, 20000 * p_ad, 5 * std::sqrt(20000 * p_ad * (1 - p_ad)));
  EXPECT_LT(ad.min_distance, 0.0);
  EXPECT_TRUE(pair(m, cm, "a", "e").disabled && pair(m, cm, "a", "e").reason == DisableReason::kDefault);
  EXPECT_EQ(cm.count(DisableReason::kAdjacent), 5);
}

TEST(CollisionMatrix, SameSeedSameMatrixAndMarginKeepsNearPairs) {
  const RobotModel m = designed_robot();
  CollisionMatrixOptions options;
  options.samples = 500;
  options.seed = 7;
  const CollisionMatrix x = compute_collision_matrix(m, options);
  const CollisionMatrix y = compute_collision_matrix(m, options);
  ASSERT_EQ(x.pairs.size(), y.pairs.size());
  for (std::size_t i = 0; i < x.pairs.size(); ++i) {
    EXPECT_EQ(x.pairs[i].colliding_samples, y.pairs[i].colliding_samples);
    EXPECT_EQ(x.pairs[i].min_distance, y.pairs[i].min_distance);
    EXPECT_EQ(x.pairs[i].disabled, y.pairs[i].disabled);
  }
  // c stays at least 4.8 m from a: a 5 m margin keeps it checked.
  options.never_margin = 5.0;
  const CollisionMatrix strict = compute_collision_matrix(m, options);
  EXPECT_FALSE(pair(m, strict, "a", "c").disabled);
}

TEST(CollisionMatrix, WrittenSrdfReadsBackAndMergesWithItsInput) {
  const RobotModel m = designed_robot();
  CollisionMatrixOptions options;
  options.samples = 2000;
  const CollisionMatrix cm = compute_collision_matrix(m, options);
  testing::TempDir dir;
  const std::string out = dir.path.string() + "/out.srdf";
  write_collision_matrix_srdf(out, m, cm);
  std::map<std::pair<std::string, std::string>, std::string> reasons;
  for (const DisabledCollision& d : read_srdf_disabled_collisions(out)) reasons[{d.link1, d.link2}] = d.reason;
  EXPECT_EQ(reasons.size(), static_cast<std::size_t>(cm.pairs.size() - cm.enabled()));
  EXPECT_EQ((reasons[{"a", "b"}]), "Always");
  EXPECT_EQ((reasons[{"a", "c"}]), "Never");
  EXPECT_EQ((reasons[{"a", "e"}]), "Default");
  EXPECT_EQ((reasons[{"base", "a"}]), "Adjacent");
  EXPECT_EQ(reasons.count({"a", "d"}), 0u);

  // Merged: the input's own pair and elements stay; its pair is not sampled again.
  const std::string in = dir.write("in.srdf",
                                   "<?xml version=\"1.0\"?>\n<robot name=\"designed\">\n"
                                   "  <group name=\"arm\"><joint name=\"ja\"/></group>\n"
                                   "  <disable_collisions link1=\"a\" link2=\"d\" reason=\"User\"/>\n</robot>\n");
  const RobotModel with_input = apply_srdf(m, in);
  const CollisionMatrix merged = compute_collision_matrix(with_input, options);
  EXPECT_EQ(merged.pairs.size(), 14u);
  const std::string merged_out = dir.path.string() + "/merged.srdf";
  write_collision_matrix_srdf(merged_out, with_input, merged, in);
  const auto pairs = read_srdf_disabled_collisions(merged_out);
  EXPECT_EQ(pairs.front().reason, "User");
  EXPECT_EQ(pairs.size(), static_cast<std::size_t>(1 + merged.pairs.size() - merged.enabled()));
  std::ifstream merged_file(merged_out);
  const std::string merged_text((std::istreambuf_iterator<char>(merged_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(merged_text.find("<group name=\"arm\">"), std::string::npos);
}

TEST(CollisionMatrix, BadOptionsAreNamed) {
  const RobotModel m = designed_robot();
  CollisionMatrixOptions options;
  options.samples = 0;
  testing::expect_throw_naming<std::invalid_argument>([&] { compute_collision_matrix(m, options); }, {"samples"});
  options.samples = 10;
  options.always_fraction = 1.5;
  testing::expect_throw_naming<std::invalid_argument>([&] { compute_collision_matrix(m, options); },
                                                      {"always_fraction"});
  options.always_fraction = 0.95;
  options.never_margin = -1.0;
  testing::expect_throw_naming<std::invalid_argument>([&] { compute_collision_matrix(m, options); },
                                                      {"never_margin"});
}

}  // namespace
}  // namespace clearance
