#pragma once
// The browser viewer's pages: one self-contained HTML file (the scene as JSON
// and the three.js bundle of web/src inline, nothing fetched) for a robot or
// for a simulation run. web/README.md documents the page's data format.
//
// Units: metres, radians, seconds. Every pose in the page is in the world
// frame W (Z up, as in ROS); a link's collision elements are given in the
// link frame L and placed by forward kinematics in the page.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/monitor/monitor.h"
#include "clearance/robot/robot_model.h"
#include "clearance/simulation/scenario.h"
#include "clearance/simulation/simulator.h"

namespace clearance::viewer {

/// Any failure to build or write a page; the message names the file or field.
class ViewerError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// True when the program was built with the page's script bundle (Node and
/// web/node_modules present at configure time); without it every page
/// function throws ViewerError saying so.
bool bundle_available() noexcept;

/// Largest number of mesh triangles one page embeds, over all its meshes; a
/// mesh that would pass it is left out (its primitive drawn with a note).
inline constexpr long kDefaultMaxMeshTriangles = 300000;

struct RobotPageOptions {
  /// The URDF the model was read from: its `<collision>` origins place the
  /// collision meshes drawn under their primitives. Empty: no meshes.
  std::string urdf_path;
  std::vector<std::string> package_paths;
  /// The configuration shown first (rad or m, model order); empty: the home
  /// configuration.
  Eigen::VectorXd q;
  /// Values each joint's slider offers, spread evenly over its limits
  /// ([-pi, pi] for a continuous joint, [-1, 1] m for an unlimited prismatic
  /// one), plus the joint's value in q. At least 2.
  int samples_per_joint = 17;
  long max_mesh_triangles = kDefaultMaxMeshTriangles;
  std::string title;
};

/// The robot page: every collision element over its collision mesh, joint
/// sliders, and the monitor's closest pair of each robot-internal class for
/// each configuration a slider offers (one joint moved from q at a time;
/// computed here, ahead of time).
/// @throws ViewerError naming the field: q of the wrong size or not finite,
///         samples_per_joint < 2; std::invalid_argument from the monitor
///         (arms it cannot tell apart).
std::string robot_page(const RobotModel& model, const MonitorOptions& monitor_options, const RobotPageOptions& options);

/// A simulation's log as `clearance simulate` writes it to trajectory.csv:
/// columns (t, base_x, base_y, base_yaw, ..., clearance_<class>,
/// obstacle<i>_x.., q_<joint>) and the values row by row. Empty cells (a
/// class without pairs) are NaN.
struct TrajectoryLog {
  std::vector<std::string> columns;
  std::vector<double> values;
  int rows() const noexcept { return columns.empty() ? 0 : static_cast<int>(values.size() / columns.size()); }
};

/// @throws ViewerError naming the file (and the line): missing, no header, no
///         rows, a row with the wrong number of cells or a cell that is not a
///         number.
TrajectoryLog read_trajectory_csv(const std::string& path);

struct SimulationPageOptions {
  /// Most time steps the page holds (the first, the last, the one of least
  /// clearance and evenly spaced others); the plot and the paths use up to
  /// 2000 rows of the log.
  int max_frames = 400;
  long max_mesh_triangles = kDefaultMaxMeshTriangles;
  /// A sensor's scans (points in W, m), drawn as points: each frame shows
  /// the last scan made at or before its time, at most kMaxPointsPerFrame
  /// of its points (evenly thinned).
  std::vector<SensorFrame> sensor_frames;
};

/// Most points of a scan one frame of the page draws.
inline constexpr std::size_t kMaxPointsPerFrame = 4000;

/// The simulation page: robot, obstacles and the monitor's closest pair of
/// each class at each frame (the log's configurations replayed through a
/// monitor built as the simulator builds its own), paths and the clearance
/// plot. `summary` is summary.json's content (collision, outcome).
/// @throws ViewerError naming the column or field: a log without the
///         columns t, base_x, base_y, base_yaw, q_<joint> for every movable
///         joint or obstacle<i>_x/y/z for every moving obstacle, no rows.
std::string simulation_page(const Scenario& scenario, const TrajectoryLog& log, const nlohmann::json& summary,
                            const SimulationPageOptions& options = {});

/// The page of a run directory written by `clearance simulate`: reads
/// DIR/summary.json, DIR/trajectory.csv, DIR/cloud.csv when there (the
/// sensor's scans: t, x, y, z) and the scenario (`scenario_path`, or else the
/// file summary.json names).
/// @throws ViewerError naming the directory and what is missing (no
///         trajectory.csv, no summary.json, a summary without "file"),
///         ScenarioError for the scenario.
std::string run_directory_page(const std::string& run_dir, const std::string& scenario_path = {},
                               const SimulationPageOptions& options = {});

/// Writes `html` to `path` (folders created).
/// @throws ViewerError naming the path when it cannot be written.
void write_page(const std::string& path, const std::string& html);

}  // namespace clearance::viewer
