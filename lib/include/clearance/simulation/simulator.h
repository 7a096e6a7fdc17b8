#pragma once
// Fixed-step kinematic simulation of a scenario: every step the obstacles
// move, the monitor places the robot, the base controller and each arm's DMP
// and controller compute velocities, and joints and base are integrated
// (explicit Euler for joints, the exact unicycle arc for the base). A
// distance below zero is a collision: it is recorded and, by default, ends
// the run.
//
// Real time: step() allocates nothing once constructed (buffers and the log
// are sized from the scenario's duration).
//
// Perceived obstacles. Obstacle files (Scenario::obstacle_files) are obstacle
// sets of every monitor. With a sensor (Scenario::sensor) the controllers
// query a second monitor that holds no primitive obstacles, only the files
// and the sensor's point cloud, rebuilt every 1 / rate s from a scan of the
// obstacles and the robot (less the sensor's own link) with the robot's
// points removed (SelfFilter); the first monitor keeps the true obstacles
// and judges clearance and collisions (summary, the log's clearance_*
// columns; perceived_clearance_min is what the controllers saw). Set
// elements reach the controllers as one pair per link and set, its nearest
// (a dense cloud would otherwise push once per point).

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "clearance/monitor/monitor.h"
#include "clearance/motion/arm_controller.h"
#include "clearance/motion/base_controller.h"
#include "clearance/motion/dmp.h"
#include "clearance/simulation/scenario.h"

namespace clearance {

struct ArmOutcome {
  std::string arm;
  bool hold = false;
  bool reached = false;
  double final_error_m = 0.0;  ///< |end effector - goal| at the end (m)
};

struct SimulationSummary {
  std::string scenario;
  bool reached_goal = false;  ///< every arm and the base within tolerance at the end
  bool collided = false;
  double collision_time_s = -1.0;
  std::string collision_pair;  ///< "link A - obstacle 'B'" at the collision (obstacles by scenario name)
  double final_error_m = 0.0;  ///< the largest arm end-effector error (m)
  double base_position_error_m = 0.0;
  double base_angle_error_rad = 0.0;
  double min_clearance_m = 0.0;                                  ///< over the run, every class
  std::array<double, kNumPairClasses> min_clearance_by_class{};  ///< +inf where a class has no pair
  int steps = 0;
  /// Steps at which more pairs were within the controllers' range than the
  /// simulator's fixed buffer holds (4096): the closest were used, the rest dropped.
  int near_pairs_truncated_steps = 0;
  double simulated_s = 0.0;
  double monitor_us_mean = 0.0, monitor_us_max = 0.0;
  double controller_us_mean = 0.0, controller_us_max = 0.0;
  std::vector<ArmOutcome> arms;
  int sensor_frames = 0;  ///< sensor scans made (0 without a sensor)
  /// Smallest robot-obstacle clearance (arm_obstacle, base_obstacle) the
  /// controllers' monitor reported (m; with a sensor, through its cloud).
  double min_perceived_clearance_m = 0.0;
};

/// A sensor scan kept for the plots: its time and its points after
/// self-filtering (m, world frame).
struct SensorFrame {
  double t = 0.0;
  std::vector<Eigen::Vector3d> points_W;
};

class Simulator {
 public:
  /// Loads the robot and builds monitor, controllers and DMPs.
  /// @throws ScenarioError naming the scenario's file and field (unknown
  ///         joint, arm or link), or whatever loading the robot throws.
  explicit Simulator(const Scenario& scenario);
  ~Simulator();

  /// One step of dt; false once the run has ended (goals held for the
  /// settle time, a collision with stop_on_collision, or the duration).
  bool step() noexcept;
  /// Steps until the end; calls `progress(t, min clearance)` about every
  /// 0.1 s of simulated time when given.
  SimulationSummary run(void (*progress)(double t_s, double clearance_m, void* context) = nullptr,
                        void* context = nullptr);
  SimulationSummary summary() const;

  /// The log: one row per step, columns named by columns().
  const std::vector<std::string>& columns() const noexcept { return columns_; }
  const std::vector<double>& log() const noexcept { return log_; }
  int rows() const noexcept;
  const Monitor& monitor() const noexcept;
  /// The monitor the controllers query: monitor() without a sensor.
  const Monitor& control_monitor() const noexcept;
  /// Scans kept for the plots: about two a second of simulated time (none
  /// without a sensor).
  const std::vector<SensorFrame>& sensor_frames() const noexcept { return kept_frames_; }
  const Scenario& scenario() const noexcept { return scenario_; }
  double time() const noexcept { return t_; }

 private:
  struct Arm;
  struct MovingObstacle;
  struct Perception;
  void record() noexcept;
  void place_moving_obstacles() noexcept;
  bool goals_reached() noexcept;
  // A body as the summary names it: scenario obstacles by their name.
  std::string body_label(const Body& body) const;
  void load_obstacle_files();
  void mount_sensor();
  void sense() noexcept;
  void keep_nearest_set_pairs() noexcept;
  Monitor& control() noexcept { return perceived_ ? *perceived_ : *monitor_; }

  Scenario scenario_;
  std::unique_ptr<Monitor> monitor_;
  std::unique_ptr<Monitor> perceived_;  // the controllers' monitor with a sensor
  std::unique_ptr<Perception> perception_;
  std::vector<SensorFrame> kept_frames_;
  std::vector<std::unique_ptr<Arm>> arms_;
  std::vector<MovingObstacle> moving_;
  std::unique_ptr<BaseController> base_controller_;
  Eigen::VectorXd q_;
  Eigen::VectorXd qdot_;
  BasePose base_;
  BaseCommand base_command_;
  std::vector<MonitorPair> near_;
  std::vector<BaseRepulsion> repulsions_;
  std::vector<ObstacleHandle> repulsion_obstacles_;  // repulsions_[i] is from this obstacle
  std::vector<std::string> obstacle_names_;          // scenario names, by handle id (obstacles are never removed)
  double near_range_ = 0.0;
  double t_ = 0.0;
  int steps_ = 0;
  double settled_s_ = 0.0;
  bool finished_ = false;
  SimulationSummary summary_;
  double monitor_us_sum_ = 0.0, controller_us_sum_ = 0.0;
  ClassMinimums current_{};
  double perceived_min_ = 0.0;  // the controllers' monitor's robot-obstacle minimum now
  std::vector<std::string> columns_;
  std::vector<double> log_;
  std::size_t log_capacity_rows_ = 0;
};

}  // namespace clearance
