// Uses an installed clearance: loads the mobile manipulator from the
// package's share folder, puts a ball, a crate and the floor around it, runs
// the monitor through 1000 updates of changing joint values and base pose,
// and prints the closest pair and the per-class minima of the last update,
// and the smallest distance seen over the run.
//
//   consumer [ROBOT.urdf]   (default: CLEARANCE_ROBOTS_DIR/mobile_manipulator.urdf)
//
// Exit status 0 when every update succeeded and the monitor found pairs.

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "clearance/monitor/monitor.h"
#include "clearance/robot/urdf_loader.h"
#include "clearance/version.h"

#ifndef CLEARANCE_ROBOTS_DIR
#error "CLEARANCE_ROBOTS_DIR must name the installed robots folder (clearance_ROBOTS_DIR)"
#endif

namespace {

constexpr int kUpdates = 1000;
constexpr double kPi = 3.14159265358979323846;

// Our obstacles by handle, for printing.
struct NamedObstacle {
  clearance::ObstacleHandle handle;
  const char* name;
};

std::string body_name(const clearance::Monitor& monitor, const std::vector<NamedObstacle>& obstacles,
                      const clearance::Body& body) {
  if (body.kind == clearance::BodyKind::kObstacle) {
    for (const auto& o : obstacles)
      if (o.handle == body.obstacle) return o.name;
  }
  return monitor.body_name(body);
}

void print_pair(const clearance::Monitor& monitor, const std::vector<NamedObstacle>& obstacles, const char* label,
                const clearance::MonitorPair& pair) {
  if (!pair.found()) {
    std::printf("  %-14s none\n", label);
    return;
  }
  const auto& r = pair.result;
  std::printf("  %-14s %s -- %s: %+.6f m, p_WA (%.4f, %.4f, %.4f) m, p_WB (%.4f, %.4f, %.4f) m\n", label,
              body_name(monitor, obstacles, pair.a).c_str(), body_name(monitor, obstacles, pair.b).c_str(), r.distance,
              r.p_WA.x(), r.p_WA.y(), r.p_WA.z(), r.p_WB.x(), r.p_WB.y(), r.p_WB.z());
}

// Joint values at step k: each joint swings about the middle of its limits
// (continuous joints about 0) by 40 % of its range, at its own frequency.
void joint_values(const clearance::RobotModel& model, int k, Eigen::VectorXd& q) {
  const double t = static_cast<double>(k) / kUpdates;
  for (int i = 0; i < model.num_positions(); ++i) {
    const auto& limits = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits;
    const bool bounded = std::isfinite(limits.lower) && std::isfinite(limits.upper);
    const double middle = bounded ? 0.5 * (limits.lower + limits.upper) : 0.0;
    const double amplitude = bounded ? 0.4 * (limits.upper - limits.lower) / 2.0 : 1.0;
    q[i] = middle + amplitude * std::sin(2.0 * kPi * (1.0 + 0.3 * i) * t);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string urdf = argc > 1 ? argv[1] : std::string(CLEARANCE_ROBOTS_DIR) + "/mobile_manipulator.urdf";
    std::printf("clearance %s (header version %d)\n", CLEARANCE_VERSION_STRING, CLEARANCE_VERSION);

    clearance::Monitor monitor(clearance::load_urdf(urdf));
    const clearance::RobotModel& model = monitor.model();
    std::printf("robot %s from %s: %d links, %d joint values, %d robot pairs\n", model.name().c_str(), urdf.c_str(),
                model.num_links(), model.num_positions(), monitor.num_robot_pairs());

    // Obstacles in W (metres): a ball ahead at shoulder height, a crate to
    // the side, and the floor {z <= -0.02} (the base box rides 2 cm above it
    // on wheels that the URDF does not model).
    std::vector<NamedObstacle> obstacles;
    obstacles.push_back({monitor.add_obstacle(clearance::Sphere(Eigen::Vector3d(0.9, 0.3, 0.8), 0.15)), "ball"});
    Eigen::Isometry3d X_WCrate = Eigen::Isometry3d::Identity();
    X_WCrate.translation() = Eigen::Vector3d(-0.3, -1.0, 0.4);
    X_WCrate.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
    obstacles.push_back({monitor.add_obstacle(clearance::Box(X_WCrate, Eigen::Vector3d(0.3, 0.2, 0.4))), "crate"});
    obstacles.push_back({monitor.add_obstacle(clearance::Halfspace(Eigen::Vector3d::UnitZ(), -0.02)), "floor"});

    Eigen::VectorXd q(model.num_positions());
    clearance::MonitorPair nearest_seen;
    int nearest_step = -1;
    double update_and_query_s = 0.0;
    for (int k = 0; k < kUpdates; ++k) {
      joint_values(model, k, q);
      const double t = static_cast<double>(k) / kUpdates;
      // The base drives forward and back along x while turning.
      const clearance::BasePose base{0.4 * std::sin(2.0 * kPi * t), 0.1 * t, 0.5 * std::sin(kPi * t)};
      const auto start = std::chrono::steady_clock::now();
      const clearance::KinematicsStatus status = monitor.update(q, base);
      const clearance::MonitorPair closest = monitor.closest();
      update_and_query_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (status != clearance::KinematicsStatus::kOk) {
        std::fprintf(stderr, "consumer: update %d failed (status %d)\n", k, static_cast<int>(status));
        return 1;
      }
      if (!closest.found()) {
        std::fprintf(stderr, "consumer: update %d found no pair\n", k);
        return 1;
      }
      if (closest.distance() < nearest_seen.distance()) {
        nearest_seen = closest;
        nearest_step = k;
      }
    }

    std::printf("%d updates, %.2f us per update + closest()\n", kUpdates, 1e6 * update_and_query_s / kUpdates);
    std::printf("last update (distances < 0 are penetration depths):\n");
    print_pair(monitor, obstacles, "closest", monitor.closest());
    const clearance::ClassMinimums by_class = monitor.closest_by_class();
    for (int c = 0; c < clearance::kNumPairClasses; ++c) {
      print_pair(monitor, obstacles, clearance::pair_class_name(static_cast<clearance::PairClass>(c)),
                 by_class[static_cast<std::size_t>(c)]);
    }
    std::printf("over the run (update %d):\n", nearest_step);
    print_pair(monitor, obstacles, "closest", nearest_seen);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
