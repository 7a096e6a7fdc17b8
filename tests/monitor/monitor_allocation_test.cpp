// The monitor's real-time path allocates nothing after setup: update and
// every query, counted by a replaced global operator new.

#include <gtest/gtest.h>

#include <random>

#include "clearance/monitor/monitor.h"
#include "clearance/robot/urdf_loader.h"
#include "support/allocation_counter.h"
#include "support/monitor_oracle.h"
#include "support/monitor_scenes.h"
#include "support/robot_configurations.h"

namespace clearance {
namespace {

// The counter is not blind: it sees operator new and, where malloc is
// counted, an Eigen heap vector and a resized distance matrix.
TEST(MonitorAllocation, CounterSeesAllocations) {
  const Eigen::VectorXd source = Eigen::VectorXd::Ones(16);
  testing::g_allocations = 0;
  testing::g_counting = true;
  { std::vector<int> v(10); }
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 1);
  testing::g_allocations = 0;
  testing::g_counting = true;
  {
    const Eigen::VectorXd copy = source;
    EXPECT_EQ(copy[3], 1.0);
  }
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), CLEARANCE_COUNTS_MALLOC ? 1 : 0);
}

TEST(MonitorAllocation, UpdateAndQueriesAllocateNothing) {
  Monitor m(load_urdf(std::string(CLEARANCE_PROJECT_DIR) + "/robots/mobile_manipulator.urdf"));
  std::mt19937_64 rng(5);
  m.reserve_obstacles(1001);
  std::vector<ObstacleHandle> handles;
  for (int i = 0; i < 1000; ++i) {
    handles.push_back(m.add_obstacle(testing::random_obstacle(rng, Eigen::Vector3d(0, 0, 0.7), 1.5)));
  }
  m.add_obstacle(Halfspace(Eigen::Vector3d::UnitZ(), -0.01));
  std::vector<Eigen::VectorXd> configurations;
  std::vector<Shape> moved;
  for (int i = 0; i < 50; ++i) {
    configurations.push_back(testing::random_q(m.model(), rng));
    moved.push_back(testing::random_obstacle(rng, Eigen::Vector3d(0, 0, 0.7), 1.5));
  }
  // Buffers sized once, as a control loop would at setup.
  std::vector<MonitorPair> per_link;
  std::vector<MonitorPair> near;
  near.reserve(4096);
  DistanceMatrices matrices;
  m.closest_per_link(per_link);
  m.distance_matrices(matrices);

  const int base_link = m.model().link_index("base_link");  // link 0, base_footprint, has no geometry
  double sink = 0.0;
  testing::g_allocations = 0;
  testing::g_counting = true;
  for (std::size_t i = 0; i < configurations.size(); ++i) {
    sink += static_cast<double>(m.update(configurations[i], BasePose{0.01 * i, 0.0, 0.1}));
    m.move_obstacle(handles[i], moved[i]);
    sink += m.closest().distance();
    for (const MonitorPair& p : m.closest_by_class()) sink += p.found();
    sink += m.closest(PairClass::kArmObstacle).distance();
    m.closest_per_link(per_link);
    m.pairs_within(0.1, near);
    m.distance_matrices(matrices);
    sink += static_cast<double>(near.size()) + matrices.link_obstacle(base_link, 0);
  }
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_FALSE(near.empty());  // the range query did fill the buffer (the base is 1 cm from the floor)
}

// A tracker's stream: every frame replaces all obstacles (set_obstacles, or
// clear_obstacles and add_obstacle), 10^6 frames of 100. Ids are reused with
// a new generation, memory stays flat (nothing allocates after the first
// frames) and the answers are the oracle's for the frame's shapes.
TEST(MonitorAllocation, ObstacleStreamKeepsMemoryFlat) {
  const double scale = std::getenv("CLEARANCE_TEST_SCALE") ? std::atof(std::getenv("CLEARANCE_TEST_SCALE")) : 1.0;
  const int frames = std::max(1000, static_cast<int>(1e6 * scale));
  constexpr int kPerFrame = 100;
  Monitor m(load_urdf(std::string(CLEARANCE_PROJECT_DIR) + "/robots/mobile_manipulator.urdf"));
  const std::vector<int> arm_of_link = testing::arms_by_prefix(m.model(), testing::mobile_manipulator_arm_prefixes());
  std::mt19937_64 rng(8);
  std::vector<std::vector<Shape>> scenes(8);
  for (auto& scene : scenes) {
    for (int i = 0; i < kPerFrame; ++i) scene.push_back(testing::random_obstacle(rng, Eigen::Vector3d(0, 0, 0.7), 1.5));
  }
  m.reserve_obstacles(kPerFrame);
  std::vector<ObstacleHandle> handles;
  handles.reserve(kPerFrame);
  const ObstacleHandle first = m.add_obstacle(scenes[0][0]);
  m.clear_obstacles();
  double sink = 0.0;
  long allocations_after_warm_up = 0;
  for (int frame = 0; frame < frames; ++frame) {
    if (frame == 4) {
      testing::g_allocations = 0;
      testing::g_counting = true;
    }
    const std::vector<Shape>& scene = scenes[static_cast<std::size_t>(frame) % scenes.size()];
    if (frame % 2 == 0) {
      m.set_obstacles(scene, handles);
    } else {
      m.clear_obstacles();
      for (int i = 0; i < kPerFrame; ++i) handles[static_cast<std::size_t>(i)] = m.add_obstacle(scene[static_cast<std::size_t>(i)]);
    }
    sink += m.closest(PairClass::kArmObstacle).distance();
    if (frame % 100003 == 0 || frame == frames - 1) {
      testing::g_counting = false;
      allocations_after_warm_up += frame >= 4 ? testing::g_allocations.load() : 0;
      ASSERT_EQ(m.num_obstacles(), kPerFrame);
      for (const ObstacleHandle h : handles) {
        ASSERT_TRUE(m.contains(h));
        ASSERT_LT(h.id, kPerFrame);  // ids reused: the table never grows
      }
      const auto want = testing::oracle_minimums(m.model(), arm_of_link, m.model().home_configuration(),
                                                 Eigen::Isometry3d::Identity(), scene);
      const auto got = m.closest_by_class();
      for (int c = 0; c < kNumPairClasses; ++c) {
        EXPECT_NEAR(got[static_cast<std::size_t>(c)].distance(), want[static_cast<std::size_t>(c)], 1e-10)
            << "frame " << frame << " class " << c;
      }
      testing::g_allocations = 0;
      testing::g_counting = frame >= 4;
    }
  }
  testing::g_counting = false;
  EXPECT_EQ(allocations_after_warm_up, 0);
  EXPECT_TRUE(std::isfinite(sink));
  // The first obstacle's handle is stale: its id was reused with a later generation.
  EXPECT_FALSE(m.contains(first));
  EXPECT_THROW(m.move_obstacle(first, scenes[0][0]), std::invalid_argument);
}

// A removed obstacle's id goes to the next one added, with the next
// generation; the old handle names nothing.
TEST(MonitorHandles, ReusedIdsGetANewGeneration) {
  Monitor m(load_urdf(std::string(CLEARANCE_PROJECT_DIR) + "/robots/mobile_manipulator.urdf"));
  const ObstacleHandle a = m.add_obstacle(Sphere(Eigen::Vector3d(3, 0, 1), 0.1));
  const ObstacleHandle b = m.add_obstacle(Sphere(Eigen::Vector3d(-3, 0, 1), 0.1));
  m.remove_obstacle(a);
  const ObstacleHandle c = m.add_obstacle(Sphere(Eigen::Vector3d(0, 3, 1), 0.2));
  EXPECT_EQ(c.id, a.id);
  EXPECT_EQ(c.generation, a.generation + 1);
  EXPECT_NE(c, a);
  EXPECT_FALSE(m.contains(a));
  EXPECT_TRUE(m.contains(b));
  EXPECT_TRUE(m.contains(c));
  EXPECT_THROW(m.obstacle(a), std::invalid_argument);
  EXPECT_THROW(m.remove_obstacle(a), std::invalid_argument);
  EXPECT_EQ(std::get<Sphere>(m.obstacle(c)).radius, 0.2);
  // set_obstacles refuses a bad shape, naming its index, and changes nothing.
  std::vector<ObstacleHandle> handles;
  Sphere negative(Eigen::Vector3d(0, 0, 5), 0.1);
  negative.radius = -1.0;  // past the constructor, as a corrupted message would be
  const std::vector<Shape> bad = {Sphere(Eigen::Vector3d(0, 0, 5), 0.1), negative};
  try {
    m.set_obstacles(bad, handles);
    ADD_FAILURE() << "set_obstacles accepted a negative radius";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("shape 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(m.num_obstacles(), 2);
  EXPECT_TRUE(m.contains(b) && m.contains(c));
}

}  // namespace
}  // namespace clearance
