// Every scenario in robots/scenarios runs to its expected outcome: with the
// obstacle term the robot reaches its goals without touching anything; with
// gamma = 0 the collision is detected. Outcomes come from the monitor's exact
// distances, the goals from the scenario files.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "clearance/simulation/simulator.h"
#include "support/allocation_counter.h"

namespace clearance {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string scenario_path(const std::string& name) {
  return std::string(CLEARANCE_PROJECT_DIR) + "/robots/scenarios/" + name + ".yaml";
}

SimulationSummary run(const std::string& name) {
  const Scenario scenario = load_scenario(scenario_path(name));
  Simulator sim(scenario);
  const SimulationSummary s = sim.run();
  std::cout << name << ": reached " << s.reached_goal << ", collided " << s.collided << " " << s.collision_pair
            << ", min clearance " << s.min_clearance_m << " m, final error " << s.final_error_m << " m, base "
            << s.base_position_error_m << " m " << s.base_angle_error_rad * 180 / kPi << " deg, " << s.steps
            << " steps, monitor " << s.monitor_us_mean << " us, controllers " << s.controller_us_mean << " us\n";
  return s;
}

void expect_success(const SimulationSummary& s, bool has_base) {
  EXPECT_FALSE(s.collided) << s.collision_pair;
  EXPECT_GT(s.min_clearance_m, 0.0);
  EXPECT_TRUE(s.reached_goal);
  for (const ArmOutcome& arm : s.arms) {
    if (arm.hold) continue;
    EXPECT_TRUE(arm.reached) << arm.arm;
    EXPECT_LE(arm.final_error_m, 0.01) << arm.arm;
  }
  if (has_base) {
    EXPECT_LE(s.base_position_error_m, 0.02);
    EXPECT_LE(s.base_angle_error_rad, 2.0 * kPi / 180.0);
  }
}

TEST(Scenarios, SingleArmWithoutTheTermCollides) {
  const SimulationSummary s = run("single_arm_gamma0");
  EXPECT_TRUE(s.collided);
  EXPECT_LT(s.min_clearance_m, 0.0);
  EXPECT_FALSE(s.reached_goal);
  // The scenario's only obstacle is named "ball"; the arm is the other body.
  EXPECT_NE(s.collision_pair.find("obstacle 'ball'"), std::string::npos) << s.collision_pair;
  EXPECT_NE(s.collision_pair.find("link "), std::string::npos) << s.collision_pair;
}

TEST(Scenarios, SingleArmWithTheTermAvoids) { expect_success(run("single_arm_gamma35"), false); }

// The two files differ in gamma alone, so the outcomes compare the term.
TEST(Scenarios, GammaIsTheOnlyDifference) {
  Scenario a = load_scenario(scenario_path("single_arm_gamma0"));
  Scenario b = load_scenario(scenario_path("single_arm_gamma35"));
  ASSERT_EQ(a.arms.size(), 1u);
  ASSERT_EQ(b.arms.size(), 1u);
  EXPECT_EQ(a.arms[0].obstacle_term.gamma, 0.0);
  EXPECT_EQ(b.arms[0].obstacle_term.gamma, 35.0);
  EXPECT_EQ(a.arms[0].obstacle_term.beta, b.arms[0].obstacle_term.beta);
  EXPECT_EQ(a.arms[0].obstacle_term.influence_distance, b.arms[0].obstacle_term.influence_distance);
  EXPECT_EQ(a.arms[0].goal, b.arms[0].goal);
  EXPECT_EQ(a.arms[0].duration, b.arms[0].duration);
  EXPECT_EQ(a.arms[0].dmp.K, b.arms[0].dmp.K);
  EXPECT_EQ(a.arms[0].controller.repulsion_distance, b.arms[0].controller.repulsion_distance);
  EXPECT_EQ(a.start_joints, b.start_joints);
  EXPECT_EQ(a.dt, b.dt);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(std::get<Sphere>(a.obstacles[i].shape_W).p_WC, std::get<Sphere>(b.obstacles[i].shape_W).p_WC);
  }
}

TEST(Scenarios, SingleArmThroughSeveralObstacles) { expect_success(run("single_arm_obstacles"), false); }

TEST(Scenarios, TwoArmsSharingAWorkspace) {
  const SimulationSummary s = run("two_arms_shared_workspace");
  expect_success(s, false);
  EXPECT_LT(s.min_clearance_by_class[static_cast<int>(PairClass::kArmArm)], 0.1);  // they did come close
}

TEST(Scenarios, BaseThroughObstacles) { expect_success(run("base_through_obstacles"), true); }

TEST(Scenarios, MobileManipulator) { expect_success(run("mobile_manipulator"), true); }

// The same drive with obstacles seen only through the head camera.
TEST(Scenarios, PerceivedObstacles) {
  const SimulationSummary s = run("perceived_obstacles");
  expect_success(s, true);
  EXPECT_GT(s.sensor_frames, 100);
}

// After construction, stepping allocates nothing: monitor, DMPs, arm and
// base controllers, moving obstacles and the log.
TEST(Scenarios, StepAllocatesNothing) {
  for (const char* name : {"mobile_manipulator", "two_arms_shared_workspace"}) {
    Simulator sim(load_scenario(scenario_path(name)));
    ASSERT_TRUE(sim.step());
    testing::g_allocations = 0;
    testing::g_counting = true;
    int steps = 0;
    while (steps < 1000 && sim.step()) ++steps;
    testing::g_counting = false;
    EXPECT_EQ(testing::g_allocations.load(), 0) << name;
    EXPECT_EQ(steps, 1000) << name;
  }
}

}  // namespace
}  // namespace clearance
