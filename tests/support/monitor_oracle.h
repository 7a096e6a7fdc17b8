#pragma once
// An oracle for the collision monitor that takes nothing from the monitor:
// the grouping comes from link-name prefixes the test states, the link poses
// from this file's own forward kinematics, the element shapes from each
// CollisionElement placed by a test-side transform, and the pair list from
// the rule in monitor.h and robot_model.h re-derived here (rigid bodies by
// union over fixed joints, adjacency by a search through bodies without
// geometry). Distances come from signed_distance on every pair: the kernels
// are validated elsewhere against the exact reference.
//
// What it uses from lib: RobotModel as data (links, joints, their origins,
// axes, types, collision elements and extra_disabled_pairs(), which is SRDF
// input), PairClass, and the kernels. Not forward_kinematics, not
// is_adjacent / rigid_body_of / disabled_pairs, not the monitor.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <deque>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/monitor.h"
#include "clearance/robot/robot_model.h"
#include "support/random_motion.h"

namespace clearance::testing {

/// Arm index of every link by name: link l is in arm i when its name starts
/// with prefixes[i], or with one of the alternatives of prefixes[i] separated
/// by '|' ("left_base_|left_shoulder_"); -1 (the base side) when no prefix
/// matches. @throws std::invalid_argument if a link matches two arms.
inline std::vector<int> arms_by_prefix(const RobotModel& model, const std::vector<std::string>& prefixes) {
  std::vector<int> arm(static_cast<std::size_t>(model.num_links()), -1);
  for (std::size_t i = 0; i < prefixes.size(); ++i) {
    std::vector<std::string> alternatives;
    std::size_t start = 0;
    while (true) {
      const std::size_t bar = prefixes[i].find('|', start);
      alternatives.push_back(prefixes[i].substr(start, bar - start));
      if (bar == std::string::npos) break;
      start = bar + 1;
    }
    for (int l = 0; l < model.num_links(); ++l) {
      const std::string& name = model.links()[static_cast<std::size_t>(l)].name;
      for (const std::string& p : alternatives) {
        if (p.empty() || name.compare(0, p.size(), p) != 0) continue;
        int& slot = arm[static_cast<std::size_t>(l)];
        if (slot >= 0 && slot != static_cast<int>(i)) {
          throw std::invalid_argument("arms_by_prefix: link '" + name + "' matches two arms");
        }
        slot = static_cast<int>(i);
      }
    }
  }
  return arm;
}

/// The class of a robot pair from the stated grouping (-1 = base side).
inline PairClass oracle_class(const std::vector<int>& arm_of_link, int link_a, int link_b) {
  const int a = arm_of_link[static_cast<std::size_t>(link_a)];
  const int b = arm_of_link[static_cast<std::size_t>(link_b)];
  if (a < 0 && b < 0) return PairClass::kSelf;
  if (a >= 0 && b >= 0) return a == b ? PairClass::kSelf : PairClass::kArmArm;
  return PairClass::kArmBase;
}

/// The class of a link against an obstacle.
inline PairClass oracle_obstacle_class(const std::vector<int>& arm_of_link, int link) {
  return arm_of_link[static_cast<std::size_t>(link)] >= 0 ? PairClass::kArmObstacle : PairClass::kBaseObstacle;
}

/// Pose X_WL of every link, the root at X_W0: X_WC = X_WP * X_PJ * motion,
/// motion a rotation by q about the unit axis (revolute, continuous), a
/// translation by q along it (prismatic), or none (fixed).
inline std::vector<Eigen::Isometry3d> oracle_link_poses(const RobotModel& model, const Eigen::VectorXd& q,
                                                        const Eigen::Isometry3d& X_W0) {
  if (q.size() != model.num_positions()) throw std::invalid_argument("oracle_link_poses: q has the wrong size");
  std::vector<Eigen::Isometry3d> X_WL(static_cast<std::size_t>(model.num_links()), Eigen::Isometry3d::Identity());
  std::vector<bool> placed(X_WL.size(), false);
  X_WL[0] = X_W0;
  placed[0] = true;
  int next_q = 0;  // movable joints take q's values in joint order
  for (const Joint& j : model.joints()) {
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type != JointType::kFixed) {
      const double value = q[next_q++];
      const Eigen::Vector3d axis = j.axis_J.normalized();
      if (j.type == JointType::kPrismatic) {
        motion.translation() = value * axis;
      } else {
        motion.linear() = Eigen::AngleAxisd(value, axis).toRotationMatrix();
      }
    }
    const auto parent = static_cast<std::size_t>(j.parent_link);
    const auto child = static_cast<std::size_t>(j.child_link);
    if (!placed[parent]) throw std::invalid_argument("oracle_link_poses: joint '" + j.name + "' before its parent");
    X_WL[child] = X_WL[parent] * j.X_PJ * motion;
    placed[child] = true;
  }
  return X_WL;
}

/// World shapes of every link's elements: shapes[l][e].
inline std::vector<std::vector<Shape>> oracle_element_shapes(const RobotModel& model, const Eigen::VectorXd& q,
                                                             const Eigen::Isometry3d& X_W0) {
  const std::vector<Eigen::Isometry3d> X_WL = oracle_link_poses(model, q, X_W0);
  std::vector<std::vector<Shape>> shapes(X_WL.size());
  for (std::size_t l = 0; l < X_WL.size(); ++l) {
    for (const CollisionElement& e : model.links()[l].collisions) shapes[l].push_back(transformed(e.shape_L, X_WL[l]));
  }
  return shapes;
}

/// Rigid body of every link: links joined by fixed joints share a label (the
/// smallest link index of the set), by union-find over the fixed joints.
inline std::vector<int> oracle_rigid_bodies(const RobotModel& model) {
  std::vector<int> up(static_cast<std::size_t>(model.num_links()));
  for (std::size_t l = 0; l < up.size(); ++l) up[l] = static_cast<int>(l);
  auto find = [&](int l) {
    while (up[static_cast<std::size_t>(l)] != l) l = up[static_cast<std::size_t>(l)];
    return l;
  };
  for (const Joint& j : model.joints()) {
    if (j.type != JointType::kFixed) continue;
    const int a = find(j.parent_link);
    const int b = find(j.child_link);
    up[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
  std::vector<int> body(up.size());
  for (std::size_t l = 0; l < up.size(); ++l) body[l] = find(static_cast<int>(l));
  return body;
}

/// Adjacent link pairs (i < j, both with geometry) as MoveIt means it, on
/// rigid bodies: two links of one body, or of two bodies joined by a movable
/// joint, or joined by a path of movable joints whose inner bodies all lack
/// geometry. Found by a breadth-first search from each body with geometry
/// that stops at every body with geometry it reaches.
inline std::set<std::pair<int, int>> oracle_adjacent_pairs(const RobotModel& model) {
  const std::vector<int> body = oracle_rigid_bodies(model);
  const std::size_t n = body.size();
  std::vector<bool> body_has_geometry(n, false);
  for (std::size_t l = 0; l < n; ++l) {
    if (!model.links()[l].collisions.empty()) body_has_geometry[static_cast<std::size_t>(body[l])] = true;
  }
  std::vector<std::vector<int>> neighbours(n);  // between body labels, over movable joints
  for (const Joint& j : model.joints()) {
    if (j.type == JointType::kFixed) continue;
    const int a = body[static_cast<std::size_t>(j.parent_link)];
    const int b = body[static_cast<std::size_t>(j.child_link)];
    neighbours[static_cast<std::size_t>(a)].push_back(b);
    neighbours[static_cast<std::size_t>(b)].push_back(a);
  }
  std::set<std::pair<int, int>> adjacent_bodies;  // (a, b) and (b, a)
  for (std::size_t start = 0; start < n; ++start) {
    if (body[start] != static_cast<int>(start) || !body_has_geometry[start]) continue;
    std::vector<bool> seen(n, false);
    std::deque<int> frontier = {static_cast<int>(start)};
    seen[start] = true;
    while (!frontier.empty()) {
      const int b = frontier.front();
      frontier.pop_front();
      for (int next : neighbours[static_cast<std::size_t>(b)]) {
        if (seen[static_cast<std::size_t>(next)]) continue;
        seen[static_cast<std::size_t>(next)] = true;
        if (body_has_geometry[static_cast<std::size_t>(next)]) {
          adjacent_bodies.insert({static_cast<int>(start), next});
        } else {
          frontier.push_back(next);  // bare: look through it
        }
      }
    }
  }
  std::set<std::pair<int, int>> out;
  for (std::size_t a = 0; a < n; ++a) {
    if (model.links()[a].collisions.empty()) continue;
    for (std::size_t b = a + 1; b < n; ++b) {
      if (model.links()[b].collisions.empty()) continue;
      if (body[a] == body[b] || adjacent_bodies.count({body[a], body[b]})) {
        out.insert({static_cast<int>(a), static_cast<int>(b)});
      }
    }
  }
  return out;
}

/// A robot link pair to check, i < j, with its class.
struct OracleLinkPair {
  int link_a = -1;
  int link_b = -1;
  PairClass pair_class = PairClass::kSelf;
};

/// Every link pair the monitor should check, sorted by (link_a, link_b):
/// both links with geometry, not one rigid body, not adjacent (unless
/// check_adjacent), not in the model's extra disabled pairs (SRDF).
inline std::vector<OracleLinkPair> oracle_link_pairs(const RobotModel& model, const std::vector<int>& arm_of_link,
                                                     bool check_adjacent = false) {
  const std::vector<int> body = oracle_rigid_bodies(model);
  const std::set<std::pair<int, int>> adjacent = oracle_adjacent_pairs(model);
  std::set<std::pair<int, int>> extra;
  for (const auto& [a, b] : model.extra_disabled_pairs()) extra.insert({std::min(a, b), std::max(a, b)});
  std::vector<OracleLinkPair> out;
  for (int a = 0; a < model.num_links(); ++a) {
    if (model.links()[static_cast<std::size_t>(a)].collisions.empty()) continue;
    for (int b = a + 1; b < model.num_links(); ++b) {
      if (model.links()[static_cast<std::size_t>(b)].collisions.empty()) continue;
      if (body[static_cast<std::size_t>(a)] == body[static_cast<std::size_t>(b)]) continue;
      if (!check_adjacent && adjacent.count({a, b})) continue;
      if (extra.count({a, b})) continue;
      out.push_back({a, b, oracle_class(arm_of_link, a, b)});
    }
  }
  return out;
}

/// Link pairs of each class.
inline std::array<int, kNumPairClasses> oracle_pair_counts(const std::vector<OracleLinkPair>& pairs) {
  std::array<int, kNumPairClasses> count{};
  for (const OracleLinkPair& p : pairs) ++count[static_cast<std::size_t>(p.pair_class)];
  return count;
}

/// One element pair's signed distance: robot pairs have link_b >= 0,
/// element pairs with an obstacle have link_b = -1 and obstacle its index.
struct OracleDistance {
  PairClass pair_class = PairClass::kSelf;
  int link_a = -1;
  int element_a = -1;
  int link_b = -1;
  int element_b = -1;
  int obstacle = -1;
  double distance = std::numeric_limits<double>::infinity();
};

/// Every element pair the monitor should check at (q, X_W0): the robot pairs
/// of oracle_link_pairs and every element against every obstacle.
inline std::vector<OracleDistance> oracle_distances(const RobotModel& model, const std::vector<int>& arm_of_link,
                                                    const Eigen::VectorXd& q, const Eigen::Isometry3d& X_W0,
                                                    const std::vector<Shape>& obstacles_W,
                                                    bool check_adjacent = false) {
  const std::vector<std::vector<Shape>> shapes = oracle_element_shapes(model, q, X_W0);
  std::vector<OracleDistance> out;
  for (const OracleLinkPair& p : oracle_link_pairs(model, arm_of_link, check_adjacent)) {
    const auto& sa = shapes[static_cast<std::size_t>(p.link_a)];
    const auto& sb = shapes[static_cast<std::size_t>(p.link_b)];
    for (std::size_t ea = 0; ea < sa.size(); ++ea) {
      for (std::size_t eb = 0; eb < sb.size(); ++eb) {
        out.push_back({p.pair_class, p.link_a, static_cast<int>(ea), p.link_b, static_cast<int>(eb), -1,
                       signed_distance(sa[ea], sb[eb]).distance});
      }
    }
  }
  for (int l = 0; l < model.num_links(); ++l) {
    const auto& sl = shapes[static_cast<std::size_t>(l)];
    for (std::size_t e = 0; e < sl.size(); ++e) {
      for (std::size_t o = 0; o < obstacles_W.size(); ++o) {
        out.push_back({oracle_obstacle_class(arm_of_link, l), l, static_cast<int>(e), -1, -1, static_cast<int>(o),
                       signed_distance(sl[e], obstacles_W[o]).distance});
      }
    }
  }
  return out;
}

/// Minimum signed distance of each class, +inf where a class has no pair.
inline std::array<double, kNumPairClasses> oracle_minimums(const std::vector<OracleDistance>& distances) {
  std::array<double, kNumPairClasses> best;
  best.fill(std::numeric_limits<double>::infinity());
  for (const OracleDistance& d : distances) {
    double& b = best[static_cast<std::size_t>(d.pair_class)];
    b = std::min(b, d.distance);
  }
  return best;
}

inline std::array<double, kNumPairClasses> oracle_minimums(const RobotModel& model, const std::vector<int>& arm_of_link,
                                                           const Eigen::VectorXd& q, const Eigen::Isometry3d& X_W0,
                                                           const std::vector<Shape>& obstacles_W,
                                                           bool check_adjacent = false) {
  return oracle_minimums(oracle_distances(model, arm_of_link, q, X_W0, obstacles_W, check_adjacent));
}

/// Minimum of every pair each link takes part in (either side, any class);
/// +inf for links without geometry or partners.
inline std::vector<double> oracle_per_link_minimums(const RobotModel& model,
                                                    const std::vector<OracleDistance>& distances) {
  std::vector<double> best(static_cast<std::size_t>(model.num_links()), std::numeric_limits<double>::infinity());
  for (const OracleDistance& d : distances) {
    double& a = best[static_cast<std::size_t>(d.link_a)];
    a = std::min(a, d.distance);
    if (d.link_b >= 0) {
      double& b = best[static_cast<std::size_t>(d.link_b)];
      b = std::min(b, d.distance);
    }
  }
  return best;
}

/// robots/mobile_manipulator.urdf's two arms as arms_by_prefix alternatives,
/// by link name (a bare "left_" would take the left wheel too).
inline std::vector<std::string> mobile_manipulator_arm_prefixes() {
  std::vector<std::string> out;
  for (const std::string side : {"left_", "right_"}) {
    std::string p;
    for (const char* link :
         {"base_link", "shoulder_link", "half_arm_1_link", "half_arm_2_link", "forearm_link", "spherical_wrist_1_link",
          "spherical_wrist_2_link", "bracelet_link", "end_effector_link"}) {
      p += (p.empty() ? "" : "|") + side + link;
    }
    out.push_back(p);
  }
  return out;
}

/// The root pose the monitor's planar BasePose stands for, by hand: (x, y, 0)
/// and a rotation by yaw about +z.
inline Eigen::Isometry3d oracle_base_pose(double x, double y, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << std::cos(yaw), -std::sin(yaw), 0.0, std::sin(yaw), std::cos(yaw), 0.0, 0.0, 0.0, 1.0;
  X.translation() = Eigen::Vector3d(x, y, 0.0);
  return X;
}

}  // namespace clearance::testing
