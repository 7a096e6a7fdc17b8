#pragma once
// Triangle meshes read from disk with assimp (STL, OBJ, DAE, ... anything
// assimp reads), for fitting primitives and for mirroring the real geometry in
// FCL. assimp stays out of this header.

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearance {

/// A triangle soup in the mesh file's own frame M, scaled (m).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  /// Indices into `vertices`, three per triangle. Faces that are not
  /// triangles after assimp's triangulation (points, lines) are left out.
  std::vector<int> triangles;
};

/// Any failure to load a mesh. what() is "load_mesh: " + reason(); reason()
/// names the file and is what callers with more context (the URDF loader)
/// put after their own.
class MeshError : public std::invalid_argument {
 public:
  explicit MeshError(const std::string& reason) : std::invalid_argument("load_mesh: " + reason), reason_(reason) {}
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string reason_;
};

/// Every mesh in the file at `path`, node transforms applied and joined into
/// one mesh (identical vertices merged), each vertex multiplied component-wise
/// by `scale`.
/// @throws MeshError naming the file: scale not finite and positive, file
///         missing or unreadable or with no vertices (with assimp's message),
///         a non-finite vertex.
TriangleMesh load_mesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace clearance
