#include "clearance/monitor/monitor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

#include "clearance/kernels/batch.h"
#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/shape_set.h"
#include "clearance/perception/point_cloud.h"
#include "clearance/perception/self_filter.h"

namespace clearance {
namespace {

int parent_link_of(const RobotModel& model, int link) {
  const int joint = model.links()[static_cast<std::size_t>(link)].parent_joint;
  return joint < 0 ? -1 : model.joints()[static_cast<std::size_t>(joint)].parent_link;
}

bool in_subtree(const RobotModel& model, int link, int subtree_root) {
  for (int l = link; l >= 0; l = parent_link_of(model, l)) {
    if (l == subtree_root) return true;
  }
  return false;
}

// The automatic arm rule (see monitor.h). chain[l]: the most movable joints
// on a path from link l down to a leaf (l's own parent joint not counted).
// A child edge of a link is "long" when its joint (if movable) plus its
// child's chain reach min_joints.
std::vector<int> find_arm_roots(const RobotModel& model, int min_joints) {
  const int n = model.num_links();
  std::vector<int> chain(static_cast<std::size_t>(n), 0);
  std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
  auto movable = [&](int child) {
    const int j = model.links()[static_cast<std::size_t>(child)].parent_joint;
    return model.joints()[static_cast<std::size_t>(j)].type == JointType::kFixed ? 0 : 1;
  };
  for (int l = n - 1; l >= 1; --l) {  // children follow their parents
    const int parent = parent_link_of(model, l);
    chain[static_cast<std::size_t>(parent)] =
        std::max(chain[static_cast<std::size_t>(parent)], movable(l) + chain[static_cast<std::size_t>(l)]);
  }
  for (int l = 1; l < n; ++l) children[static_cast<std::size_t>(parent_link_of(model, l))].push_back(l);
  for (auto& c : children) std::sort(c.begin(), c.end());
  auto long_children = [&](int l) {
    std::vector<int> out;
    for (int c : children[static_cast<std::size_t>(l)]) {
      if (movable(c) + chain[static_cast<std::size_t>(c)] >= min_joints) out.push_back(c);
    }
    return out;
  };
  auto name = [&](int l) { return "'" + model.links()[static_cast<std::size_t>(l)].name + "'"; };

  std::vector<int> roots;
  std::vector<int> branch_points = {0};
  while (!branch_points.empty()) {
    const int at = branch_points.back();
    branch_points.pop_back();
    const std::vector<int> starts = long_children(at);
    for (auto it = starts.rbegin(); it != starts.rend(); ++it) {
      // Follow the one long path down to the next link with two or more long
      // children (a branch point), counting the movable joints on the way.
      int l = *it;
      int stem = movable(l);
      std::vector<int> below = long_children(l);
      while (below.size() == 1) {
        l = below.front();
        stem += movable(l);
        below = long_children(l);
      }
      // A lone chain to its end (an end effector's short fingers included).
      if (below.empty()) {
        roots.push_back(*it);
      } else if (stem < min_joints) {
        branch_points.push_back(l);  // a torso: its branches are the arms
      } else {
        std::string branches;
        for (int b : below) branches += (branches.empty() ? "" : ", ") + name(b);
        throw std::invalid_argument(
            "monitor of robot '" + model.name() + "': cannot tell the arms apart: the chain from link " + name(*it) +
            " has " + std::to_string(stem) + " movable joints and then branches at link " + name(l) + " into " +
            branches + " (a torso carrying arms, or an arm carrying a multi-fingered hand); name the arms " +
            "explicitly: MonitorOptions::arms, `--arm NAME=ROOT_LINK` on the command line, or robot.arms in a scenario");
      }
    }
  }
  std::sort(roots.begin(), roots.end());
  return roots;
}

// "left_base_link", "left_shoulder_link" -> "left"; "" when the names share
// no prefix ending at an underscore.
std::string common_prefix_name(const RobotModel& model, const std::vector<int>& links) {
  std::string prefix = model.links()[static_cast<std::size_t>(links.front())].name;
  for (int l : links) {
    const std::string& name = model.links()[static_cast<std::size_t>(l)].name;
    std::size_t n = 0;
    while (n < prefix.size() && n < name.size() && prefix[n] == name[n]) ++n;
    prefix.resize(n);
  }
  const std::size_t underscore = prefix.rfind('_');
  return underscore == std::string::npos ? std::string() : prefix.substr(0, underscore);
}

// Elements per group searched together against the obstacle tree (runs of
// one arm): a tree node is bounded by the union of all groups, a leaf by
// each group's box before its elements are tested. Instruction counts per
// loop of the mobile manipulator among 100 and 10,000 random obstacles
// (monitor_bench's scene): groups of 3: 38.0k, 64.1k; 4: 37.6k, 62.1k; one
// per arm: 37.7k, 63.9k. Bounding nodes by each group instead cost more
// (one per arm: 43.0k, 73.8k).
constexpr int kElementsPerGroup = 4;
// Element gaps a leaf keeps between its two passes; larger groups recompute.
constexpr std::size_t kCachedGaps = 64;
// Groups whose boxes an obstacle leaf tests by one batch call, above this
// many (the mobile manipulator's few groups ran 3-4% slower batched); at
// most kMaxListedGroups (the list lives on the stack).
constexpr std::size_t kMinBatchedGroups = 8;
constexpr std::size_t kMaxListedGroups = 512;

bool is_halfspace(const Shape& shape) noexcept { return std::holds_alternative<Halfspace>(shape); }

void resize_filled(Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
  m.setConstant(std::numeric_limits<double>::infinity());
}

}  // namespace

const char* pair_class_name(PairClass pair_class) noexcept {
  switch (pair_class) {
    case PairClass::kSelf:
      return "self";
    case PairClass::kArmArm:
      return "arm_arm";
    case PairClass::kArmBase:
      return "arm_base";
    case PairClass::kArmObstacle:
      return "arm_obstacle";
    case PairClass::kBaseObstacle:
      return "base_obstacle";
  }
  return "unknown";
}

Eigen::Isometry3d BasePose::to_isometry() const noexcept {
  Eigen::Isometry3d X_W0 = Eigen::Isometry3d::Identity();
  X_W0.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_W0.translation() = Eigen::Vector3d(x, y, 0.0);
  return X_W0;
}

Monitor::Monitor(RobotModel model, MonitorOptions options) : model_(std::move(model)), state_(model_) {
  if (!(options.obstacle_box_margin >= 0.0) || !std::isfinite(options.obstacle_box_margin)) {
    throw std::invalid_argument("monitor: MonitorOptions::obstacle_box_margin must be finite and >= 0 m, got " +
                                std::to_string(options.obstacle_box_margin));
  }
  tree_ = AabbTree(options.obstacle_box_margin);
  group_links(options);
  list_pairs(options);
  element_shapes_W_.resize(elements_.size());
  element_boxes_.resize(elements_.size());
  element_spheres_.resize(elements_.size());
  // A ball's radius is the same in every pose (the square root of
  // bounding_sphere_of, once): place_elements moves only its centre.
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const Link& link = model_.links()[static_cast<std::size_t>(elements_[e].link)];
    element_spheres_[e].radius =
        bounding_sphere_of(link.collisions[static_cast<std::size_t>(elements_[e].element)].shape_L).radius;
  }
  element_box_columns_.reserve(elements_.size());
  for (std::size_t e = 0; e < elements_.size(); ++e) element_box_columns_.push_back(Aabb{});
  element_block_boxes_.resize((elements_.size() + kPairBlock - 1) / kPairBlock);
  for (std::size_t g = 0; g < arm_groups_.size(); ++g) arm_group_boxes_.push_back(Aabb{});
  for (std::size_t g = 0; g < base_groups_.size(); ++g) base_group_boxes_.push_back(Aabb{});
  list_block_pairs();
  update(model_.home_configuration(), BasePose{});
}

void Monitor::group_links(const MonitorOptions& options) {
  const int n = model_.num_links();
  arm_of_link_.assign(static_cast<std::size_t>(n), -1);
  const std::vector<int> arm_roots = options.arms.empty() ? find_arm_roots(model_, options.min_arm_joints)
                                                          : std::vector<int>();
  auto subtree_of = [&](int root) {
    std::vector<int> links;
    for (int l = root; l < n; ++l) {
      if (in_subtree(model_, l, root)) links.push_back(l);
    }
    return links;
  };
  auto assign = [&](const std::vector<int>& links) {
    for (int l : links) arm_of_link_[static_cast<std::size_t>(l)] = static_cast<int>(arm_names_.size());
  };

  if (options.arms.empty()) {
    for (int root : arm_roots) {
      const std::vector<int> links = subtree_of(root);
      std::string name = common_prefix_name(model_, links);
      if (name.empty()) name = model_.links()[static_cast<std::size_t>(root)].name;
      if (std::find(arm_names_.begin(), arm_names_.end(), name) != arm_names_.end()) {
        name = model_.links()[static_cast<std::size_t>(root)].name;
      }
      assign(links);
      arm_names_.push_back(name);
    }
  } else {
    for (const ArmSpec& arm : options.arms) {
      const std::string where = "monitor of robot '" + model_.name() + "': arm '" + arm.name + "'";
      if (arm.name.empty()) throw std::invalid_argument("monitor of robot '" + model_.name() + "': an arm has no name");
      if (std::find(arm_names_.begin(), arm_names_.end(), arm.name) != arm_names_.end()) {
        throw std::invalid_argument(where + " is given twice");
      }
      const int root = model_.find_link(arm.root_link);
      if (root < 0) throw std::invalid_argument(where + ": root_link '" + arm.root_link + "' is not a link");
      if (root == 0) throw std::invalid_argument(where + ": root_link '" + arm.root_link + "' is the robot's root");
      const std::vector<int> links = subtree_of(root);
      for (int l : links) {
        const int other = arm_of_link_[static_cast<std::size_t>(l)];
        if (other >= 0) {
          throw std::invalid_argument(where + ": link '" + model_.links()[static_cast<std::size_t>(l)].name +
                                      "' is also in arm '" + arm_names_[static_cast<std::size_t>(other)] + "'");
        }
      }
      assign(links);
      arm_names_.push_back(arm.name);
    }
  }
  for (int l = 0; l < n; ++l) {
    if (arm_of_link_[static_cast<std::size_t>(l)] < 0) base_links_.push_back(l);
  }
}

void Monitor::list_pairs(const MonitorOptions& options) {
  const int n = model_.num_links();
  first_element_of_link_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int l = 0; l < n; ++l) {
    const Link& link = model_.links()[static_cast<std::size_t>(l)];
    first_element_of_link_[static_cast<std::size_t>(l)] = static_cast<int>(elements_.size());
    for (std::size_t c = 0; c < link.collisions.size(); ++c) {
      const int arm = arm_of_link_[static_cast<std::size_t>(l)];
      elements_.push_back({l, static_cast<int>(c), arm});
      const int e = static_cast<int>(elements_.size()) - 1;
      std::vector<ElementGroup>& groups = arm < 0 ? base_groups_ : arm_groups_;
      const bool extend = !groups.empty() &&
                          elements_[static_cast<std::size_t>(groups.back().elements.back())].arm == arm &&
                          static_cast<int>(groups.back().elements.size()) < kElementsPerGroup;
      if (!extend) groups.emplace_back();
      groups.back().elements.push_back(e);
    }
  }
  first_element_of_link_[static_cast<std::size_t>(n)] = static_cast<int>(elements_.size());

  // Links of one rigid body keep their distance: never checked. Adjacent
  // links are skipped unless asked for; SRDF pairs always are.
  auto skipped = [&](int a, int b) {
    if (model_.rigid_body_of(a) == model_.rigid_body_of(b)) return true;
    return options.check_adjacent_links ? model_.is_extra_disabled(a, b) : model_.is_disabled(a, b);
  };
  for (std::size_t ea = 0; ea < elements_.size(); ++ea) {
    for (std::size_t eb = ea + 1; eb < elements_.size(); ++eb) {
      const Element& a = elements_[ea];
      const Element& b = elements_[eb];
      if (a.link == b.link || skipped(a.link, b.link)) continue;
      PairClass pair_class = PairClass::kSelf;
      int first = static_cast<int>(ea);
      int second = static_cast<int>(eb);
      if (a.arm >= 0 && b.arm >= 0 && a.arm != b.arm) {
        pair_class = PairClass::kArmArm;
      } else if ((a.arm < 0) != (b.arm < 0)) {
        pair_class = PairClass::kArmBase;
        if (a.arm < 0) std::swap(first, second);  // the arm's element first
      }
      robot_pairs_.push_back({first, second, pair_class});
    }
  }
  std::stable_sort(robot_pairs_.begin(), robot_pairs_.end(),
                   [](const RobotPair& x, const RobotPair& y) { return x.pair_class < y.pair_class; });
  for (int c = 0; c <= kNumPairClasses; ++c) {
    class_begin_[static_cast<std::size_t>(c)] = static_cast<int>(
        std::lower_bound(robot_pairs_.begin(), robot_pairs_.end(), c,
                         [](const RobotPair& p, int cls) { return static_cast<int>(p.pair_class) < cls; }) -
        robot_pairs_.begin());
  }
}

void Monitor::list_block_pairs() {
  block_pairs_.clear();
  constexpr int kBlock = static_cast<int>(kPairBlock);
  // Each pair as a one-bit entry, sorted and merged: O(P log P) for P pairs.
  std::vector<BlockPairs> bits;
  for (int c = 0; c < kNumPairClasses; ++c) {
    block_pairs_begin_[static_cast<std::size_t>(c)] = static_cast<int>(block_pairs_.size());
    bits.clear();
    for (int k = class_begin_[static_cast<std::size_t>(c)]; k < class_begin_[static_cast<std::size_t>(c) + 1]; ++k) {
      const RobotPair& p = robot_pairs_[static_cast<std::size_t>(k)];
      const int lo = std::min(p.a, p.b);
      const int hi = std::max(p.a, p.b);
      const std::uint64_t bit = std::uint64_t{1} << (kBlock * (lo % kBlock) + hi % kBlock);
      bits.push_back({lo / kBlock, hi / kBlock, bit, p.a > p.b ? bit : 0});
    }
    std::sort(bits.begin(), bits.end(), [](const BlockPairs& x, const BlockPairs& y) {
      return std::tie(x.rows, x.cols) < std::tie(y.rows, y.cols);
    });
    for (const BlockPairs& entry : bits) {
      const bool same = static_cast<int>(block_pairs_.size()) > block_pairs_begin_[static_cast<std::size_t>(c)] &&
                        block_pairs_.back().rows == entry.rows && block_pairs_.back().cols == entry.cols;
      if (!same) {
        block_pairs_.push_back(entry);
      } else {
        block_pairs_.back().pairs |= entry.pairs;
        block_pairs_.back().swapped |= entry.swapped;
      }
    }
  }
  block_pairs_begin_[kNumPairClasses] = static_cast<int>(block_pairs_.size());
}

// --- Obstacles.

int Monitor::slot_of(ObstacleHandle handle) const {
  if (!contains(handle)) {
    std::string name = "monitor: obstacle " + std::to_string(handle.id);
    if (handle.generation > 0) name += " (generation " + std::to_string(handle.generation) + ")";
    throw std::invalid_argument(name + " does not exist");
  }
  return handle_entries_[static_cast<std::size_t>(handle.id)].slot;
}

bool Monitor::contains(ObstacleHandle handle) const noexcept {
  if (handle.id < 0 || handle.id >= static_cast<int>(handle_entries_.size())) return false;
  const HandleEntry& entry = handle_entries_[static_cast<std::size_t>(handle.id)];
  return entry.slot >= 0 && entry.generation == handle.generation;
}

ObstacleHandle Monitor::take_handle(int slot) {
  if (free_handle_ids_.empty()) {
    handle_entries_.push_back(HandleEntry{});
    free_handle_ids_.push_back(static_cast<int>(handle_entries_.size()) - 1);
    // Freeing every id must never allocate (clear_obstacles is noexcept).
    if (free_handle_ids_.capacity() < handle_entries_.capacity()) free_handle_ids_.reserve(handle_entries_.capacity());
  }
  const int id = free_handle_ids_.back();
  free_handle_ids_.pop_back();
  HandleEntry& entry = handle_entries_[static_cast<std::size_t>(id)];
  entry.slot = slot;
  return ObstacleHandle{id, entry.generation};
}

void Monitor::free_handle(ObstacleHandle handle) noexcept {
  HandleEntry& entry = handle_entries_[static_cast<std::size_t>(handle.id)];
  entry.slot = -1;
  ++entry.generation;  // wraps after 2^32 reuses of one id
  free_handle_ids_.push_back(handle.id);  // within capacity, see take_handle
}

const Shape& Monitor::obstacle(ObstacleHandle handle) const {
  return obstacles_[static_cast<std::size_t>(slot_of(handle))];
}

void Monitor::reserve_obstacles(int count) {
  const std::size_t total = obstacles_.size() + static_cast<std::size_t>(std::max(count, 0));
  obstacles_.reserve(total);
  obstacle_boxes_.reserve(total);
  obstacle_spheres_.reserve(total);
  obstacle_handles_.reserve(total);
  obstacle_leaf_.reserve(total);
  // Ids are reused: the table needs as many entries as obstacles at once.
  if (handle_entries_.size() < total) {
    handle_entries_.reserve(total);
    free_handle_ids_.reserve(total);
  }
  tree_.reserve(static_cast<int>(total));
}

ObstacleHandle Monitor::add_obstacle(const Shape& shape_W) {
  try {
    validate(shape_W);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("monitor: new obstacle (number " + std::to_string(obstacles_.size()) +
                                "): " + e.what());
  }
  return insert_obstacle(shape_W);
}

ObstacleHandle Monitor::insert_obstacle(const Shape& shape_W) {
  const int slot = static_cast<int>(obstacles_.size());
  const ObstacleHandle handle = take_handle(slot);
  const Aabb box = aabb_of(shape_W);
  obstacles_.push_back(shape_W);
  obstacle_boxes_.push_back(box);
  obstacle_spheres_.push_back(bounding_sphere_of(shape_W));
  obstacle_handles_.push_back(handle);
  if (is_halfspace(shape_W)) {
    halfspace_slots_.push_back(slot);
    obstacle_leaf_.push_back(-1);
  } else {
    obstacle_leaf_.push_back(tree_.insert(box, slot));
    if (++inserts_since_rebuild_ >= std::max(kInsertsBeforeRebuild, leaves_at_rebuild_)) rebuild_tree();
  }
  return handle;
}

void Monitor::rebuild_tree() noexcept {
  tree_.rebuild();
  inserts_since_rebuild_ = 0;
  leaves_at_rebuild_ = tree_.size();
}

void Monitor::move_obstacle(ObstacleHandle handle, const Shape& shape_W) {
  const int slot = slot_of(handle);
  try {
    validate(shape_W);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("monitor: obstacle " + std::to_string(handle.id) + ": " + e.what());
  }
  const std::size_t s = static_cast<std::size_t>(slot);
  const bool was_halfspace = obstacle_leaf_[s] < 0;
  const Aabb box = aabb_of(shape_W);
  if (was_halfspace && !is_halfspace(shape_W)) {
    halfspace_slots_.erase(std::find(halfspace_slots_.begin(), halfspace_slots_.end(), slot));
    obstacle_leaf_[s] = tree_.insert(box, slot);
  } else if (!was_halfspace && is_halfspace(shape_W)) {
    tree_.remove(obstacle_leaf_[s]);
    obstacle_leaf_[s] = -1;
    halfspace_slots_.push_back(slot);
  } else if (!was_halfspace) {
    tree_.move(obstacle_leaf_[s], box);
  }
  obstacles_[s] = shape_W;
  obstacle_boxes_[s] = box;
  obstacle_spheres_[s] = bounding_sphere_of(shape_W);
}

void Monitor::remove_obstacle(ObstacleHandle handle) {
  const int slot = slot_of(handle);
  const std::size_t s = static_cast<std::size_t>(slot);
  if (obstacle_leaf_[s] < 0) {
    halfspace_slots_.erase(std::find(halfspace_slots_.begin(), halfspace_slots_.end(), slot));
  } else {
    tree_.remove(obstacle_leaf_[s]);
  }
  // Keep the slots dense: the last obstacle takes the freed slot.
  const std::size_t last = obstacles_.size() - 1;
  if (s != last) {
    obstacles_[s] = obstacles_[last];
    obstacle_boxes_[s] = obstacle_boxes_[last];
    obstacle_spheres_[s] = obstacle_spheres_[last];
    obstacle_handles_[s] = obstacle_handles_[last];
    obstacle_leaf_[s] = obstacle_leaf_[last];
    if (obstacle_leaf_[s] < 0) {
      *std::find(halfspace_slots_.begin(), halfspace_slots_.end(), static_cast<int>(last)) = slot;
    } else {
      tree_.set_payload(obstacle_leaf_[s], slot);
    }
    handle_entries_[static_cast<std::size_t>(obstacle_handles_[s].id)].slot = slot;
  }
  obstacles_.pop_back();
  obstacle_boxes_.pop_back();
  obstacle_spheres_.pop_back();
  obstacle_handles_.pop_back();
  obstacle_leaf_.pop_back();
  free_handle(handle);
}

void Monitor::set_obstacles(const std::vector<Shape>& shapes_W, std::vector<ObstacleHandle>& handles_out) {
  for (std::size_t i = 0; i < shapes_W.size(); ++i) {
    try {
      validate(shapes_W[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("monitor: set_obstacles: shape " + std::to_string(i) + ": " + e.what());
    }
  }
  handles_out.resize(shapes_W.size());
  clear_obstacles();
  for (std::size_t i = 0; i < shapes_W.size(); ++i) handles_out[i] = insert_obstacle(shapes_W[i]);
  rebuild_tree();
}

void Monitor::clear_obstacles() noexcept {
  for (ObstacleHandle h : obstacle_handles_) free_handle(h);
  obstacles_.clear();
  obstacle_boxes_.clear();
  obstacle_spheres_.clear();
  obstacle_handles_.clear();
  obstacle_leaf_.clear();
  halfspace_slots_.clear();
  tree_.clear();
  inserts_since_rebuild_ = 0;
  leaves_at_rebuild_ = 0;
}

// --- Real-time path.

KinematicsStatus Monitor::update(const Eigen::Ref<const Eigen::VectorXd>& q, const BasePose& base) noexcept {
  if (!std::isfinite(base.x) || !std::isfinite(base.y) || !std::isfinite(base.yaw)) {
    return KinematicsStatus::kNonFinitePose;
  }
  return update(q, base.to_isometry());
}

KinematicsStatus Monitor::update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Isometry3d& X_W0) noexcept {
  const KinematicsStatus status = forward_kinematics(model_, state_, X_W0, q);
  if (status == KinematicsStatus::kOk) place_elements();
  return status;
}

void Monitor::update_checked(const Eigen::Ref<const Eigen::VectorXd>& q, const BasePose& base) {
  const KinematicsStatus status = update(q, base);
  if (status == KinematicsStatus::kOk) return;
  std::ostringstream message;
  message << "monitor of robot '" << model_.name() << "': ";
  if (status == KinematicsStatus::kWrongJointCount) {
    message << "q has " << q.size() << " values, the robot has " << model_.num_positions() << " movable joints";
  } else if (status == KinematicsStatus::kNonFiniteJoint) {
    int i = 0;
    while (i < q.size() && std::isfinite(q[i])) ++i;
    message << "q[" << i << "] (joint " << model_.joints()[static_cast<std::size_t>(model_.joint_of_position(i))].name
            << ") is not finite";
  } else {
    message << "base pose (x " << base.x << ", y " << base.y << ", yaw " << base.yaw << ") is not finite";
  }
  throw std::invalid_argument(message.str());
}

void Monitor::place_elements() noexcept {
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const Element& el = elements_[e];
    const Link& link = model_.links()[static_cast<std::size_t>(el.link)];
    const Eigen::Isometry3d& X_WL = state_.X_WL[static_cast<std::size_t>(el.link)];
    // One visit per element, the world shape written in place.
    std::visit(
        [&](const auto& shape_L) {
          using T = std::decay_t<decltype(shape_L)>;
          T* shape_W = std::get_if<T>(&element_shapes_W_[e]);
          if (shape_W == nullptr) shape_W = &element_shapes_W_[e].template emplace<T>(shape_L);
          *shape_W = transformed(X_WL, shape_L);
          element_boxes_[e] = aabb_of(*shape_W);
          element_spheres_[e].centre = bounding_sphere_centre(*shape_W);
        },
        link.collisions[static_cast<std::size_t>(el.element)].shape_L);
    element_box_columns_.set(e, element_boxes_[e]);
  }
  auto fit = [this](ElementGroup& group) {
    group.box = Aabb{};
    for (int e : group.elements) group.box = group.box.merged(element_boxes_[static_cast<std::size_t>(e)]);
  };
  for (std::size_t k = 0; k < element_block_boxes_.size(); ++k) {
    Aabb block;
    const std::size_t end = std::min(elements_.size(), kPairBlock * (k + 1));
    for (std::size_t e = kPairBlock * k; e < end; ++e) block = block.merged(element_boxes_[e]);
    element_block_boxes_[k] = block;
  }
  Aabb all;
  for (const Aabb& block : element_block_boxes_) all = all.merged(block);
  robot_extent_ =
      element_block_boxes_.empty() ? 0.0 : std::max(all.lower.cwiseAbs().maxCoeff(), all.upper.cwiseAbs().maxCoeff());
  for (std::size_t g = 0; g < arm_groups_.size(); ++g) {
    fit(arm_groups_[g]);
    arm_group_boxes_.set(g, arm_groups_[g].box);
  }
  for (std::size_t g = 0; g < base_groups_.size(); ++g) {
    fit(base_groups_[g]);
    base_group_boxes_.set(g, base_groups_[g].box);
  }
}

// --- Queries.

Body Monitor::element_body(int e) const noexcept {
  const Element& el = elements_[static_cast<std::size_t>(e)];
  Body body;
  body.kind = BodyKind::kLink;
  body.link = el.link;
  body.element = el.element;
  return body;
}

MonitorPair Monitor::robot_pair_result(const RobotPair& pair, const SignedDistanceResult& r) const noexcept {
  MonitorPair out;
  out.pair_class = pair.pair_class;
  out.a = element_body(pair.a);
  out.b = element_body(pair.b);
  out.result = r;
  return out;
}

// Pruned by the boxes against the best so far. (Visiting the pair with the
// nearest boxes first cost more instructions than it saved on our robots.)
void Monitor::closest_robot_pair(PairClass pair_class, MonitorPair& best) const noexcept {
  const std::size_t c = static_cast<std::size_t>(pair_class);
  auto consider = [&](const RobotPair& p, double g2) {
    if (!gap_may_be_closer_than(g2, best.result.distance)) return;
    // Links along a chain have overlapping boxes; their balls prune more.
    if (!may_be_closer_than(element_spheres_[static_cast<std::size_t>(p.a)],
                            element_spheres_[static_cast<std::size_t>(p.b)], best.result.distance)) {
      return;
    }
    const SignedDistanceResult r = signed_distance(element_shapes_W_[static_cast<std::size_t>(p.a)],
                                                   element_shapes_W_[static_cast<std::size_t>(p.b)]);
    if (r.distance < best.result.distance) {
      // Field by field: no temporary MonitorPair built and then copied.
      best.pair_class = p.pair_class;
      best.a = element_body(p.a);
      best.b = element_body(p.b);
      best.result = r;
    }
  };
  // Robots with thousands of pairs spend most of this query on box tests.
  // Pairs go by blocks of elements: two blocks whose boxes are beyond the
  // bound are skipped whole; otherwise one batch call lists their pairs
  // below the bound at the call, and each is then pruned pair by pair,
  // against the bound as it falls.
  std::array<double, kPairBlock * kPairBlock> gaps;
  std::array<std::uint8_t, kPairBlock * kPairBlock> codes;
  // For bounds whose square is not a normal number every pair is listed and
  // the exact rule decides.
  const auto limit2 = [&best] {
    const double bound = best.result.distance;
    return bound > 1e-150 ? bound * bound : std::numeric_limits<double>::infinity();
  };
  for (int k = block_pairs_begin_[c]; k < block_pairs_begin_[c + 1]; ++k) {
    const BlockPairs& blocks = block_pairs_[static_cast<std::size_t>(k)];
    if (!may_be_closer_than(element_block_boxes_[static_cast<std::size_t>(blocks.rows)],
                            element_block_boxes_[static_cast<std::size_t>(blocks.cols)], best.result.distance)) {
      continue;
    }
    const int row_first = static_cast<int>(kPairBlock) * blocks.rows;
    const int col_first = static_cast<int>(kPairBlock) * blocks.cols;
    const std::size_t count =
        batch_block_gaps_below(element_box_columns_, static_cast<std::size_t>(row_first),
                               static_cast<std::size_t>(col_first), blocks.pairs, limit2(), gaps.data(), codes.data());
    for (std::size_t i = 0; i < count; ++i) {
      const int code = codes[i];
      const int a = row_first + code / static_cast<int>(kPairBlock);
      const int b = col_first + code % static_cast<int>(kPairBlock);
      const bool swapped = ((blocks.swapped >> code) & 1u) != 0;
      consider(RobotPair{swapped ? b : a, swapped ? a : b, pair_class}, gaps[i]);
    }
  }
}

void Monitor::closest_obstacle(int e, PairClass pair_class, MonitorPair& best) const noexcept {
  const std::size_t ei = static_cast<std::size_t>(e);
  const Shape& shape = element_shapes_W_[ei];
  const Aabb& box = element_boxes_[ei];
  auto consider = [&](int slot) {
    // The tree holds grown boxes: the tight one prunes better.
    if (!may_be_closer_than(box, obstacle_boxes_[static_cast<std::size_t>(slot)], best.result.distance)) return;
    const SignedDistanceResult r = signed_distance(shape, obstacles_[static_cast<std::size_t>(slot)]);
    if (r.distance < best.result.distance) {
      best.pair_class = pair_class;
      best.a = element_body(e);
      best.b = Body{};
      best.b.kind = BodyKind::kObstacle;
      best.b.obstacle = obstacle_handles_[static_cast<std::size_t>(slot)];
      best.result = r;
    }
  };
  for (int slot : halfspace_slots_) consider(slot);
  tree_.branch_and_bound([&](const Aabb& node) { return gap_squared(box, node); },
                         [&](double g2) { return !gap_may_be_closer_than(g2, best.result.distance); }, consider);
  closest_set_element(e, pair_class, best);
}

void Monitor::closest_obstacle(const std::vector<ElementGroup>& groups, const AabbColumns& group_boxes,
                               PairClass pair_class, MonitorPair& best) const noexcept {
  auto consider = [&](int slot) {
    const std::size_t s = static_cast<std::size_t>(slot);
    auto evaluate = [&](int e) {
      const std::size_t ei = static_cast<std::size_t>(e);
      const Capsule* capsule = std::get_if<Capsule>(&element_shapes_W_[ei]);
      if (capsule ? !may_be_closer_than(*capsule, obstacle_spheres_[s], best.result.distance)
                  : !may_be_closer_than(element_spheres_[ei], obstacle_spheres_[s], best.result.distance)) {
        return;
      }
      const SignedDistanceResult r = signed_distance(element_shapes_W_[ei], obstacles_[s]);
      if (r.distance < best.result.distance) {
        best.pair_class = pair_class;
        best.a = element_body(e);
        best.b = Body{};
        best.b.kind = BodyKind::kObstacle;
        best.b.obstacle = obstacle_handles_[s];
        best.result = r;
      }
    };
    // The groups whose boxes are within the bound, listed once for both
    // passes (by one batch call when there are many); beyond the list's room
    // each pass tests them against the same bound.
    const Aabb& obstacle_box = obstacle_boxes_[s];
    const double first_pass_bound = best.result.distance;
    const bool listed = groups.size() <= kMaxListedGroups;
    std::array<std::uint16_t, kMaxListedGroups> near_groups;
    std::size_t near_count = 0;
    if (listed && groups.size() > kMinBatchedGroups) {
      std::array<double, kMaxListedGroups + kBatchPadding> group_gaps;
      const double limit2 =
          first_pass_bound > 1e-150 ? first_pass_bound * first_pass_bound : std::numeric_limits<double>::infinity();
      const std::size_t count =
          batch_gaps_below(obstacle_box, group_boxes, 0, groups.size(), limit2, group_gaps.data(), near_groups.data());
      for (std::size_t i = 0; i < count; ++i) {
        if (gap_may_be_closer_than(group_gaps[near_groups[i]], first_pass_bound)) {
          near_groups[near_count++] = near_groups[i];
        }
      }
    } else if (listed) {
      for (std::size_t g = 0; g < groups.size(); ++g) {
        if (may_be_closer_than(groups[g].box, obstacle_box, first_pass_bound)) {
          near_groups[near_count++] = static_cast<std::uint16_t>(g);
        }
      }
    }
    const auto for_each_near_group = [&](const auto& visit) {
      if (listed) {
        for (std::size_t i = 0; i < near_count; ++i) visit(groups[near_groups[i]]);
      } else {
        for (const ElementGroup& group : groups) {
          if (may_be_closer_than(group.box, obstacle_box, first_pass_bound)) visit(group);
        }
      }
    };
    // The element whose box is nearest first: it sets the bound the others
    // are pruned against. Gaps are kept for the second pass when they fit.
    std::array<double, kCachedGaps> gaps;
    std::size_t n = 0;
    int first = -1;
    double first_gap2 = std::numeric_limits<double>::infinity();
    for_each_near_group([&](const ElementGroup& group) {
      for (int e : group.elements) {
        const double g2 = gap_squared(element_boxes_[static_cast<std::size_t>(e)], obstacle_box);
        if (n < kCachedGaps) gaps[n++] = g2;
        if (g2 < first_gap2) {
          first_gap2 = g2;
          first = e;
        }
      }
    });
    if (first < 0 || !gap_may_be_closer_than(first_gap2, best.result.distance)) return;
    evaluate(first);
    std::size_t k = 0;
    for_each_near_group([&](const ElementGroup& group) {
      for (int e : group.elements) {
        const double g2 = k < n ? gaps[k] : gap_squared(element_boxes_[static_cast<std::size_t>(e)], obstacle_box);
        ++k;
        if (e != first && gap_may_be_closer_than(g2, best.result.distance)) evaluate(e);
      }
    });
  };
  for (int slot : halfspace_slots_) consider(slot);
  // Nodes are bounded by the union of the groups (one box test per node);
  // leaves by each group, then each element.
  Aabb all;
  for (const ElementGroup& group : groups) all = all.merged(group.box);
  tree_.branch_and_bound([&](const Aabb& node) { return gap_squared(all, node); },
                         [&](double g2) { return !gap_may_be_closer_than(g2, best.result.distance); }, consider);
  closest_set_element(groups, pair_class, best);
}

// --- Obstacle sets.

int Monitor::add_obstacle_set(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("monitor: add_obstacle_set: the name must not be empty");
  for (const ObstacleSet& set : obstacle_sets_) {
    if (set.name == name) throw std::invalid_argument("monitor: add_obstacle_set: '" + name + "' already exists");
  }
  obstacle_sets_.push_back({name, nullptr, nullptr});
  return static_cast<int>(obstacle_sets_.size()) - 1;
}

const std::string& Monitor::obstacle_set_name(int set) const {
  if (set < 0 || set >= num_obstacle_sets()) {
    throw std::invalid_argument("monitor: obstacle set " + std::to_string(set) + " does not exist (" +
                                std::to_string(num_obstacle_sets()) + " sets)");
  }
  return obstacle_sets_[static_cast<std::size_t>(set)].name;
}

bool Monitor::attach_point_cloud(int set, const PointCloud* cloud) noexcept {
  if (set < 0 || set >= num_obstacle_sets()) return false;
  ObstacleSet& s = obstacle_sets_[static_cast<std::size_t>(set)];
  s.cloud = cloud;
  s.shapes = nullptr;
  return true;
}

bool Monitor::attach_shape_set(int set, const ShapeSet* shapes) noexcept {
  if (set < 0 || set >= num_obstacle_sets()) return false;
  ObstacleSet& s = obstacle_sets_[static_cast<std::size_t>(set)];
  s.cloud = nullptr;
  s.shapes = shapes;
  return true;
}

const PointCloud* Monitor::point_cloud(int set) const noexcept {
  return set < 0 || set >= num_obstacle_sets() ? nullptr : obstacle_sets_[static_cast<std::size_t>(set)].cloud;
}

const ShapeSet* Monitor::shape_set(int set) const noexcept {
  return set < 0 || set >= num_obstacle_sets() ? nullptr : obstacle_sets_[static_cast<std::size_t>(set)].shapes;
}

namespace {

/// The nearest element of one attached set to `shape` (box `box`), if
/// strictly below `bound`: its index and result.
bool closest_in_set(const PointCloud* cloud, const ShapeSet* shapes, const Shape& shape, const Aabb& box,
                    double bound, std::size_t* index, SignedDistanceResult* result) noexcept {
  if (cloud != nullptr) {
    if (!may_be_closer_than(box, cloud->bounds(), bound)) return false;
    PointHit hit;
    if (!cloud->closest(shape, bound, &hit)) return false;
    *index = hit.index;
    *result = hit.result;
    return true;
  }
  if (shapes != nullptr) {
    if (!shapes->has_halfspaces() && !may_be_closer_than(box, shapes->bounds(), bound)) return false;
    ShapeHit hit;
    if (!shapes->closest(shape, bound, &hit)) return false;
    *index = hit.index;
    *result = hit.result;
    return true;
  }
  return false;
}

/// May any element of the set come strictly closer than bound to a shape
/// inside `box`?
bool set_may_be_closer_than(const PointCloud* cloud, const ShapeSet* shapes, const Aabb& box, double bound) noexcept {
  if (cloud != nullptr) return cloud->size() > 0 && may_be_closer_than(box, cloud->bounds(), bound);
  if (shapes != nullptr) return shapes->has_halfspaces() || may_be_closer_than(box, shapes->bounds(), bound);
  return false;
}

}  // namespace

void Monitor::closest_set_element(int e, PairClass pair_class, MonitorPair& best) const noexcept {
  const std::size_t ei = static_cast<std::size_t>(e);
  for (std::size_t k = 0; k < obstacle_sets_.size(); ++k) {
    const ObstacleSet& set = obstacle_sets_[k];
    std::size_t index = 0;
    SignedDistanceResult r;
    if (!closest_in_set(set.cloud, set.shapes, element_shapes_W_[ei], element_boxes_[ei], best.result.distance, &index,
                        &r)) {
      continue;
    }
    best.pair_class = pair_class;
    best.a = element_body(e);
    best.b = Body{};
    best.b.kind = BodyKind::kSetElement;
    best.b.obstacle_set = static_cast<int>(k);
    best.b.set_element = index;
    best.result = r;
  }
}

void Monitor::closest_set_element(const std::vector<ElementGroup>& groups, PairClass pair_class,
                                  MonitorPair& best) const noexcept {
  for (const ObstacleSet& set : obstacle_sets_) {
    for (const ElementGroup& group : groups) {
      if (!set_may_be_closer_than(set.cloud, set.shapes, group.box, best.result.distance)) continue;
      for (int e : group.elements) {
        // One set at a time: closest_set_element(e) would revisit the others.
        const std::size_t ei = static_cast<std::size_t>(e);
        std::size_t index = 0;
        SignedDistanceResult r;
        if (!closest_in_set(set.cloud, set.shapes, element_shapes_W_[ei], element_boxes_[ei], best.result.distance,
                            &index, &r)) {
          continue;
        }
        best.pair_class = pair_class;
        best.a = element_body(e);
        best.b = Body{};
        best.b.kind = BodyKind::kSetElement;
        best.b.obstacle_set = static_cast<int>(&set - obstacle_sets_.data());
        best.b.set_element = index;
        best.result = r;
      }
    }
  }
}

// A box gap or ball bound rounds to within about 1e-10 m of the distance it
// bounds, and a kernel's distance is exact to 1e-12 of the pair's scale
// (2e5 m at most for shapes in the valid range, shapes.h): the hint's bound
// is padded past both, so that it never prunes the answer.
constexpr double kHintSlack = 1e-6;
constexpr double kHintSlackPerMetre = 1e-11;

double Monitor::hint_bound(PairClass pair_class) const noexcept {
  int a = 0, b = 0;
  if (!hints_[static_cast<std::size_t>(pair_class)].get(a, b)) return std::numeric_limits<double>::infinity();
  const Shape& shape_a = element_shapes_W_[static_cast<std::size_t>(a)];
  double distance = 0.0;
  if (pair_class == PairClass::kArmObstacle || pair_class == PairClass::kBaseObstacle) {
    // Slots move as obstacles come and go; any obstacle gives a bound.
    if (b >= static_cast<int>(obstacles_.size())) return std::numeric_limits<double>::infinity();
    distance = signed_distance(shape_a, obstacles_[static_cast<std::size_t>(b)]).distance;
  } else {
    distance = signed_distance(shape_a, element_shapes_W_[static_cast<std::size_t>(b)]).distance;
  }
  return distance + kHintSlack + kHintSlackPerMetre * robot_extent_;
}

void Monitor::keep_hint(PairClass pair_class, const MonitorPair& answer) const noexcept {
  if (!answer.found() || answer.pair_class != pair_class) return;
  const int a = first_element_of_link_[static_cast<std::size_t>(answer.a.link)] + answer.a.element;
  PairHint& hint = hints_[static_cast<std::size_t>(pair_class)];
  if (answer.b.kind == BodyKind::kLink) {
    hint.set(a, first_element_of_link_[static_cast<std::size_t>(answer.b.link)] + answer.b.element);
  } else if (answer.b.kind == BodyKind::kObstacle) {
    hint.set(a, handle_entries_[static_cast<std::size_t>(answer.b.obstacle.id)].slot);
  }
  // A set element keeps the last hint: still a pair of the class.
}

// The last answer's pair, evaluated anew, bounds the search from its start:
// a pair whose lower bound exceeds it cannot be the closest. The answer is
// the one found without it (the first closest pair in the search's order
// is never pruned), only found sooner.
void Monitor::closest_of_class(PairClass pair_class, MonitorPair& best) const noexcept {
  const double bound = hint_bound(pair_class);
  if (bound < best.result.distance) {
    MonitorPair bounded;
    bounded.result.distance = bound;
    search_class(pair_class, bounded);
    // Found unless the hint's pair left the class (it cannot).
    if (bounded.found()) best = bounded;
  } else {
    search_class(pair_class, best);
  }
  keep_hint(pair_class, best);
}

void Monitor::search_class(PairClass pair_class, MonitorPair& best) const noexcept {
  switch (pair_class) {
    case PairClass::kArmObstacle:
      closest_obstacle(arm_groups_, arm_group_boxes_, pair_class, best);
      break;
    case PairClass::kBaseObstacle:
      closest_obstacle(base_groups_, base_group_boxes_, pair_class, best);
      break;
    default:
      closest_robot_pair(pair_class, best);
  }
}

MonitorPair Monitor::closest(PairClass pair_class) const noexcept {
  MonitorPair best;
  best.pair_class = pair_class;
  closest_of_class(pair_class, best);
  return best;
}

ClassMinimums Monitor::closest_by_class() const noexcept {
  ClassMinimums out;
  for (int c = 0; c < kNumPairClasses; ++c) out[static_cast<std::size_t>(c)] = closest(static_cast<PairClass>(c));
  return out;
}

MonitorPair Monitor::closest() const noexcept {
  // One bound shared by every class prunes more than five separate minima.
  MonitorPair best;
  for (int c = 0; c < kNumPairClasses; ++c) closest_of_class(static_cast<PairClass>(c), best);
  return best;
}

void Monitor::closest_per_link(std::vector<MonitorPair>& out) const {
  out.resize(static_cast<std::size_t>(model_.num_links()));
  std::fill(out.begin(), out.end(), MonitorPair{});
  for (const RobotPair& p : robot_pairs_) {
    const std::size_t a = static_cast<std::size_t>(p.a);
    const std::size_t b = static_cast<std::size_t>(p.b);
    MonitorPair& best_a = out[static_cast<std::size_t>(elements_[a].link)];
    MonitorPair& best_b = out[static_cast<std::size_t>(elements_[b].link)];
    const double bound = std::max(best_a.result.distance, best_b.result.distance);
    if (!may_be_closer_than(element_boxes_[a], element_boxes_[b], bound)) continue;
    const SignedDistanceResult r = signed_distance(element_shapes_W_[a], element_shapes_W_[b]);
    if (r.distance < best_a.result.distance) best_a = robot_pair_result(p, r);
    if (r.distance < best_b.result.distance) best_b = robot_pair_result({p.b, p.a, p.pair_class}, r.swapped());
  }
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const PairClass pair_class = elements_[e].arm >= 0 ? PairClass::kArmObstacle : PairClass::kBaseObstacle;
    closest_obstacle(static_cast<int>(e), pair_class, out[static_cast<std::size_t>(elements_[e].link)]);
  }
}

std::size_t Monitor::pairs_within(double max_distance, std::vector<MonitorPair>& out, OutCapacity capacity) const {
  out.clear();
  const bool fixed = capacity == OutCapacity::kFixed;
  const std::size_t room = out.capacity();
  std::size_t found = 0;
  // Once a fixed-capacity out is full it is kept as a max-heap on distance,
  // so a closer pair replaces the farthest one held: out ends with the room
  // closest pairs, in O(log room) per replacement and with no allocation.
  const auto farther = [](const MonitorPair& x, const MonitorPair& y) { return x.result.distance < y.result.distance; };
  const auto keep = [&](const MonitorPair& pair) {
    ++found;
    if (!fixed || out.size() < room) {
      out.push_back(pair);
      if (fixed && out.size() == room) std::make_heap(out.begin(), out.end(), farther);
      return;
    }
    if (room == 0 || !(pair.result.distance < out.front().result.distance)) return;
    std::pop_heap(out.begin(), out.end(), farther);
    out.back() = pair;
    std::push_heap(out.begin(), out.end(), farther);
  };
  for (const RobotPair& p : robot_pairs_) {
    const std::size_t a = static_cast<std::size_t>(p.a);
    const std::size_t b = static_cast<std::size_t>(p.b);
    if (!may_be_within(element_boxes_[a], element_boxes_[b], max_distance)) continue;
    const SignedDistanceResult r = signed_distance(element_shapes_W_[a], element_shapes_W_[b]);
    if (r.distance <= max_distance) keep(robot_pair_result(p, r));
  }
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const PairClass pair_class = elements_[e].arm >= 0 ? PairClass::kArmObstacle : PairClass::kBaseObstacle;
    const Shape& shape = element_shapes_W_[e];
    const Aabb& box = element_boxes_[e];
    auto consider = [&](int slot) {
      if (!may_be_within(box, obstacle_boxes_[static_cast<std::size_t>(slot)], max_distance)) return;
      const SignedDistanceResult r = signed_distance(shape, obstacles_[static_cast<std::size_t>(slot)]);
      if (!(r.distance <= max_distance)) return;
      MonitorPair pair;
      pair.pair_class = pair_class;
      pair.a = element_body(static_cast<int>(e));
      pair.b.kind = BodyKind::kObstacle;
      pair.b.obstacle = obstacle_handles_[static_cast<std::size_t>(slot)];
      pair.result = r;
      keep(pair);
    };
    for (int slot : halfspace_slots_) consider(slot);
    tree_.query([&](const Aabb& node) { return may_be_within(box, node, max_distance); }, consider);
    for (std::size_t k = 0; k < obstacle_sets_.size(); ++k) {
      const ObstacleSet& set = obstacle_sets_[k];
      MonitorPair pair;
      pair.pair_class = pair_class;
      pair.a = element_body(static_cast<int>(e));
      pair.b.kind = BodyKind::kSetElement;
      pair.b.obstacle_set = static_cast<int>(k);
      // The sets' visitors are noexcept: a bad_alloc of a growing out is
      // carried out of them and rethrown here.
      bool out_of_memory = false;
      auto keep_hit = [&](std::size_t index, const SignedDistanceResult& r) noexcept {
        if (out_of_memory) return;
        pair.b.set_element = index;
        pair.result = r;
        try {
          keep(pair);
        } catch (const std::bad_alloc&) {
          out_of_memory = true;
        }
      };
      if (set.cloud != nullptr && may_be_within(box, set.cloud->bounds(), max_distance)) {
        set.cloud->for_each_within(shape, max_distance, [&](const PointHit& hit) { keep_hit(hit.index, hit.result); });
      } else if (set.shapes != nullptr &&
                 (set.shapes->has_halfspaces() || may_be_within(box, set.shapes->bounds(), max_distance))) {
        set.shapes->for_each_within(shape, max_distance,
                                    [&](const ShapeHit& hit) { keep_hit(hit.index, hit.result); });
      }
      if (out_of_memory) throw std::bad_alloc();
    }
  }
  return found;
}

void Monitor::distance_matrices(DistanceMatrices& out) const {
  const Eigen::Index links = model_.num_links();
  const Eigen::Index obstacles = num_obstacles();
  const Eigen::Index columns = obstacles + num_obstacle_sets();
  resize_filled(out.link_obstacle, links, columns);
  resize_filled(out.link_link, links, links);
  resize_filled(out.base_obstacle, static_cast<Eigen::Index>(base_links_.size()), columns);
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const Eigen::Index row = elements_[e].link;
    for (Eigen::Index o = 0; o < obstacles; ++o) {
      const double d = signed_distance(element_shapes_W_[e], obstacles_[static_cast<std::size_t>(o)]).distance;
      out.link_obstacle(row, o) = std::min(out.link_obstacle(row, o), d);
    }
    for (std::size_t k = 0; k < obstacle_sets_.size(); ++k) {
      const ObstacleSet& set = obstacle_sets_[k];
      double& entry = out.link_obstacle(row, obstacles + static_cast<Eigen::Index>(k));
      std::size_t index = 0;
      SignedDistanceResult r;
      if (closest_in_set(set.cloud, set.shapes, element_shapes_W_[e], element_boxes_[e], entry, &index, &r)) {
        entry = r.distance;
      }
    }
  }
  for (const RobotPair& p : robot_pairs_) {
    const std::size_t a = static_cast<std::size_t>(p.a);
    const std::size_t b = static_cast<std::size_t>(p.b);
    const double d = signed_distance(element_shapes_W_[a], element_shapes_W_[b]).distance;
    const Eigen::Index la = elements_[a].link;
    const Eigen::Index lb = elements_[b].link;
    out.link_link(la, lb) = out.link_link(lb, la) = std::min(out.link_link(la, lb), d);
  }
  for (std::size_t i = 0; i < base_links_.size(); ++i) {
    out.base_obstacle.row(static_cast<Eigen::Index>(i)) = out.link_obstacle.row(base_links_[i]);
  }
}

// --- What the monitor holds.

std::vector<RobotElementPair> Monitor::robot_element_pairs() const {
  std::vector<RobotElementPair> pairs;
  for (const RobotPair& p : robot_pairs_) pairs.push_back({element_body(p.a), element_body(p.b), p.pair_class});
  return pairs;
}

std::vector<std::pair<int, int>> Monitor::checked_link_pairs() const {
  std::vector<std::pair<int, int>> pairs;
  for (const RobotPair& p : robot_pairs_) {
    const int la = elements_[static_cast<std::size_t>(p.a)].link;
    const int lb = elements_[static_cast<std::size_t>(p.b)].link;
    pairs.emplace_back(std::min(la, lb), std::max(la, lb));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

std::size_t Monitor::filter_robot_points(SelfFilter& filter, std::vector<Eigen::Vector3d>* p_W, double padding) const {
  filter.set_shapes(element_shapes_W_, padding);
  return filter.remove_near(p_W);
}

const Shape& Monitor::element_shape(int link, int element) const noexcept {
  return element_shapes_W_[static_cast<std::size_t>(first_element_of_link_[static_cast<std::size_t>(link)] + element)];
}

std::string Monitor::body_name(const Body& body) const {
  switch (body.kind) {
    case BodyKind::kLink: {
      const Link& link = model_.links()[static_cast<std::size_t>(body.link)];
      std::string name = "link " + link.name;
      if (link.collisions.size() > 1) name += " (" + link.collisions[static_cast<std::size_t>(body.element)].name + ")";
      return name;
    }
    case BodyKind::kObstacle:
      return "obstacle " + std::to_string(body.obstacle.id);
    case BodyKind::kSetElement: {
      if (body.obstacle_set < 0 || body.obstacle_set >= num_obstacle_sets()) return "unknown obstacle set element";
      const ObstacleSet& set = obstacle_sets_[static_cast<std::size_t>(body.obstacle_set)];
      const char* what = set.cloud != nullptr ? "point " : set.shapes != nullptr ? "shape " : "element ";
      return std::string(what) + std::to_string(body.set_element) + " of obstacle set '" + set.name + "'";
    }
    case BodyKind::kNone:
      break;
  }
  return "none";
}

}  // namespace clearance
