// Timing of the collision monitor against the same scene mirrored in FCL
// (fcl_monitor.h), both in one run on the same inputs.
//
// Cases:
//   Seed/<operation>/<engine>: the operations of the system we grow from,
//     for one Gen3 arm (robots/gen3.urdf) and one sphere:
//       initialise            load the URDF and build the monitor (fcl: and
//                             its FCL mirror);
//       add_obstacle          add one sphere (fcl: create the object and
//                             register it with a DynamicAABBTreeCollisionManager);
//       update_pose           place the arm at new joint values (fcl: our
//                             forward kinematics, then the mirror's sync);
//       distance_to_obstacles the closest arm-obstacle pair;
//       distance_to_own_links the closest self and arm-base pairs;
//       loop                  update_pose and the minimum of every pair class.
//   MonitorLoop/<engine>/<obstacles>: the loop for robots/mobile_manipulator.urdf (with its SRDF)
//     (two arms on a box base) among 1 to 10,000 obstacles.
//   MovingObstacles/<engine>/<obstacles>: the same loop while every obstacle
//     moves (tracked objects): each cycle first moves all obstacles along
//     circles of kOrbitRadius, kOrbitFrames steps a lap (about 2 mm a step;
//     fcl: setTransform + computeAABB each, then the manager's update()).
// engine = clearance | fcl. Joint values cycle through kConfigurations
// configurations drawn within the joint limits before timing; obstacles are
// spheres, capsules and boxes (2–40 cm) in a 10 x 10 x 2 m room around the
// base, none within kKeepOut of its centre, the same for both engines.

#include <benchmark/benchmark.h>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "clearance/adapters/fcl_monitor.h"
#include "clearance/monitor/monitor.h"
#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"

namespace {

using clearance::BasePose;
using clearance::Monitor;
using clearance::PairClass;
using clearance::Shape;
using clearance::fcl_adapter::FclMonitor;

constexpr int kConfigurations = 64;
constexpr std::uint64_t kSeed = 20261212;
/// Horizontal radius (m) around the base centre kept free of obstacles, so
/// that the robot starts clear of them, as a planner would ask.
constexpr double kKeepOut = 1.3;
/// Obstacle additions timed before the monitor is emptied again.
constexpr int kAddBatch = 256;

std::string robot_path(const char* file) { return std::string(CLEARANCE_SOURCE_DIR) + "/robots/" + file; }

std::vector<Eigen::VectorXd> configurations(const clearance::RobotModel& model) {
  std::mt19937_64 rng(kSeed);
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < kConfigurations; ++i) {
    Eigen::VectorXd q(model.num_positions());
    for (int k = 0; k < q.size(); ++k) {
      const auto& lim = model.joints()[static_cast<std::size_t>(model.joint_of_position(k))].limits;
      const double lo = std::isfinite(lim.lower) ? lim.lower : -M_PI;
      const double hi = std::isfinite(lim.upper) ? lim.upper : M_PI;
      q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    out.push_back(q);
  }
  return out;
}

Shape room_obstacle(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> xy(-5.0, 5.0);
  std::uniform_real_distribution<double> z(0.0, 2.0);
  std::uniform_real_distribution<double> half(0.01, 0.2);
  Eigen::Vector3d p;
  do {
    p = Eigen::Vector3d(xy(rng), xy(rng), z(rng));
  } while (p.head<2>().norm() < kKeepOut);
  const Eigen::Quaterniond rotation = Eigen::Quaterniond::UnitRandom();
  switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
    case 0:
      return clearance::Sphere(p, half(rng));
    case 1: {
      const Eigen::Vector3d axis = rotation * Eigen::Vector3d(half(rng), 0, 0);
      return clearance::Capsule(p - axis, p + axis, half(rng));
    }
    default: {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = rotation.toRotationMatrix();
      X.translation() = p;
      return clearance::Box(X, Eigen::Vector3d(half(rng), half(rng), half(rng)));
    }
  }
}

// --- The seed's table: one Gen3 arm, one sphere.

const clearance::Sphere kSeedSphere(Eigen::Vector3d(0.5, 0.2, 0.6), 0.1);

struct SeedScene {
  Monitor monitor{clearance::load_urdf(robot_path("gen3.urdf"))};
  std::vector<Eigen::VectorXd> q = configurations(monitor.model());
  std::unique_ptr<FclMonitor> fcl;
  SeedScene() {
    monitor.add_obstacle(kSeedSphere);
    fcl = std::make_unique<FclMonitor>(monitor);
  }
};

SeedScene& seed_scene() {
  static SeedScene scene;
  return scene;
}

void update(SeedScene& s, std::size_t i, bool fcl) {
  s.monitor.update(s.q[i % s.q.size()], BasePose{});
  if (fcl) s.fcl->sync(s.monitor);
}

void BM_SeedInitialise(benchmark::State& state, bool fcl) {
  const std::string path = robot_path("gen3.urdf");
  for (auto _ : state) {
    Monitor monitor(clearance::load_urdf(path));
    monitor.add_obstacle(kSeedSphere);
    if (fcl) {
      FclMonitor fcl(monitor);
      benchmark::DoNotOptimize(fcl);
    }
    benchmark::DoNotOptimize(monitor);
  }
}

void BM_SeedAddObstacle(benchmark::State& state, bool fcl) {
  Monitor monitor(clearance::load_urdf(robot_path("gen3.urdf")));
  monitor.reserve_obstacles(kAddBatch);
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  objects.reserve(kAddBatch);
  const auto sphere_geometry = std::make_shared<fcl::Sphered>(kSeedSphere.radius);
  int added = 0;
  for (auto _ : state) {
    if (added == kAddBatch) {
      state.PauseTiming();
      monitor.clear_obstacles();
      manager.clear();
      objects.clear();
      added = 0;
      state.ResumeTiming();
    }
    const Eigen::Vector3d p = kSeedSphere.p_WC + Eigen::Vector3d(0.01 * added, 0, 0);
    if (fcl) {
      objects.push_back(
          std::make_unique<fcl::CollisionObjectd>(sphere_geometry, fcl::Transform3d(Eigen::Translation3d(p))));
      objects.back()->computeAABB();
      manager.registerObject(objects.back().get());
    } else {
      benchmark::DoNotOptimize(monitor.add_obstacle(clearance::Sphere(p, kSeedSphere.radius)));
    }
    ++added;
  }
}

void BM_SeedUpdatePose(benchmark::State& state, bool fcl) {
  SeedScene& s = seed_scene();
  std::size_t i = 0;
  for (auto _ : state) update(s, i++, fcl);
}

void BM_SeedDistanceToObstacles(benchmark::State& state, bool fcl) {
  SeedScene& s = seed_scene();
  update(s, 0, true);
  for (auto _ : state) {
    const double d = fcl ? s.fcl->closest(PairClass::kArmObstacle).distance()
                         : s.monitor.closest(PairClass::kArmObstacle).distance();
    benchmark::DoNotOptimize(std::as_const(d));
  }
}

void BM_SeedDistanceToOwnLinks(benchmark::State& state, bool fcl) {
  SeedScene& s = seed_scene();
  update(s, 0, true);
  for (auto _ : state) {
    double d = 0.0;
    if (fcl) {
      d = std::min(s.fcl->closest(PairClass::kSelf).distance(), s.fcl->closest(PairClass::kArmBase).distance());
    } else {
      d = std::min(s.monitor.closest(PairClass::kSelf).distance(), s.monitor.closest(PairClass::kArmBase).distance());
    }
    benchmark::DoNotOptimize(std::as_const(d));
  }
}

template <typename Scene>
void run_loop(benchmark::State& state, Scene& s, bool fcl) {
  std::size_t i = 0;
  double closest = 0.0;
  for (auto _ : state) {
    const std::size_t k = i++ % s.q.size();
    s.monitor.update(s.q[k], s.base[k]);
    clearance::ClassMinimums m;
    if (fcl) {
      s.fcl->sync(s.monitor);
      m = s.fcl->closest_by_class();
    } else {
      m = s.monitor.closest_by_class();
    }
    closest = m[0].distance();
    benchmark::DoNotOptimize(m);
  }
  benchmark::DoNotOptimize(std::as_const(closest));
  state.counters["obstacles"] = s.monitor.num_obstacles();
  state.counters["robot_pairs"] = s.monitor.num_robot_pairs();
}

struct LoopScene {
  Monitor monitor;
  std::vector<Eigen::VectorXd> q;
  std::vector<BasePose> base;
  std::unique_ptr<FclMonitor> fcl;
};

void BM_SeedLoop(benchmark::State& state, bool fcl) {
  SeedScene& s = seed_scene();
  LoopScene view{Monitor(s.monitor.model()), s.q, std::vector<BasePose>(s.q.size()), nullptr};
  view.monitor.add_obstacle(kSeedSphere);
  view.fcl = std::make_unique<FclMonitor>(view.monitor);
  run_loop(state, view, fcl);
}

// --- The mobile manipulator among many obstacles.

LoopScene& loop_scene(int obstacles) {
  static std::map<int, std::unique_ptr<LoopScene>> scenes;
  auto& slot = scenes[obstacles];
  if (!slot) {
    slot = std::make_unique<LoopScene>(
        LoopScene{Monitor(clearance::apply_srdf(clearance::load_urdf(robot_path("mobile_manipulator.urdf")),
                                                robot_path("mobile_manipulator.srdf"))),
                  {},
                  {},
                  nullptr});
    std::mt19937_64 rng(kSeed + static_cast<std::uint64_t>(obstacles));
    slot->monitor.reserve_obstacles(obstacles);
    for (int i = 0; i < obstacles; ++i) slot->monitor.add_obstacle(room_obstacle(rng));
    slot->q = configurations(slot->monitor.model());
    std::uniform_real_distribution<double> offset(-0.3, 0.3);
    for (std::size_t k = 0; k < slot->q.size(); ++k) {
      slot->base.push_back(BasePose{offset(rng), offset(rng), 3.0 * offset(rng)});
    }
    slot->fcl = std::make_unique<FclMonitor>(slot->monitor);
  }
  return *slot;
}

void BM_MonitorLoop(benchmark::State& state, bool fcl, int obstacles) { run_loop(state, loop_scene(obstacles), fcl); }

// --- Moving obstacles.

constexpr int kOrbitFrames = 64;
constexpr double kOrbitRadius = 0.02;

struct MovingScene {
  LoopScene loop;
  std::vector<std::vector<Shape>> frames;  // frames[k][i]: obstacle i at step k
};

MovingScene& moving_scene(int obstacles) {
  static std::map<int, std::unique_ptr<MovingScene>> scenes;
  auto& slot = scenes[obstacles];
  if (!slot) {
    const LoopScene& still = loop_scene(obstacles);
    slot = std::make_unique<MovingScene>(MovingScene{LoopScene{still.monitor, still.q, still.base, nullptr}, {}});
    std::mt19937_64 rng(kSeed);
    std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
    const std::vector<clearance::ObstacleHandle>& handles = slot->loop.monitor.obstacle_handles();
    std::vector<double> phases(handles.size());
    for (double& p : phases) p = phase(rng);
    slot->frames.resize(kOrbitFrames);
    for (int k = 0; k < kOrbitFrames; ++k) {
      for (std::size_t i = 0; i < handles.size(); ++i) {
        const double a = phases[i] + 2.0 * M_PI * k / kOrbitFrames;
        const Eigen::Isometry3d X(Eigen::Translation3d(kOrbitRadius * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)));
        slot->frames[static_cast<std::size_t>(k)].push_back(
            clearance::transformed(X, still.monitor.obstacle(handles[i])));
      }
    }
    slot->loop.fcl = std::make_unique<FclMonitor>(slot->loop.monitor);
  }
  return *slot;
}

void BM_MovingObstacles(benchmark::State& state, bool fcl, int obstacles) {
  MovingScene& s = moving_scene(obstacles);
  Monitor& monitor = s.loop.monitor;
  const std::vector<clearance::ObstacleHandle>& handles = monitor.obstacle_handles();
  std::size_t i = 0;
  double closest = 0.0;
  for (auto _ : state) {
    const std::size_t k = i++;
    const std::vector<Shape>& frame = s.frames[k % s.frames.size()];
    for (std::size_t o = 0; o < handles.size(); ++o) monitor.move_obstacle(handles[o], frame[o]);
    monitor.update(s.loop.q[k % s.loop.q.size()], s.loop.base[k % s.loop.base.size()]);
    clearance::ClassMinimums m;
    if (fcl) {
      s.loop.fcl->move_obstacles(monitor);
      s.loop.fcl->sync(monitor);
      m = s.loop.fcl->closest_by_class();
    } else {
      m = monitor.closest_by_class();
    }
    closest = m[0].distance();
    benchmark::DoNotOptimize(m);
  }
  benchmark::DoNotOptimize(std::as_const(closest));
  state.counters["obstacles"] = monitor.num_obstacles();
}

void register_all() {
  for (const bool fcl : {false, true}) {
    const std::string engine = fcl ? "fcl" : "clearance";
    auto add = [&](const char* operation, void (*fn)(benchmark::State&, bool)) {
      benchmark::RegisterBenchmark(("Seed/" + std::string(operation) + "/" + engine).c_str(),
                                   [fn, fcl](benchmark::State& state) { fn(state, fcl); });
    };
    add("initialise", BM_SeedInitialise);
    add("add_obstacle", BM_SeedAddObstacle);
    add("update_pose", BM_SeedUpdatePose);
    add("distance_to_obstacles", BM_SeedDistanceToObstacles);
    add("distance_to_own_links", BM_SeedDistanceToOwnLinks);
    add("loop", BM_SeedLoop);
  }
  // Engines interleaved, so that a change in machine load hits both.
  for (const int obstacles : {1, 10, 100, 1000, 10000}) {
    for (const bool fcl : {false, true}) {
      const std::string name =
          "MonitorLoop/" + std::string(fcl ? "fcl" : "clearance") + "/" + std::to_string(obstacles);
      benchmark::RegisterBenchmark(
          name.c_str(), [fcl, obstacles](benchmark::State& state) { BM_MonitorLoop(state, fcl, obstacles); });
    }
  }
  for (const int obstacles : {100, 1000}) {
    for (const bool fcl : {false, true}) {
      const std::string name =
          "MovingObstacles/" + std::string(fcl ? "fcl" : "clearance") + "/" + std::to_string(obstacles);
      benchmark::RegisterBenchmark(
          name.c_str(), [fcl, obstacles](benchmark::State& state) { BM_MovingObstacles(state, fcl, obstacles); });
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_all();
  benchmark::AddCustomContext("clearance_build_type", CLEARANCE_BUILD_TYPE);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
