#include "robot_args.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <stdexcept>

#include "clearance/robot/urdf_loader.h"

namespace clearance::tools {

void add_robot_options(CLI::App& cmd, RobotArgs& args) {
  cmd.add_option("urdf", args.urdf, "Robot description (URDF)")->required();
  cmd.add_option("--srdf", args.srdf, "SRDF whose <disable_collisions> pairs are not checked");
  cmd.add_option("--package-path", args.package_paths,
                 "Folder holding ROS packages for package:// mesh paths (repeatable; searched before "
                 "ROS_PACKAGE_PATH)");
  cmd.add_option("--arm", args.arms,
                 "An arm, NAME=ROOT_LINK: the arm is ROOT_LINK and every link below it (repeatable; replaces the "
                 "automatic grouping)");
  cmd.add_flag("--strict-srdf", args.strict_srdf, "Refuse an SRDF pair naming a link the robot lacks (default: skip it)");
}

ArmSpec parse_arm_option(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw std::invalid_argument("--arm '" + text + "': expected NAME=ROOT_LINK");
  }
  return ArmSpec{text.substr(0, eq), text.substr(eq + 1)};
}

LoadedRobot load_robot(const RobotArgs& args) {
  LoadedRobot out;
  out.model = load_urdf(args.urdf, UrdfOptions{args.package_paths});
  if (!args.srdf.empty()) {
    out.model = apply_srdf(out.model, args.srdf, SrdfOptions{args.strict_srdf}, &out.skipped_pairs);
    if (!out.skipped_pairs.empty()) std::cerr << "warning: skipped SRDF pairs:\n" << describe_skipped(out.skipped_pairs);
  }
  for (const std::string& arm : args.arms) {
    ArmSpec spec = parse_arm_option(arm);
    if (out.model.find_link(spec.root_link) < 0) {
      throw std::invalid_argument("--arm '" + arm + "': robot '" + out.model.name() + "' has no link '" +
                                  spec.root_link + "'");
    }
    out.monitor_options.arms.push_back(std::move(spec));
  }
  return out;
}

}  // namespace clearance::tools
