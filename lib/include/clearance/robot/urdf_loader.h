#pragma once
// Builds a RobotModel from a URDF file (urdfdom). Every <collision> element of
// every link becomes one primitive in the link frame; <visual> is ignored.
//   sphere   -> Sphere (radius as given)
//   box      -> Box (half the size, at the collision origin)
//   cylinder -> the enclosing Capsule: same radius r, core segment from -L/2
//               to +L/2 along the cylinder's z axis (the segment reaches the
//               cap centres, so every rim point is within r of it)
//   mesh     -> loaded with load_mesh (mesh_loader.h: COLLADA as written
//               times its unit, whatever its up axis), <mesh scale> applied
//               component-wise (a negative component mirrors), and fitted (see
//               mesh_fit.h) with the smaller-volume of a capsule and an
//               oriented box that contain every vertex, or where that is
//               loose with several (UrdfOptions::mesh_fit_max_parts), each
//               triangle whole inside one: consecutive elements named
//               "<collision name>#<part>" (CollisionElement says how the
//               mesh's volumes are shared out).
// Mesh filenames: "package://NAME/rest" resolves to ROOT/NAME/rest for each
// ROOT in options.package_paths, then in $ROS_PACKAGE_PATH (':'-separated),
// first existing file wins (a ROOT whose last component is NAME is tried as
// the package itself); "file:///abs" and absolute paths as given; other paths
// relative to the URDF file's folder.
// The file is read whole (at most kMaxUrdfFileBytes) and first parsed with
// tinyxml2, which refuses nesting deeper than kMaxXmlDepth (mesh_loader.h)
// before urdfdom's recursive TinyXML sees it; the joint graph must be a tree
// (no joint from a link to itself, no link with two parent joints, every link
// reachable from the root), checked before urdfdom builds its own.
// Joints: revolute, continuous, prismatic, fixed; <mimic> is ignored (the
// mimicking joint gets its own entry in q, as in Pinocchio's parser). Joint
// order: depth first from the root, a link's children in urdfdom's order
// (by joint name).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/robot/robot_model.h"

namespace clearance {

/// Any failure to load a URDF; the message names the file and, where there is
/// one, the link or joint and the field.
class UrdfError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Largest URDF file load_urdf reads (64 MiB), checked before reading; a
/// 12,000-link chain is 2 MiB.
constexpr std::uintmax_t kMaxUrdfFileBytes = std::uintmax_t{64} << 20;

struct UrdfOptions {
  /// Folders holding ROS packages, searched before $ROS_PACKAGE_PATH.
  std::vector<std::string> package_paths;
  /// A mesh is fitted with up to mesh_fit_max_parts primitives (>= 1; 1 = one
  /// primitive per mesh), as few as bring their summed volume to at most
  /// mesh_fit_volume_target (> 0) times the convex hull's (fit_enclosing_parts
  /// in mesh_fit.h). Defaults 4 and 1.2: on the published Gen3 they bring
  /// the median from 1.46 to 1.19 and the worst mesh to 1.34 with 1-4 parts
  /// (robots/README.md; the Panda's coarse rounded meshes stay near 1.5).
  int mesh_fit_max_parts = 4;
  double mesh_fit_volume_target = 1.2;
};

/// @throws UrdfError: file missing, larger than kMaxUrdfFileBytes, malformed
///         XML (with tinyxml2's or urdfdom's own messages) or nested deeper
///         than kMaxXmlDepth (naming the line); a joint whose parent and child
///         are the same link, a link with two parent joints, links not
///         reachable from the root (naming them and their joint cycle);
///         unsupported joint type (floating, planar), unknown
///         package, mesh missing, unreadable or refused by load_mesh (with
///         its reason), zero, negative or non-finite dimension or one over the shapes'
///         range (a radius over kMaxShapeSize, a box size or cylinder length over
///         twice it; a shape beyond kMaxCoordinate, naming the link), zero or
///         non-finite mesh scale component, invalid limits.
RobotModel load_urdf(const std::string& path, const UrdfOptions& options = {});

/// The file a URDF mesh filename names, by the rules in the header notes
/// ("package://", "file://", absolute, or relative to the folder of the URDF
/// at `urdf_path`), for tools that read a URDF's meshes themselves.
/// @throws UrdfError naming the URDF and `where` (the link and element):
///         empty filename, unknown package, file missing.
std::string resolve_mesh_filename(const std::string& filename, const std::string& urdf_path, const UrdfOptions& options,
                                  const std::string& where);

}  // namespace clearance
