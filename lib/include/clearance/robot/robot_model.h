#pragma once
// What a robot is: an immutable kinematic tree of links joined by joints, each
// link carrying its collision shapes in its own frame (Pinocchio's Model; the
// per-query link poses live in RobotState).
//
// Frames: W world, L a link, P a joint's parent link, J a joint frame. A
// joint's child link frame C coincides with its joint frame J at q = 0 and
// moves by the joint motion: X_PC(q) = X_PJ * motion(axis_J, q), as in URDF.

#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "clearance/geometry/shapes.h"

namespace clearance {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

/// "revolute", "continuous", "prismatic", "fixed".
const char* joint_type_name(JointType type) noexcept;

/// Position limits (rad or m) and velocity limit (rad/s or m/s). A continuous
/// joint has lower = -inf, upper = +inf; a joint without a velocity limit has
/// velocity = +inf. Unused for fixed joints.
struct JointLimits {
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  ///< index into RobotModel::links()
  int child_link = -1;   ///< index into RobotModel::links()
  /// Pose of the joint frame J in the parent link frame P (the URDF `<origin>`).
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  /// Unit axis in J (rotation axis through J's origin, or translation
  /// direction). Unused for fixed joints.
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();
  JointLimits limits;
  /// Index of this joint's value in q; -1 for a fixed joint.
  int q_index = -1;
};

/// How forward kinematics applies a joint, derived from it once by
/// RobotModel (RobotModel::joint_motions).
struct JointMotion {
  /// X_PJ has a rotation; without one the child takes the parent's.
  bool origin_rotated = false;
  /// 0, 1 or 2 when axis_J is +-x, +-y or +-z exactly; -1 otherwise.
  int axis_along = -1;
  /// axis_J points along -x, -y or -z.
  bool axis_negative = false;
};

/// Where a collision shape came from, and how tight its fit is.
enum class GeometrySource { kSphere, kBox, kCylinder, kMesh, kDirect };

/// "sphere", "box", "cylinder", "mesh", "direct".
const char* geometry_source_name(GeometrySource source) noexcept;

/// One collision element of a link: a primitive expressed in the link frame L
/// (read the shape's "W" as L: Box::X_WB is X_LB, Capsule::p_WP is p_LP).
///
/// A mesh may be fitted with several primitives (fit_enclosing_parts): it then
/// becomes part_count consecutive elements of its link, parts 0..part_count-1,
/// named `NAME#PART`, each with the same mesh_file, mesh_scale and
/// mesh_vertices. Each part's primitive_volume is its own shape's; the
/// whole-mesh volumes (source_volume, mesh_hull_volume, mesh_aabb_volume) are
/// shared out in proportion to the parts' primitive volumes, so that they sum
/// over the parts to the whole mesh's, and every part's primitive_volume /
/// mesh_hull_volume is the whole fit's tightness (summed part volumes over the
/// hull volume).
struct CollisionElement {
  std::string name;    ///< the URDF `<collision name>`, or `"<link>/collision_<i>"`; "#<part>" added for a part
  int part_index = 0;  ///< which part of a multi-primitive mesh fit (0 otherwise)
  int part_count = 1;  ///< parts the URDF collision became (1 unless a mesh fitted with several)
  Shape shape_L;
  GeometrySource source = GeometrySource::kDirect;
  std::string mesh_file;  ///< resolved path, for kMesh
  /// The URDF `<mesh scale>`, for kMesh: load_mesh(mesh_file, mesh_scale) gives
  /// the vertices in the mesh frame; the fit encloses them placed at the
  /// collision origin.
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  int mesh_vertices = 0;  ///< for kMesh
  /// Volume of shape_L (m^3).
  double primitive_volume = 0.0;
  /// Volume of what it stands for (m^3): the sphere, box or cylinder itself, or
  /// for a mesh the volume the mesh encloses (divergence theorem), at most
  /// mesh_hull_volume.
  double source_volume = 0.0;
  /// Volume of the convex hull of the mesh's vertices (m^3), for kMesh
  /// (convex_hull_volume): the least a convex primitive holding the mesh can
  /// have, so primitive_volume / mesh_hull_volume is the fit's tightness.
  double mesh_hull_volume = 0.0;
  /// Volume of the mesh's axis-aligned bounding box in L (m^3), for kMesh.
  double mesh_aabb_volume = 0.0;
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< index into RobotModel::joints(); -1 for the root
  std::vector<CollisionElement> collisions;
};

/// Immutable robot model. Links are in depth-first order from the root (link
/// 0), and joint j moves link j + 1, so a parent always precedes its child and
/// forward kinematics is one pass. q holds one value per movable joint, in
/// joint order (q_index increases with the joint index).
class RobotModel {
 public:
  RobotModel() = default;
  /// Builds and validates a model. `links` and `joints` must satisfy the
  /// ordering above (links[j + 1].parent_joint == j, joints[j].child_link ==
  /// j + 1, joints[j].parent_link <= j); q_index is assigned here. The disabled
  /// pairs are the adjacent links (adjacent_pairs()) plus
  /// `extra_disabled_pairs`.
  /// @throws std::invalid_argument naming the robot, link or joint: empty or
  ///         duplicate names, broken ordering, non-finite origin, zero axis,
  ///         lower > upper, negative or NaN velocity limit, invalid shape.
  RobotModel(std::string name, std::vector<Link> links, std::vector<Joint> joints,
             std::vector<std::pair<int, int>> extra_disabled_pairs = {});

  const std::string& name() const noexcept { return name_; }
  const std::vector<Link>& links() const noexcept { return links_; }
  const std::vector<Joint>& joints() const noexcept { return joints_; }
  int num_links() const noexcept { return static_cast<int>(links_.size()); }
  int num_joints() const noexcept { return static_cast<int>(joints_.size()); }
  /// Number of movable joints, the size of q.
  int num_positions() const noexcept { return static_cast<int>(q_joints_.size()); }
  /// Joint index of q[i].
  int joint_of_position(int i) const noexcept { return q_joints_[static_cast<std::size_t>(i)]; }
  /// One per joint, in joint order.
  const std::vector<JointMotion>& joint_motions() const noexcept { return joint_motions_; }
  /// Every joint index once, by the depth of its child link (the root's
  /// children first), joint order within a depth: each joint after its
  /// parent link's.
  const std::vector<int>& joints_by_depth() const noexcept { return joints_by_depth_; }

  /// Index of the link named `name`, or -1.
  int find_link(const std::string& name) const noexcept;
  /// Index of the joint named `name`, or -1.
  int find_joint(const std::string& name) const noexcept;
  /// @throws std::invalid_argument naming the link if there is none.
  int link_index(const std::string& name) const;

  /// Index in q of the movable joint named `joint_name` (rad or m).
  /// @throws std::invalid_argument naming the joint if there is none or it is fixed.
  int position_index(const std::string& joint_name) const;
  /// The home configuration: every joint at 0, clamped into its limits
  /// (rad or m); what q = 0 means where 0 is outside a joint's range.
  Eigen::VectorXd home_configuration() const;

  /// Link pairs (i < j) never checked for self-collision, sorted: the
  /// adjacent pairs and the extra ones (SRDF).
  const std::vector<std::pair<int, int>>& disabled_pairs() const noexcept { return disabled_pairs_; }
  bool is_disabled(int link_a, int link_b) const noexcept;
  /// Adjacent pairs (i < j) of links with collision geometry, sorted, as
  /// MoveIt means it: links of one rigid body (welded by fixed joints),
  /// links of two bodies joined by a movable joint, and links of bodies
  /// joined through bodies without collision geometry (a wheel hanging from
  /// a bare suspension link is adjacent to the base).
  const std::vector<std::pair<int, int>>& adjacent_pairs() const noexcept { return adjacent_pairs_; }
  bool is_adjacent(int link_a, int link_b) const noexcept;
  /// The pairs disabled beyond adjacency (extra_disabled_pairs: SRDF), sorted.
  const std::vector<std::pair<int, int>>& extra_disabled_pairs() const noexcept { return extra_disabled_pairs_; }
  bool is_extra_disabled(int link_a, int link_b) const noexcept;
  /// The rigid body of link l: the index of the first link of the set welded
  /// to l by fixed joints (its top-most link).
  int rigid_body_of(int link) const noexcept { return rigid_body_[static_cast<std::size_t>(link)]; }

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> q_joints_;
  std::vector<JointMotion> joint_motions_;
  std::vector<int> joints_by_depth_;
  void find_adjacent_pairs();

  std::vector<int> rigid_body_;
  std::vector<std::pair<int, int>> adjacent_pairs_;
  std::vector<std::pair<int, int>> extra_disabled_pairs_;
  std::vector<std::pair<int, int>> disabled_pairs_;
};

/// Volume (m^3) of a shape; +inf for a half-space.
double shape_volume(const Shape& shape) noexcept;

}  // namespace clearance
