// Forward kinematics and point Jacobians against independent truths: KDL
// (its tree built here from urdfdom's parse, not by our loader), central
// finite differences of our FK, and a hand-derived planar arm.
#include "clearance/robot/kinematics.h"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <map>
#include <new>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "clearance/robot/urdf_loader.h"
#include "clearance/validation/large_robot.h"
#include "support/allocation_counter.h"
#include "support/expect_throw_naming.h"
#include "support/robot_configurations.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

using testing::g_allocations;
using testing::g_counting;
using testing::random_q;
using testing::rotation_angle;
constexpr auto expect_throw_naming = testing::expect_throw_naming<std::invalid_argument>;

const std::string kRobots = std::string(CLEARANCE_PUBLISHED_ROBOTS);
const std::string kGen3 = kRobots + "/kortex_description/arms/gen3/7dof/urdf/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf";
const std::string kPanda = kRobots + "/example-robot-data/robots/panda_description/urdf/panda.urdf";

// Agreement with KDL: both compose the same double-precision joint origins, in
// a different order; a 7-joint chain accumulates a few ulps of metre scale.
constexpr double kKdlTolerance = 1e-12;
// Central differences with step h: truncation ~h^2, rounding ~eps/h.
constexpr double kFdStep = 1e-6;
constexpr double kFdTolerance = 1e-8;
constexpr int kKdlConfigurations = 10000;

KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// The kdl_parser construction: segment = joint about its axis at the joint
// origin (in the parent frame), then the origin as the tip frame.
void add_children(KDL::Tree& tree, const urdf::ModelInterface& model, const urdf::LinkConstSharedPtr& link) {
  for (const urdf::JointSharedPtr& j : link->child_joints) {
    const KDL::Frame F = to_kdl(j->parent_to_joint_origin_transform);
    const KDL::Vector axis = F.M * KDL::Vector(j->axis.x, j->axis.y, j->axis.z);
    KDL::Joint joint(j->name, KDL::Joint::None);
    if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) {
      joint = KDL::Joint(j->name, F.p, axis, KDL::Joint::RotAxis);
    } else if (j->type == urdf::Joint::PRISMATIC) {
      joint = KDL::Joint(j->name, F.p, axis, KDL::Joint::TransAxis);
    }
    ASSERT_TRUE(tree.addSegment(KDL::Segment(j->child_link_name, joint, F), link->name));
    add_children(tree, model, model.getLink(j->child_link_name));
  }
}

struct KdlRobot {
  KDL::Tree tree;
  std::map<std::string, int> q_nr_of_joint;
};

KdlRobot make_kdl(const std::string& path) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  EXPECT_TRUE(model);
  KdlRobot kdl{KDL::Tree(model->getRoot()->name), {}};
  add_children(kdl.tree, *model, model->getRoot());
  for (const auto& [name, element] : kdl.tree.getSegments()) {
    const KDL::Joint& joint = GetTreeElementSegment(element).getJoint();
    if (joint.getType() != KDL::Joint::None) kdl.q_nr_of_joint[joint.getName()] = GetTreeElementQNr(element);
  }
  return kdl;
}

struct KdlAgreement {
  double max_position_error = 0.0;
  double max_rotation_error = 0.0;
};

KdlAgreement compare_with_kdl(const std::string& path, const UrdfOptions& options) {
  const RobotModel model = load_urdf(path, options);
  const KdlRobot kdl = make_kdl(path);
  EXPECT_EQ(kdl.tree.getNrOfJoints(), static_cast<unsigned>(model.num_positions()));
  KDL::TreeFkSolverPos_recursive solver(kdl.tree);
  RobotState state(model);
  KDL::JntArray q_kdl(kdl.tree.getNrOfJoints());
  std::mt19937_64 rng(20240611);
  KdlAgreement worst;
  for (int n = 0; n < kKdlConfigurations; ++n) {
    const Eigen::VectorXd q = random_q(model, rng);
    EXPECT_EQ(forward_kinematics(model, state, q), KinematicsStatus::kOk);
    for (int i = 0; i < q.size(); ++i) {
      q_kdl(static_cast<unsigned>(kdl.q_nr_of_joint.at(model.joints()[model.joint_of_position(i)].name))) = q[i];
    }
    for (int l = 0; l < model.num_links(); ++l) {
      KDL::Frame F;
      EXPECT_GE(solver.JntToCart(q_kdl, F, model.links()[l].name), 0);
      Eigen::Matrix3d R_kdl;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) R_kdl(r, c) = F.M(r, c);
      }
      const Eigen::Vector3d p_kdl(F.p.x(), F.p.y(), F.p.z());
      const Eigen::Isometry3d& X_WL = state.X_WL[static_cast<std::size_t>(l)];
      worst.max_position_error = std::max(worst.max_position_error, (X_WL.translation() - p_kdl).norm());
      worst.max_rotation_error = std::max(worst.max_rotation_error, rotation_angle(X_WL.linear(), R_kdl));
    }
  }
  return worst;
}

UrdfOptions shared_packages() { return UrdfOptions{{kRobots}}; }

TEST(Kinematics, Gen3AgreesWithKdl) {
  const KdlAgreement a = compare_with_kdl(kGen3, shared_packages());
  std::printf("Gen3 vs KDL, %d configurations, every link: max position error %.3g m, max rotation error %.3g rad\n",
              kKdlConfigurations, a.max_position_error, a.max_rotation_error);
  EXPECT_LE(a.max_position_error, kKdlTolerance);
  EXPECT_LE(a.max_rotation_error, kKdlTolerance);
}

TEST(Kinematics, PandaAgreesWithKdl) {
  const KdlAgreement a = compare_with_kdl(kPanda, shared_packages());
  std::printf("Panda vs KDL, %d configurations, every link: max position error %.3g m, max rotation error %.3g rad\n",
              kKdlConfigurations, a.max_position_error, a.max_rotation_error);
  EXPECT_LE(a.max_position_error, kKdlTolerance);
  EXPECT_LE(a.max_rotation_error, kKdlTolerance);
}

// Joints about +-x and +-y (and a prismatic lift) as well as z: the
// generated robot of validation/large_robot.h, its right arm's axes
// negated, and a joint about a skew axis.
TEST(Kinematics, AxesOtherThanZAgreeWithKdl) {
  validation::LargeRobotOptions options;
  options.arm_links = 8;
  options.joint_limit = 2.0;
  std::string urdf = validation::large_robot_urdf(options);
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"right_joint_1\" type=\"revolute\"><parent link=\"right_link_0\"/><child link=\"right_link_1\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"0 1 0\"",
            "right_joint_1\" type=\"revolute\"><parent link=\"right_link_0\"/><child link=\"right_link_1\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"0 -1 0\""},
           {"right_joint_2\" type=\"revolute\"><parent link=\"right_link_1\"/><child link=\"right_link_2\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"1 0 0\"",
            "right_joint_2\" type=\"revolute\"><parent link=\"right_link_1\"/><child link=\"right_link_2\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"-1 0 0\""},
           {"right_joint_3\" type=\"revolute\"><parent link=\"right_link_2\"/><child link=\"right_link_3\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"0 1 0\"",
            "right_joint_3\" type=\"revolute\"><parent link=\"right_link_2\"/><child link=\"right_link_3\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"0 0 -1\""},
           {"right_joint_4\" type=\"revolute\"><parent link=\"right_link_3\"/><child link=\"right_link_4\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"1 0 0\"",
            "right_joint_4\" type=\"revolute\"><parent link=\"right_link_3\"/><child link=\"right_link_4\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"0.6 0 0.8\""}}) {
    const std::size_t at = urdf.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    urdf.replace(at, from.size(), to);
  }
  testing::TempDir dir;
  const KdlAgreement a = compare_with_kdl(dir.write("axes.urdf", urdf), UrdfOptions{});
  std::printf("x, y, z and skew axes vs KDL, %d configurations, every link: max position error %.3g m, max rotation "
              "error %.3g rad\n",
              kKdlConfigurations, a.max_position_error, a.max_rotation_error);
  EXPECT_LE(a.max_position_error, kKdlTolerance);
  EXPECT_LE(a.max_rotation_error, kKdlTolerance);
}

// Rotation vector of R (angle times unit axis).
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

void check_jacobian_by_finite_differences(const std::string& path) {
  const RobotModel model = load_urdf(path, shared_packages());
  RobotState state(model), plus(model), minus(model);
  std::mt19937_64 rng(7);
  const Eigen::Vector3d p_LQ(0.07, -0.04, 0.11);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.num_positions());
  double worst = 0.0;
  for (int n = 0; n < 200; ++n) {
    const Eigen::VectorXd q = random_q(model, rng);
    ASSERT_EQ(forward_kinematics(model, state, q), KinematicsStatus::kOk);
    for (int l = 0; l < model.num_links(); ++l) {
      const Eigen::Vector3d p_WQ = state.X_WL[l] * p_LQ;
      ASSERT_EQ(point_jacobian(model, state, l, p_WQ, J), KinematicsStatus::kOk);
      for (int i = 0; i < q.size(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += kFdStep;
        qm[i] -= kFdStep;
        forward_kinematics(model, plus, qp);
        forward_kinematics(model, minus, qm);
        Eigen::Matrix<double, 6, 1> fd;
        fd.head<3>() = (plus.X_WL[l] * p_LQ - minus.X_WL[l] * p_LQ) / (2.0 * kFdStep);
        fd.tail<3>() = rotation_vector(plus.X_WL[l].linear() * minus.X_WL[l].linear().transpose()) / (2.0 * kFdStep);
        const double error = (J.col(i) - fd).cwiseAbs().maxCoeff();
        worst = std::max(worst, error);
        ASSERT_LE(error, kFdTolerance) << path << " link " << model.links()[l].name << " q[" << i << "]";
      }
    }
  }
  std::printf("%s: Jacobian vs central differences, max error %.3g\n", model.name().c_str(), worst);
}

TEST(Kinematics, Gen3JacobianMatchesFiniteDifferences) { check_jacobian_by_finite_differences(kGen3); }
TEST(Kinematics, PandaJacobianMatchesFiniteDifferences) { check_jacobian_by_finite_differences(kPanda); }

// Planar arm: revolute z at the base, revolute z at (a, 0, 0), prismatic x at
// (b, 0, 0). With theta = q0 + q1 and s = b + q2 the tool origin is
// (a cos q0 + s cos theta, a sin q0 + s sin theta, 0).
RobotModel planar_arm(double a, double b) {
  std::vector<Link> links(4);
  const char* names[] = {"base", "upper", "fore", "tool"};
  for (int i = 0; i < 4; ++i) {
    links[i].name = names[i];
    links[i].parent_joint = i - 1;
  }
  std::vector<Joint> joints(3);
  const JointType types[] = {JointType::kRevolute, JointType::kContinuous, JointType::kPrismatic};
  const double offsets[] = {0.0, a, b};
  for (int j = 0; j < 3; ++j) {
    joints[j].name = "j" + std::to_string(j);
    joints[j].type = types[j];
    joints[j].parent_link = j;
    joints[j].child_link = j + 1;
    joints[j].X_PJ.translation() = Eigen::Vector3d(offsets[j], 0.0, 0.0);
    joints[j].axis_J = j == 2 ? Eigen::Vector3d(2.0, 0.0, 0.0) : Eigen::Vector3d(0.0, 0.0, 1.0);  // normalised
    joints[j].limits = JointLimits{-1.0, 1.0, 2.0};
  }
  return RobotModel("planar", links, joints);
}

TEST(Kinematics, PlanarArmHandDerived) {
  const double a = 0.4, b = 0.3;
  const RobotModel model = planar_arm(a, b);
  ASSERT_EQ(model.num_positions(), 3);
  RobotState state(model);
  const Eigen::Vector3d q(0.3, -0.7, 0.12);
  ASSERT_EQ(forward_kinematics(model, state, q), KinematicsStatus::kOk);
  const double theta = q[0] + q[1], s = b + q[2];
  const Eigen::Vector3d p_expected(a * std::cos(q[0]) + s * std::cos(theta), a * std::sin(q[0]) + s * std::sin(theta),
                                   0.0);
  EXPECT_LE((state.X_WL[3].translation() - p_expected).norm(), 1e-15);
  EXPECT_LE(rotation_angle(state.X_WL[3].linear(), Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).matrix()), 1e-15);

  Eigen::Matrix<double, 6, 3> J_expected = Eigen::Matrix<double, 6, 3>::Zero();
  J_expected.col(0) << -a * std::sin(q[0]) - s * std::sin(theta), a * std::cos(q[0]) + s * std::cos(theta), 0, 0, 0, 1;
  J_expected.col(1) << -s * std::sin(theta), s * std::cos(theta), 0, 0, 0, 1;
  J_expected.col(2) << std::cos(theta), std::sin(theta), 0, 0, 0, 0;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 3);
  ASSERT_EQ(point_jacobian(model, state, 3, state.X_WL[3].translation(), J), KinematicsStatus::kOk);
  EXPECT_LE((J - J_expected).cwiseAbs().maxCoeff(), 1e-15);
  // A point on the upper arm moves with q0 only.
  ASSERT_EQ(point_jacobian(model, state, 1, state.X_WL[1].translation(), J), KinematicsStatus::kOk);
  EXPECT_TRUE(J.rightCols<2>().isZero(0.0));

  // The root pose is applied on the left.
  Eigen::Isometry3d X_W0 = Eigen::Isometry3d::Identity();
  X_W0.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  ASSERT_EQ(forward_kinematics(model, state, X_W0, q), KinematicsStatus::kOk);
  EXPECT_LE((state.X_WL[3].translation() - (p_expected + X_W0.translation())).norm(), 1e-15);
}

// What the model derives for forward kinematics, by hand: the planar arm's
// joints have unrotated origins and axes along +z, +z and +x (given as
// (2, 0, 0)); one rotated origin, a -y axis and a skew axis changed in.
TEST(Kinematics, JointMotionsHandDerived) {
  const RobotModel planar = planar_arm(0.4, 0.3);
  ASSERT_EQ(planar.joint_motions().size(), 3u);
  for (int j = 0; j < 3; ++j) {
    const JointMotion& m = planar.joint_motions()[static_cast<std::size_t>(j)];
    EXPECT_FALSE(m.origin_rotated) << j;
    EXPECT_EQ(m.axis_along, j == 2 ? 0 : 2) << j;
    EXPECT_FALSE(m.axis_negative) << j;
  }
  std::vector<Link> links = planar.links();
  std::vector<Joint> joints = planar.joints();
  joints[0].X_PJ.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).matrix();
  joints[1].axis_J = Eigen::Vector3d(0.0, -3.0, 0.0);
  joints[2].axis_J = Eigen::Vector3d(0.6, 0.0, 0.8);
  const RobotModel changed("changed", links, joints);
  const std::vector<JointMotion>& m = changed.joint_motions();
  EXPECT_TRUE(m[0].origin_rotated);
  EXPECT_EQ(m[1].axis_along, 1);
  EXPECT_TRUE(m[1].axis_negative);
  EXPECT_EQ(m[2].axis_along, -1);
  // The -y joint turns the other way from +y: q about -y is -q about +y.
  RobotState state(changed);
  const Eigen::Vector3d q(0.0, 0.5, 0.0);
  ASSERT_EQ(forward_kinematics(changed, state, q), KinematicsStatus::kOk);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).matrix() *
                                   Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()).matrix();
  EXPECT_LE(rotation_angle(state.X_WL[2].linear(), expected), 1e-15);
}

// Two arms of three links on a torso (validation/large_robot.h): joints
// torso 0, left 1-3, right 4-6; by depth the arms alternate.
TEST(Kinematics, JointsByDepthHandDerived) {
  validation::LargeRobotOptions options;
  options.arm_links = 3;
  testing::TempDir dir;
  const RobotModel model = load_urdf(dir.write("two_arms.urdf", validation::large_robot_urdf(options)));
  ASSERT_EQ(model.num_joints(), 7);
  ASSERT_EQ(model.joints()[1].name, "left_joint_0");
  ASSERT_EQ(model.joints()[4].name, "right_joint_0");
  EXPECT_EQ(model.joints_by_depth(), (std::vector<int>{0, 1, 4, 2, 5, 3, 6}));
  EXPECT_EQ(planar_arm(0.4, 0.3).joints_by_depth(), (std::vector<int>{0, 1, 2}));
}

TEST(Kinematics, BadInputReportedThroughStatus) {
  const RobotModel model = planar_arm(0.4, 0.3);
  RobotState state(model);
  ASSERT_EQ(forward_kinematics(model, state, Eigen::Vector3d(0.1, 0.2, 0.0)), KinematicsStatus::kOk);
  const Eigen::Isometry3d before = state.X_WL[3];
  EXPECT_EQ(forward_kinematics(model, state, Eigen::Vector2d(0.1, 0.2)), KinematicsStatus::kWrongJointCount);
  EXPECT_EQ(forward_kinematics(model, state, Eigen::Vector3d(0.1, NAN, 0.0)), KinematicsStatus::kNonFiniteJoint);
  EXPECT_EQ(forward_kinematics(model, state, Eigen::Vector3d(0.1, 0.2, INFINITY)), KinematicsStatus::kNonFiniteJoint);
  EXPECT_TRUE(state.X_WL[3].isApprox(before, 0.0)) << "state changed by a rejected call";
  RobotState wrong;
  EXPECT_EQ(forward_kinematics(model, wrong, Eigen::Vector3d::Zero()), KinematicsStatus::kWrongOutputSize);

  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 3), J_small(6, 2);
  EXPECT_EQ(point_jacobian(model, state, 4, Eigen::Vector3d::Zero(), J), KinematicsStatus::kBadLink);
  EXPECT_EQ(point_jacobian(model, state, -1, Eigen::Vector3d::Zero(), J), KinematicsStatus::kBadLink);
  EXPECT_EQ(point_jacobian(model, state, 2, Eigen::Vector3d::Zero(), J_small), KinematicsStatus::kWrongOutputSize);
  EXPECT_EQ(point_jacobian(model, state, 2, Eigen::Vector3d(NAN, 0, 0), J), KinematicsStatus::kNonFinitePose);
}

TEST(Kinematics, CheckedVariantsNameTheField) {
  const RobotModel model = planar_arm(0.4, 0.3);
  RobotState state(model);
  expect_throw_naming([&] { forward_kinematics_checked(model, state, Eigen::Vector2d(0.1, 0.2)); },
                      {"planar", "q has 2 entries", "3 movable joints"});
  expect_throw_naming([&] { forward_kinematics_checked(model, state, Eigen::Vector3d(0.1, NAN, 0.0)); },
                      {"q[1]", "joint 'j1'", "not finite"});
  expect_throw_naming([&] { point_jacobian_checked(model, state, 7, Eigen::Vector3d::Zero()); }, {"link index 7"});
  expect_throw_naming([&] { point_jacobian_checked(model, state, 1, Eigen::Vector3d(0, NAN, 0)); }, {"p_WQ"});
  expect_throw_naming([&] { joints_out_of_limits(model, Eigen::Vector2d::Zero()); }, {"q has 2 entries"});
}

TEST(Kinematics, OutOfLimitsReportedNotClamped) {
  const RobotModel model = load_urdf(kGen3, shared_packages());
  ASSERT_EQ(model.num_positions(), 7);
  // joint_2 is limited to +-2.24 rad (published Gen3 limits), joint_1 is
  // continuous.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[0] = 100.0;
  EXPECT_TRUE(within_limits(model, q));
  q[1] = 2.3;
  q[3] = -2.6;  // joint_4: +-2.57
  EXPECT_FALSE(within_limits(model, q));
  EXPECT_EQ(joints_out_of_limits(model, q), (std::vector<int>{1, 3}));
  q[4] = NAN;
  EXPECT_EQ(joints_out_of_limits(model, q), (std::vector<int>{1, 3, 4}));
  q[4] = 0.0;
  // Not clamped: the pose at 2.3 differs from the pose at the limit 2.24.
  RobotState at_value(model), at_limit(model);
  ASSERT_EQ(forward_kinematics(model, at_value, q), KinematicsStatus::kOk);
  q[1] = 2.24;
  q[3] = -2.57;
  ASSERT_EQ(forward_kinematics(model, at_limit, q), KinematicsStatus::kOk);
  EXPECT_GT((at_value.X_WL.back().translation() - at_limit.X_WL.back().translation()).norm(), 1e-3);
}

TEST(Kinematics, HotPathAllocatesNothing) {
  const RobotModel model = load_urdf(kPanda, shared_packages());
  RobotState state(model);
  std::mt19937_64 rng(3);
  std::vector<Eigen::VectorXd> qs;
  for (int n = 0; n < 100; ++n) qs.push_back(random_q(model, rng));
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.num_positions());
  double sum = 0.0;
  g_allocations = 0;
  g_counting = true;
  for (const Eigen::VectorXd& q : qs) {
    forward_kinematics(model, state, q);
    for (int l = 0; l < model.num_links(); ++l) {
      point_jacobian(model, state, l, state.X_WL[l].translation(), J);
      sum += J(0, 0);
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sum));
  // The counter does count: a heap vector with the counter armed.
  g_counting = true;
  std::vector<double> heap(16, 1.0);
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
  EXPECT_EQ(heap.size(), 16u);
}

}  // namespace
}  // namespace clearance
