// Our robot descriptions in robots/: they load; robots/gen3.urdf has the real
// Gen3's kinematics (forward kinematics of every link frame agrees with the
// published URDF's) and primitives that enclose every vertex of the real
// meshes; the mobile manipulator is two such arms on a box base.
//
// Gen3Description.FitOfRealMeshes prints the capsule fit the collision
// geometry of robots/gen3.urdf (and the arms of robots/mobile_manipulator.urdf)
// was written from, with the box and two-capsule alternatives (see
// robots/README.md).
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
#include <variant>
#include <vector>

#include "clearance/robot/kinematics.h"
#include "clearance/robot/mesh_fit.h"
#include "clearance/robot/urdf_loader.h"
#include "support/mesh_vertices.h"
#include "support/robot_configurations.h"

namespace clearance {
namespace {

namespace fs = std::filesystem;
const std::string kRobots = std::string(CLEARANCE_PUBLISHED_ROBOTS);
const std::string kRealGen3 =
    kRobots + "/kortex_description/arms/gen3/7dof/urdf/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf";
// The project root, from this file's path (CMake compiles it by absolute path).
const std::string kSourceDir = fs::path(__FILE__).parent_path().parent_path().parent_path().string();
const std::string kOurGen3 = kSourceDir + "/robots/gen3.urdf";
const std::string kMobile = kSourceDir + "/robots/dual_arm_box.urdf";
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

// A capsule as a URDF <cylinder>, which our loader reads as the capsule with
// the same radius and the core from -length/2 to +length/2 on the cylinder's
// z axis: origin at the core's midpoint, z along it, length = core length. A
// zero-length core (a sphere) is written as a <sphere>.
std::string urdf_collision(const Capsule& c) {
  char text[512];
  const Eigen::Vector3d d = c.p_WQ - c.p_WP;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (d.norm() > 0.0) X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
  X.translation() = 0.5 * (c.p_WP + c.p_WQ);
  const double radius = round_up_um(c.radius + kWriteMargin);
  if (d.norm() > 0.0) {
    std::snprintf(text, sizeof text, "<cylinder radius=\"%.6f\" length=\"%.6f\"/>", radius,
                  round_up_um(d.norm() + 2.0 * kWriteMargin));
  } else {
    std::snprintf(text, sizeof text, "<sphere radius=\"%.6f\"/>", radius);
  }
  const std::string geometry = text;
  const Eigen::Vector3d ypr = X.linear().eulerAngles(2, 1, 0);  // R = Rz(y) Ry(p) Rx(r), URDF's rpy
  const Eigen::Vector3d p = X.translation();
  std::snprintf(text, sizeof text,
                "    <collision>\n      <origin xyz=\"%.9f %.9f %.9f\" rpy=\"%.17g %.17g %.17g\"/>\n"
                "      <geometry>%s</geometry>\n    </collision>",
                p.x(), p.y(), p.z(), ypr[2] + 0.0, ypr[1] + 0.0, ypr[0] + 0.0, geometry.c_str());
  return text;
}

// Two capsules on a link pay for themselves (in volume, against a second
// shape to check in every query) only where together they take at most this
// fraction of the single capsule's volume. No Gen3 link reaches it (the best
// split saves 15%, see robots/README.md), so every link gets one capsule.
constexpr double kSplitGain = 0.75;
// Split planes tried: normal to each link axis and to the single capsule's
// core, at every 1/kSplitSteps of the mesh's extent along that normal.
constexpr int kSplitSteps = 20;

// The best split of a mesh into two capsules, one per side of a plane. A
// triangle crossing the plane goes to both sides, so every triangle lies whole
// inside one capsule (capsules are convex): the union covers the mesh's
// surface, not just its vertices.
struct CapsulePair {
  std::vector<Capsule> capsules;
  double volume = INFINITY;  ///< sum of both (bounds their union from above)
};

CapsulePair best_capsule_pair(const std::vector<Eigen::Vector3d>& vertices, const Capsule& single) {
  CapsulePair best;
  const Eigen::Vector3d core = single.p_WQ - single.p_WP;
  std::vector<Eigen::Vector3d> normals = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  if (core.norm() > 0.0) normals.push_back(core.normalized());
  for (const Eigen::Vector3d& n : normals) {
    double lo = INFINITY, hi = -INFINITY;
    for (const Eigen::Vector3d& v : vertices) lo = std::min(lo, n.dot(v)), hi = std::max(hi, n.dot(v));
    for (int step = 1; step < kSplitSteps; ++step) {
      const double cut = lo + (hi - lo) * step / kSplitSteps;
      std::vector<Eigen::Vector3d> below, above;
      for (std::size_t t = 0; t + 2 < vertices.size(); t += 3) {
        const double s0 = n.dot(vertices[t]), s1 = n.dot(vertices[t + 1]), s2 = n.dot(vertices[t + 2]);
        const auto first = vertices.begin() + static_cast<std::ptrdiff_t>(t);
        if (std::min({s0, s1, s2}) <= cut) below.insert(below.end(), first, first + 3);
        if (std::max({s0, s1, s2}) >= cut) above.insert(above.end(), first, first + 3);
      }
      if (below.empty() || above.empty()) continue;
      const Capsule a = fit_enclosing_capsule(below), b = fit_enclosing_capsule(above);
      const double volume = shape_volume(a) + shape_volume(b);
      if (volume < best.volume) best = CapsulePair{{a, b}, volume};
    }
  }
  return best;
}

// Largest over the triangles of the least over the shapes of the triangle's
// worst vertex excess: <= 0 iff every triangle has all three vertices inside
// one shape, so lies whole inside it (the shapes are convex).
double worst_triangle_excess(const std::vector<Eigen::Vector3d>& vertices, const std::vector<Shape>& shapes) {
  double worst = -INFINITY;
  for (std::size_t t = 0; t + 2 < vertices.size(); t += 3) {
    double least = INFINITY;
    for (const Shape& c : shapes) {
      least =
          std::min(least, std::max({excess(c, vertices[t]), excess(c, vertices[t + 1]), excess(c, vertices[t + 2])}));
    }
    worst = std::max(worst, least);
  }
  return worst;
}

void print_capsule(const char* label, const Capsule& c) {
  std::printf("    %s radius %.9f core %.9f P (%.6f %.6f %.6f) Q (%.6f %.6f %.6f) volume %.4e\n", label, c.radius,
              (c.p_WQ - c.p_WP).norm(), c.p_WP.x(), c.p_WP.y(), c.p_WP.z(), c.p_WQ.x(), c.p_WQ.y(), c.p_WQ.z(),
              shape_volume(c));
}

// Volumes by hand from a shape's parameters (not shape_volume): a capsule is
// a cylinder of its core's length plus a ball, a box 8 times its half extents.
double hand_volume(const Shape& shape) {
  constexpr double kPi = 3.14159265358979323846;
  if (const auto* c = std::get_if<Capsule>(&shape)) {
    return kPi * c->radius * c->radius * ((c->p_WQ - c->p_WP).norm() + 4.0 / 3.0 * c->radius);
  }
  if (const auto* s = std::get_if<Sphere>(&shape)) return 4.0 / 3.0 * kPi * std::pow(s->radius, 3);
  const Box& b = std::get<Box>(shape);
  return 8.0 * b.half_extents.prod();
}

// Volume a closed triangle soup encloses, by the divergence theorem: the sum
// of the signed tetrahedra (origin, v0, v1, v2) over outward-wound triangles.
double divergence_volume(const std::vector<Eigen::Vector3d>& triangle_vertices) {
  double six_v = 0.0;
  for (std::size_t t = 0; t + 2 < triangle_vertices.size(); t += 3) {
    six_v += triangle_vertices[t].dot(triangle_vertices[t + 1].cross(triangle_vertices[t + 2]));
  }
  return std::abs(six_v) / 6.0;
}

// Largest excess of any vertex over a shape (m): <= 0 iff it holds them all.
double worst_vertex_excess(const std::vector<Eigen::Vector3d>& vertices, const Shape& shape) {
  double worst = -INFINITY;
  for (const Eigen::Vector3d& v : vertices) worst = std::max(worst, excess(shape, v));
  return worst;
}

// The numbers robots/gen3.urdf's collision geometry was written from: per
// link the fit_enclosing_capsule of the real mesh (and the URDF lines), the
// fit_enclosing_box for comparison, and the best two-capsule split. Each fit
// is checked against the mesh itself, read from the STL without assimp (the
// Gen3's collision origins are all identity with scale 1, so the STL's
// coordinates are the link frame's): every vertex inside by point-in-shape
// algebra (mesh_vertices.h), volumes by hand formula, and the volumes ordered
// as containment demands: the mesh's own (divergence theorem on the STL's
// triangles) <= its convex hull's <= every enclosing primitive's.
TEST(Gen3Description, FitOfRealMeshes) {
  // Volumes from float vertices summed over ~1e5 triangles.
  constexpr double kVolumeRelTol = 1e-9;
  const RobotModel real = load_urdf(kRealGen3, UrdfOptions{{kRobots}});
  std::printf("fit_enclosing_capsule on the real Gen3 meshes (link frame, m, m^3):\n");
  int meshes = 0;
  for (const Link& link : real.links()) {
    for (std::size_t i = 0; i < link.collisions.size(); ++i) {
      const CollisionElement& c = link.collisions[i];
      if (c.part_index != 0) continue;  // the parts of one multi-primitive fit share the mesh
      ++meshes;
      SCOPED_TRACE(link.name);
      ASSERT_EQ(c.source, GeometrySource::kMesh);
      ASSERT_EQ(c.mesh_scale, Eigen::Vector3d::Ones());
      const std::vector<Eigen::Vector3d> vertices = read_binary_stl(c.mesh_file);
      ASSERT_EQ(static_cast<int>(vertices.size()) % 3, 0);
      const double mesh_volume = divergence_volume(vertices);
      EXPECT_GT(mesh_volume, 0.0);
      // The whole mesh's volumes, shared out over its parts.
      double source_volume = 0.0, hull_volume = 0.0;
      for (int k = 0; k < c.part_count; ++k) {
        source_volume += link.collisions[i + static_cast<std::size_t>(k)].source_volume;
        hull_volume += link.collisions[i + static_cast<std::size_t>(k)].mesh_hull_volume;
      }
      EXPECT_NEAR(source_volume, mesh_volume, kVolumeRelTol * mesh_volume);
      EXPECT_GE(hull_volume, mesh_volume * (1.0 - kVolumeRelTol));

      // The loaded model's primitives: every vertex inside one of the parts
      // (how the parts share a triangle crossing them is mesh_fit_test's).
      std::vector<Shape> parts;
      for (int k = 0; k < c.part_count; ++k) parts.push_back(link.collisions[i + static_cast<std::size_t>(k)].shape_L);
      double worst_outside_parts = -INFINITY;
      for (const Eigen::Vector3d& v : vertices) {
        double least = INFINITY;
        for (const Shape& part : parts) least = std::min(least, excess(part, v));
        worst_outside_parts = std::max(worst_outside_parts, least);
      }
      EXPECT_LE(worst_outside_parts, 0.0);
      double parts_volume = 0.0;
      for (int k = 0; k < c.part_count; ++k) {
        const CollisionElement& part = link.collisions[i + static_cast<std::size_t>(k)];
        EXPECT_NEAR(part.primitive_volume, hand_volume(part.shape_L), kVolumeRelTol * hand_volume(part.shape_L));
        parts_volume += hand_volume(part.shape_L);
      }

      const Capsule capsule = fit_enclosing_capsule(vertices);
      const Box box = fit_enclosing_box(vertices);
      const MeshFit fit = fit_enclosing_primitive(vertices);
      const CapsulePair pair = best_capsule_pair(vertices, capsule);
      for (const Shape& one : {Shape(capsule), Shape(box), fit.shape}) {
        EXPECT_LE(worst_vertex_excess(vertices, one), 0.0) << shape_name(one);
        // A convex shape holding every vertex holds the hull.
        EXPECT_LE(hull_volume, hand_volume(one) * (1.0 + kVolumeRelTol)) << shape_name(one);
      }
      EXPECT_LE(worst_triangle_excess(vertices, {pair.capsules.begin(), pair.capsules.end()}), 0.0);
      // fit_enclosing_primitive reports its shape's volume and is the smaller of the two.
      const double capsule_volume = hand_volume(capsule);
      const double box_volume = hand_volume(box);
      EXPECT_NEAR(fit.volume, hand_volume(fit.shape), kVolumeRelTol * fit.volume);
      EXPECT_NEAR(fit.best_capsule_volume, capsule_volume, kVolumeRelTol * capsule_volume);
      EXPECT_NEAR(fit.best_box_volume, box_volume, kVolumeRelTol * box_volume);
      EXPECT_NEAR(fit.volume, std::min(capsule_volume, box_volume), kVolumeRelTol * fit.volume);
      std::printf(
          "  %s: capsule volume %.4e, mesh encloses %.4e, tightness %.2f; box %.4e (tightness %.2f); "
          "best two capsules %.4e (%.0f%% of one)%s; loaded %d part(s) %.4e over hull %.4e\n",
          link.name.c_str(), capsule_volume, mesh_volume, capsule_volume / mesh_volume, box_volume,
          box_volume / mesh_volume, pair.volume, 100.0 * pair.volume / capsule_volume,
          pair.volume <= kSplitGain * capsule_volume ? ": SPLIT" : "", c.part_count, parts_volume, hull_volume);
      print_capsule("capsule", capsule);
      for (const Capsule& half : pair.capsules) print_capsule("split  ", half);
      if (pair.volume <= kSplitGain * capsule_volume) {
        for (const Capsule& half : pair.capsules) std::printf("%s\n", urdf_collision(half).c_str());
      } else {
        std::printf("%s\n", urdf_collision(capsule).c_str());
      }
    }
  }
  EXPECT_EQ(meshes, 8);  // base to bracelet: one mesh each in the published URDF
}

TEST(RobotDescriptions, Load) {
  const RobotModel gen3 = load_urdf(kOurGen3);
  EXPECT_EQ(gen3.name(), "gen3");
  EXPECT_EQ(gen3.num_links(), 9);
  EXPECT_EQ(gen3.num_positions(), 7);
  for (const Link& link : gen3.links()) {
    EXPECT_EQ(link.collisions.size(), link.name == "end_effector_link" ? 0u : 1u) << link.name;
    for (const CollisionElement& c : link.collisions) EXPECT_EQ(c.source, GeometrySource::kCylinder) << link.name;
  }
  const RobotModel mobile = load_urdf(kMobile);
  EXPECT_EQ(mobile.name(), "dual_arm_box");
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

// Conservative: every triangle of each real link mesh lies whole inside one
// of that link's capsules in robots/gen3.urdf (so every vertex, and the whole
// surface, is covered); tight: some vertex within the write margin (plus the
// 1 um rounding) of the surface of their union.
TEST(RobotDescriptions, Gen3PrimitivesEncloseRealMeshes) {
  const RobotModel ours = load_urdf(kOurGen3);
  const RobotModel real = load_urdf(kRealGen3, UrdfOptions{{kRobots}});
  int meshes = 0;
  std::printf("robots/gen3.urdf capsules vs the real meshes:\n");
  for (const Link& link : real.links()) {
    for (const CollisionElement& c : link.collisions) {
      if (c.part_index != 0) continue;  // one mesh, fitted with c.part_count parts
      ++meshes;
      double mesh_volume = 0.0;  // shared out over the parts
      for (const CollisionElement& part : link.collisions) mesh_volume += part.source_volume;
      const Link& mine = ours.links()[static_cast<std::size_t>(ours.link_index(link.name))];
      ASSERT_FALSE(mine.collisions.empty()) << link.name;
      std::vector<Shape> shapes;
      double volume = 0.0;
      for (const CollisionElement& prim : mine.collisions) {
        EXPECT_TRUE(std::holds_alternative<Capsule>(prim.shape_L)) << link.name;
        shapes.push_back(prim.shape_L);
        volume += prim.primitive_volume;
      }
      const std::vector<Eigen::Vector3d> vertices = read_binary_stl(c.mesh_file);
      EXPECT_LE(worst_triangle_excess(vertices, shapes), 0.0) << link.name;
      double worst = -INFINITY;  // over vertices of the least excess over the shapes
      for (const Eigen::Vector3d& v : vertices) {
        double least = INFINITY;
        for (const Shape& shape : shapes) least = std::min(least, excess(shape, v));
        worst = std::max(worst, least);
      }
      EXPECT_LE(worst, 0.0) << link.name;
      EXPECT_GE(worst, -4.0 * kWriteMargin) << link.name;
      std::printf(
          "  %-24s %zu capsule(s), volume %.4e m^3, mesh %.4e m^3, tightness %.2f, closest vertex %.2e m "
          "inside\n",
          link.name.c_str(), shapes.size(), volume, mesh_volume, volume / mesh_volume, -worst);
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
        if (k == 0) {
          for (std::size_t e = 0; e < mc.size(); ++e) {
            EXPECT_EQ(mc[e].primitive_volume, link.collisions[e].primitive_volume) << prefix << link.name;
            EXPECT_EQ(shape_name(mc[e].shape_L), std::string(shape_name(link.collisions[e].shape_L)));
          }
        }
      }
    }
  }
  EXPECT_LE(worst, kFkTolerance);
  // The arm base mesh's flat bottom lies on the mount plane (its link frame's
  // z = 0), so the lower cap centre of its capsule does: the cap dips one
  // radius into the base box, a pair never checked (adjacent links).
  const Capsule& left_base = std::get<Capsule>(
      mobile.links()[static_cast<std::size_t>(mobile.link_index("left_base_link"))].collisions[0].shape_L);
  EXPECT_NEAR(std::min(left_base.p_WP.z(), left_base.p_WQ.z()), 0.0, 1e-5);
}

}  // namespace
}  // namespace clearance
