// Real meshes in FCL (fcl_mesh.h) and the price of fitting them: on the real
// Kinova Gen3, the distance from an obstacle to a link's fitted primitive is
// never more than FCL's distance to the link's mesh, and the test reports how
// much less it is, per link.
//
// Why it must hold: the fit's parts (one primitive, or several for a
// multi-primitive fit) cover every mesh triangle, so their union contains the
// mesh surface, and a superset is never farther from an obstacle. FCL
// measures to the mesh triangles independently of our kernels and of the fit.

#include "clearance/adapters/fcl_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/robot/kinematics.h"
#include "clearance/robot/mesh_loader.h"
#include "clearance/robot/robot_state.h"
#include "clearance/robot/urdf_loader.h"
#include "support/expect_throw_naming.h"
#include "support/mesh_vertices.h"
#include "support/random_motion.h"
#include "support/robot_configurations.h"
#include "support/temp_files.h"

namespace clearance::fcl_adapter {
namespace {

using clearance::testing::excess;
using clearance::testing::expect_throw_naming;
using clearance::testing::random_isometry;
using clearance::testing::random_q;
using clearance::testing::read_binary_stl;
using clearance::testing::transformed;
using Eigen::Vector3d;

const std::string kRobots = std::string(CLEARANCE_PUBLISHED_ROBOTS);
const std::string kGen3Urdf = kRobots + "/kortex_description/arms/gen3/7dof/urdf/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf";
const std::string kGen3Meshes = kRobots + "/kortex_description/arms/gen3/7dof/meshes";

// FCL's triangle distances: sphere-triangle is a closed form, box-triangle
// GJK stopped at distance_tolerance 1e-9; both far inside this (m).
constexpr double kFclTol = 1e-6;
// Our kernels are exact up to rounding of metre-scale coordinates (m).
constexpr double kOurTol = 1e-9;

Eigen::Isometry3d translation(const Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// One triangle in the plane z = 0 of its frame M: (0,0,0), (1,0,0), (0,1,0).
TriangleMesh unit_triangle() {
  TriangleMesh m;
  m.vertices = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0)};
  m.triangles = {0, 1, 2};
  return m;
}

TEST(LoadMesh, MatchesAnIndependentStlReaderWithScale) {
  const std::string stl = kGen3Meshes + "/forearm_link.STL";
  const std::vector<Vector3d> soup = read_binary_stl(stl);  // 3 vertices per triangle
  const Vector3d scale(0.5, 1.0, 2.0);
  const TriangleMesh mesh = load_mesh(stl, scale);
  ASSERT_EQ(mesh.triangles.size(), soup.size());
  ASSERT_FALSE(mesh.vertices.empty());
  // Triangle by triangle, the indexed corners are the STL's corners scaled
  // (both read the same float32 values; scaling by 0.5, 1, 2 is exact).
  for (std::size_t i = 0; i < soup.size(); ++i) {
    const int v = mesh.triangles[i];
    ASSERT_GE(v, 0);
    ASSERT_LT(v, static_cast<int>(mesh.vertices.size()));
    ASSERT_EQ(mesh.vertices[static_cast<std::size_t>(v)], scale.cwiseProduct(soup[i])) << "corner " << i;
  }
  // Identical corners are merged.
  EXPECT_LT(mesh.vertices.size(), soup.size());
}

TEST(LoadMesh, ErrorsNameTheFile) {
  clearance::testing::TempDir dir("fcl_mesh_test");
  const std::string missing = (dir.path / "missing.stl").string();
  expect_throw_naming<MeshError>([&] { load_mesh(missing); }, {"load_mesh", missing, "cannot read mesh"});
  const std::string garbage = dir.write("garbage.stl", "this is not a mesh at all, just forty bytes of text");
  expect_throw_naming<MeshError>([&] { load_mesh(garbage); }, {garbage, "cannot read mesh"});
  const std::string stl = kGen3Meshes + "/base_link.STL";
  expect_throw_naming<MeshError>([&] { load_mesh(stl, Vector3d(1, 0, 1)); }, {stl, "scale"});
  expect_throw_naming<MeshError>([&] { load_mesh(stl, Vector3d(1, 1, NAN)); }, {stl, "scale"});
}

TEST(FclMesh, HandDerivedDistancesToOneTriangle) {
  const auto mesh = make_mesh_geometry(unit_triangle());
  std::mt19937_64 rng(7);
  for (int m = 0; m <= 10; ++m) {
    SCOPED_TRACE("motion " + std::to_string(m));
    const Eigen::Isometry3d X_WM = m == 0 ? Eigen::Isometry3d::Identity() : random_isometry(rng, 2.0);
    for (Solver solver : {Solver::kIndep, Solver::kLibccd}) {
      // Above the interior: height 0.5 minus radius 0.1, or minus the box's
      // half height 0.1 (the box is axis-aligned in M).
      EXPECT_NEAR(fcl_mesh_distance(mesh, X_WM, Sphere(X_WM * Vector3d(0.2, 0.2, 0.5), 0.1), solver), 0.4, kFclTol);
      Box box(X_WM * translation(Vector3d(0.2, 0.2, 0.5)), Vector3d(0.1, 0.05, 0.1));
      EXPECT_NEAR(fcl_mesh_distance(mesh, X_WM, box, solver), 0.4, kFclTol);
      // Beyond the vertex (1, 0, 0) along +x: 0.5 - 0.2.
      EXPECT_NEAR(fcl_mesh_distance(mesh, X_WM, Sphere(X_WM * Vector3d(1.5, 0.0, 0.0), 0.2), solver), 0.3, kFclTol);
      // Crossing the triangle (FCL's own distance would be uninitialised).
      EXPECT_EQ(fcl_mesh_distance(mesh, X_WM, Sphere(X_WM * Vector3d(0.2, 0.2, 0.05), 0.1), solver), -1.0);
      EXPECT_EQ(fcl_mesh_distance(mesh, X_WM, Box(X_WM * translation(Vector3d(0.2, 0.2, 0.0)), Vector3d::Constant(0.1)),
                                  solver),
                -1.0);
    }
  }
}

TEST(FclMesh, BadInputIsRefused) {
  TriangleMesh m = unit_triangle();
  m.triangles = {0, 1, 3};
  expect_throw_naming<std::invalid_argument>([&] { make_mesh_geometry(m); }, {"index 3", "out of range"});
  m.triangles = {0, 1};
  expect_throw_naming<std::invalid_argument>([&] { make_mesh_geometry(m); }, {"multiple of 3"});
  expect_throw_naming<std::invalid_argument>([&] { make_mesh_geometry(TriangleMesh{}); }, {"no vertices"});
  const auto mesh = make_mesh_geometry(unit_triangle());
  expect_throw_naming<std::invalid_argument>(
      [&] { fcl_mesh_distance(mesh, Eigen::Isometry3d::Identity(), Halfspace(Vector3d::UnitZ(), -1.0)); },
      {"half-space"});
  expect_throw_naming<std::invalid_argument>(
      [&] { fcl_mesh_distance(make_geometry(Sphere(Vector3d::Zero(), 1.0)), Eigen::Isometry3d::Identity(),
                              Sphere(Vector3d(3, 0, 0), 1.0)); },
      {"not a BVH"});
}

struct LinkMesh {
  std::string name;
  int link = -1;
  std::vector<Shape> shapes_L;  // the fit's parts (one, or several for a multi-primitive fit)
  std::vector<Vector3d> p_L;    // mesh vertices in the link frame
  std::shared_ptr<fcl::CollisionGeometry<double>> fcl_mesh;
};

struct Gap {  // FCL mesh distance - our primitive distance (m), separated pairs
  int separated = 0;
  int overlapping = 0;
  double sum = 0.0;
  double max = 0.0;
  double min = INFINITY;
};

TEST(FclMesh, FittedPrimitiveIsNeverFartherThanTheGen3Mesh) {
  UrdfOptions options;
  options.package_paths = {kRobots};
  const RobotModel model = load_urdf(kGen3Urdf, options);
  std::vector<LinkMesh> links;
  for (int i = 0; i < model.num_links(); ++i) {
    const auto& collisions = model.links()[static_cast<std::size_t>(i)].collisions;
    for (std::size_t e = 0; e < collisions.size(); ++e) {
      const CollisionElement& c = collisions[e];
      if (c.source != GeometrySource::kMesh || c.part_index != 0) continue;
      const TriangleMesh mesh = load_mesh(c.mesh_file, c.mesh_scale);
      std::vector<Shape> parts;
      for (int k = 0; k < c.part_count; ++k) parts.push_back(collisions[e + static_cast<std::size_t>(k)].shape_L);
      // The Gen3's collision origins are all identity, so the mesh frame is
      // the link frame; every vertex inside the fit's union confirms it.
      double worst = -INFINITY;
      for (const Vector3d& p : mesh.vertices) {
        double least = INFINITY;
        for (const Shape& part : parts) least = std::min(least, excess(part, p));
        worst = std::max(worst, least);
      }
      ASSERT_LE(worst, 0.0) << c.mesh_file;
      links.push_back(
          {model.links()[static_cast<std::size_t>(i)].name, i, parts, mesh.vertices, make_mesh_geometry(mesh)});
    }
  }
  ASSERT_EQ(links.size(), 8u);

  constexpr int kConfigurations = 4;
  constexpr int kObstaclesPerLink = 24;  // half spheres, half boxes
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal;
  RobotState state(model);
  std::vector<Gap> gaps(links.size());
  int solver_pairs = 0;
  double solver_disagreement = 0.0;
  for (int k = 0; k < kConfigurations; ++k) {
    forward_kinematics_checked(model, state, random_q(model, rng));
    for (std::size_t l = 0; l < links.size(); ++l) {
      const LinkMesh& link = links[l];
      const Eigen::Isometry3d& X_WL = state.X_WL[static_cast<std::size_t>(link.link)];
      std::vector<Shape> fit_W;
      for (const Shape& part : link.shapes_L) fit_W.push_back(transformed(part, X_WL));
      Vector3d centroid_L = Vector3d::Zero();
      for (const Vector3d& p : link.p_L) centroid_L += p;
      centroid_L /= static_cast<double>(link.p_L.size());
      for (int o = 0; o < kObstaclesPerLink; ++o) {
        // From a random mesh vertex, mostly outward, 1-30 cm beyond it (other
        // parts of the link may be nearer, or the obstacle may cross it).
        const Vector3d& v_L = link.p_L[static_cast<std::size_t>(unit(rng) * static_cast<double>(link.p_L.size())) %
                                      link.p_L.size()];
        Vector3d u_L = Vector3d(normal(rng), normal(rng), normal(rng)).normalized() +
                       (v_L - centroid_L).normalized();
        u_L = u_L.norm() > 1e-6 ? Vector3d(u_L.normalized()) : Vector3d::UnitZ();
        const double gap = 0.01 + 0.29 * unit(rng);
        Shape obstacle;
        if (o % 2 == 0) {
          const double radius = 0.01 + 0.04 * unit(rng);
          obstacle = Sphere(X_WL * (v_L + (gap + radius) * u_L), radius);
        } else {
          const Vector3d half = Vector3d(0.005, 0.005, 0.005) + 0.02 * Vector3d(unit(rng), unit(rng), unit(rng));
          Eigen::Isometry3d X_WO = random_isometry(rng, 0.0);
          X_WO.translation() = X_WL * (v_L + (gap + half.norm()) * u_L);
          obstacle = Box(X_WO, half);
        }
        double ours = INFINITY;  // to the union of the parts
        for (const Shape& part : fit_W) ours = std::min(ours, signed_distance(part, obstacle).distance);
        const double fcl = fcl_mesh_distance(link.fcl_mesh, X_WL, obstacle, Solver::kIndep);
        const double fcl_ccd = fcl_mesh_distance(link.fcl_mesh, X_WL, obstacle, Solver::kLibccd);
        SCOPED_TRACE(link.name + " configuration " + std::to_string(k) + " obstacle " + std::to_string(o) + " " +
                     shape_name(obstacle));
        ASSERT_TRUE(std::isfinite(ours) && std::isfinite(fcl) && std::isfinite(fcl_ccd));
        Gap& g = gaps[l];
        if (fcl > 0.0) {
          EXPECT_LE(ours, fcl + kFclTol + kOurTol) << "FCL " << fcl;
          ++g.separated;
          g.sum += fcl - ours;
          g.max = std::max(g.max, fcl - ours);
          g.min = std::min(g.min, fcl - ours);
        } else {
          EXPECT_LE(ours, kOurTol) << "FCL " << fcl;
          ++g.overlapping;
        }
        // FCL's two solvers, as a check on FCL itself.
        EXPECT_EQ(fcl > 0.0, fcl_ccd > 0.0) << fcl << " " << fcl_ccd;
        if (fcl > 0.0 && fcl_ccd > 0.0) {
          ++solver_pairs;
          solver_disagreement = std::max(solver_disagreement, std::abs(fcl - fcl_ccd));
          EXPECT_NEAR(fcl, fcl_ccd, kFclTol);
        }
      }
    }
  }
  std::printf("Gen3: FCL mesh distance - fitted primitive distance (mm), %d configurations, obstacles 1-30 cm out:\n",
              kConfigurations);
  std::printf("  %-24s %5s %5s %8s %8s %8s\n", "link", "sep", "hit", "mean", "max", "min");
  for (std::size_t l = 0; l < links.size(); ++l) {
    const Gap& g = gaps[l];
    std::printf("  %-24s %5d %5d %8.2f %8.2f %8.2f\n", links[l].name.c_str(), g.separated, g.overlapping,
                g.separated > 0 ? 1e3 * g.sum / g.separated : 0.0, 1e3 * g.max,
                g.separated > 0 ? 1e3 * g.min : 0.0);
    EXPECT_GT(g.separated, 0) << links[l].name;
  }
  std::printf("  FCL GST_INDEP vs GST_LIBCCD: max |difference| %.3g m over %d separated pairs\n", solver_disagreement,
              solver_pairs);
}

}  // namespace
}  // namespace clearance::fcl_adapter
