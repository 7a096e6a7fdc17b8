// Mesh loading (assimp behind load_mesh) and the primitive fit.
//
// Input: one byte choosing the format (0 STL, 1 COLLADA, 2 OBJ, 3 PLY, by
// the byte mod 4), then the file's bytes, written to <scratch>/mesh.<ext>.
// load_mesh's std::exception is a clean rejection. A mesh that loads must
// fit: fit_enclosing_parts (on its convex hull volume) and
// fit_enclosing_primitive must not throw, and every vertex must lie inside a
// part (to kFitMargin plus rounding of the coordinates), or it is a finding.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "clearance/robot/convex_hull.h"
#include "clearance/robot/mesh_fit.h"
#include "clearance/robot/mesh_loader.h"
#include "fuzz_support.h"

namespace {

using clearance::fuzz::finding;

// Distance (m) from p to the shape's surface, negative inside, by the
// textbook formulas (not the kernels'): a capsule is its segment dilated, a
// box the clamp of p in its frame.
double point_distance(const clearance::Shape& shape, const Eigen::Vector3d& p) {
  return std::visit(
      [&](const auto& s) -> double {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, clearance::Capsule>) {
          const Eigen::Vector3d d = s.p_WQ - s.p_WP;
          const double length2 = d.squaredNorm();
          const double t = length2 > 0.0 ? std::clamp((p - s.p_WP).dot(d) / length2, 0.0, 1.0) : 0.0;
          return (p - (s.p_WP + t * d)).norm() - s.radius;
        } else if constexpr (std::is_same_v<T, clearance::Box>) {
          const Eigen::Vector3d p_B = s.X_WB.inverse() * p;
          const Eigen::Vector3d outside = (p_B.cwiseAbs() - s.half_extents).cwiseMax(0.0);
          return outside.norm();  // 0 inside: containment is what is checked
        } else {
          return 0.0;  // the fit gives capsules and boxes only
        }
      },
      shape);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {"stl", "dae", "obj", "ply"};
  const std::string path =
      clearance::fuzz::write_scratch(std::string("mesh.") + kExtensions[data[0] % 4], data + 1, size - 1);
  clearance::TriangleMesh mesh;
  try {
    mesh = clearance::load_mesh(path);
  } catch (const std::exception& e) {
    clearance::fuzz::rejected(e);
    return 0;
  }
  if (mesh.vertices.empty()) finding("load_mesh returned no vertices");
  double extent = 0.0;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) finding("load_mesh returned a non-finite vertex");
    extent = std::max(extent, v.cwiseAbs().maxCoeff());
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const int t = mesh.triangles[i];
    if (t < 0 || t >= static_cast<int>(mesh.vertices.size())) finding("load_mesh returned a face index out of range");
  }
  if (mesh.triangles.size() % 3 != 0) finding("load_mesh returned a partial triangle");
  clearance::MeshPartsFit fit;
  try {
    const double hull = clearance::convex_hull_volume(mesh.vertices);
    fit = clearance::fit_enclosing_parts(mesh.vertices, mesh.triangles, hull);
    clearance::fit_enclosing_primitive(mesh.vertices);
  } catch (const std::exception& e) {
    finding(std::string("a mesh load_mesh accepted does not fit: ") + e.what());
  }
  if (fit.parts.empty()) finding("fit_enclosing_parts returned no part");
  // kFitMargin covers metre-scale rounding; far from the origin the
  // coordinates' own rounding (a few ulps of the extent) adds to it.
  const double tolerance = clearance::kFitMargin + 1e-12 * extent;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    double best = INFINITY;
    for (const clearance::MeshFit& part : fit.parts) best = std::min(best, point_distance(part.shape, mesh.vertices[i]));
    if (!(best <= tolerance)) {
      finding("vertex " + std::to_string(i) + " lies " + std::to_string(best) + " m outside every fitted part");
    }
  }
  return 0;
}
