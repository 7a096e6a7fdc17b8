#pragma once
// The collision monitor: a robot (arms on a moving base) among obstacles.
// update() places the robot; the const queries then report signed distances
// (kernels/signed_distance.h) between the robot's collision elements, and
// between them and the obstacles, by pair class.
//
// Frames and units: every pose and point is in the world frame W, in metres
// and radians. The base pose is planar: the robot's root link frame sits at
// (x, y, 0) in W, rotated by yaw about +z.
//
// Bodies. The robot's links are grouped into the base and arms:
//   - arms are given by MonitorOptions::arms (a name and the link at which
//     the arm's subtree starts), or, when none are given, found by a rule
//     that survives ROS layouts (a base_footprint root, a torso lift carrying
//     both arms, wheels, casters, a pan-tilt head, sensors on joints):
//     a chain is "long" when a path down it holds at least min_arm_joints
//     (3) movable joints. From the root, follow each long chain down to the
//     next link where two or more long chains branch. A chain that never
//     branches is an arm (its end effector and short fingers included),
//     starting at its top link. A chain that branches after fewer than
//     min_arm_joints movable joints is the base side (a torso), and its
//     branches are examined in turn. A chain that branches after min_arm_joints
//     or more (a long torso carrying arms, or an arm carrying a
//     multi-fingered hand) cannot be decided: the constructor throws naming
//     the links, and MonitorOptions::arms settles it. An arm is named by the
//     common prefix of its link names ("left_" gives "left") or else by its
//     top link;
//   - every other link belongs to the base side: the links welded to the
//     root, a torso, head, wheels, casters and sensors.
// Pair classes: within one arm (kSelf; pairs inside the base side also count
// as kSelf), between two arms (kArmArm), arm and base (kArmBase), arm and
// obstacle (kArmObstacle), base and obstacle (kBaseObstacle).
// Skipped link pairs: links of one rigid body (welded by fixed joints:
// their distance never changes), adjacent links as MoveIt means it
// (RobotModel::adjacent_pairs: joined by a joint, or through fixed joints or
// links without geometry; MonitorOptions::check_adjacent_links keeps them),
// and pairs disabled in the model (SRDF, see robot/srdf.h). Elements of one
// link are never paired. The robot starts at its home configuration
// (RobotModel::home_configuration).
//
// Real time: update() and every query allocate nothing after setup, do not
// throw, and report bad input through a status. Queries are const and read
// only the monitor, so any number of threads may run them at once between
// two updates. Adding, moving and removing obstacles and update() must not
// run concurrently with queries.
//
// Broad phase: obstacles other than half-spaces live in a dynamic AABB tree
// (monitor/aabb_tree.h) of boxes grown by MonitorOptions::obstacle_box_margin;
// a query descends it by branch and bound (minimum) or pruning (range), and
// tests each obstacle's tight box before its kernel. Robot pairs go by
// blocks of eight elements, skipped whole when their boxes are beyond the
// bound. Each minimum query (closest, closest_by_class) first evaluates
// its class's last answer and searches within that distance: a robot that
// moves little between updates is answered sooner. Results are those of
// checking every pair, whatever was queried before. Adding, moving or
// removing one obstacle costs O(log n) at worst (balanced by rotations,
// never rebuilt), and a move that stays inside its grown box O(1).
//
// Obstacle sets: point clouds (perception/point_cloud.h) and shape sets
// (monitor/shape_set.h: an OctoMap's voxel boxes, a tracker's frame) are
// obstacles too, read through a pointer the caller attaches
// (attach_point_cloud, attach_shape_set) and never copied: every query that
// covers obstacles covers them (class minima, per link, within-distance,
// matrices), with a Body of kind kSetElement naming the set and the point
// or shape index. A perception thread builds the next set while the control
// thread queries the current one and hands it over with a TripleBuffer
// (perception/triple_buffer.h); the control thread attaches the value it
// acquired before its queries. Attaching is a pointer store: it allocates
// nothing and never frees. The attached set must stay alive and unchanged
// until another is attached (or the monitor is destroyed).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "clearance/geometry/aabb.h"
#include "clearance/geometry/bounding_sphere.h"
#include "clearance/geometry/shapes.h"
#include "clearance/kernels/batch.h"
#include "clearance/kernels/signed_distance_result.h"
#include "clearance/monitor/aabb_tree.h"
#include "clearance/robot/kinematics.h"
#include "clearance/robot/robot_model.h"
#include "clearance/robot/robot_state.h"

namespace clearance {

// Obstacle sets and the self filter are read through pointers and
// references: their headers (perception/point_cloud.h, monitor/shape_set.h,
// perception/self_filter.h) are included by whoever builds them.
class PointCloud;
class ShapeSet;
class SelfFilter;

enum class PairClass { kSelf, kArmArm, kArmBase, kArmObstacle, kBaseObstacle };
inline constexpr int kNumPairClasses = 5;
/// "self", "arm_arm", "arm_base", "arm_obstacle", "base_obstacle".
const char* pair_class_name(PairClass pair_class) noexcept;

/// Names an obstacle for as long as it exists. Ids of removed obstacles are
/// reused (so a loop that clears and re-adds obstacles keeps memory flat),
/// each time with the next generation: a handle kept past its obstacle's
/// removal never names the obstacle that took its id.
struct ObstacleHandle {
  int id = -1;                   ///< index in the monitor's handle table
  std::uint32_t generation = 0;  ///< how many obstacles held this id before
  friend bool operator==(ObstacleHandle a, ObstacleHandle b) noexcept {
    return a.id == b.id && a.generation == b.generation;
  }
  friend bool operator!=(ObstacleHandle a, ObstacleHandle b) noexcept { return !(a == b); }
};

enum class BodyKind {
  kNone,
  kLink,        ///< a collision element of a robot link
  kObstacle,    ///< an obstacle added with add_obstacle or set_obstacles
  kSetElement,  ///< a point of an attached point cloud, or a shape of an attached shape set
};

/// One side of a pair: a collision element of a link, or an obstacle.
struct Body {
  BodyKind kind = BodyKind::kNone;
  int link = -1;            ///< RobotModel link index, for kLink
  int element = -1;         ///< index into that link's collisions, for kLink
  ObstacleHandle obstacle;  ///< for kObstacle
  int obstacle_set = -1;    ///< for kSetElement: the set (Monitor::add_obstacle_set)
  /// For kSetElement: the point's input index (PointHit::index) or the
  /// shape's index in the set (ShapeHit::index).
  std::size_t set_element = static_cast<std::size_t>(-1);
};

/// A pair and its signed distance, result from a to b (a is always a link).
/// When no pair exists (no obstacles, say) both bodies are kNone and the
/// distance is +inf.
struct MonitorPair {
  PairClass pair_class = PairClass::kSelf;
  Body a;
  Body b;
  SignedDistanceResult result = no_pair();

  bool found() const noexcept { return a.kind != BodyKind::kNone; }
  double distance() const noexcept { return result.distance; }

 private:
  static SignedDistanceResult no_pair() noexcept {
    SignedDistanceResult r;
    r.distance = std::numeric_limits<double>::infinity();
    return r;
  }
};

/// A robot-internal pair the monitor checks: two collision elements (for
/// kArmBase, a is the arm's) and their class.
struct RobotElementPair {
  Body a;
  Body b;
  PairClass pair_class = PairClass::kSelf;
};

/// The minimum of each pair class, indexed by static_cast<int>(PairClass).
using ClassMinimums = std::array<MonitorPair, kNumPairClasses>;

/// Planar pose of the base in W: metres, metres, radians (yaw about +z).
struct BasePose {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  Eigen::Isometry3d to_isometry() const noexcept;
};

struct ArmSpec {
  std::string name;
  std::string root_link;  ///< the arm is this link and everything below it
};

struct MonitorOptions {
  /// Empty: arms found automatically (see the header notes).
  std::vector<ArmSpec> arms;
  /// The automatic rule's least number of movable joints in a chain for it
  /// to be an arm.
  int min_arm_joints = 3;
  /// Check adjacent link pairs too (RobotModel::adjacent_pairs); links of
  /// one rigid body and SRDF pairs stay skipped.
  bool check_adjacent_links = false;
  /// How far (m, finite, >= 0) each obstacle's box in the broad phase is
  /// grown, so that moves within it leave the tree alone. Larger margins
  /// make moves cheaper and queries prune less; answers do not depend on it.
  double obstacle_box_margin = 0.02;
};

/// The matrices of the system we grow from, signed distances in metres.
/// Skipped pairs (see the header notes) and links without collision geometry
/// hold +inf; a link's entry is its closest element's.
struct DistanceMatrices {
  /// num_links x (num_obstacles + num_obstacle_sets): columns in
  /// obstacle_handles() order, then one per obstacle set (the distance to
  /// its nearest point or shape; +inf for an empty or detached set).
  Eigen::MatrixXd link_obstacle;
  /// num_links x num_links, symmetric, +inf on the diagonal.
  Eigen::MatrixXd link_link;
  /// base_links().size() x (num_obstacles + num_obstacle_sets).
  Eigen::MatrixXd base_obstacle;
};

class Monitor {
 public:
  /// Groups the links, lists the pairs to check and places the robot at
  /// its home configuration and base pose (0, 0, 0).
  /// @throws std::invalid_argument naming the field: obstacle_box_margin
  ///         negative or not finite.
  /// @throws std::invalid_argument naming the arm or link: an arm whose
  ///         root link does not exist, is the root, or lies inside another
  ///         arm; duplicate or empty arm names; arms the automatic rule
  ///         cannot tell apart (naming the candidate links).
  explicit Monitor(RobotModel model, MonitorOptions options = {});

  // --- Obstacles (setup-time or between updates; not concurrent with
  // queries). Shapes are in W.

  /// O(log n) amortised in the number of obstacles: each time the obstacles
  /// added since the broad phase's last rebuild reach the number it then
  /// held (and at least kInsertsBeforeRebuild), it is rebuilt top-down,
  /// O(n log n) and allocation-free: trees grown one insert at a time
  /// answer queries more slowly (measured: 27% at 10^4 obstacles).
  /// @throws std::invalid_argument naming the obstacle's field if invalid.
  ObstacleHandle add_obstacle(const Shape& shape_W);
  static constexpr int kInsertsBeforeRebuild = 256;
  /// Replaces the obstacle's shape (any type). Allocates nothing unless a
  /// half-space becomes a bounded shape or the other way round. O(log n)
  /// in the number of obstacles at worst; O(1) while the new shape's box
  /// stays inside the old one grown by obstacle_box_margin.
  /// @throws std::invalid_argument for an unknown handle or invalid shape.
  void move_obstacle(ObstacleHandle handle, const Shape& shape_W);
  /// @throws std::invalid_argument for an unknown handle.
  void remove_obstacle(ObstacleHandle handle);
  void clear_obstacles() noexcept;
  /// Replaces every obstacle by `shapes_W` (one frame of a tracker, say) and
  /// writes their handles to `handles_out` (resized to shapes_W.size();
  /// allocating only when it grows), building the broad phase top-down in
  /// one pass. Allocates nothing when reserve_obstacles covered the count.
  /// @throws std::invalid_argument naming the index and field of an invalid
  ///         shape; the monitor is then unchanged.
  void set_obstacles(const std::vector<Shape>& shapes_W, std::vector<ObstacleHandle>& handles_out);
  /// Room for `count` more obstacles, so that adding up to that many later
  /// (and removing and re-adding them, any number of times) does not allocate.
  void reserve_obstacles(int count);
  bool contains(ObstacleHandle handle) const noexcept;
  int num_obstacles() const noexcept { return static_cast<int>(obstacles_.size()); }
  /// @throws std::invalid_argument for an unknown handle.
  const Shape& obstacle(ObstacleHandle handle) const;
  /// Current obstacles, in the order of the matrices' columns.
  const std::vector<ObstacleHandle>& obstacle_handles() const noexcept { return obstacle_handles_; }

  // --- Obstacle sets (see the header notes).

  /// Adds an obstacle set named `name` (for body_name), empty until a cloud
  /// or shape set is attached; returns its index (0, 1, ...). Setup time.
  /// @throws std::invalid_argument if the name is empty or already used.
  int add_obstacle_set(const std::string& name);
  int num_obstacle_sets() const noexcept { return static_cast<int>(obstacle_sets_.size()); }
  /// @throws std::invalid_argument naming the index if out of range.
  const std::string& obstacle_set_name(int set) const;
  /// Makes set `set` the point cloud `cloud` (world frame; nullptr: empty).
  /// Real time: a pointer store. Returns false (and changes nothing) for a
  /// set index out of range.
  bool attach_point_cloud(int set, const PointCloud* cloud) noexcept;
  /// Makes set `set` the shapes of `shapes` (world frame; nullptr: empty).
  bool attach_shape_set(int set, const ShapeSet* shapes) noexcept;
  /// The cloud attached to `set`, or nullptr (none, a shape set, or a set
  /// index out of range).
  const PointCloud* point_cloud(int set) const noexcept;
  /// The shape set attached to `set`, or nullptr.
  const ShapeSet* shape_set(int set) const noexcept;

  // --- Real-time path.

  /// Places the robot: q one value per movable joint (rad or m, model
  /// order), the base at `base`. On any status but kOk nothing changes.
  KinematicsStatus update(const Eigen::Ref<const Eigen::VectorXd>& q, const BasePose& base) noexcept;
  /// As above with a full root pose X_W0 (for bases that are not planar).
  KinematicsStatus update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Isometry3d& X_W0) noexcept;
  /// As update(), throwing std::invalid_argument naming "q", "q[i] (joint
  /// NAME)" or "base pose".
  void update_checked(const Eigen::Ref<const Eigen::VectorXd>& q, const BasePose& base);

  /// The closest pair over every class.
  MonitorPair closest() const noexcept;
  /// The closest pair of one class.
  MonitorPair closest(PairClass pair_class) const noexcept;
  /// The closest pair of every class.
  ClassMinimums closest_by_class() const noexcept;
  /// out[l]: the closest pair with link l as body a, over every class;
  /// found() is false for links without geometry or partners. out is
  /// resized to num_links (allocating only when its size differs).
  void closest_per_link(std::vector<MonitorPair>& out) const;
  /// How pairs_within treats out's capacity.
  enum class OutCapacity {
    kGrow,   ///< out grows as needed (setup and reports; may allocate, may throw bad_alloc)
    kFixed,  ///< real time: out never grows beyond out.capacity(), so nothing allocates
  };
  /// Every checked pair at signed distance <= max_distance (m), in no
  /// particular order. out is cleared first. Returns how many pairs are
  /// within max_distance. With kGrow, out holds them all (it allocates only
  /// when the pairs outgrow its capacity). With kFixed, out keeps the
  /// out.capacity() closest of them (ties broken arbitrarily) and the rest
  /// are dropped: truncation is a return value greater than out.size().
  /// kFixed neither allocates nor throws; reserve out at setup.
  std::size_t pairs_within(double max_distance, std::vector<MonitorPair>& out,
                           OutCapacity capacity = OutCapacity::kGrow) const;
  /// Every distance, for reports: O(links x obstacles), no broad phase.
  /// Allocates only when a matrix changes size.
  void distance_matrices(DistanceMatrices& out) const;

  // --- What the monitor holds.

  const RobotModel& model() const noexcept { return model_; }
  /// Link poses of the last successful update.
  const RobotState& state() const noexcept { return state_; }
  const std::vector<std::string>& arm_names() const noexcept { return arm_names_; }
  /// Arm index of link l, or -1 for a base link.
  int arm_of_link(int link) const noexcept { return arm_of_link_[static_cast<std::size_t>(link)]; }
  /// Links of the base, in model order.
  const std::vector<int>& base_links() const noexcept { return base_links_; }
  /// Robot-internal element pairs checked, with their class.
  int num_robot_pairs() const noexcept { return static_cast<int>(robot_pairs_.size()); }
  /// Every robot-internal element pair checked, sorted by class. Allocates:
  /// for setup, such as mirroring the scene into another engine.
  std::vector<RobotElementPair> robot_element_pairs() const;
  /// Link pairs (i < j) with at least one element pair checked, sorted.
  std::vector<std::pair<int, int>> checked_link_pairs() const;
  /// World-frame shape of a link's collision element at the last update.
  const Shape& element_shape(int link, int element) const noexcept;
  /// Every collision element's world-frame shape at the last update, links
  /// in model order and each link's elements in order.
  const std::vector<Shape>& element_shapes() const noexcept { return element_shapes_W_; }

  /// Self-filtering (what ROS's robot_self_filter does to a depth camera's
  /// view of its own robot): removes from *p_W (m, world frame) the points
  /// within `padding` (m, >= 0) of the robot's collision elements at the last
  /// update, judged by the kernels (see perception/self_filter.h), keeping
  /// the others in order; returns how many were removed. `filter` is the
  /// caller's scratch: reserved for element_shapes().size() shapes at setup,
  /// the call allocates nothing. Non-finite points are kept.
  /// @throws std::invalid_argument naming `padding` if it is negative or not
  ///         finite.
  std::size_t filter_robot_points(SelfFilter& filter, std::vector<Eigen::Vector3d>* p_W, double padding) const;
  /// "link NAME" or "obstacle ID"; "none" for kNone.
  std::string body_name(const Body& body) const;

 private:
  struct Element {
    int link;
    int element;
    int arm;  // -1 base
  };
  // Elements searched against the obstacle tree together: runs of at most
  // kElementsPerGroup consecutive arm elements (any arm), or base elements;
  // box = their union.
  struct ElementGroup {
    std::vector<int> elements;
    Aabb box;
  };
  struct RobotPair {
    int a;  // element indices
    int b;
    PairClass pair_class;
  };

  void group_links(const MonitorOptions& options);
  void list_pairs(const MonitorOptions& options);
  void list_block_pairs();
  void place_elements() noexcept;
  int slot_of(ObstacleHandle handle) const;
  Body element_body(int e) const noexcept;
  MonitorPair robot_pair_result(const RobotPair& pair, const SignedDistanceResult& r) const noexcept;
  // Closest obstacle to element e, if strictly closer than best.distance.
  void closest_obstacle(int e, PairClass pair_class, MonitorPair& best) const noexcept;
  // The same for a group of elements inside group_box: one descent of the
  // tree, pruned against the group's box, elements tested at the leaves.
  // One descent of the obstacle tree for all of `groups`, a node's bound
  // being its nearest group box; elements are tested at the leaves.
  void closest_obstacle(const std::vector<ElementGroup>& groups, const AabbColumns& group_boxes, PairClass pair_class,
                        MonitorPair& best) const noexcept;
  // The closest pair of one class, if strictly closer than best.distance.
  void closest_of_class(PairClass pair_class, MonitorPair& best) const noexcept;
  void search_class(PairClass pair_class, MonitorPair& best) const noexcept;
  // The distance of class c's hint pair, padded by the rounding slack
  // (+inf without a hint); then the hint is the answer's pair.
  double hint_bound(PairClass pair_class) const noexcept;
  void keep_hint(PairClass pair_class, const MonitorPair& answer) const noexcept;

  void closest_robot_pair(PairClass pair_class, MonitorPair& best) const noexcept;

  RobotModel model_;
  RobotState state_;
  std::vector<std::string> arm_names_;
  std::vector<int> arm_of_link_;
  std::vector<int> base_links_;
  std::vector<Element> elements_;
  std::vector<int> first_element_of_link_;  // elements of link l: [first[l], first[l + 1])
  std::vector<Shape> element_shapes_W_;
  std::vector<Aabb> element_boxes_;
  std::vector<BoundingSphere> element_spheres_;
  AabbColumns element_box_columns_;     // element_boxes_, for batch_block_gaps_below
  std::vector<RobotPair> robot_pairs_;  // sorted by class, then a, then b
  /// Robot pairs of one class between two blocks of kPairBlock elements,
  /// rows <= cols: bit kPairBlock r + c of `pairs` is the pair of elements
  /// kPairBlock rows + r and kPairBlock cols + c (r < c in a diagonal
  /// block); of `swapped`, one listed with the second of those first
  /// (arm-base pairs name the arm's element first).
  struct BlockPairs {
    int rows, cols;
    std::uint64_t pairs, swapped;
  };
  std::vector<BlockPairs> block_pairs_;                       // sorted by class, then rows, then cols
  std::array<int, kNumPairClasses + 1> block_pairs_begin_{};  // block_pairs_ of class c: [begin[c], begin[c + 1])
  std::vector<Aabb> element_block_boxes_;                     // block k: union of its elements' boxes
  std::array<int, kNumPairClasses + 1> class_begin_{};  // robot_pairs_ of class c: [begin[c], begin[c + 1])
  std::vector<ElementGroup> arm_groups_;
  std::vector<ElementGroup> base_groups_;
  AabbColumns arm_group_boxes_;   // arm_groups_[g].box
  AabbColumns base_group_boxes_;  // base_groups_[g].box

  /// A pair of element indices a, b (obstacle classes: element a and
  /// obstacle slot b), or none. Written by concurrent queries: relaxed
  /// atomics, since any value read names a pair.
  class PairHint {
   public:
    PairHint() = default;
    PairHint(const PairHint& other) noexcept : packed_(other.packed_.load(std::memory_order_relaxed)) {}
    PairHint& operator=(const PairHint& other) noexcept {
      packed_.store(other.packed_.load(std::memory_order_relaxed), std::memory_order_relaxed);
      return *this;
    }
    /// False when none.
    bool get(int& a, int& b) const noexcept {
      const std::uint64_t v = packed_.load(std::memory_order_relaxed);
      if (v == kNone) return false;
      a = static_cast<int>(v >> 32);
      b = static_cast<int>(v & 0xFFFFFFFFu);
      return true;
    }
    void set(int a, int b) noexcept {
      packed_.store(static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32 | static_cast<std::uint32_t>(b),
                    std::memory_order_relaxed);
    }

   private:
    static constexpr std::uint64_t kNone = ~std::uint64_t{0};
    std::atomic<std::uint64_t> packed_{kNone};
  };
  mutable std::array<PairHint, kNumPairClasses> hints_;
  double robot_extent_ = 0.0;  // largest |coordinate| of the elements' boxes (m)

  // Obstacles, dense: slot i holds obstacles_[i] named obstacle_handles_[i].
  std::vector<Shape> obstacles_;
  std::vector<Aabb> obstacle_boxes_;
  std::vector<BoundingSphere> obstacle_spheres_;
  std::vector<ObstacleHandle> obstacle_handles_;
  std::vector<int> obstacle_leaf_;   // tree leaf, or -1 for a half-space
  struct HandleEntry {
    int slot = -1;  // -1 while the id is free
    std::uint32_t generation = 0;
  };
  std::vector<HandleEntry> handle_entries_;  // by handle id
  std::vector<int> free_handle_ids_;         // capacity kept >= handle_entries_.size()
  ObstacleHandle take_handle(int slot);
  ObstacleHandle insert_obstacle(const Shape& shape_W);  // shape_W validated
  void free_handle(ObstacleHandle handle) noexcept;
  std::vector<int> halfspace_slots_;
  AabbTree tree_;
  int inserts_since_rebuild_ = 0;
  int leaves_at_rebuild_ = 0;
  void rebuild_tree() noexcept;

  struct ObstacleSet {
    std::string name;
    const PointCloud* cloud = nullptr;
    const ShapeSet* shapes = nullptr;
  };
  std::vector<ObstacleSet> obstacle_sets_;
  // Closest element of every attached set to element e (or to the groups'
  // elements), if strictly closer than best.distance.
  void closest_set_element(int e, PairClass pair_class, MonitorPair& best) const noexcept;
  void closest_set_element(const std::vector<ElementGroup>& groups, PairClass pair_class,
                           MonitorPair& best) const noexcept;
};

}  // namespace clearance
