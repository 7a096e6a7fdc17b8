#pragma once
// Real meshes mirrored in FCL 0.7 as fcl::BVHModel<fcl::OBBRSS<double>>, to
// measure what fitting a mesh with a primitive costs: the distance from an
// obstacle to the enclosing primitive is never more than to the mesh itself.
// FCL headers stay out of this header, as in fcl_adapter.h.

#include <Eigen/Geometry>
#include <memory>

#include "clearance/adapters/fcl_adapter.h"
#include "clearance/geometry/shapes.h"
#include "clearance/robot/mesh_loader.h"

namespace clearance::fcl_adapter {

/// An fcl::BVHModel<fcl::OBBRSS<double>> of the mesh, in the mesh's frame M.
/// @throws std::invalid_argument: no vertices or no triangles, a triangle
///         count not a multiple of three, an index out of range, a
///         non-finite vertex.
std::shared_ptr<fcl::CollisionGeometry<double>> make_mesh_geometry(const TriangleMesh& mesh);

/// FCL's unsigned distance (m) between the mesh geometry placed at X_WM and
/// `obstacle`: -1 when fcl::collide reports contact (the obstacle touches or
/// crosses a triangle; no penetration depth), else fcl::distance (nearest
/// points off, rel_err = abs_err = 0 so the BVH search is exhaustive, GJK
/// distance_tolerance 1e-9), > 0. Collision is decided first because FCL
/// 0.7's own distance on an overlapping sphere reads an uninitialised value.
/// An obstacle wholly inside a closed mesh, touching no triangle, reads as
/// separated: FCL sees triangles, not solids.
/// @throws std::invalid_argument: `mesh` null or not a BVH model, X_WM not
///         finite, obstacle invalid or a half-space (FCL's half-space
///         distance is unusable, see fcl_adapter.h).
double fcl_mesh_distance(const std::shared_ptr<fcl::CollisionGeometry<double>>& mesh, const Eigen::Isometry3d& X_WM,
                         const Shape& obstacle, Solver solver = Solver::kIndep);

}  // namespace clearance::fcl_adapter
