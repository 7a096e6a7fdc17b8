// The monitor's real-time path allocates nothing after setup: update and
// every query, counted by a replaced global operator new.

#include <gtest/gtest.h>

#include <random>

#include "clearance/monitor/monitor.h"
#include "clearance/robot/urdf_loader.h"
#include "support/allocation_counter.h"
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

}  // namespace
}  // namespace clearance
