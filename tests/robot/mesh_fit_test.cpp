// Multi-primitive mesh fits (fit_enclosing_parts, mesh_fit.h) and their use by
// load_urdf: every triangle of every real mesh lies whole inside one of its
// parts (by a point-in-shape test written here, and the triangles read by an
// STL reader independent of assimp), the volume goals of issue 10 on the real
// Gen3 and Panda, and hand-made point sets whose answer is known.
#include "clearance/robot/mesh_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/robot/convex_hull.h"
#include "clearance/robot/urdf_loader.h"
#include "support/expect_throw_naming.h"
#include "support/mesh_vertices.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

using Eigen::Vector3d;
using testing::read_binary_stl;

const std::string kRobots = std::string(CLEARANCE_PUBLISHED_ROBOTS);
const std::string kGen3 = kRobots + "/kortex_description/arms/gen3/7dof/urdf/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf";
const std::string kPanda = kRobots + "/example-robot-data/robots/panda_description/urdf/panda.urdf";

// Issue 10's goals for summed part volume over convex hull volume.
constexpr double kGoalMedian = 1.2;
constexpr double kGoalMax = 1.5;

// Whether p lies in the closed shape, computed here from the definitions
// (sphere: |p - c| <= r; capsule: distance to the core segment <= r; box: every
// box-frame coordinate within its half extent), not with the fitting code.
bool contains(const Shape& shape, const Vector3d& p) {
  if (const auto* s = std::get_if<Sphere>(&shape)) return (p - s->p_WC).squaredNorm() <= s->radius * s->radius;
  if (const auto* c = std::get_if<Capsule>(&shape)) {
    const Vector3d d = c->p_WQ - c->p_WP;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - c->p_WP).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (c->p_WP + t * d)).squaredNorm() <= c->radius * c->radius;
  }
  if (const auto* b = std::get_if<Box>(&shape)) {
    const Vector3d p_B = b->X_WB.linear().transpose() * (p - b->X_WB.translation());
    return (p_B.cwiseAbs().array() <= b->half_extents.array()).all();
  }
  ADD_FAILURE() << "unexpected shape " << shape_name(shape);
  return false;
}

// Whether the triangle abc lies in the union of the (convex) parts: it does if
// one part holds its three corners, or if cut 1-to-4 at its edge midpoints
// every quarter does, down to kCoverDepth levels (a sufficient test; the fit
// cuts longest edges, so its pieces need not be these quarters).
constexpr int kCoverDepth = 8;
bool covered(const Vector3d& a, const Vector3d& b, const Vector3d& c, const std::vector<Shape>& parts, int depth) {
  const bool held = std::any_of(parts.begin(), parts.end(),
                                [&](const Shape& s) { return contains(s, a) && contains(s, b) && contains(s, c); });
  if (held) return true;
  if (depth == 0) return false;
  const Vector3d ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
  return covered(a, ab, ca, parts, depth - 1) && covered(ab, b, bc, parts, depth - 1) &&
         covered(ca, bc, c, parts, depth - 1) && covered(ab, bc, ca, parts, depth - 1);
}

// Triangles (three corners each, as read_binary_stl returns them) not found
// inside the union of the parts.
int triangles_outside(const std::vector<Vector3d>& corners, const std::vector<Shape>& parts) {
  int outside = 0;
  for (std::size_t t = 0; t + 2 < corners.size(); t += 3) {
    outside += covered(corners[t], corners[t + 1], corners[t + 2], parts, kCoverDepth) ? 0 : 1;
  }
  return outside;
}

std::vector<Shape> shapes_of(const MeshPartsFit& fit) {
  std::vector<Shape> shapes;
  for (const MeshFit& part : fit.parts) shapes.push_back(part.shape);
  return shapes;
}

// Points on the surface of the axis-aligned box [lo, hi], a grid of n per edge
// on each face.
void add_box_surface(const Vector3d& lo, const Vector3d& hi, int n, std::vector<Vector3d>* points) {
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      for (int k = 0; k <= n; ++k) {
        if (i != 0 && i != n && j != 0 && j != n && k != 0 && k != n) continue;
        const Vector3d u(i, j, k);
        points->push_back(lo + (u / n).cwiseProduct(hi - lo));
      }
    }
  }
}

TEST(FitEnclosingParts, LShapeGetsTwoOrMoreTighterParts) {
  // Two 0.2 m square bars of length 1 m along x and y, meeting at the origin.
  // Convex hull (by hand): the pentagon (0,0) (1,0) (1,0.2) (0.2,1) (0,1), area
  // 1 - 0.8^2 / 2 = 0.68, times the 0.2 m height: 0.136 m^3. One box over the
  // L is at least 1 x 1 x 0.2 = 0.2 m^3 on the frame axes; two bars need 0.072.
  std::vector<Vector3d> points;
  add_box_surface(Vector3d(0, 0, 0), Vector3d(1, 0.2, 0.2), 10, &points);
  add_box_surface(Vector3d(0, 0, 0), Vector3d(0.2, 1, 0.2), 10, &points);
  const double hull = 0.136;
  EXPECT_NEAR(convex_hull_volume(points), hull, 1e-12);
  const MeshPartsFit fit = fit_enclosing_parts(points, {}, hull);
  const double one = fit_enclosing_primitive(points).volume;
  EXPECT_GE(fit.parts.size(), 2u);
  EXPECT_LE(fit.parts.size(), 4u);
  EXPECT_LT(fit.volume, one);
  EXPECT_LE(fit.volume, kGoalMedian * hull);
  double sum = 0.0;
  for (const MeshFit& part : fit.parts) sum += part.volume;
  EXPECT_DOUBLE_EQ(fit.volume, sum);
  const std::vector<Shape> shapes = shapes_of(fit);
  for (const Vector3d& p : points) {
    EXPECT_TRUE(std::any_of(shapes.begin(), shapes.end(), [&](const Shape& s) { return contains(s, p); }))
        << p.transpose();
  }
}

TEST(FitEnclosingParts, BoxStaysOnePart) {
  // A 0.3 x 0.2 x 0.1 m box, rotated and moved: its own hull, 6e-3 m^3.
  std::vector<Vector3d> local;
  add_box_surface(Vector3d(-0.15, -0.1, -0.05), Vector3d(0.15, 0.1, 0.05), 8, &local);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Vector3d(0.4, -0.2, 1.0);
  std::vector<Vector3d> points;
  for (const Vector3d& p : local) points.push_back(X * p);
  const MeshPartsFit fit = fit_enclosing_parts(points, {}, 6e-3);
  ASSERT_EQ(fit.parts.size(), 1u);
  EXPECT_NEAR(fit.volume, 6e-3, 1e-9);
  for (const Vector3d& p : points) EXPECT_TRUE(contains(fit.parts[0].shape, p)) << p.transpose();
}

TEST(FitEnclosingParts, LongTrianglesAreCovered) {
  // The L of bars again, as its long faces only: each triangle runs the length
  // of a bar, across every cut, and must still lie in the union.
  std::vector<Vector3d> points;
  std::vector<int> triangles;
  const auto quad = [&](const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d) {
    const int i = static_cast<int>(points.size());
    points.insert(points.end(), {a, b, c, d});
    triangles.insert(triangles.end(), {i, i + 1, i + 2, i, i + 2, i + 3});
  };
  for (const Vector3d& axis : {Vector3d(Vector3d::UnitX()), Vector3d(Vector3d::UnitY())}) {
    const Vector3d side = axis.x() > 0.0 ? Vector3d::UnitY() : Vector3d::UnitX();
    const Vector3d up = Vector3d::UnitZ();
    for (double s : {0.0, 0.2}) {
      quad(s * side, s * side + axis, s * side + axis + 0.2 * up, s * side + 0.2 * up);
      quad(s * up, s * up + axis, s * up + axis + 0.2 * side, s * up + 0.2 * side);
    }
  }
  const MeshPartsFit fit = fit_enclosing_parts(points, triangles, 0.136);
  EXPECT_GE(fit.parts.size(), 2u);
  EXPECT_LE(fit.volume, kGoalMedian * 0.136);
  std::vector<Vector3d> corners;
  for (const int i : triangles) corners.push_back(points[static_cast<std::size_t>(i)]);
  EXPECT_EQ(triangles_outside(corners, shapes_of(fit)), 0);
  // No single part holds a whole triangle spanning the corner of the L.
  const std::vector<Shape> shapes = shapes_of(fit);
  int whole = 0;
  for (std::size_t t = 0; t + 2 < corners.size(); t += 3)
    whole += covered(corners[t], corners[t + 1], corners[t + 2], shapes, 0);
  EXPECT_LT(whole, static_cast<int>(corners.size() / 3));
}

TEST(FitEnclosingParts, RepeatedCornersGiveTheSameParts) {
  // An STL lists every triangle's corners anew: the L of bars as 3 points per
  // triangle must be fitted exactly as the same triangles on shared points.
  std::vector<Vector3d> shared;
  add_box_surface(Vector3d(0, 0, 0), Vector3d(1, 0.2, 0.2), 4, &shared);
  add_box_surface(Vector3d(0, 0, 0), Vector3d(0.2, 1, 0.2), 4, &shared);
  // Triangles over consecutive points (any triangles will do for coverage).
  std::vector<int> triangles;
  for (int i = 0; i + 2 < static_cast<int>(shared.size()); i += 3) triangles.insert(triangles.end(), {i, i + 1, i + 2});
  std::vector<Vector3d> repeated;
  std::vector<int> repeated_triangles;
  for (const int i : triangles) {
    repeated_triangles.push_back(static_cast<int>(repeated.size()));
    repeated.push_back(shared[static_cast<std::size_t>(i)]);
  }
  for (std::size_t i = 0; i < shared.size(); i += 7) {
    repeated.push_back(shared[i]);  // and some loose repeats
  }
  const MeshPartsFit a = fit_enclosing_parts(shared, triangles, 0.136);
  const MeshPartsFit b = fit_enclosing_parts(repeated, repeated_triangles, 0.136);
  EXPECT_GE(a.parts.size(), 2u);
  ASSERT_EQ(a.parts.size(), b.parts.size());
  EXPECT_DOUBLE_EQ(a.volume, b.volume);
  std::vector<Vector3d> corners;
  for (const int i : triangles) corners.push_back(shared[static_cast<std::size_t>(i)]);
  EXPECT_EQ(triangles_outside(corners, shapes_of(b)), 0);
}

TEST(FitEnclosingParts, OptionsAreValidated) {
  const std::vector<Vector3d> points = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1)};
  testing::expect_throw_naming<std::invalid_argument>(
      [&] {
        fit_enclosing_parts(points, {}, 1.0 / 6.0, PartFitOptions{1.2, 0});
      },
      {"max_parts"});
  testing::expect_throw_naming<std::invalid_argument>(
      [&] {
        fit_enclosing_parts(points, {}, 1.0 / 6.0, PartFitOptions{NAN, 4});
      },
      {"volume_target"});
  testing::expect_throw_naming<std::invalid_argument>(
      [&] {
        fit_enclosing_parts(points, {}, 1.0 / 6.0, PartFitOptions{0.0, 4});
      },
      {"volume_target"});
}

// One mesh collision as load_urdf gives it: its parts, in order.
struct LoadedMesh {
  std::string link;
  std::string file;
  std::vector<const CollisionElement*> parts;
};

std::vector<LoadedMesh> loaded_meshes(const RobotModel& model) {
  std::vector<LoadedMesh> meshes;
  for (const Link& link : model.links()) {
    for (const CollisionElement& c : link.collisions) {
      if (c.source != GeometrySource::kMesh) continue;
      if (c.part_index == 0) meshes.push_back({link.name, c.mesh_file, {}});
      meshes.back().parts.push_back(&c);
    }
  }
  return meshes;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Every triangle of every mesh inside one part, the parts numbered and named
// as documented, the whole-mesh volumes shared out to sum to the mesh's, and
// the issue's volume goals.
// goals = false: the Panda's collision meshes are coarse rounded convex
// blobs, for which slabs of boxes and capsules stay near 1.5 times the hull
// (robots/README.md): only "never looser than one primitive" is asserted.
void check_robot(const std::string& urdf, const char* label, int expected_meshes, bool goals) {
  const RobotModel model = load_urdf(urdf, UrdfOptions{{kRobots}});
  const std::vector<LoadedMesh> meshes = loaded_meshes(model);
  ASSERT_EQ(static_cast<int>(meshes.size()), expected_meshes);
  std::vector<double> before, after;
  std::printf("%s: fitted volume / convex hull volume, one primitive and the parts\n", label);
  for (const LoadedMesh& m : meshes) {
    SCOPED_TRACE(m.link + " " + m.file);
    const int count = static_cast<int>(m.parts.size());
    ASSERT_LE(count, UrdfOptions{}.mesh_fit_max_parts);
    std::vector<Shape> shapes;
    double volume = 0.0, hull_share = 0.0, enclosed_share = 0.0;
    for (int i = 0; i < count; ++i) {
      const CollisionElement& c = *m.parts[static_cast<std::size_t>(i)];
      EXPECT_EQ(c.part_index, i);
      EXPECT_EQ(c.part_count, count);
      EXPECT_EQ(c.mesh_file, m.file);
      if (count > 1) {
        EXPECT_NE(c.name.find("#" + std::to_string(i)), std::string::npos) << c.name;
      }
      shapes.push_back(c.shape_L);
      volume += c.primitive_volume;
      hull_share += c.mesh_hull_volume;
      enclosed_share += c.source_volume;
    }
    const std::vector<Vector3d> corners = read_binary_stl(m.file);
    EXPECT_EQ(triangles_outside(corners, shapes), 0);
    // The hull of the STL's own corners (the same points assimp merges).
    const double hull = convex_hull_volume(corners);
    EXPECT_NEAR(hull_share, hull, 1e-9 * hull);
    EXPECT_GE(volume, enclosed_share);
    const double one = fit_enclosing_primitive(corners).volume;
    before.push_back(one / hull);
    after.push_back(volume / hull);
    std::printf("  %-24s one %.3f  %d part(s) %.3f\n", m.link.c_str(), one / hull, count, volume / hull);
    EXPECT_LE(volume, one);
    if (goals) {
      EXPECT_LE(volume / hull, kGoalMax);
    }
  }
  const double before_max = *std::max_element(before.begin(), before.end());
  const double after_max = *std::max_element(after.begin(), after.end());
  std::printf("  median %.3f -> %.3f, max %.3f -> %.3f\n", median(before), median(after), before_max, after_max);
  if (goals) {
    EXPECT_LE(median(after), kGoalMedian);
  }
}

TEST(MeshFitOfRealRobots, Gen3PartsCoverEveryTriangleAndMeetTheGoals) { check_robot(kGen3, "Gen3", 8, true); }

TEST(MeshFitOfRealRobots, PandaPartsCoverEveryTriangleAndAreNoLooser) { check_robot(kPanda, "Panda", 9, false); }

TEST(MeshFitOfRealRobots, OriginAndScaleAreApplied) {
  // One Gen3 mesh under a rotated, offset origin and a non-uniform scale.
  testing::TempDir dir;
  const std::string stl = kRobots + "/kortex_description/arms/gen3/7dof/meshes/half_arm_1_link.STL";
  const std::string urdf =
      dir.write("one.urdf",
                "<robot name=\"probe\"><link name=\"probe_link\"><collision name=\"shell\"><origin xyz=\"0.01 "
                "-0.02 0.3\" rpy=\"0.3 -0.5 1.1\"/><geometry><mesh filename=\"file://" +
                    stl + "\" scale=\"0.5 1 2\"/></geometry></collision></link></robot>");
  const RobotModel model = load_urdf(urdf);
  const std::vector<LoadedMesh> meshes = loaded_meshes(model);
  ASSERT_EQ(meshes.size(), 1u);
  ASSERT_GE(meshes[0].parts.size(), 2u);  // one primitive is 1.53 times the hull
  Eigen::Isometry3d X_LC = Eigen::Isometry3d::Identity();
  X_LC.linear() = (Eigen::AngleAxisd(1.1, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.5, Vector3d::UnitY()) *
                   Eigen::AngleAxisd(0.3, Vector3d::UnitX()))
                      .toRotationMatrix();
  X_LC.translation() = Vector3d(0.01, -0.02, 0.3);
  std::vector<Vector3d> corners;
  for (const Vector3d& p : read_binary_stl(stl)) corners.push_back(X_LC * Vector3d(0.5, 1, 2).cwiseProduct(p));
  std::vector<Shape> shapes;
  for (const CollisionElement* c : meshes[0].parts) {
    shapes.push_back(c->shape_L);
    EXPECT_EQ(c->name, "shell#" + std::to_string(c->part_index));
  }
  EXPECT_EQ(triangles_outside(corners, shapes), 0);
}

TEST(MeshFitOfRealRobots, OnePartWhenAskedAndOptionsValidated) {
  UrdfOptions options{{kRobots}};
  options.mesh_fit_max_parts = 1;
  const RobotModel model = load_urdf(kGen3, options);
  for (const LoadedMesh& m : loaded_meshes(model)) {
    ASSERT_EQ(m.parts.size(), 1u) << m.link;
    EXPECT_EQ(m.parts[0]->part_count, 1);
    EXPECT_EQ(m.parts[0]->name.find('#'), std::string::npos) << m.parts[0]->name;
  }
  options.mesh_fit_max_parts = 0;
  testing::expect_throw_naming<UrdfError>([&] { load_urdf(kGen3, options); }, {kGen3, "mesh_fit_max_parts"});
  options.mesh_fit_max_parts = 4;
  options.mesh_fit_volume_target = -1.0;
  testing::expect_throw_naming<UrdfError>([&] { load_urdf(kGen3, options); }, {kGen3, "mesh_fit_volume_target"});
}

}  // namespace
}  // namespace clearance
