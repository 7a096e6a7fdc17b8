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

/// An obstacle set read from a file at load time: a point cloud (".pcd",
/// ".ply": perception_io/point_cloud_file.h; its points in W, or moved by the
/// PCD's VIEWPOINT) or an OctoMap (".bt", ".ot": each occupied leaf a box).
struct ObstacleFileSpec {
  std::string name;       ///< the monitor's obstacle set (default: the file name)
  std::string file;       ///< resolved path
  bool octomap = false;   ///< by extension
  double radius = 0.0;    ///< m, each point's sphere (point clouds)
};

/// A simulated depth sensor (perception/depth_sensor.h) mounted on a link.
/// With a sensor the monitor and the controllers see the obstacles only
/// through its point cloud: every `1 / rate` s it casts its rays against the
/// obstacles and the robot's own collision shapes, removes the points within
/// self_filter_padding of the robot (robot self-filtering) and publishes the
/// rest, each a sphere of `radius`, as the obstacle set "sensor".
struct SensorSpec {
  bool enabled = false;
  bool lidar = false;  ///< a planar lidar; else a pinhole depth camera
  std::string link;    ///< the link carrying it
  /// Sensor pose on the link (m, rad). Camera: z forward, x right, y down
  /// (ROS optical frame); lidar: beams in its x-y plane from +x.
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  int width = 64;                 ///< camera pixels across
  int height = 48;                ///< camera pixels down
  double fov = 1.0;               ///< rad, camera horizontal field of view
  int beams = 360;                ///< lidar beams
  double angle_min = -3.14159265358979;  ///< rad, lidar first beam
  double angle_max = 3.14159265358979;   ///< rad, lidar last beam
  double max_range = 8.0;         ///< m
  double noise = 0.0;             ///< m, standard deviation along each ray
  double rate = 30.0;             ///< Hz, frames per second
  double radius = 0.02;           ///< m, each point's sphere
  double self_filter_padding = 0.03;  ///< m
  int seed = 1;                   ///< noise generator seed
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
  std::vector<ObstacleFileSpec> obstacle_files;
  SensorSpec sensor;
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
