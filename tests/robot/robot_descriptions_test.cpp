// Our robot descriptions in robots/: they load; robots/gen3.urdf has the real
// Gen3's kinematics (forward kinematics of every link frame agrees with the
// published URDF's) and primitives that enclose every vertex of the real
// meshes; the mobile manipulator is two such arms on a box base.
//
// Gen3Description.FitOfRealMeshes prints the fit the collision sizes of
// robots/gen3.urdf were written from (see robots/README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "clearance/robot/kinematics.h"
#include "clearance/robot/mesh_fit.h"
#include "clearance/robot/urdf_loader.h"
#include "support/mesh_vertices.h"
#include "support/robot_configurations.h"

namespace clearance {
namespace {

namespace fs = std::filesystem;
const std::string kRobots = std::string(CLEARANCE_SHARED_DIR) + "/robots";
const std::string kRealGen3 =
    kRobots + "/kortex_description/arms/gen3/7dof/urdf/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf";
// The project root, from this file's path (CMake compiles it by absolute path).
const std::string kSourceDir = fs::path(__FILE__).parent_path().parent_path().parent_path().string();
const std::string kOurGen3 = kSourceDir + "/robots/gen3.urdf";
const std::string kMobile = kSourceDir + "/robots/mobile_manipulator.urdf";
using testing::excess;
using testing::random_q;
using testing::read_binary_stl;
using testing::rotation_angle;

// Same double-precision joint origins composed in the same order: only the
// rounding of the two parses can differ.
constexpr double kFkTolerance = 1e-12;
constexpr int kConfigurations = 10000;

// The fit written as a URDF <collision>: sizes grown by kWriteMargin and
// rounded up to 1 um, centres to 1 nm, angles in full precision, so that the
// written primitive still holds every vertex.
constexpr double kWriteMargin = 1e-6;
double round_up_um(double x) { return std::ceil(x * 1e6) / 1e6; }

std::string urdf_collision(const Shape& shape) {
  char text[512];
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::string geometry;
  if (const auto* b = std::get_if<Box>(&shape)) {
    X = b->X_WB;
    const Eigen::Vector3d size = 2.0 * (b->half_extents.array() + kWriteMargin);
    std::snprintf(text, sizeof text, "<box size=\"%.6f %.6f %.6f\"/>", round_up_um(size.x()), round_up_um(size.y()),
                  round_up_um(size.z()));
    geometry = text;
  } else if (const auto* c = std::get_if<Capsule>(&shape)) {
    // URDF cylinder along its z axis; our loader maps it to the capsule with
    // the same radius and core from cap centre to cap centre.
    const Eigen::Vector3d d = c->p_WQ - c->p_WP;
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
    X.translation() = 0.5 * (c->p_WP + c->p_WQ);
    std::snprintf(text, sizeof text, "<cylinder radius=\"%.6f\" length=\"%.6f\"/>",
                  round_up_um(c->radius + kWriteMargin), round_up_um(d.norm() + 2.0 * kWriteMargin));
    geometry = text;
  }
  const Eigen::Vector3d ypr = X.linear().eulerAngles(2, 1, 0);  // R = Rz(y) Ry(p) Rx(r), URDF's rpy
  const Eigen::Vector3d p = X.translation();
  std::snprintf(text, sizeof text,
                "      <collision>\n        <origin xyz=\"%.9f %.9f %.9f\" rpy=\"%.17g %.17g %.17g\"/>\n"
                "        <geometry>%s</geometry>\n      </collision>",
                p.x(), p.y(), p.z(), ypr[2] + 0.0, ypr[1] + 0.0, ypr[0] + 0.0, geometry.c_str());
  return text;
}

TEST(Gen3Description, FitOfRealMeshes) {
  const RobotModel real = load_urdf(kRealGen3, UrdfOptions{{kRobots}});
  std::printf("fit_enclosing_primitive on the real Gen3 meshes (link frame, m):\n");
  for (const Link& link : real.links()) {
    for (const CollisionElement& c : link.collisions) {
      const std::vector<Eigen::Vector3d> vertices = read_binary_stl(c.mesh_file);
      const MeshFit fit = fit_enclosing_primitive(vertices);
      double worst = -1.0;
      for (const Eigen::Vector3d& v : vertices) worst = std::max(worst, excess(fit.shape, v));
      EXPECT_LE(worst, 0.0) << link.name;
      std::printf("  %-24s %s  volume %.4e (best box %.4e, best capsule %.4e), mesh encloses %.4e\n", link.name.c_str(),
                  shape_name(fit.shape), fit.volume, fit.best_box_volume, fit.best_capsule_volume, c.source_volume);
      std::printf("%s\n", urdf_collision(fit.shape).c_str());
    }
  }
}

TEST(RobotDescriptions, Load) {
  const RobotModel gen3 = load_urdf(kOurGen3);
  EXPECT_EQ(gen3.name(), "gen3");
  EXPECT_EQ(gen3.num_links(), 9);
  EXPECT_EQ(gen3.num_positions(), 7);
  for (const Link& link : gen3.links()) {
    EXPECT_EQ(link.collisions.size(), link.name == "end_effector_link" ? 0u : 1u) << link.name;
    for (const CollisionElement& c : link.collisions) EXPECT_NE(c.source, GeometrySource::kMesh) << link.name;
  }
  const RobotModel mobile = load_urdf(kMobile);
  EXPECT_EQ(mobile.name(), "mobile_manipulator");
  EXPECT_EQ(mobile.num_links(), 19);
  EXPECT_EQ(mobile.num_positions(), 14);
  EXPECT_EQ(mobile.links()[0].name, "base_link");  // the root: its planar pose is the monitor's input
  // The base: a 0.66 x 0.60 x 0.30 m box standing on the floor (z = 0).
  ASSERT_EQ(mobile.links()[0].collisions.size(), 1u);
  const Box& base = std::get<Box>(mobile.links()[0].collisions[0].shape_L);
  EXPECT_TRUE(base.half_extents.isApprox(Eigen::Vector3d(0.33, 0.30, 0.15), 1e-15));
  EXPECT_TRUE(base.X_WB.translation().isApprox(Eigen::Vector3d(0, 0, 0.15), 1e-15));
}

// Every link frame of robots/gen3.urdf against the published Gen3 URDF, by
// name, on random configurations within the limits.
TEST(RobotDescriptions, Gen3KinematicsMatchPublished) {
  const RobotModel ours = load_urdf(kOurGen3);
  const RobotModel real = load_urdf(kRealGen3, UrdfOptions{{kRobots}});
  ASSERT_EQ(ours.num_links(), real.num_links());
  ASSERT_EQ(ours.num_positions(), real.num_positions());
  for (int j = 0; j < real.num_joints(); ++j) {
    const Joint& a = ours.joints()[static_cast<std::size_t>(j)];
    const Joint& b = real.joints()[static_cast<std::size_t>(j)];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.type, b.type) << a.name;
    EXPECT_EQ(a.q_index, b.q_index) << a.name;
    EXPECT_EQ(a.limits.lower, b.limits.lower) << a.name;
    EXPECT_EQ(a.limits.upper, b.limits.upper) << a.name;
    EXPECT_EQ(a.limits.velocity, b.limits.velocity) << a.name;
  }
  RobotState s_ours(ours), s_real(real);
  std::mt19937_64 rng(20240603);
  double worst_p = 0.0, worst_R = 0.0;
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = random_q(real, rng);
    forward_kinematics_checked(ours, s_ours, q);
    forward_kinematics_checked(real, s_real, q);
    for (int i = 0; i < real.num_links(); ++i) {
      const int o = ours.link_index(real.links()[static_cast<std::size_t>(i)].name);
      const Eigen::Isometry3d& A = s_ours.X_WL[static_cast<std::size_t>(o)];
      const Eigen::Isometry3d& B = s_real.X_WL[static_cast<std::size_t>(i)];
      worst_p = std::max(worst_p, (A.translation() - B.translation()).norm());
      worst_R = std::max(worst_R, rotation_angle(A.linear(), B.linear()));
    }
  }
  std::printf("robots/gen3.urdf vs published Gen3 over %d configurations: %.3g m, %.3g rad\n", kConfigurations, worst_p,
              worst_R);
  EXPECT_LE(worst_p, kFkTolerance);
  EXPECT_LE(worst_R, kFkTolerance);
}

// Conservative: every vertex of each real link mesh lies inside that link's
// primitive in robots/gen3.urdf; tight: some vertex within the write margin
// (plus the 1 um rounding) of its surface.
TEST(RobotDescriptions, Gen3PrimitivesEncloseRealMeshes) {
  const RobotModel ours = load_urdf(kOurGen3);
  const RobotModel real = load_urdf(kRealGen3, UrdfOptions{{kRobots}});
  int meshes = 0;
  std::printf("robots/gen3.urdf primitives vs the real meshes:\n");
  for (const Link& link : real.links()) {
    for (const CollisionElement& c : link.collisions) {
      ++meshes;
      const Link& mine = ours.links()[static_cast<std::size_t>(ours.link_index(link.name))];
      ASSERT_EQ(mine.collisions.size(), 1u) << link.name;
      const CollisionElement& prim = mine.collisions[0];
      double worst = -1.0;
      for (const Eigen::Vector3d& v : read_binary_stl(c.mesh_file)) worst = std::max(worst, excess(prim.shape_L, v));
      EXPECT_LE(worst, 0.0) << link.name;
      EXPECT_GE(worst, -4.0 * kWriteMargin) << link.name;
      std::printf("  %-24s %-7s volume %.4e m^3, mesh %.4e m^3, tightness %.2f, closest vertex %.2e m inside\n",
                  link.name.c_str(), shape_name(prim.shape_L), prim.primitive_volume, c.source_volume,
                  prim.primitive_volume / c.source_volume, -worst);
    }
  }
  EXPECT_EQ(meshes, 8);
}

// Each arm of the mobile manipulator is robots/gen3.urdf mounted on the top
// face at y = +-0.15 m: link frames and primitives are the Gen3's, moved by
// the mount, for random configurations of both arms.
TEST(RobotDescriptions, MobileManipulatorArmsAreMountedGen3s) {
  const RobotModel mobile = load_urdf(kMobile);
  const RobotModel gen3 = load_urdf(kOurGen3);
  RobotState s_mobile(mobile), s_gen3(gen3);
  std::mt19937_64 rng(7);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd q = random_q(mobile, rng);
    forward_kinematics_checked(mobile, s_mobile, q);
    for (const auto& [prefix, y] :
         {std::make_pair(std::string("left_"), 0.15), std::make_pair(std::string("right_"), -0.15)}) {
      Eigen::VectorXd q_arm(gen3.num_positions());
      for (int i = 0; i < gen3.num_positions(); ++i) {
        const std::string& name = gen3.joints()[static_cast<std::size_t>(gen3.joint_of_position(i))].name;
        q_arm[i] = q[mobile.joints()[static_cast<std::size_t>(mobile.find_joint(prefix + name))].q_index];
      }
      forward_kinematics_checked(gen3, s_gen3, q_arm);
      const Eigen::Isometry3d X_WM(Eigen::Translation3d(0.0, y, 0.30));
      for (int i = 0; i < gen3.num_links(); ++i) {
        const Link& link = gen3.links()[static_cast<std::size_t>(i)];
        const int m = mobile.link_index(prefix + link.name);
        const Eigen::Isometry3d expected = X_WM * s_gen3.X_WL[static_cast<std::size_t>(i)];
        worst = std::max(worst, (s_mobile.X_WL[static_cast<std::size_t>(m)].matrix() - expected.matrix()).norm());
        const auto& mc = mobile.links()[static_cast<std::size_t>(m)].collisions;
        ASSERT_EQ(mc.size(), link.collisions.size()) << prefix << link.name;
        if (k == 0 && !mc.empty()) {
          EXPECT_EQ(mc[0].primitive_volume, link.collisions[0].primitive_volume);
        }
      }
    }
  }
  EXPECT_LE(worst, kFkTolerance);
  // The two arm bases stand on the top face, 0.30 m apart.
  const Box& left_base = std::get<Box>(
      mobile.links()[static_cast<std::size_t>(mobile.link_index("left_base_link"))].collisions[0].shape_L);
  EXPECT_NEAR(left_base.X_WB.translation().z() - left_base.half_extents.z(), 0.0, 1e-5);  // its bottom at the mount
}

}  // namespace
}  // namespace clearance
