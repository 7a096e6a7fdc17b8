#include "clearance/robot/robot_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_set>

namespace clearance {
namespace {

// Shortest axis accepted (before normalisation): below this the direction is
// rounding noise.
constexpr double kMinAxisNorm = 1e-12;
// Rotation part of an origin must be orthonormal to this (urdfdom builds it
// from a unit quaternion, so it is at rounding level).
constexpr double kOrthonormalTolerance = 1e-9;

[[noreturn]] void fail(const std::string& robot, const std::string& what) {
  throw std::invalid_argument("RobotModel '" + robot + "': " + what);
}

std::pair<int, int> ordered(int a, int b) { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); }

}  // namespace

const char* joint_type_name(JointType type) noexcept {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kFixed:
      return "fixed";
  }
  return "unknown";
}

const char* geometry_source_name(GeometrySource source) noexcept {
  switch (source) {
    case GeometrySource::kSphere:
      return "sphere";
    case GeometrySource::kBox:
      return "box";
    case GeometrySource::kCylinder:
      return "cylinder";
    case GeometrySource::kMesh:
      return "mesh";
    case GeometrySource::kDirect:
      return "direct";
  }
  return "unknown";
}

double shape_volume(const Shape& shape) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  struct Visitor {
    double operator()(const Sphere& s) const { return 4.0 / 3.0 * kPi * s.radius * s.radius * s.radius; }
    double operator()(const Capsule& c) const {
      const double r = c.radius;
      return kPi * r * r * (c.p_WQ - c.p_WP).norm() + 4.0 / 3.0 * kPi * r * r * r;
    }
    double operator()(const Box& b) const { return 8.0 * b.half_extents.prod(); }
    double operator()(const Halfspace&) const { return std::numeric_limits<double>::infinity(); }
  };
  return std::visit(Visitor{}, shape);
}

RobotModel::RobotModel(std::string name, std::vector<Link> links, std::vector<Joint> joints,
                       std::vector<std::pair<int, int>> extra_disabled_pairs)
    : name_(std::move(name)), links_(std::move(links)), joints_(std::move(joints)) {
  if (links_.empty()) fail(name_, "has no links");
  if (joints_.size() + 1 != links_.size()) {
    fail(name_, "has " + std::to_string(links_.size()) + " links and " + std::to_string(joints_.size()) +
                    " joints; a tree needs one joint fewer than links");
  }
  std::unordered_set<std::string> link_names, joint_names;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const Link& link = links_[i];
    if (link.name.empty()) fail(name_, "link " + std::to_string(i) + " has an empty name");
    if (!link_names.insert(link.name).second) fail(name_, "duplicate link name '" + link.name + "'");
    const int expected_parent = static_cast<int>(i) - 1;
    if (link.parent_joint != expected_parent) {
      fail(name_, "link '" + link.name + "': parent_joint is " + std::to_string(link.parent_joint) + ", expected " +
                      std::to_string(expected_parent) + " (links in depth-first order)");
    }
    for (const CollisionElement& c : link.collisions) {
      try {
        validate(c.shape_L);
      } catch (const std::invalid_argument& e) {
        fail(name_, "link '" + link.name + "' collision '" + c.name + "': " + e.what());
      }
    }
  }
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    Joint& joint = joints_[j];
    const std::string where = "joint '" + joint.name + "'";
    if (joint.name.empty()) fail(name_, "joint " + std::to_string(j) + " has an empty name");
    if (!joint_names.insert(joint.name).second) fail(name_, "duplicate joint name '" + joint.name + "'");
    if (joint.child_link != static_cast<int>(j) + 1) {
      fail(name_,
           where + ": child_link is " + std::to_string(joint.child_link) + ", expected " + std::to_string(j + 1));
    }
    if (joint.parent_link < 0 || joint.parent_link > static_cast<int>(j)) {
      fail(name_, where + ": parent_link " + std::to_string(joint.parent_link) + " does not precede its child");
    }
    if (!joint.X_PJ.matrix().allFinite()) fail(name_, where + ": origin is not finite");
    const Eigen::Matrix3d R = joint.X_PJ.linear();
    if (!(R.transpose() * R).isIdentity(kOrthonormalTolerance) || R.determinant() < 0.0) {
      fail(name_, where + ": origin rotation is not a proper rotation");
    }
    if (joint.type == JointType::kFixed) {
      joint.q_index = -1;
      continue;
    }
    const double axis_norm = joint.axis_J.norm();
    if (!std::isfinite(axis_norm) || axis_norm < kMinAxisNorm) fail(name_, where + ": axis is zero or not finite");
    joint.axis_J /= axis_norm;
    JointLimits& lim = joint.limits;
    if (joint.type == JointType::kContinuous) {
      lim.lower = -std::numeric_limits<double>::infinity();
      lim.upper = std::numeric_limits<double>::infinity();
    } else {
      if (!std::isfinite(lim.lower)) fail(name_, where + ": limit lower is not finite");
      if (!std::isfinite(lim.upper)) fail(name_, where + ": limit upper is not finite");
      if (lim.lower > lim.upper) fail(name_, where + ": limit lower > upper");
    }
    if (std::isnan(lim.velocity) || lim.velocity < 0.0) fail(name_, where + ": limit velocity is negative or NaN");
    joint.q_index = static_cast<int>(q_joints_.size());
    q_joints_.push_back(static_cast<int>(j));
  }
  for (const Joint& joint : joints_) {
    JointMotion motion;
    motion.origin_rotated = joint.X_PJ.linear() != Eigen::Matrix3d::Identity();
    const Eigen::Vector3d& axis = joint.axis_J;
    for (int k = 0; k < 3; ++k) {
      if (axis[(k + 1) % 3] == 0.0 && axis[(k + 2) % 3] == 0.0) {
        motion.axis_along = k;
        motion.axis_negative = axis[k] < 0.0;
      }
    }
    joint_motions_.push_back(motion);
  }
  // Parents come first (the ordering above), so depths fill in one pass.
  std::vector<int> depth(links_.size(), 0);
  for (const Joint& joint : joints_) {
    depth[static_cast<std::size_t>(joint.child_link)] = depth[static_cast<std::size_t>(joint.parent_link)] + 1;
  }
  joints_by_depth_.resize(joints_.size());
  std::iota(joints_by_depth_.begin(), joints_by_depth_.end(), 0);
  std::stable_sort(joints_by_depth_.begin(), joints_by_depth_.end(), [&](int x, int y) {
    return depth[static_cast<std::size_t>(joints_[static_cast<std::size_t>(x)].child_link)] <
           depth[static_cast<std::size_t>(joints_[static_cast<std::size_t>(y)].child_link)];
  });
  find_adjacent_pairs();
  for (const auto& [a, b] : extra_disabled_pairs) {
    if (a < 0 || b < 0 || a >= num_links() || b >= num_links() || a == b) {
      fail(name_, "disabled pair (" + std::to_string(a) + ", " + std::to_string(b) + ") is not two distinct links");
    }
    extra_disabled_pairs_.push_back(ordered(a, b));
  }
  std::sort(extra_disabled_pairs_.begin(), extra_disabled_pairs_.end());
  extra_disabled_pairs_.erase(std::unique(extra_disabled_pairs_.begin(), extra_disabled_pairs_.end()),
                              extra_disabled_pairs_.end());
  disabled_pairs_ = adjacent_pairs_;
  disabled_pairs_.insert(disabled_pairs_.end(), extra_disabled_pairs_.begin(), extra_disabled_pairs_.end());
  std::sort(disabled_pairs_.begin(), disabled_pairs_.end());
  disabled_pairs_.erase(std::unique(disabled_pairs_.begin(), disabled_pairs_.end()), disabled_pairs_.end());
}

void RobotModel::find_adjacent_pairs() {
  // MoveIt's connection graph: links welded by fixed joints are one rigid
  // body; bodies joined by a movable joint are neighbours; bodies without
  // collision geometry are bridged, so every two bodies with geometry joined
  // through bare bodies only are neighbours too. In a tree that is: the
  // bodies with geometry around one connected set of bare bodies are all
  // each other's neighbours. Linear in the links plus the pairs found.
  const std::size_t n = links_.size();
  rigid_body_.assign(n, 0);
  for (std::size_t l = 0; l < n; ++l) {
    const int j = links_[l].parent_joint;
    const bool welded = j >= 0 && joints_[static_cast<std::size_t>(j)].type == JointType::kFixed;
    rigid_body_[l] = welded ? rigid_body_[static_cast<std::size_t>(joints_[static_cast<std::size_t>(j)].parent_link)]
                            : static_cast<int>(l);
  }
  std::vector<std::vector<int>> geometry_links(n);  // by body
  for (std::size_t l = 0; l < n; ++l) {
    if (!links_[l].collisions.empty()) geometry_links[static_cast<std::size_t>(rigid_body_[l])].push_back(static_cast<int>(l));
  }
  auto bare = [&](int body) { return geometry_links[static_cast<std::size_t>(body)].empty(); };
  // Connected sets of bare bodies: each bare body points at the top-most
  // bare body of its set (parents precede children).
  std::vector<int> bare_set(n, -1);
  std::vector<std::pair<int, int>> body_pairs;
  std::vector<std::vector<int>> around_set(n);  // bodies with geometry next to a bare set
  for (const Joint& joint : joints_) {
    if (joint.type == JointType::kFixed) continue;
    const int parent = rigid_body_[static_cast<std::size_t>(joint.parent_link)];
    const int child = rigid_body_[static_cast<std::size_t>(joint.child_link)];
    if (!bare(parent) && !bare(child)) {
      body_pairs.emplace_back(parent, child);
    } else if (bare(parent) && bare(child)) {
      bare_set[static_cast<std::size_t>(child)] = bare_set[static_cast<std::size_t>(parent)] >= 0
                                                      ? bare_set[static_cast<std::size_t>(parent)]
                                                      : parent;
    }
  }
  auto set_of = [&](int body) {
    return bare_set[static_cast<std::size_t>(body)] >= 0 ? bare_set[static_cast<std::size_t>(body)] : body;
  };
  for (const Joint& joint : joints_) {
    if (joint.type == JointType::kFixed) continue;
    const int parent = rigid_body_[static_cast<std::size_t>(joint.parent_link)];
    const int child = rigid_body_[static_cast<std::size_t>(joint.child_link)];
    if (bare(parent) != bare(child)) {
      const int set = set_of(bare(parent) ? parent : child);
      around_set[static_cast<std::size_t>(set)].push_back(bare(parent) ? child : parent);
    }
  }
  for (const std::vector<int>& around : around_set) {
    for (std::size_t x = 0; x < around.size(); ++x) {
      for (std::size_t y = x + 1; y < around.size(); ++y) body_pairs.emplace_back(around[x], around[y]);
    }
  }
  adjacent_pairs_.clear();
  for (const std::vector<int>& links : geometry_links) {  // one rigid body
    for (std::size_t x = 0; x < links.size(); ++x) {
      for (std::size_t y = x + 1; y < links.size(); ++y) adjacent_pairs_.push_back(ordered(links[x], links[y]));
    }
  }
  for (const auto& [a, b] : body_pairs) {
    if (a == b) continue;
    for (int la : geometry_links[static_cast<std::size_t>(a)]) {
      for (int lb : geometry_links[static_cast<std::size_t>(b)]) adjacent_pairs_.push_back(ordered(la, lb));
    }
  }
  std::sort(adjacent_pairs_.begin(), adjacent_pairs_.end());
  adjacent_pairs_.erase(std::unique(adjacent_pairs_.begin(), adjacent_pairs_.end()), adjacent_pairs_.end());
}

int RobotModel::find_link(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::find_joint(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::link_index(const std::string& name) const {
  const int i = find_link(name);
  if (i < 0) fail(name_, "no link named '" + name + "'");
  return i;
}

bool RobotModel::is_disabled(int link_a, int link_b) const noexcept {
  return std::binary_search(disabled_pairs_.begin(), disabled_pairs_.end(), ordered(link_a, link_b));
}

bool RobotModel::is_adjacent(int link_a, int link_b) const noexcept {
  return std::binary_search(adjacent_pairs_.begin(), adjacent_pairs_.end(), ordered(link_a, link_b));
}

bool RobotModel::is_extra_disabled(int link_a, int link_b) const noexcept {
  return std::binary_search(extra_disabled_pairs_.begin(), extra_disabled_pairs_.end(), ordered(link_a, link_b));
}

int RobotModel::position_index(const std::string& joint_name) const {
  const int j = find_joint(joint_name);
  if (j < 0) fail(name_, "no joint named '" + joint_name + "'");
  const int i = joints_[static_cast<std::size_t>(j)].q_index;
  if (i < 0) fail(name_, "joint '" + joint_name + "' is fixed: it has no position in q");
  return i;
}

Eigen::VectorXd RobotModel::home_configuration() const {
  Eigen::VectorXd q(num_positions());
  for (int i = 0; i < num_positions(); ++i) {
    const JointLimits& lim = joints_[static_cast<std::size_t>(q_joints_[static_cast<std::size_t>(i)])].limits;
    q[i] = std::clamp(0.0, lim.lower, lim.upper);
  }
  return q;
}

}  // namespace clearance
