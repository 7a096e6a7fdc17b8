// Hostile scenario files: every scenario reproducer of the fuzzing round
// (tests/data/fuzz-findings, README there) gives a clear error naming the
// file and the field, or loads, within a generous time bound. The words
// expected come from reading each file by hand.
#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "clearance/simulation/scenario.h"
#include "clearance/simulation/simulator.h"
#include "support/expect_throw_naming.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

using Clock = std::chrono::steady_clock;
using testing::TempDir;

const std::string kFindings = std::string(CLEARANCE_PROJECT_DIR) + "/tests/data/fuzz-findings/";
const std::string kRobots = std::string(CLEARANCE_PROJECT_DIR) + "/robots";
// Each reproducer ran for 14 s to minutes before; 5 s bounds the answer
// generously on a loaded 2-core machine (a load takes milliseconds).
constexpr double kMaxSeconds = 5.0;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Processor time of this process (s): what the load costs, unaffected by
// other processes sharing a loaded machine (wall time on 2 busy cores was
// 2.7 times the 0.39 s of CPU time of a 10,000-obstacle load).
double cpu_seconds_since(std::clock_t start) { return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC; }

// The load-time bound (s of processor time): 1 s in an optimised build;
// AddressSanitizer's allocator makes yaml-cpp's many small allocations
// several times slower (1.05 s measured for 10,000 obstacles), so the
// sanitizer build bounds at 5 s and the linearity test below carries the
// point there.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr double kLoadBound = 5.0;
#else
constexpr double kLoadBound = 1.0;
#endif

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The reproducer with ROBOTS_DIR replaced by the project's robots/ folder,
// written into dir under its own name.
std::string instantiate(const TempDir& dir, const std::string& name) {
  std::string text = read_text(kFindings + name);
  const std::string placeholder = "ROBOTS_DIR";
  for (std::size_t at = text.find(placeholder); at != std::string::npos; at = text.find(placeholder, at)) {
    text.replace(at, placeholder.size(), kRobots);
  }
  return dir.write(name, text);
}

void expect_refused(const std::string& path, std::vector<std::string> words) {
  SCOPED_TRACE(path);
  words.push_back(path);
  const Clock::time_point start = Clock::now();
  testing::expect_throw_naming<ScenarioError>([&] { load_scenario(path); }, words);
  EXPECT_LT(seconds_since(start), kMaxSeconds);
}

TEST(ScenarioHostile, BasisFunctionsBounded) {
  TempDir dir;
  // basis_functions: 100000000 (line 41) against the documented maximum.
  expect_refused(instantiate(dir, "scen_basis_1e8.yaml"),
                 {":41:", "arms[0].dmp.basis_functions", "from 1 to 1000", "100000000"});
}

TEST(ScenarioHostile, DuplicateArmNamesBothEntries) {
  TempDir dir;
  // arms[0] starts on line 31, arms[1] (the same arm, another goal) on line 51.
  expect_refused(instantiate(dir, "scen_dup_arm_conflicting_goals.yaml"),
                 {":51:", "arms[1].arm", "'arm'", "arms[0] (line 31)"});
}

TEST(ScenarioHostile, NegativeInfluenceDistance) {
  TempDir dir;
  expect_refused(instantiate(dir, "scen_negative_influence_distance.yaml"),
                 {":45:", "arms[0].obstacle_term.influence_distance", "must be positive"});
}

TEST(ScenarioHostile, GoalOutsideTheValidRange) {
  TempDir dir;
  expect_refused(instantiate(dir, "scen_goal_minus_1e308.yaml"),
                 {":25:", "arms[0].goal[0]", "within +-100000 m", "-1e+308"});
}

// Every distance and gain that must be positive (or >= 0) is checked, each
// error naming its field; positions are bounded like the shapes' coordinates.
TEST(ScenarioHostile, EveryBoundedFieldNamed) {
  struct Case {
    const char* yaml;   // appended to a valid one-arm scenario
    const char* field;  // the path the error must name
  };
  const std::string arm = "arms:\n  - {arm: arm, end_effector_link: end_effector_link, goal: [0.5, 0.1, 0.4], ";
  const std::vector<Case> cases = {
      {"obstacle_term: {influence_distance: 0}}", "arms[0].obstacle_term.influence_distance"},
      {"obstacle_term: {gamma: -1}}", "arms[0].obstacle_term.gamma"},
      {"obstacle_term: {beta: -0.5}}", "arms[0].obstacle_term.beta"},
      {"controller: {joint_limit_margin: -0.1}}", "arms[0].controller.joint_limit_margin"},
      {"controller: {tracking_gain: 0}}", "arms[0].controller.tracking_gain"},
      {"controller: {repulsion_distance: -1}}", "arms[0].controller.repulsion_distance"},
      {"dmp: {basis_functions: 0}}", "arms[0].dmp.basis_functions"},
      {"dmp: {basis_functions: 1001}}", "arms[0].dmp.basis_functions"},
      {"dmp: {basis_functions: 2.5}}", "arms[0].dmp.basis_functions"},
      {"via: [[0, 0, 0], [0, 2e5, 0]]}", "arms[0].via[1][1]"},
  };
  const std::string base_cases[][2] = {
      {"base: {goal: {x: 1}, controller: {influence_distance: -0.6}}", "base.controller.influence_distance"},
      {"base: {goal: {x: 1}, controller: {repulsion_gain: -1}}", "base.controller.repulsion_gain"},
      {"base: {goal: {x: 1}, controller: {tangential_angle: 2}}", "base.controller.tangential_angle"},
      {"base: {goal: {x: 1e6}}", "base.goal.x"},
      {"start: {base: {y: -1e300}}", "start.base.y"},
      {"obstacles: [{sphere: {center: [0, 0, 0], radius: 0.1}, path: {waypoints: [[0, 0, 1e9]], speed: 1}}]",
       "obstacles[0].path.waypoints[0][2]"},
  };
  TempDir dir;
  const std::string head = "robot: {urdf: " + kRobots + "/gen3.urdf, arms: [{name: arm, root_link: shoulder_link}]}\n";
  for (const Case& c : cases) {
    const std::string path = dir.write("scenario.yaml", head + arm + c.yaml + "\n");
    expect_refused(path, {c.field});
  }
  for (const auto& c : base_cases) {
    const std::string path = dir.write("scenario.yaml", head + c[0] + "\n");
    expect_refused(path, {c[1]});
  }
}

// The reproducers' shape: the one-arm gamma = 35 scenario with `far` extra
// spheres 15 to 50 m away and `via` demonstration via points.
std::string long_scenario(int far, int via) {
  std::ostringstream s;
  s << "robot: {urdf: " << kRobots << "/gen3.urdf, arms: [{name: arm, root_link: shoulder_link}]}\n"
    << "simulation: {dt: 0.002, duration: 8.0, settle_time: 1.0}\n"
    << "start: {joints: {joint_2: 0.26, joint_3: 3.14, joint_4: -2.27, joint_6: 0.96, joint_7: 1.57}}\n"
    << "obstacles:\n- name: ball\n  sphere: {center: [0.506, 0.225, 0.434], radius: 0.05}\n";
  for (int i = 0; i < far; ++i) {
    s << "- sphere:\n    center:\n    - " << 15.0 + (i * 37 % 350) * 0.1 << "\n    - " << 15.0 + (i * 53 % 350) * 0.1
      << "\n    - " << 0.8 + (i % 5) * 0.1 << "\n    radius: 0.05\n";
  }
  s << "arms:\n- arm: arm\n  end_effector_link: end_effector_link\n  goal: [0.456, 0.45, 0.434]\n"
    << "  obstacle_term: {gamma: 35, beta: 2.0, influence_distance: 0.3}\n";
  if (via > 0) s << "  via:\n";
  for (int i = 0; i < via; ++i) {
    s << "  - - " << 0.40 + (i % 10) * 0.01 << "\n    - " << 0.10 + (i % 20) * 0.01 << "\n    - 0.434\n";
  }
  return s.str();
}

// scen_2000_far_obstacles.yaml took 14 s and scen_4000_far_obstacles.yaml
// over 100 s to load (quadratic); loading is linear now: 10,000 obstacles
// load in under a second of processor time (0.39 s measured, most of it
// yaml-cpp's parse).
TEST(ScenarioHostile, TenThousandObstaclesLoadInUnderASecond) {
  TempDir dir;
  const std::string path = dir.write("far_10000.yaml", long_scenario(10000, 0));
  const std::clock_t start = std::clock();
  const Scenario sc = load_scenario(path);
  const double seconds = cpu_seconds_since(start);
  EXPECT_LT(seconds, kLoadBound);
  ASSERT_EQ(sc.obstacles.size(), 10001u);
  // Linear, not quadratic: a fifth of the obstacles takes about a fifth of
  // the time (quadratic loading gave a 25th).
  const std::string small = dir.write("far_2000.yaml", long_scenario(2000, 0));
  const std::clock_t small_start = std::clock();
  load_scenario(small);
  EXPECT_LT(seconds, 12.0 * cpu_seconds_since(small_start) + 0.05) << "10,000 vs 2,000 obstacles";
  const auto& last = std::get<Sphere>(sc.obstacles.back().shape_W);
  EXPECT_DOUBLE_EQ(last.radius, 0.05);
  EXPECT_EQ(sc.obstacles.back().name, "obstacle 10000");
}

// scen_5000_via.yaml took 35 s to load.
TEST(ScenarioHostile, FiveThousandViaPointsLoadInUnderASecond) {
  TempDir dir;
  const std::string path = dir.write("via_5000.yaml", long_scenario(0, 5000));
  const std::clock_t start = std::clock();
  const Scenario sc = load_scenario(path);
  EXPECT_LT(cpu_seconds_since(start), kLoadBound);
  ASSERT_EQ(sc.arms.size(), 1u);
  ASSERT_EQ(sc.arms[0].via.size(), 5000u);
  EXPECT_DOUBLE_EQ(sc.arms[0].via[4999].x(), 0.49);
  EXPECT_DOUBLE_EQ(sc.arms[0].via[4999].y(), 0.29);
}

// The 4,000 far obstacles of the reproducer: loaded and set up for the run
// (the monitor and the controllers) within the bound.
TEST(ScenarioHostile, FourThousandFarObstaclesSetUp) {
  TempDir dir;
  const std::string path = dir.write("far_4000.yaml", long_scenario(4000, 0));
  const Clock::time_point start = Clock::now();
  const Scenario sc = load_scenario(path);
  Simulator sim(sc);
  EXPECT_LT(seconds_since(start), kMaxSeconds);
}

}  // namespace
}  // namespace clearance
