#pragma once
// Triangle meshes read from disk with assimp (STL, OBJ, DAE, PLY, ... anything
// assimp reads), for fitting primitives and for mirroring the real geometry in
// FCL. assimp stays out of this header.

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearance {

/// A triangle soup in the mesh file's own frame M, scaled (m).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  /// Indices into `vertices`, three per triangle, every one in range. Faces
  /// that are not triangles after assimp's triangulation (points, lines) are
  /// left out. The winding is the file's, reversed where the scale (or a node
  /// transform) mirrors, so outward normals stay outward.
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

/// Largest mesh file load_mesh reads (512 MiB), checked before reading: a
/// bigger file is refused rather than parsed for minutes (the largest
/// published robot mesh is a few MiB).
constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{512} << 20;

/// Deepest XML nesting load_mesh accepts in a COLLADA file (and load_urdf in a
/// URDF): tinyxml2's own limit, which the pre-scan uses; real files nest fewer
/// than 20 levels.
constexpr int kMaxXmlDepth = 100;

/// Every mesh in the file at `path`, node transforms applied and joined into
/// one mesh (identical vertices within each mesh merged), each vertex then
/// multiplied component-wise by `scale`. A negative scale component mirrors
/// the mesh.
///
/// COLLADA (.dae, or any file whose head holds `<COLLADA`): coordinates are
/// as written in the file times its `<asset><unit meter="...">` (1 if absent),
/// node transforms applied; the `<up_axis>` is ignored (assimp's conversion to
/// Y up is discarded), as ROS's geometric_shapes and RViz do. Before assimp
/// sees the file it is pre-scanned with tinyxml2: the nesting depth, the unit,
/// and every index list (`<p>`, `<vcount>`, `<v>`, `<h>`, `<ph>`) must hold plain
/// non-negative integers below 2^31 (assimp 5.2 loops forever on "1e308").
///
/// PLY: the header must use only PLY's keywords and types, and an ASCII
/// body must hold, one element a line, exactly the numbers the header
/// declares (integers for integer types, lists of at most 65,536 items):
/// assimp 5.2 aborts the process or leaks on malformed lines.
///
/// Every mesh goes through assimp's aiProcess_ValidateDataStructure and
/// aiProcess_FindInvalidData (which drops a mesh whose positions are all
/// equal or not finite), and face indices are checked again here.
///
/// @throws MeshError naming the file: a scale component zero or not finite;
///         the file missing, not a regular file or larger than
///         kMaxMeshFileBytes; unreadable (with assimp's message) or failing
///         assimp's validation; COLLADA that is malformed XML, nested deeper
///         than kMaxXmlDepth, with a unit meter that is zero, negative or not
///         finite, or an index that is not a plain integer below 2^31; a PLY
///         header or ASCII body that is malformed (naming the line); a face
///         index out of range, a non-finite vertex, a scaled vertex beyond
///         ±kMaxCoordinate or a bounding box whose diagonal exceeds
///         kMaxShapeSize (shapes.h: the fitted primitives must be valid
///         shapes); fewer than four vertices, or all of them in one plane (no
///         volume to fit).
TriangleMesh load_mesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace clearance
