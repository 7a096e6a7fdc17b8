#pragma once
// A simulation scenario, read from YAML (yaml-cpp): the robot, obstacles
// (static or moving along a path), the start state, the goals and every
// parameter. robots/scenarios/README.md documents the format field by field.
//
// Units: metres, seconds, radians, except fields whose name ends in _deg
// (degrees). Frames: positions are in the world frame W unless an arm goal
// says `frame: base` (the robot's root link frame, moving with the base).

#include <Eigen/Core>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/geometry/shapes.h"
#include "clearance/monitor/monitor.h"
#include "clearance/motion/arm_controller.h"
#include "clearance/motion/base_controller.h"
#include "clearance/motion/dmp.h"
#include "clearance/motion/obstacle_term.h"

namespace clearance {

/// Any failure to read a scenario: the message names the file and the field
/// (as a path such as "obstacles[2].sphere.radius").
class ScenarioError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ObstacleSpec {
  std::string name;
  Shape shape_W;  ///< at time 0
  /// Waypoints (m, W) the shape's reference point visits in order, starting
  /// where the shape is at time 0; empty for a static obstacle. The shape
  /// translates (never rotates) along straight segments at `speed` (m/s).
  std::vector<Eigen::Vector3d> path;
  double speed = 0.0;
  bool loop = false;  ///< after the last waypoint, return to the start and repeat
};

struct ArmGoalSpec {
  std::string arm;                                 ///< the monitor's arm name
  std::string end_effector_link;                   ///< its end effector
  bool hold = false;                               ///< keep the start configuration (no goal)
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();  ///< end-effector goal (m)
  /// Goal and via points in the robot root frame, which moves with the base
  /// (the DMP then runs in that frame); else in W.
  bool goal_in_base_frame = false;
  std::vector<Eigen::Vector3d> via;  ///< demonstration via points (m), same frame
  double duration = 4.0;             ///< demonstration length, the DMP's tau (s)
  DmpParameters dmp;
  ObstacleTermParameters obstacle_term;
  ArmControllerParameters controller;
  double tracking_gain = 5.0;  ///< 1/s: pulls the end effector back onto the DMP's position
};

struct BaseGoalSpec {
  bool enabled = false;
  BasePose goal;
  BaseControllerParameters controller;
};

struct Scenario {
  std::string file;  ///< where it was read from
  std::string name;
  std::string description;
  std::string urdf;  ///< resolved path
  std::string srdf;  ///< resolved path, or empty
  std::vector<std::string> package_paths;
  MonitorOptions monitor;

  double dt = 0.002;         ///< s, fixed step
  double duration = 10.0;    ///< s, longest run
  double settle_time = 0.2;  ///< s: goals held this long end the run
  bool stop_on_collision = true;

  BasePose start_base;
  std::map<std::string, double> start_joints;  ///< by joint name; others start at 0

  std::vector<ObstacleSpec> obstacles;
  std::vector<ArmGoalSpec> arms;
  BaseGoalSpec base;

  double arm_tolerance = 0.01;              ///< m
  double base_position_tolerance = 0.02;    ///< m
  double base_angle_tolerance = 0.0349066;  ///< rad (2 deg)
};

/// @throws ScenarioError naming the file and field: unreadable file, YAML
///         syntax (with its line), unknown or missing keys, wrong types,
///         invalid shapes or parameters, a missing robot file.
Scenario load_scenario(const std::string& path);

}  // namespace clearance
