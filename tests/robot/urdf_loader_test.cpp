// URDF loading: primitives mapped as documented, meshes fitted conservatively
// (every vertex of every mesh in robots/published inside its primitive, read
// back by an STL reader written here, independent of assimp), package and
// path resolution, and one test per bad input checking the message names the
// culprit.
#include "clearance/robot/urdf_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "clearance/robot/kinematics.h"
#include "support/expect_throw_naming.h"
#include "support/mesh_vertices.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

namespace fs = std::filesystem;
const std::string kRobots = std::string(CLEARANCE_PUBLISHED_ROBOTS);
const std::string kGen3 = kRobots + "/kortex_description/arms/gen3/7dof/urdf/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf";
const std::string kPandaDir = kRobots + "/example-robot-data/robots/panda_description";
const std::string kPanda = kPandaDir + "/urdf/panda.urdf";
const std::string kPandaCollision = kPandaDir + "/urdf/panda_collision.urdf";
const std::string kFingerStl = kPandaDir + "/meshes/collision/finger.stl";
constexpr double kPi = 3.14159265358979323846;
using testing::excess;
using testing::read_binary_stl;
using testing::TempDir;
constexpr auto expect_error_naming = testing::expect_throw_naming<UrdfError>;

// URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll), computed here independently.
Eigen::Matrix3d rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string one_link_urdf(const std::string& collisions) {
  return "<robot name=\"probe\"><link name=\"probe_link\">" + collisions + "</link></robot>";
}

UrdfOptions shared_packages() { return UrdfOptions{{kRobots}}; }

void expect_mesh_vertices_inside(const RobotModel& model, const Eigen::Isometry3d& X_LC, const Eigen::Vector3d& scale,
                                 int* mesh_count) {
  // A mesh may be fitted with several parts (consecutive elements, part_index
  // 0..part_count-1): every vertex must lie inside one of them.
  for (const Link& link : model.links()) {
    for (std::size_t e = 0; e < link.collisions.size(); ++e) {
      const CollisionElement& c = link.collisions[e];
      if (c.source != GeometrySource::kMesh || c.part_index != 0) continue;
      ++*mesh_count;
      ASSERT_LE(e + static_cast<std::size_t>(c.part_count), link.collisions.size()) << link.name;
      const std::vector<Eigen::Vector3d> vertices = read_binary_stl(c.mesh_file);
      ASSERT_FALSE(vertices.empty());
      double worst = -1.0;
      for (const Eigen::Vector3d& v : vertices) {
        double inside_best = INFINITY;
        for (int k = 0; k < c.part_count; ++k) {
          inside_best = std::min(inside_best, excess(link.collisions[e + static_cast<std::size_t>(k)].shape_L,
                                                     X_LC * scale.cwiseProduct(v)));
        }
        worst = std::max(worst, inside_best);
      }
      EXPECT_LE(worst, 0.0) << link.name << " " << c.mesh_file;
      // Tight: some vertex touches the primitive (within the margin), for a
      // single primitive (a part's extremes may be points cut from edges).
      if (c.part_count == 1) {
        EXPECT_GE(worst, -1e-8) << link.name << " " << c.mesh_file;
      }
      for (int k = 0; k < c.part_count; ++k) {
        const CollisionElement& part = link.collisions[e + static_cast<std::size_t>(k)];
        EXPECT_EQ(part.part_index, k) << link.name;
        EXPECT_EQ(part.mesh_file, c.mesh_file) << link.name;
        EXPECT_GE(part.primitive_volume, part.source_volume) << link.name;
      }
    }
  }
}

TEST(UrdfLoader, Gen3Model) {
  const RobotModel model = load_urdf(kGen3, shared_packages());
  EXPECT_EQ(model.name(), "GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12");
  ASSERT_EQ(model.num_links(), 9);
  ASSERT_EQ(model.num_joints(), 8);
  ASSERT_EQ(model.num_positions(), 7);
  EXPECT_EQ(model.links()[0].name, "base_link");
  EXPECT_EQ(model.links()[8].name, "end_effector_link");
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(model.joints()[model.joint_of_position(i)].name, "joint_" + std::to_string(i + 1));
  // Published limits (from the file): joint_2 +-2.24 rad, 1.3963 rad/s;
  // joint_1 continuous.
  const Joint& j2 = model.joints()[model.find_joint("joint_2")];
  EXPECT_EQ(j2.type, JointType::kRevolute);
  EXPECT_EQ(j2.limits.lower, -2.24);
  EXPECT_EQ(j2.limits.upper, 2.24);
  EXPECT_EQ(j2.limits.velocity, 1.3963);
  const Joint& j1 = model.joints()[model.find_joint("joint_1")];
  EXPECT_EQ(j1.type, JointType::kContinuous);
  EXPECT_TRUE(std::isinf(j1.limits.lower) && j1.limits.lower < 0 && std::isinf(j1.limits.upper));
  EXPECT_EQ(model.joints()[model.find_joint("end_effector")].type, JointType::kFixed);
  EXPECT_EQ(model.joints()[model.find_joint("end_effector")].q_index, -1);
  // joint_1 origin: xyz 0 0 0.15643.
  EXPECT_EQ(j1.X_PJ.translation(), Eigen::Vector3d(0, 0, 0.15643));
  // Adjacent pairs among the 8 links with geometry (end_effector_link has
  // none): the 7 parent-child pairs of the chain.
  EXPECT_EQ(model.disabled_pairs().size(), 7u);
  EXPECT_TRUE(model.is_disabled(model.link_index("shoulder_link"), model.link_index("base_link")));
  EXPECT_FALSE(model.is_disabled(model.link_index("base_link"), model.link_index("forearm_link")));

  int meshes = 0;
  expect_mesh_vertices_inside(model, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Ones(), &meshes);
  EXPECT_EQ(meshes, 8);
  std::printf("Gen3 fitted primitives (tightness = primitive volume / mesh enclosed volume; / mesh AABB volume):\n");
  for (const Link& link : model.links()) {
    for (const CollisionElement& c : link.collisions) {
      std::printf("  %-24s %-7s %6d vertices  primitive %.3e m^3  mesh %.3e m^3  tightness %.2f  vs AABB %.2f",
                  link.name.c_str(), shape_name(c.shape_L), c.mesh_vertices, c.primitive_volume, c.source_volume,
                  c.primitive_volume / c.source_volume, c.primitive_volume / c.mesh_aabb_volume);
      if (const auto* cap = std::get_if<Capsule>(&c.shape_L)) {
        std::printf("  radius %.4f m  core %.4f m", cap->radius, (cap->p_WQ - cap->p_WP).norm());
      } else if (const auto* box = std::get_if<Box>(&c.shape_L)) {
        std::printf("  half extents %.4f %.4f %.4f m", box->half_extents.x(), box->half_extents.y(),
                    box->half_extents.z());
      }
      std::printf("\n");
    }
  }
}

TEST(UrdfLoader, PandaMeshesAndPrimitives) {
  const RobotModel model = load_urdf(kPanda, shared_packages());
  EXPECT_EQ(model.num_positions(), 9);  // 7 arm joints + 2 fingers (mimic ignored)
  int meshes = 0;
  expect_mesh_vertices_inside(model, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Ones(), &meshes);
  EXPECT_EQ(meshes, 9);
  const Link& finger = model.links()[model.link_index("panda_leftfinger")];
  ASSERT_EQ(finger.collisions.size(), 4u);
  for (const CollisionElement& c : finger.collisions) EXPECT_EQ(c.source, GeometrySource::kBox);
  EXPECT_EQ(finger.collisions[0].name, "panda_leftfinger/collision_0");
  // Screw mount: box size 22e-3 15e-3 20e-3 at xyz 0 18.5e-3 11e-3.
  const Box& mount = std::get<Box>(finger.collisions[0].shape_L);
  EXPECT_TRUE(mount.half_extents.isApprox(Eigen::Vector3d(11e-3, 7.5e-3, 10e-3), 1e-15));
  EXPECT_TRUE(mount.X_WB.translation().isApprox(Eigen::Vector3d(0, 18.5e-3, 11e-3), 1e-15));
  const JointLimits& f = model.joints()[model.find_joint("panda_finger_joint2")].limits;
  EXPECT_EQ(f.lower, 0.0);
  EXPECT_EQ(f.upper, 0.04);

  const RobotModel prim = load_urdf(kPandaCollision, shared_packages());
  int capsules = 0, spheres = 0;
  for (const Link& link : prim.links()) {
    for (const CollisionElement& c : link.collisions) {
      capsules += c.source == GeometrySource::kCylinder;
      spheres += c.source == GeometrySource::kSphere;
      EXPECT_NE(c.source, GeometrySource::kMesh);
    }
  }
  EXPECT_GT(capsules, 0);
  EXPECT_EQ(spheres, 2 * capsules);  // README: cylinders with a sphere at each end
  std::printf("panda_collision.urdf: %d cylinders -> capsules, %d spheres\n", capsules, spheres);
}

// Every STL under robots/published, loaded through a URDF written here with a
// rotated, offset origin and a non-uniform scale.
TEST(UrdfLoader, EveryMeshVertexInsideItsFit) {
  TempDir dir;
  std::vector<std::string> meshes;
  for (const auto& entry : fs::recursive_directory_iterator(kRobots)) {
    std::string ext = entry.path().extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (entry.is_regular_file() && ext == ".stl") meshes.push_back(entry.path().string());
  }
  ASSERT_EQ(meshes.size(), 18u);
  const Eigen::Vector3d scale(0.5, 1.0, 2.0);
  Eigen::Isometry3d X_LC = Eigen::Isometry3d::Identity();
  X_LC.linear() = rpy(0.3, -0.5, 1.1);
  X_LC.translation() = Eigen::Vector3d(0.01, -0.02, 0.3);
  for (const std::string& mesh : meshes) {
    for (const bool transformed : {false, true}) {
      const std::string collision =
          transformed
              ? "<collision><origin xyz=\"0.01 -0.02 0.3\" rpy=\"0.3 -0.5 1.1\"/><geometry><mesh filename=\"file://" +
                    mesh + "\" scale=\"0.5 1 2\"/></geometry></collision>"
              : "<collision><geometry><mesh filename=\"file://" + mesh + "\"/></geometry></collision>";
      const RobotModel model = load_urdf(dir.write("mesh.urdf", one_link_urdf(collision)));
      int count = 0;
      SCOPED_TRACE(mesh);
      if (transformed) {
        expect_mesh_vertices_inside(model, X_LC, scale, &count);
      } else {
        expect_mesh_vertices_inside(model, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Ones(), &count);
      }
      EXPECT_EQ(count, 1);
    }
  }
}

TEST(UrdfLoader, PrimitivesMapAsDocumented) {
  TempDir dir;
  const std::string path = dir.write(
      "prims.urdf",
      one_link_urdf("<collision name=\"ball\"><origin xyz=\"1 2 3\"/><geometry><sphere radius=\"0.1\"/></geometry>"
                    "</collision>"
                    "<collision><origin rpy=\"0 0 1.5707963267948966\"/><geometry><box size=\"0.2 0.4 0.6\"/>"
                    "</geometry></collision>"
                    "<collision name=\"can\"><origin xyz=\"0 0 1\" rpy=\"1.5707963267948966 0 0\"/><geometry>"
                    "<cylinder radius=\"0.05\" length=\"0.3\"/></geometry></collision>"
                    "<visual><geometry><sphere radius=\"9\"/></geometry></visual>"));
  const RobotModel model = load_urdf(path);
  const std::vector<CollisionElement>& c = model.links()[0].collisions;
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].name, "ball");
  EXPECT_EQ(c[1].name, "probe_link/collision_1");
  const Sphere& ball = std::get<Sphere>(c[0].shape_L);
  EXPECT_EQ(ball.p_WC, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(ball.radius, 0.1);
  const Box& box = std::get<Box>(c[1].shape_L);
  EXPECT_TRUE(box.half_extents.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-15));
  EXPECT_TRUE(box.X_WB.linear().isApprox(rpy(0, 0, kPi / 2), 1e-15));
  // Cylinder axis z rotated by roll pi/2 becomes -y; core from cap centre to
  // cap centre.
  const Capsule& can = std::get<Capsule>(c[2].shape_L);
  EXPECT_EQ(can.radius, 0.05);
  EXPECT_LE((can.p_WP - Eigen::Vector3d(0, 0.15, 1)).norm(), 1e-15);
  EXPECT_LE((can.p_WQ - Eigen::Vector3d(0, -0.15, 1)).norm(), 1e-15);
  EXPECT_NEAR(c[2].source_volume, kPi * 0.05 * 0.05 * 0.3, 1e-18);
  // The capsule encloses the cylinder: rim points of both caps and the side.
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * kPi * k / 64;
    for (const double z : {-0.15, 0.0, 0.15}) {
      const Eigen::Vector3d p_C(0.05 * std::cos(a), 0.05 * std::sin(a), z);
      const Eigen::Vector3d p_L = rpy(kPi / 2, 0, 0) * p_C + Eigen::Vector3d(0, 0, 1);
      EXPECT_LE(excess(can, p_L), 1e-15);
    }
  }
}

TEST(UrdfLoader, PathResolution) {
  TempDir dir;
  fs::create_directories(dir.path / "meshes");
  fs::copy_file(kFingerStl, dir.path / "meshes" / "finger.stl");
  const std::string mesh = "<collision><geometry><mesh filename=\"%s\"/></geometry></collision>";
  auto urdf_with = [&](const std::string& filename) {
    std::string c = mesh;
    c.replace(c.find("%s"), 2, filename);
    return one_link_urdf(c);
  };
  // Relative to the URDF's folder.
  // (the finger is fitted with one or more parts: mesh_fit_test checks how many)
  EXPECT_FALSE(load_urdf(dir.write("urdf/rel.urdf", urdf_with("../meshes/finger.stl"))).links()[0].collisions.empty());
  // file:// and absolute.
  EXPECT_NO_THROW(load_urdf(dir.write("abs.urdf", urdf_with("file://" + kFingerStl))));
  EXPECT_NO_THROW(load_urdf(dir.write("abs2.urdf", urdf_with(kFingerStl))));
  // A package root given as the package folder itself.
  EXPECT_NO_THROW(load_urdf(kGen3, UrdfOptions{{kRobots + "/kortex_description"}}));
  // ROS_PACKAGE_PATH, after an entry that does not hold the package.
  const char* saved = std::getenv("ROS_PACKAGE_PATH");
  const std::string saved_value = saved ? saved : "";
  setenv("ROS_PACKAGE_PATH", (dir.path.string() + ":" + kRobots).c_str(), 1);
  EXPECT_EQ(load_urdf(kGen3).num_links(), 9);
  if (saved) {
    setenv("ROS_PACKAGE_PATH", saved_value.c_str(), 1);
  } else {
    unsetenv("ROS_PACKAGE_PATH");
  }
}

// ---- bad input: each message names the file and the culprit ----

TEST(UrdfLoaderErrors, MissingAndMalformedFile) {
  TempDir dir;
  const std::string missing = (dir.path / "nope.urdf").string();
  expect_error_naming([&] { load_urdf(missing); }, {missing, "cannot open"});
  const std::string bad = dir.write("bad.urdf", "<robot name=\"r\"><link name=\"a\">");
  expect_error_naming([&] { load_urdf(bad); }, {bad, "malformed"});
  const std::string not_urdf = dir.write("html.urdf", "<html></html>");
  expect_error_naming([&] { load_urdf(not_urdf); }, {not_urdf, "malformed"});
}

TEST(UrdfLoaderErrors, MissingUnreadableEmptyMesh) {
  TempDir dir;
  const std::string garbage = dir.write("garbage.stl", "this is not a mesh at all, just forty bytes of text");
  const std::string empty = dir.write("empty.stl", "solid empty\nendsolid empty\n");
  auto with_mesh = [&](const std::string& file) {
    return dir.write("m.urdf", one_link_urdf("<collision name=\"shell\"><geometry><mesh filename=\"" + file +
                                             "\"/></geometry></collision>"));
  };
  std::string path = with_mesh("missing.stl");
  expect_error_naming([&] { load_urdf(path); }, {path, "probe_link", "shell", "missing.stl", "not found"});
  path = with_mesh("garbage.stl");
  expect_error_naming([&] { load_urdf(path); }, {path, "probe_link", garbage, "cannot read mesh"});
  path = with_mesh("empty.stl");
  expect_error_naming([&] { load_urdf(path); }, {path, "probe_link", empty, "no vertices"});
}

TEST(UrdfLoaderErrors, UnknownPackage) {
  TempDir dir;
  const std::string path = dir.write(
      "p.urdf",
      one_link_urdf("<collision><geometry><mesh filename=\"package://no_such_pkg/m.stl\"/></geometry></collision>"));
  expect_error_naming([&] { load_urdf(path, UrdfOptions{{kRobots}}); },
                      {path, "probe_link", "unknown package 'no_such_pkg'", kRobots});
  // Known package, missing file.
  const std::string path2 = dir.write(
      "p2.urdf", one_link_urdf("<collision><geometry><mesh filename=\"package://kortex_description/none.stl\"/>"
                               "</geometry></collision>"));
  expect_error_naming([&] { load_urdf(path2, UrdfOptions{{kRobots}}); },
                      {path2, "probe_link", "none.stl", "not found"});
}

TEST(UrdfLoaderErrors, BadDimensions) {
  TempDir dir;
  const std::string stl = "file://" + kFingerStl;
  struct Case {
    const char* name;
    std::string geometry;
    std::vector<std::string> words;
  };
  const std::vector<Case> cases = {
      {"zero sphere radius", "<sphere radius=\"0\"/>", {"sphere radius", "zero or negative"}},
      {"negative sphere radius", "<sphere radius=\"-0.1\"/>", {"sphere radius", "-0.1"}},
      {"NaN sphere radius", "<sphere radius=\"nan\"/>", {"radius [nan]", "probe_link"}},
      {"infinite box size", "<box size=\"1 inf 1\"/>", {"probe_link"}},
      {"negative box size", "<box size=\"0.1 0.2 -0.3\"/>", {"box size z", "-0.3"}},
      {"zero cylinder length", "<cylinder radius=\"0.1\" length=\"0\"/>", {"cylinder length"}},
      {"negative cylinder radius", "<cylinder radius=\"-0.1\" length=\"1\"/>", {"cylinder radius"}},
      {"NaN cylinder length", "<cylinder radius=\"0.1\" length=\"nan\"/>", {"length", "probe_link"}},
      // A negative scale mirrors (mesh_loader_test); zero has no meaning.
      {"zero mesh scale", "<mesh filename=\"" + stl + "\" scale=\"1 0 1\"/>", {"mesh scale y is zero", "finger.stl"}},
      {"infinite mesh scale", "<mesh filename=\"" + stl + "\" scale=\"-1 1 inf\"/>", {"Mesh scale", "[inf]"}},
      {"NaN mesh scale", "<mesh filename=\"" + stl + "\" scale=\"1 1 nan\"/>", {"probe_link"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path =
        dir.write("d.urdf", one_link_urdf("<collision><geometry>" + c.geometry + "</geometry></collision>"));
    std::vector<std::string> words = c.words;
    words.push_back(path);
    words.push_back("probe_link");
    expect_error_naming([&] { load_urdf(path); }, words);
  }
}

TEST(UrdfLoaderErrors, BadJoints) {
  TempDir dir;
  auto two_links = [&](const std::string& joint) {
    return dir.write("j.urdf", "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>" + joint + "</robot>");
  };
  std::string path =
      two_links("<joint name=\"float_j\" type=\"floating\"><parent link=\"a\"/><child link=\"b\"/></joint>");
  expect_error_naming([&] { load_urdf(path); }, {path, "float_j", "not supported"});
  path = two_links(
      "<joint name=\"rev_j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>"
      "<limit lower=\"1\" upper=\"-1\" velocity=\"1\" effort=\"1\"/></joint>");
  expect_error_naming([&] { load_urdf(path); }, {path, "rev_j", "lower > upper"});
  path = two_links(
      "<joint name=\"rev_j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>"
      "<limit lower=\"-1\" upper=\"1\" velocity=\"-2\" effort=\"1\"/></joint>");
  expect_error_naming([&] { load_urdf(path); }, {path, "rev_j", "velocity"});
  path = two_links(
      "<joint name=\"rev_j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"0 nan 0\"/>"
      "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>");
  expect_error_naming([&] { load_urdf(path); }, {path, "malformed"});
}

}  // namespace
}  // namespace clearance
