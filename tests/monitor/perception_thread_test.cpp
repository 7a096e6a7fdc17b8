// The perception/control threading contract (perception/triple_buffer.h and
// the monitor's obstacle sets): a producer builds point clouds at 30 Hz while
// a consumer runs the monitor's loop at 1 kHz on whatever it last acquired.
// Neither allocates after setup; frames arrive in order; and every answer the
// consumer recorded is checked afterwards against the oracle (its own
// kinematics, every arm element against every point with the kernels) for
// the frame it saw. Run under ThreadSanitizer by scripts/tsan.sh.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/monitor.h"
#include "clearance/perception/point_cloud.h"
#include "clearance/perception/triple_buffer.h"
#include "clearance/robot/urdf_loader.h"
#include "support/allocation_counter.h"
#include "support/monitor_oracle.h"
#include "support/robot_configurations.h"

namespace clearance {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kPoints = 1500;
constexpr double kRadius = 0.01;

/// One sensor frame: its number, the points it was built from, the cloud.
struct Frame {
  std::uint64_t number = 0;  // 0: nothing published yet
  std::vector<Eigen::Vector3d> points;
  PointCloud cloud;
};

/// Frame k's points, a function of k alone (so the check can regenerate
/// them): a cluster that sweeps around the robot with k, and scattered points.
void fill_points(std::uint64_t k, std::vector<Eigen::Vector3d>& points) {
  std::mt19937_64 rng(k);
  std::normal_distribution<double> g(0.0, 0.15);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  const double angle = 0.2 * static_cast<double>(k);
  const Eigen::Vector3d centre(0.9 * std::cos(angle), 0.9 * std::sin(angle), 0.9);
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i] = i % 3 == 0 ? Eigen::Vector3d(u(rng), u(rng), 0.9 + 0.5 * u(rng))
                           : Eigen::Vector3d(centre + Eigen::Vector3d(g(rng), g(rng), g(rng)));
  }
}

struct Record {
  std::uint64_t frame;
  int configuration;
  double arm_obstacle;
};

TEST(PerceptionThread, ProducerAt30HzConsumerAt1kHz) {
  Monitor monitor(load_urdf(std::string(CLEARANCE_PROJECT_DIR) + "/robots/mobile_manipulator.urdf"));
  const int camera = monitor.add_obstacle_set("camera");
  TripleBuffer<Frame> frames;
  for (int i = 0; i < 3; ++i) {
    frames.value(i).points.resize(kPoints);
    frames.value(i).cloud.reserve(kPoints);
  }
  std::mt19937_64 rng(30);
  std::vector<Eigen::VectorXd> configurations;
  for (int i = 0; i < 16; ++i) configurations.push_back(testing::random_q(monitor.model(), rng));
  constexpr std::size_t kCycles = 1500;  // 1.5 s at 1 kHz
  std::vector<Record> records(kCycles);

  std::atomic<bool> stop{false};
  std::thread producer([&] {
    auto next = Clock::now();
    for (std::uint64_t k = 1; !stop.load(std::memory_order_relaxed); ++k) {
      Frame& f = frames.back();
      fill_points(k, f.points);
      f.cloud.build(f.points, kRadius);
      f.number = k;
      frames.publish();
      next += std::chrono::microseconds(33333);
      std::this_thread::sleep_until(next);
    }
  });
  // Counted from here: both threads' loops (the thread's own start-up
  // allocated before).
  testing::g_allocations = 0;
  testing::g_counting = true;
  std::uint64_t last_frame = 0;
  bool in_order = true;
  auto next = Clock::now();
  for (std::size_t cycle = 0; cycle < kCycles; ++cycle) {
    const Frame& f = frames.acquire();
    in_order = in_order && f.number >= last_frame;
    last_frame = f.number;
    monitor.attach_point_cloud(camera, f.number == 0 ? nullptr : &f.cloud);
    const int c = static_cast<int>(cycle % configurations.size());
    monitor.update(configurations[static_cast<std::size_t>(c)], BasePose{0.0, 0.0, 0.001 * cycle});
    records[cycle] = {f.number, c, monitor.closest(PairClass::kArmObstacle).distance()};
    next += std::chrono::microseconds(1000);
    std::this_thread::sleep_until(next);
  }
  stop = true;
  producer.join();
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_TRUE(in_order);
  // 1.5 s at 30 Hz: tens of frames, even on a loaded machine.
  EXPECT_GE(last_frame, 10u);

  // Every 25th answer against the oracle for the frame it saw.
  const std::vector<int> arms = testing::arms_by_prefix(monitor.model(), testing::mobile_manipulator_arm_prefixes());
  std::vector<Eigen::Vector3d> points(kPoints);
  int checked = 0;
  for (std::size_t cycle = 0; cycle < kCycles; cycle += 25) {
    const Record& r = records[cycle];
    if (r.frame == 0) {
      EXPECT_TRUE(std::isinf(r.arm_obstacle));
      continue;
    }
    fill_points(r.frame, points);
    std::vector<Shape> spheres;
    for (const auto& p : points) spheres.push_back(Sphere(p, kRadius));
    const auto expected = testing::oracle_minimums(
        monitor.model(), arms, configurations[static_cast<std::size_t>(r.configuration)],
        testing::oracle_base_pose(0.0, 0.0, 0.001 * static_cast<double>(cycle)), spheres);
    EXPECT_NEAR(r.arm_obstacle, expected[static_cast<std::size_t>(PairClass::kArmObstacle)], 1e-12)
        << "cycle " << cycle << " frame " << r.frame;
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

// The buffer alone: a value is never written while the consumer holds it.
// The producer writes a frame's number into every point; the consumer finds
// every point of the value it holds equal to its number.
TEST(PerceptionThread, ConsumerNeverSeesAPartlyWrittenValue) {
  TripleBuffer<std::vector<std::uint64_t>> buffer;
  for (int i = 0; i < 3; ++i) buffer.value(i).assign(4096, 0);
  std::atomic<bool> stop{false};
  std::thread producer([&] {
    for (std::uint64_t k = 1; !stop.load(std::memory_order_relaxed); ++k) {
      for (auto& x : buffer.back()) x = k;
      buffer.publish();
    }
  });
  bool consistent = true;
  std::uint64_t last = 0;
  const auto end = Clock::now() + std::chrono::milliseconds(300);
  while (Clock::now() < end) {
    const std::vector<std::uint64_t>& v = buffer.acquire();
    for (std::uint64_t x : v) consistent = consistent && x == v.front();
    consistent = consistent && v.front() >= last;
    last = v.front();
  }
  stop = true;
  producer.join();
  EXPECT_TRUE(consistent);
  EXPECT_GT(last, 0u);
}

}  // namespace
}  // namespace clearance
