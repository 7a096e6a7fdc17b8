// The arm controller against forward kinematics: commanded end-effector
// velocities are realised, repulsion stays out of the end-effector task, and
// limits hold.

#include "clearance/motion/arm_controller.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "clearance/robot/urdf_loader.h"
#include "support/allocation_counter.h"
#include "support/expect_throw_naming.h"
#include "support/robot_configurations.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

using Eigen::Vector3d;

std::string robot_path(const std::string& file) { return std::string(CLEARANCE_PROJECT_DIR) + "/robots/" + file; }

// Velocity of link `link`'s point p (fixed in the link) under qdot, by
// central differences of the forward kinematics: independent of the
// Jacobian the controller uses.
Vector3d point_velocity_fd(const Monitor& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, int link,
                           const Vector3d& p_WQ) {
  constexpr double h = 1e-6;
  const RobotModel& model = m.model();
  const Eigen::Isometry3d X_W0 = m.state().X_WL[0];
  RobotState s0(model), s1(model), s2(model);
  EXPECT_EQ(forward_kinematics(model, s0, X_W0, q), KinematicsStatus::kOk);
  const Vector3d p_LQ = s0.X_WL[static_cast<std::size_t>(link)].inverse() * p_WQ;
  EXPECT_EQ(forward_kinematics(model, s1, X_W0, q + h * qdot), KinematicsStatus::kOk);
  EXPECT_EQ(forward_kinematics(model, s2, X_W0, q - h * qdot), KinematicsStatus::kOk);
  return (s1.X_WL[static_cast<std::size_t>(link)] * p_LQ - s2.X_WL[static_cast<std::size_t>(link)] * p_LQ) / (2 * h);
}

// A configuration away from singularities and limits.
Eigen::VectorXd bent_q(const RobotModel& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_positions());
  const double arm[7] = {0.3, 0.6, -0.2, 1.6, 0.1, 0.9, 0.2};
  for (int i = 0; i < q.size(); ++i) q[i] = arm[i % 7];
  return q;
}

TEST(ArmController, RealisesEndEffectorVelocity) {
  Monitor m(load_urdf(robot_path("dual_arm_box.urdf")));
  const Eigen::VectorXd q = bent_q(m.model());
  ASSERT_EQ(m.update(q, BasePose{0.3, -0.2, 0.5}), KinematicsStatus::kOk);
  ArmControllerParameters p;
  p.damping = 1e-5;  // nearly the exact inverse
  ArmController left(m, "left", "left_end_effector_link", p);
  ASSERT_EQ(left.q_indices().size(), 7u);
  const Vector3d v(0.05, -0.02, 0.03);
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(q.size());
  EXPECT_EQ(left.step(m, q, v, Vector3d::Zero(), {}, 0.01, qdot), ArmStatus::kOk);
  const Vector3d realised = point_velocity_fd(m, q, qdot, left.end_effector_link(), left.end_effector_position(m));
  EXPECT_LT((realised - v).norm(), 1e-6 * v.norm()) << realised.transpose();
  // The right arm's joints are untouched.
  for (int i = 7; i < 14; ++i) EXPECT_EQ(qdot[i], 0.0);

  // What the base already gives is subtracted.
  Eigen::VectorXd qdot2 = Eigen::VectorXd::Zero(q.size());
  left.step(m, q, v, v, {}, 0.01, qdot2);
  EXPECT_LT(qdot2.norm(), 1e-9);
}

TEST(ArmController, RepulsionStaysInTheNullSpace) {
  Monitor m(load_urdf(robot_path("dual_arm_box.urdf")));
  const Eigen::VectorXd q = bent_q(m.model());
  ASSERT_EQ(m.update(q, BasePose{}), KinematicsStatus::kOk);
  ArmControllerParameters p;
  p.damping = 1e-5;
  p.repulsion_speed = 0.05;  // slow enough that no joint velocity limit binds
  ArmController left(m, "left", "left_end_effector_link", p);
  // An obstacle 3 cm from the forearm, on the side n (from the link to it).
  const int forearm = m.model().link_index("left_forearm_link");
  MonitorPair near;
  near.pair_class = PairClass::kArmObstacle;
  near.a.kind = BodyKind::kLink;
  near.a.link = forearm;
  near.a.element = 0;
  near.b.kind = BodyKind::kObstacle;
  near.result.distance = 0.03;
  near.result.p_WA = m.state().X_WL[static_cast<std::size_t>(forearm)].translation();
  near.result.n_AB_W = Vector3d(0, 1, 0);
  near.result.p_WB = near.result.p_WA + 0.03 * near.result.n_AB_W;

  const Vector3d v(0.02, 0.0, -0.01);
  Eigen::VectorXd with = Eigen::VectorXd::Zero(q.size());
  Eigen::VectorXd without = Eigen::VectorXd::Zero(q.size());
  EXPECT_EQ(left.step(m, q, v, Vector3d::Zero(), {near}, 0.01, with), ArmStatus::kOk);
  // (1 - 0.03 / 0.12)^2 of the push speed, away from the obstacle.
  EXPECT_NEAR(left.last_repulsion_speed(), p.repulsion_speed * 0.75 * 0.75, 1e-15);
  EXPECT_EQ(left.step(m, q, v, Vector3d::Zero(), {}, 0.01, without), ArmStatus::kOk);
  EXPECT_GT((with - without).norm(), 1e-3);  // the repulsion does something
  const int ee = left.end_effector_link();
  const Vector3d p_ee = left.end_effector_position(m);
  // The end effector still moves as commanded...
  EXPECT_LT((point_velocity_fd(m, q, with, ee, p_ee) - v).norm(), 1e-6);
  // ...and the forearm point moves away from the obstacle faster than without.
  const double away_with = -point_velocity_fd(m, q, with, forearm, near.result.p_WA).dot(near.result.n_AB_W);
  const double away_without = -point_velocity_fd(m, q, without, forearm, near.result.p_WA).dot(near.result.n_AB_W);
  EXPECT_GT(away_with, away_without);

  // A pair beyond the repulsion distance does nothing.
  near.result.distance = 2 * p.repulsion_distance;
  Eigen::VectorXd far = Eigen::VectorXd::Zero(q.size());
  left.step(m, q, v, Vector3d::Zero(), {near}, 0.01, far);
  EXPECT_EQ(far, without);
}

TEST(ArmController, KeepsJointLimits) {
  Monitor m(load_urdf(robot_path("gen3.urdf")));
  ArmController arm(m, m.arm_names()[0], "end_effector_link");
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q = testing::random_q(m.model(), rng);
    for (int i = 0; i < q.size(); ++i) {
      const JointLimits& lim = m.model().joints()[static_cast<std::size_t>(m.model().joint_of_position(i))].limits;
      if (std::isfinite(lim.lower)) q[i] = std::clamp(q[i], lim.lower + 0.03, lim.upper - 0.03);
    }
    ASSERT_EQ(m.update(q, BasePose{}), KinematicsStatus::kOk);
    // A fast command: velocity limits must bind.
    const Vector3d v = 5.0 * Vector3d(std::cos(trial), std::sin(trial), 0.3);
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(q.size());
    const double dt = 0.05;
    arm.step(m, q, v, Vector3d::Zero(), {}, dt, qdot);
    for (int i = 0; i < q.size(); ++i) {
      const JointLimits& lim = m.model().joints()[static_cast<std::size_t>(m.model().joint_of_position(i))].limits;
      EXPECT_LE(std::abs(qdot[i]), lim.velocity * (1 + 1e-12)) << i;
      if (std::isfinite(lim.lower)) {
        EXPECT_GE(q[i] + qdot[i] * dt, lim.lower + 0.02 - 1e-12) << i;
        EXPECT_LE(q[i] + qdot[i] * dt, lim.upper - 0.02 + 1e-12) << i;
      }
    }
  }
}

TEST(ArmController, BadInput) {
  Monitor m(load_urdf(robot_path("dual_arm_box.urdf")));
  using Err = std::invalid_argument;
  testing::expect_throw_naming<Err>([&] { ArmController(m, "middle", "left_end_effector_link"); }, {"arm 'middle'"});
  testing::expect_throw_naming<Err>([&] { ArmController(m, "left", "nowhere"); }, {"nowhere"});
  testing::expect_throw_naming<Err>([&] { ArmController(m, "left", "right_end_effector_link"); },
                                    {"right_end_effector_link", "not in that arm"});
  ArmControllerParameters p;
  p.damping = -1;
  testing::expect_throw_naming<Err>([&] { ArmController(m, "left", "left_end_effector_link", p); }, {"damping"});

  ArmController left(m, "left", "left_end_effector_link");
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(14);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(14);
  EXPECT_EQ(left.step(m, Eigen::VectorXd::Zero(3), Vector3d::Zero(), Vector3d::Zero(), {}, 0.01, qdot),
            ArmStatus::kBadInput);
  EXPECT_EQ(left.step(m, q, Vector3d(NAN, 0, 0), Vector3d::Zero(), {}, 0.01, qdot), ArmStatus::kBadInput);
  EXPECT_EQ(left.step(m, q, Vector3d::Zero(), Vector3d::Zero(), {}, 0.0, qdot), ArmStatus::kBadInput);
  EXPECT_TRUE(qdot.isZero());
}

// A joint with velocity limit 0 (velocity="0", or velocity= omitted with a
// urdfdom that defaults it to 0; ours refuses the omission): the controller
// would clamp every command to 0 and report success while the arm stood
// still. It is refused at construction, naming the joint.
TEST(ArmController, ZeroVelocityLimitRefused) {
  std::ifstream in(robot_path("gen3.urdf"));
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string with = R"(<limit lower="-2.24" upper="2.24" effort="39" velocity="1.3963"/>)";
  const std::size_t at = urdf.find(with);  // joint_2's limit
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, with.size(), R"(<limit lower="-2.24" upper="2.24" effort="39" velocity="0"/>)");
  testing::TempDir dir;
  const std::string path = dir.write("gen3_no_velocity.urdf", urdf);
  MonitorOptions options;
  options.arms.push_back({"arm", "shoulder_link"});
  Monitor m(load_urdf(path), options);
  const int j = m.model().find_joint("joint_2");
  ASSERT_GE(j, 0);
  ASSERT_EQ(m.model().joints()[static_cast<std::size_t>(j)].limits.velocity, 0.0);
  testing::expect_throw_naming<std::invalid_argument>([&] { ArmController(m, "arm", "end_effector_link"); },
                                                      {"arm 'arm'", "joint 'joint_2'", "velocity limit 0"});
}

TEST(ArmController, StepAllocatesNothing) {
  Monitor m(load_urdf(robot_path("dual_arm_box.urdf")));
  const Eigen::VectorXd q = bent_q(m.model());
  m.update(q, BasePose{});
  m.add_obstacle(Sphere(m.state().X_WL[5].translation() + Vector3d(0, 0.1, 0), 0.05));
  ArmController left(m, "left", "left_end_effector_link");
  std::vector<MonitorPair> near;
  near.reserve(256);
  m.pairs_within(0.2, near);
  ASSERT_FALSE(near.empty());
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(q.size());
  testing::g_allocations = 0;
  testing::g_counting = true;
  for (int i = 0; i < 100; ++i) left.step(m, q, Vector3d(0.01, 0, 0), Vector3d::Zero(), near, 0.01, qdot);
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
}

}  // namespace
}  // namespace clearance
