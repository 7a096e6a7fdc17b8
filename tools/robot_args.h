#pragma once
// The robot options the commands share: URDF, SRDF, package paths and
// explicit arms (--arm NAME=ROOT_LINK), and loading them.

#include <string>
#include <vector>

#include "clearance/monitor/monitor.h"
#include "clearance/robot/robot_model.h"
#include "clearance/robot/srdf.h"

namespace CLI {
class App;
}

namespace clearance::tools {

struct RobotArgs {
  std::string urdf;
  std::string srdf;
  std::vector<std::string> package_paths;
  std::vector<std::string> arms;  ///< "NAME=ROOT_LINK"
  bool strict_srdf = false;
};

/// Adds the positional URDF and --srdf, --package-path, --arm, --strict-srdf.
void add_robot_options(CLI::App& cmd, RobotArgs& args);

struct LoadedRobot {
  RobotModel model;
  MonitorOptions monitor_options;
  /// SRDF pairs naming links the robot lacks (skipped unless --strict-srdf).
  std::vector<DisabledCollision> skipped_pairs;
};

/// Loads the URDF and applies the SRDF; prints a warning to stderr for
/// every skipped SRDF pair.
/// @throws std::invalid_argument naming the file, link or the --arm value.
LoadedRobot load_robot(const RobotArgs& args);

/// "NAME=ROOT_LINK" as an ArmSpec.
/// @throws std::invalid_argument naming the value when it has no '=' or an empty side.
ArmSpec parse_arm_option(const std::string& text);

}  // namespace clearance::tools
