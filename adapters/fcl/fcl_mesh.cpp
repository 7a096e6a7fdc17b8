#include "clearance/adapters/fcl_mesh.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace clearance::fcl_adapter {
namespace {

// FCL's GJK stops when the distance changes by less than this (m), as in
// fcl_adapter.cpp.
constexpr double kDistanceTolerance = 1e-9;

// What fcl_mesh_distance returns for overlapping shapes, as FCL does.
constexpr double kOverlapping = -1.0;

[[noreturn]] void bad_mesh(const std::string& what) {
  throw std::invalid_argument("make_mesh_geometry: " + what);
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometry<double>> make_mesh_geometry(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) bad_mesh("mesh has no vertices");
  if (mesh.triangles.empty()) bad_mesh("mesh has no triangles");
  if (mesh.triangles.size() % 3 != 0) bad_mesh("triangles holds " + std::to_string(mesh.triangles.size()) +
                                               " indices, not a multiple of 3");
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3d& p : mesh.vertices) {
    if (!p.allFinite()) bad_mesh("mesh has a non-finite vertex");
  }
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size() / 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); t += 3) {
    for (std::size_t k = 0; k < 3; ++k) {
      const int i = mesh.triangles[t + k];
      if (i < 0 || i >= num_vertices) {
        bad_mesh("triangle " + std::to_string(t / 3) + " has vertex index " + std::to_string(i) + " out of range [0, " +
                 std::to_string(num_vertices) + ")");
      }
    }
    triangles.emplace_back(mesh.triangles[t], mesh.triangles[t + 1], mesh.triangles[t + 2]);
  }
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  if (model->beginModel(static_cast<int>(triangles.size()), num_vertices) != fcl::BVH_OK ||
      model->addSubModel(mesh.vertices, triangles) != fcl::BVH_OK || model->endModel() != fcl::BVH_OK) {
    bad_mesh("FCL refused to build the BVH model");
  }
  model->computeLocalAABB();
  return model;
}

double fcl_mesh_distance(const std::shared_ptr<fcl::CollisionGeometry<double>>& mesh, const Eigen::Isometry3d& X_WM,
                         const Shape& obstacle, Solver solver) {
  if (!mesh || mesh->getObjectType() != fcl::OT_BVH) {
    throw std::invalid_argument("fcl_mesh_distance: mesh is null or not a BVH model (use make_mesh_geometry)");
  }
  if (!X_WM.matrix().allFinite()) throw std::invalid_argument("fcl_mesh_distance: X_WM is not finite");
  if (std::holds_alternative<Halfspace>(obstacle)) {
    throw std::invalid_argument("fcl_mesh_distance: FCL distance is not usable for a half-space obstacle");
  }
  // make_geometry and make_pose validate the obstacle.
  fcl::CollisionObjectd object_m(mesh, X_WM);
  fcl::CollisionObjectd object_o(make_geometry(obstacle), make_pose(obstacle));
  // On a triangle it crosses, FCL 0.7's sphere-triangle distance returns
  // false without writing the distance, and the BVH traversal uses the
  // uninitialised value (seen: 4e-16 instead of -1). Overlap is therefore
  // decided by collide(), and distance() is asked only of separated pairs.
  fcl::CollisionRequestd collision_request;
  fcl::CollisionResultd collision_result;
  collision_request.gjk_solver_type = solver == Solver::kLibccd ? fcl::GST_LIBCCD : fcl::GST_INDEP;
  fcl::collide(&object_m, &object_o, collision_request, collision_result);
  if (collision_result.isCollision()) return kOverlapping;

  fcl::DistanceRequestd request;
  request.enable_nearest_points = false;
  request.enable_signed_distance = false;
  request.rel_err = 0.0;
  request.abs_err = 0.0;
  request.distance_tolerance = kDistanceTolerance;
  request.gjk_solver_type = solver == Solver::kLibccd ? fcl::GST_LIBCCD : fcl::GST_INDEP;
  fcl::DistanceResultd result;
  // A result keeps the smallest value ever seen: start from a clean one.
  result.clear();
  return fcl::distance(&object_m, &object_o, request, result);
}

}  // namespace clearance::fcl_adapter
