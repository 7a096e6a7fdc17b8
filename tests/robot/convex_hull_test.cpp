// convex_hull_volume against hand-derived volumes (cube, regular
// tetrahedron, inscribed sphere polytopes), its degenerate answers, and on
// every real STL under robots/published the bounds it must sit between: the
// volume the mesh encloses <= hull <= any convex primitive holding the mesh
// (the fitted one) and <= the mesh's AABB.
#include "clearance/robot/convex_hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "clearance/robot/mesh_fit.h"
#include "clearance/robot/urdf_loader.h"
#include "support/mesh_vertices.h"

namespace clearance {
namespace {

namespace fs = std::filesystem;
using Points = std::vector<Eigen::Vector3d>;
constexpr double kPi = 3.14159265358979323846;
// Hull volumes are sums of O(n) tetrahedra of O(1) size: rounding ~1e-15.
constexpr double kVolumeTolerance = 1e-12;

const std::string kRobots = std::string(CLEARANCE_PUBLISHED_ROBOTS);

Points cube_corners(double side) {
  Points p;
  for (int i = 0; i < 8; ++i) p.emplace_back(side * (i & 1), side * ((i >> 1) & 1), side * ((i >> 2) & 1));
  return p;
}

Points with_random_interior(Points p, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

TEST(ConvexHull, UnitCubeWithInteriorPoints) {
  EXPECT_NEAR(convex_hull_volume(cube_corners(1.0)), 1.0, kVolumeTolerance);
  // Interior points before and after the corners: order must not matter.
  Points interior_first = with_random_interior({}, 500, 1);
  for (const Eigen::Vector3d& c : cube_corners(1.0)) interior_first.push_back(c);
  EXPECT_NEAR(convex_hull_volume(interior_first), 1.0, kVolumeTolerance);
  EXPECT_NEAR(convex_hull_volume(with_random_interior(cube_corners(1.0), 500, 2)), 1.0, kVolumeTolerance);
  // Face centres and edge midpoints lie on the hull, not beyond it.
  Points on_surface = cube_corners(1.0);
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d c = Eigen::Vector3d::Constant(0.5);
    c[k] = 0.0;
    on_surface.push_back(c);
    c[k] = 1.0;
    on_surface.push_back(c);
  }
  on_surface.emplace_back(0.5, 0.0, 0.0);
  on_surface.emplace_back(1.0, 0.5, 1.0);
  EXPECT_NEAR(convex_hull_volume(on_surface), 1.0, kVolumeTolerance);
}

TEST(ConvexHull, RegularTetrahedron) {
  // Alternate corners of a cube of side s: a regular tetrahedron of edge
  // a = s sqrt(2), volume a^3 / (6 sqrt(2)) = s^3 / 3.
  const double s = 0.3;
  const double a = s * std::sqrt(2.0);
  const Points corners{{0, 0, 0}, {s, s, 0}, {s, 0, s}, {0, s, s}};
  EXPECT_NEAR(convex_hull_volume(corners), a * a * a / (6.0 * std::sqrt(2.0)), kVolumeTolerance);
  EXPECT_NEAR(convex_hull_volume(corners), s * s * s / 3.0, kVolumeTolerance);
}

TEST(ConvexHull, SphereApproachedFromBelow) {
  const double r = 0.7;
  const double sphere = 4.0 / 3.0 * kPi * r * r * r;
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Vector3d centre(0.2, -1.0, 3.0);
  double previous = 0.0;
  for (int n : {100, 500, 2000, 8000}) {
    Points p;
    for (int i = 0; i < n; ++i) p.push_back(centre + r * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
    const double v = convex_hull_volume(p);
    EXPECT_LE(v, sphere) << n << " points";
    EXPECT_GT(v, previous) << n << " points";  // fresh, larger samples: grows in practice
    if (n >= 2000) {
      EXPECT_GT(v, 0.99 * sphere) << n << " points";
    }
    previous = v;
  }
}

// Brute force (points in general position): a triple is a hull facet iff
// every other point lies on one side of its plane; the volume is the sum of
// the facets' tetrahedra from the centroid. O(n^4), independent of the
// incremental construction.
double brute_force_hull_volume(const Points& p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : p) c += x / static_cast<double>(p.size());
  double volume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      for (std::size_t k = j + 1; k < p.size(); ++k) {
        const Eigen::Vector3d n = (p[j] - p[i]).cross(p[k] - p[i]);
        int above = 0, below = 0;
        for (std::size_t m = 0; m < p.size(); ++m) {
          if (m == i || m == j || m == k) continue;
          (n.dot(p[m] - p[i]) > 0.0 ? above : below) += 1;
        }
        if (above == 0 || below == 0) volume += std::abs(n.dot(p[i] - c)) / 6.0;
      }
    }
  }
  return volume;
}

TEST(ConvexHull, MatchesBruteForceOnRandomSets) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Points p;
    const int n = 8 + trial * 2;
    for (int i = 0; i < n; ++i) {
      // Half the sets mostly on a sphere (most points on the hull), half in a
      // stretched box (many inside).
      p.push_back(trial % 2 == 0 ? Eigen::Vector3d(0.3 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized())
                                 : Eigen::Vector3d(u(rng), 0.2 * u(rng), 3.0 * u(rng)));
    }
    const double truth = brute_force_hull_volume(p);
    EXPECT_NEAR(convex_hull_volume(p), truth, 1e-12 * truth + 1e-15) << "trial " << trial << ", " << n << " points";
  }
}

TEST(ConvexHull, Degenerate) {
  EXPECT_EQ(convex_hull_volume({}), 0.0);
  EXPECT_EQ(convex_hull_volume({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), 0.0);
  EXPECT_EQ(convex_hull_volume(Points(10, Eigen::Vector3d(1, 2, 3))), 0.0);
  // Collinear.
  Points line;
  for (int i = 0; i < 20; ++i) line.push_back(Eigen::Vector3d(1, 2, 3) + i * Eigen::Vector3d(0.1, -0.2, 0.05));
  EXPECT_EQ(convex_hull_volume(line), 0.0);
  // Coplanar (a tilted plane, random points on it).
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d e1 = Eigen::Vector3d(1, 1, 0).normalized(), e2 = Eigen::Vector3d(-1, 1, 2).normalized();
  Points plane;
  for (int i = 0; i < 200; ++i) plane.push_back(Eigen::Vector3d(0.5, 0, 0) + u(rng) * e1 + u(rng) * e2);
  EXPECT_EQ(convex_hull_volume(plane), 0.0);
}

TEST(ConvexHull, DuplicatedPoints) {
  // Every corner five times, interleaved, plus the corners of a tetrahedron
  // inside the cube repeated.
  Points p;
  for (int copy = 0; copy < 5; ++copy) {
    for (const Eigen::Vector3d& c : cube_corners(2.0)) p.push_back(c);
    p.emplace_back(1.0, 1.0, 1.0);
  }
  EXPECT_NEAR(convex_hull_volume(p), 8.0, 8.0 * kVolumeTolerance);
  // A tetrahedron with each corner repeated: s^3 / 6 for the corner one.
  Points t;
  for (int copy = 0; copy < 3; ++copy) {
    for (const Eigen::Vector3d& c : Points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}) t.push_back(c);
  }
  EXPECT_NEAR(convex_hull_volume(t), 1.0 / 6.0, kVolumeTolerance);
}

std::vector<std::string> shared_stls() {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(kRobots)) {
    std::string ext = entry.path().extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (entry.is_regular_file() && ext == ".stl") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ConvexHull, RealMeshesBetweenEnclosedAndFitted) {
  const std::vector<std::string> files = shared_stls();
  ASSERT_FALSE(files.empty()) << kRobots;
  for (const std::string& file : files) {
    const Points p = testing::read_binary_stl(file);
    ASSERT_GE(p.size(), 4u) << file;
    std::vector<int> triangles(p.size());
    std::iota(triangles.begin(), triangles.end(), 0);
    const double enclosed = enclosed_volume(p, triangles);
    const double hull = convex_hull_volume(p);
    const MeshFit fit = fit_enclosing_primitive(p);
    Eigen::Vector3d lo = p[0], hi = p[0];
    for (const Eigen::Vector3d& x : p) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    const double aabb = (hi - lo).prod();
    // Slack: the hull's plane tolerance (1e-10 of the extent) times its area.
    const double slack = 1e-9 * aabb;
    EXPECT_LE(enclosed, hull + slack) << file;
    EXPECT_LE(hull, fit.volume + slack) << file;
    EXPECT_LE(hull, aabb + slack) << file;
    EXPECT_GT(hull, 0.0) << file;
    std::printf("  %-40s %6zu vertices  encloses %.4e  hull %.4e  fit %.4e  AABB %.4e m^3\n",
                fs::path(file).filename().string().c_str(), p.size(), enclosed, hull, fit.volume, aabb);
  }
}

// The numbers robots/README.md's Gen3 table quotes: hull of each real mesh
// (in its link frame) and tightness = written capsule(s) of robots/gen3.urdf
// over it.
TEST(ConvexHull, Gen3TightnessByHull) {
  const std::string real_gen3 =
      kRobots + "/kortex_description/arms/gen3/7dof/urdf/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf";
  const std::string our_gen3 =
      fs::path(__FILE__).parent_path().parent_path().parent_path().string() + "/robots/gen3.urdf";
  const RobotModel real = load_urdf(real_gen3, UrdfOptions{{kRobots}});
  const RobotModel ours = load_urdf(our_gen3);
  std::printf("Gen3 (link, hull of the real mesh, written primitive volume, tightness by hull / by enclosed):\n");
  for (const Link& link : real.links()) {
    for (const CollisionElement& c : link.collisions) {
      if (c.part_index != 0) continue;  // one mesh, fitted with c.part_count parts
      const double hull = convex_hull_volume(testing::read_binary_stl(c.mesh_file));
      // The loader's field, summed over the parts it is shared out to, is the
      // hull of the same vertices in the link frame; so is the enclosed volume.
      double hull_field = 0.0, enclosed = 0.0;
      for (const CollisionElement& part : link.collisions) {
        hull_field += part.mesh_hull_volume;
        enclosed += part.source_volume;
      }
      EXPECT_NEAR(hull_field, hull, 1e-9 * hull) << link.name;
      const int i = ours.find_link(link.name);
      ASSERT_GE(i, 0) << link.name;
      double written = 0.0;
      for (const CollisionElement& o : ours.links()[static_cast<std::size_t>(i)].collisions)
        written += o.primitive_volume;
      EXPECT_GE(written, hull) << link.name;
      std::printf("  %-24s hull %.4e  written %.4e  tightness %.2f (by enclosed %.4e: %.2f)\n", link.name.c_str(), hull,
                  written, written / hull, enclosed, written / enclosed);
    }
  }
}

}  // namespace
}  // namespace clearance
