// Scenarios whose obstacles are perceived: a head camera (Scenario::sensor)
// and obstacle files (point clouds, OctoMaps). The sensor's cloud is checked
// against the true scene by brute force with the kernels: every kept point
// lies on a true obstacle (to the noise) and none within the self-filter
// padding of the robot; the controllers' clearance through the cloud is
// never below the true one by more than a point's radius and the noise.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "clearance/kernels/signed_distance.h"
#include "clearance/perception/point_cloud.h"
#include "clearance/simulation/scenario.h"
#include "clearance/simulation/simulator.h"
#include "support/allocation_counter.h"
#include "support/expect_throw_naming.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

const std::string kScenarios = std::string(CLEARANCE_PROJECT_DIR) + "/robots/scenarios/";

double nearest_obstacle(const Monitor& truth, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const ObstacleHandle h : truth.obstacle_handles()) {
    best = std::min(best, signed_distance(Sphere(p, 0.0), truth.obstacle(h)).distance);
  }
  return best;
}

double nearest_robot_element(const Monitor& m, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int l = 0; l < m.model().num_links(); ++l) {
    const int n = static_cast<int>(m.model().links()[static_cast<std::size_t>(l)].collisions.size());
    for (int e = 0; e < n; ++e) best = std::min(best, signed_distance(Sphere(p, 0.0), m.element_shape(l, e)).distance);
  }
  return best;
}

TEST(PerceivedObstacles, CameraCloudIsTheTrueSceneLessTheRobot) {
  Scenario sc = load_scenario(kScenarios + "perceived_obstacles.yaml");
  ASSERT_TRUE(sc.sensor.enabled);
  sc.duration = 6.0;
  Simulator sim(sc);
  const Monitor& truth = sim.monitor();
  const Monitor& seen = sim.control_monitor();
  ASSERT_NE(&truth, &seen);
  EXPECT_EQ(seen.num_obstacles(), 0);  // the controllers see no primitive
  ASSERT_EQ(seen.num_obstacle_sets(), 1);
  // 4 sigma of the range noise, along the ray; the surface is at most that far.
  const double noise_bound = 4.0 * sc.sensor.noise + 1e-9;
  int checked_frames = 0;
  std::size_t points_seen = 0;
  int step = 0;
  do {
    if (step++ % 50 != 0) continue;
    const PointCloud* cloud = seen.point_cloud(0);
    ASSERT_NE(cloud, nullptr);
    for (std::size_t i = 0; i < cloud->input_size(); ++i) {
      const Eigen::Vector3d p = cloud->point(i);
      if (!p.allFinite()) continue;
      ++points_seen;
      EXPECT_LE(std::abs(nearest_obstacle(truth, p)), noise_bound) << "point " << i << " at step " << step;
    }
    ++checked_frames;
  } while (sim.step());
  EXPECT_GT(checked_frames, 5);
  EXPECT_GT(points_seen, 100u);  // the camera does see the pillar or the ball
  const SimulationSummary s = sim.summary();
  EXPECT_GT(s.sensor_frames, 50);  // 15 Hz over the run
  // Through spheres of `radius` on the true surfaces, pushed by the noise:
  // never closer than the truth by more than radius + noise.
  EXPECT_GE(s.min_perceived_clearance_m,
            std::min(s.min_clearance_by_class[static_cast<std::size_t>(PairClass::kArmObstacle)],
                     s.min_clearance_by_class[static_cast<std::size_t>(PairClass::kBaseObstacle)]) -
                sc.sensor.radius - noise_bound);
  EXPECT_FALSE(sim.sensor_frames().empty());
}

TEST(PerceivedObstacles, SelfFilterRemovesTheRobot) {
  // The camera looks at the robot's own arms (the head turned back and
  // down), and nothing else is in the scene: every point it keeps is an
  // obstacle point, so none may remain.
  Scenario sc = load_scenario(kScenarios + "perceived_obstacles.yaml");
  sc.obstacles.clear();
  sc.start_joints["head_tilt_joint"] = 1.0;
  sc.duration = 0.5;
  Simulator sim(sc);
  const PointCloud* cloud = sim.control_monitor().point_cloud(0);
  ASSERT_NE(cloud, nullptr);
  EXPECT_EQ(cloud->size(), 0u);
  // And without the filter's padding the arm is seen: the same scan with
  // padding 0 keeps points on the robot's surface only if rounding puts
  // them outside; with the head looking down they are on the robot.
  for (std::size_t i = 0; i < cloud->input_size(); ++i) EXPECT_FALSE(cloud->point(i).allFinite());
  sc.sensor.self_filter_padding = 0.0;
  sc.sensor.noise = 0.01;  // points pushed off the surface by the noise survive a zero padding
  Simulator unfiltered(sc);
  const PointCloud* raw = unfiltered.control_monitor().point_cloud(0);
  ASSERT_NE(raw, nullptr);
  EXPECT_GT(raw->size(), 0u);
  for (std::size_t i = 0; i < raw->input_size(); ++i) {
    const Eigen::Vector3d p = raw->point(i);
    if (p.allFinite()) {
      EXPECT_LE(nearest_robot_element(unfiltered.monitor(), p), 0.05);
    }
  }
}

TEST(PerceivedObstacles, StepAllocatesNothingWithASensor) {
  Scenario sc = load_scenario(kScenarios + "perceived_obstacles.yaml");
  sc.duration = 1.0;
  Simulator sim(sc);
  sim.step();
  testing::g_allocations = 0;
  testing::g_counting = true;
  int steps = 0;
  while (sim.step() && steps < 100) ++steps;
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_GT(sim.summary().sensor_frames, 1);
}

TEST(PerceivedObstacles, ObstacleFilesAreSetsOfEveryMonitor) {
  testing::TempDir dir;
  // A PCD of two points and an OctoMap-free scene: the point 0.5 m above
  // the robot's highest arm point is its nearest obstacle.
  dir.write("two.pcd",
            "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 0 3\n50 50 50\n");
  const std::string yaml =
      "name: files\nrobot: {urdf: " + std::string(CLEARANCE_PROJECT_DIR) +
      "/robots/mobile_manipulator.urdf}\nsimulation: {dt: 0.01, duration: 0.05}\n"
      "obstacle_files:\n  - {file: two.pcd, radius: 0.1, name: scan}\n";
  const Scenario sc = load_scenario(dir.write("files.yaml", yaml));
  ASSERT_EQ(sc.obstacle_files.size(), 1u);
  Simulator sim(sc);
  const Monitor& m = sim.monitor();
  ASSERT_EQ(m.num_obstacle_sets(), 1);
  EXPECT_EQ(m.obstacle_set_name(0), "scan");
  const MonitorPair arm = m.closest(PairClass::kArmObstacle);
  ASSERT_EQ(arm.b.kind, BodyKind::kSetElement);
  EXPECT_EQ(arm.b.set_element, 0u);
  const Shape& shape = m.element_shape(arm.a.link, arm.a.element);
  EXPECT_NEAR(arm.distance(), signed_distance(shape, Sphere(Eigen::Vector3d(0, 0, 3), 0.1)).distance, 1e-12);
}

TEST(PerceivedObstacles, ScenarioErrorsNameTheField) {
  testing::TempDir dir;
  const std::string head = "name: bad\nrobot: {urdf: " + std::string(CLEARANCE_PROJECT_DIR) +
                           "/robots/mobile_manipulator.urdf}\n";
  auto load = [&](const std::string& body) { load_scenario(dir.write("bad.yaml", head + body)); };
  testing::expect_throw_naming<ScenarioError>([&] { load("sensor: {type: sonar, link: head_tilt_link}\n"); },
                                              {"bad.yaml", "sensor.type", "sonar"});
  testing::expect_throw_naming<ScenarioError>([&] { load("sensor: {type: camera, link: head_tilt_link, fov: 3.2}\n"); },
                                              {"sensor.fov", "below pi"});
  testing::expect_throw_naming<ScenarioError>(
      [&] { load("sensor: {type: camera, link: head_tilt_link, beams: 10}\n"); }, {"sensor.beams", "not a camera"});
  testing::expect_throw_naming<ScenarioError>([&] { load("sensor: {type: lidar, link: head_tilt_link, noise: -1}\n"); },
                                              {"sensor.noise", ">= 0"});
  testing::expect_throw_naming<ScenarioError>(
      [&] { Simulator sim(load_scenario(dir.write("bad.yaml", head + "sensor: {type: camera, link: nose}\n"))); },
      {"sensor.link", "nose"});
  testing::expect_throw_naming<ScenarioError>([&] { load("obstacle_files: [{file: missing.pcd}]\n"); },
                                              {"obstacle_files[0].file", "missing.pcd"});
  testing::expect_throw_naming<ScenarioError>([&] { load("obstacle_files: [{file: map.txt}]\n"); },
                                              {"obstacle_files[0].file", ".pcd"});
  dir.write("broken.pcd", "# .PCD v0.7\nFIELDS x y z\nPOINTS 2\nDATA ascii\n1 2\n");
  testing::expect_throw_naming<ScenarioError>(
      [&] { Simulator sim(load_scenario(dir.write("bad.yaml", head + "obstacle_files: [{file: broken.pcd}]\n"))); },
      {"obstacle_files[0]", "broken.pcd"});
}

}  // namespace
}  // namespace clearance
