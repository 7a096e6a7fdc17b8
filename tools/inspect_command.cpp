// `clearance inspect`: what the library makes of a URDF (and SRDF): links,
// joints and limits, the fitted collision primitives with their tightness,
// and the link pairs left for self-collision checking.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "clearance/monitor/monitor.h"
#include "clearance/robot/robot_model.h"
#include "clearance/robot/srdf.h"
#include "commands.h"
#include "robot_args.h"

namespace clearance::tools {
namespace {

using InspectArgs = RobotArgs;

std::string vec(const Eigen::Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.6g, %.6g, %.6g)", v.x(), v.y(), v.z());
  return text;
}

// Sizes in metres, position in the link frame L.
std::string describe(const Shape& shape_L) {
  char text[256];
  if (const auto* s = std::get_if<Sphere>(&shape_L)) {
    std::snprintf(text, sizeof text, "sphere  radius %.4f m at %s", s->radius, vec(s->p_WC).c_str());
  } else if (const auto* c = std::get_if<Capsule>(&shape_L)) {
    std::snprintf(text, sizeof text, "capsule radius %.4f m, core length %.4f m, from %s to %s", c->radius,
                  (c->p_WQ - c->p_WP).norm(), vec(c->p_WP).c_str(), vec(c->p_WQ).c_str());
  } else if (const auto* b = std::get_if<Box>(&shape_L)) {
    const Eigen::Vector3d size = 2.0 * b->half_extents;
    std::snprintf(text, sizeof text, "box     size %.4f x %.4f x %.4f m, centre %s", size.x(), size.y(), size.z(),
                  vec(b->X_WB.translation()).c_str());
  } else {
    std::snprintf(text, sizeof text, "%s", shape_name(shape_L));
  }
  return text;
}

std::string limits_text(const Joint& joint) {
  if (joint.type == JointType::kFixed) return "";
  const bool prismatic = joint.type == JointType::kPrismatic;
  const char* unit = prismatic ? "m" : "rad";
  char text[160];
  char velocity[48];
  if (std::isinf(joint.limits.velocity)) {
    std::snprintf(velocity, sizeof velocity, "no velocity limit");
  } else {
    std::snprintf(velocity, sizeof velocity, "velocity %.4g %s/s", joint.limits.velocity, unit);
  }
  if (joint.type == JointType::kContinuous) {
    std::snprintf(text, sizeof text, "unbounded, %s", velocity);
  } else {
    std::snprintf(text, sizeof text, "[%.4g, %.4g] %s, %s", joint.limits.lower, joint.limits.upper, unit, velocity);
  }
  return text;
}

void print_model(const RobotModel& model, const InspectArgs& args) {
  const auto& links = model.links();
  const auto& joints = model.joints();
  std::printf("robot '%s' from %s\n", model.name().c_str(), args.urdf.c_str());
  if (!args.srdf.empty()) std::printf("srdf %s\n", args.srdf.c_str());
  std::printf("%d links, %d joints, %d positions (size of q)\n", model.num_links(), model.num_joints(),
              model.num_positions());

  std::printf("\nlinks\n");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Link& link = links[i];
    const std::string parent =
        link.parent_joint < 0 ? std::string("root")
                              : "child of joint '" + joints[static_cast<std::size_t>(link.parent_joint)].name + "'";
    std::printf("  %2zu %-28s %-40s %zu collision element(s)\n", i, link.name.c_str(), parent.c_str(),
                link.collisions.size());
  }

  std::printf("\njoints (axis in the joint frame; limits in rad and rad/s, or m and m/s for prismatic)\n");
  for (const Joint& joint : joints) {
    const std::string q = joint.q_index < 0 ? std::string("-") : "q[" + std::to_string(joint.q_index) + "]";
    std::printf("  %-24s %-10s %-6s %s -> %s", joint.name.c_str(), joint_type_name(joint.type), q.c_str(),
                links[static_cast<std::size_t>(joint.parent_link)].name.c_str(),
                links[static_cast<std::size_t>(joint.child_link)].name.c_str());
    if (joint.type != JointType::kFixed) {
      std::printf("  axis %s  %s", vec(joint.axis_J).c_str(), limits_text(joint).c_str());
    }
    std::printf("\n");
  }

  std::printf(
      "\ncollision shapes (link frame, metres; tightness = primitive volume / volume of what it stands for: the\n"
      "primitive itself, or for a mesh the convex hull of its vertices; a mesh also shows primitive / the volume\n"
      "the mesh encloses and primitive / its AABB)\n");
  int shapes = 0;
  for (const Link& link : links) {
    for (const CollisionElement& c : link.collisions) {
      ++shapes;
      std::printf("  %-24s %-34s %-8s %s\n", link.name.c_str(), c.name.c_str(), geometry_source_name(c.source),
                  describe(c.shape_L).c_str());
      if (c.source == GeometrySource::kMesh) {
        std::printf(
            "  %-24s %-34s %-8s volume %.4e m^3, hull %.4e m^3, tightness (primitive / hull volume) %.3f, "
            "encloses %.4e m^3 (%.3f), vs mesh AABB %.3f, %d vertices, %s",
            "", "", "", c.primitive_volume, c.mesh_hull_volume,
            c.mesh_hull_volume > 0.0 ? c.primitive_volume / c.mesh_hull_volume : 1.0, c.source_volume,
            c.source_volume > 0.0 ? c.primitive_volume / c.source_volume : 1.0,
            c.mesh_aabb_volume > 0.0 ? c.primitive_volume / c.mesh_aabb_volume : 1.0, c.mesh_vertices,
            c.mesh_file.c_str());
      } else {
        std::printf("  %-24s %-34s %-8s volume %.4e m^3, source %.4e m^3, tightness %.3f", "", "", "",
                    c.primitive_volume, c.source_volume,
                    c.source_volume > 0.0 ? c.primitive_volume / c.source_volume : 1.0);
      }
      std::printf("\n");
    }
  }
  if (shapes == 0) std::printf("  (none)\n");

  const auto pairs = self_collision_pairs(model);
  int with_geometry = 0;
  for (const Link& link : links) with_geometry += link.collisions.empty() ? 0 : 1;
  std::printf(
      "\nself-collision pairs checked: %zu (of %d pairs of the %d links with geometry; %zu pairs disabled: adjacent "
      "%zu%s)\n",
      pairs.size(), with_geometry * (with_geometry - 1) / 2, with_geometry, model.disabled_pairs().size(),
      model.adjacent_pairs().size(), args.srdf.empty() ? "" : ", rest from the SRDF");
  for (const auto& [a, b] : pairs) {
    std::printf("  %-28s %s\n", links[static_cast<std::size_t>(a)].name.c_str(),
                links[static_cast<std::size_t>(b)].name.c_str());
  }
}

// The monitor's grouping: base side, each arm, and the class of every
// checked link pair.
void print_grouping(const Monitor& monitor) {
  const auto& links = monitor.model().links();
  auto names = [&](const std::vector<int>& ls) {
    std::string text;
    for (int l : ls) text += (text.empty() ? "" : ", ") + links[static_cast<std::size_t>(l)].name;
    return text.empty() ? std::string("(none)") : text;
  };
  std::printf("\nbodies: base side and %zu arm(s)\n", monitor.arm_names().size());
  std::printf("  base: %s\n", names(monitor.base_links()).c_str());
  for (std::size_t a = 0; a < monitor.arm_names().size(); ++a) {
    std::vector<int> arm;
    for (int l = 0; l < monitor.model().num_links(); ++l) {
      if (monitor.arm_of_link(l) == static_cast<int>(a)) arm.push_back(l);
    }
    std::printf("  arm '%s': %s\n", monitor.arm_names()[a].c_str(), names(arm).c_str());
  }
  // The monitor's own classes, one per link pair (its element pairs share it).
  std::map<std::pair<int, int>, PairClass> pairs;
  for (const RobotElementPair& p : monitor.robot_element_pairs()) {
    pairs[std::minmax(p.a.link, p.b.link)] = p.pair_class;
  }
  std::array<int, kNumPairClasses> per_class{};
  for (const auto& entry : pairs) ++per_class[static_cast<std::size_t>(entry.second)];
  std::printf("\nlink pairs checked by the monitor: %zu (self %d, arm_arm %d, arm_base %d)\n", pairs.size(),
              per_class[0], per_class[1], per_class[2]);
  for (const auto& [links_ab, pair_class] : pairs) {
    std::printf("  %-9s %-28s %s\n", pair_class_name(pair_class),
                links[static_cast<std::size_t>(links_ab.first)].name.c_str(),
                links[static_cast<std::size_t>(links_ab.second)].name.c_str());
  }
}

int run(const InspectArgs& args) {
  try {
    LoadedRobot robot = load_robot(args);
    print_model(robot.model, args);
    if (!robot.skipped_pairs.empty()) {
      std::printf("\nSRDF pairs skipped (a link the robot lacks): %zu\n%s", robot.skipped_pairs.size(),
                  describe_skipped(robot.skipped_pairs).c_str());
    }
    const Monitor monitor(std::move(robot.model), robot.monitor_options);
    print_grouping(monitor);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "clearance inspect: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_inspect_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* cmd = app.add_subcommand("inspect", "Print the robot model made from a URDF (and SRDF) and its grouping");
  add_robot_options(*cmd, *args);
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace clearance::tools
