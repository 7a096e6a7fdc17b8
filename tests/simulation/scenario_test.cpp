// Scenario files: bad input is rejected with the file and the field named.

#include "clearance/simulation/scenario.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "clearance/simulation/simulator.h"
#include "support/expect_throw_naming.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

using testing::expect_throw_naming;

const std::string kRobot = std::string(CLEARANCE_PROJECT_DIR) + "/robots/gen3.urdf";

std::string write_scenario(const testing::TempDir& dir, const std::string& body) {
  return dir.write("scenario.yaml", body);
}

std::string minimal(const std::string& extra) {
  return "robot: {urdf: " + kRobot + ", arms: [{name: arm, root_link: shoulder_link}]}\n" + extra;
}

TEST(Scenario, ReadsEveryField) {
  testing::TempDir dir;
  const std::string path = write_scenario(dir, minimal(R"(
name: all
simulation: {dt: 0.005, duration: 2.5, settle_time: 0.3, stop_on_collision: false}
start:
  base: {x: 1.0, y: -2.0, yaw_deg: 90}
  joints: {joint_2: 0.5}
obstacles:
  - {name: ball, sphere: {center: [1, 2, 3], radius: 0.1}, path: {waypoints: [[1, 2, 4]], speed: 0.5, loop: true}}
  - {capsule: {p: [0, 0, 0], q: [0, 0, 1], radius: 0.2}}
  - {box: {center: [0, 1, 0], rpy: [0, 0, 1.5707963267948966], size: [0.2, 0.4, 0.6]}}
  - {halfspace: {normal: [0, 0, 2], offset: -0.1}}
arms:
  - arm: arm
    end_effector_link: end_effector_link
    goal: [0.5, 0.1, 0.4]
    frame: base
    via: [[0.5, 0.0, 0.5]]
    duration: 3
    dmp: {K: 100, alpha: 5, basis_functions: 10}
    obstacle_term: {gamma: 20, beta: 3, influence_distance: 0.2}
    controller: {damping: 0.1, repulsion_distance: 0.2, repulsion_speed: 0.5, tracking_gain: 4}
base:
  goal: {x: 2, y: 3, yaw: 0.5}
  controller: {max_linear_velocity: 0.3, angle_tolerance_deg: 2}
tolerances: {arm: 0.02, base_position: 0.03, base_angle_deg: 3}
)"));
  const Scenario s = load_scenario(path);
  EXPECT_EQ(s.name, "all");
  EXPECT_EQ(s.dt, 0.005);
  EXPECT_EQ(s.duration, 2.5);
  EXPECT_FALSE(s.stop_on_collision);
  EXPECT_NEAR(s.start_base.yaw, 3.14159265358979323846 / 2, 1e-15);
  EXPECT_EQ(s.start_joints.at("joint_2"), 0.5);
  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(s.obstacles[0].path.size(), 1u);
  EXPECT_TRUE(s.obstacles[0].loop);
  // Box sizes are full lengths, turned 90 degrees about z.
  const Box& box = std::get<Box>(s.obstacles[2].shape_W);
  EXPECT_EQ(box.half_extents, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_NEAR(box.X_WB.linear()(1, 0), 1.0, 1e-15);
  EXPECT_NEAR(std::get<Halfspace>(s.obstacles[3].shape_W).n_W.z(), 1.0, 1e-15);  // normalised
  ASSERT_EQ(s.arms.size(), 1u);
  EXPECT_TRUE(s.arms[0].goal_in_base_frame);
  EXPECT_EQ(s.arms[0].dmp.K, 100.0);
  EXPECT_EQ(s.arms[0].dmp.D, 20.0);  // critically damped: 2 sqrt(K)
  EXPECT_EQ(s.arms[0].obstacle_term.gamma, 20.0);
  EXPECT_EQ(s.arms[0].tracking_gain, 4.0);
  EXPECT_TRUE(s.base.enabled);
  EXPECT_EQ(s.base.controller.max_linear_velocity, 0.3);
  EXPECT_EQ(s.arm_tolerance, 0.02);
}

TEST(Scenario, BadInputNamesFileAndField) {
  testing::TempDir dir;
  auto expect = [&](const std::string& body, const std::vector<std::string>& words) {
    const std::string path = write_scenario(dir, body);
    std::vector<std::string> all = words;
    all.push_back("scenario.yaml");
    expect_throw_naming<ScenarioError>([&] { load_scenario(path); }, all);
  };
  expect("robot: [unclosed", {"malformed YAML"});
  expect("name: x\n", {"robot", "missing"});
  expect("robot: {urdf: nowhere.urdf}\n", {"robot.urdf", "no such file"});
  expect(minimal("colour: red\n"), {"colour", "unknown key"});
  expect(minimal("obstacles: [{sphere: {center: [0, 0], radius: 1}}]\n"), {"obstacles[0].sphere.center", "3 numbers"});
  expect(minimal("obstacles: [{sphere: {center: [0, 0, 0], radius: -1}}]\n"), {"obstacles[0].sphere", "radius"});
  expect(minimal("obstacles: [{sphere: {center: [0, 0, 0], radius: .nan}}]\n"), {"obstacles[0].sphere.radius"});
  expect(minimal("obstacles: [{name: two, sphere: {center: [0, 0, 0], radius: 1}, box: {center: [0, 0, 0], size: "
                 "[1, 1, 1]}}]\n"),
         {"obstacles[0]", "exactly one"});
  expect(minimal("simulation: {dt: 0}\n"), {"simulation.dt", "positive"});
  expect(minimal("simulation: {dt: fast}\n"), {"simulation.dt", "number"});
  expect(minimal("arms: [{arm: arm, end_effector_link: end_effector_link, goal: [0, 0, 0], frame: moon}]\n"),
         {"arms[0].frame"});
  expect(minimal("arms: [{arm: arm, end_effector_link: end_effector_link}]\n"), {"arms[0].goal", "missing"});
  expect(minimal("obstacles: [{halfspace: {normal: [0, 0, 1], offset: 0}, path: {waypoints: [[0, 0, 1]], speed: "
                 "1}}]\n"),
         {"obstacles[0].path", "cannot move"});

  // Errors found once the robot is loaded name the field too.
  auto expect_sim = [&](const std::string& body, const std::vector<std::string>& words) {
    const std::string path = write_scenario(dir, body);
    expect_throw_naming<ScenarioError>([&] { Simulator sim(load_scenario(path)); }, words);
  };
  expect_sim(minimal("start: {joints: {joint_9: 1}}\n"), {"start.joints.joint_9"});
  expect_sim(minimal("arms: [{arm: leg, end_effector_link: end_effector_link, goal: [0, 0, 0]}]\n"),
             {"arms[0]", "leg"});
  expect_sim(minimal("arms: [{arm: arm, end_effector_link: hand, goal: [0, 0, 0]}]\n"), {"arms[0]", "hand"});
}

}  // namespace
}  // namespace clearance
