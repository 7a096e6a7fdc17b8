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
//   MonitorGradient/clearance/100: MonitorLoop/clearance/100 plus the
//     gradient (monitor/gradient.h: d/dq and d/d(base x, y, yaw)) of every
//     class minimum; its overhead is read against MonitorLoop/clearance/100.
//   MovingObstacles/<engine>/<obstacles>: the same loop while every obstacle
//     moves (tracked objects): each cycle first moves all obstacles along
//     circles of kOrbitRadius, kOrbitFrames steps a lap (about 2 mm a step;
//     fcl: setTransform + computeAABB each, then the manager's update()).
//   LargeRobotLoop/<engine>/<obstacles>: the loop for a generated robot of
//     kLargeRobotLinks links (large_robot_urdf: a base, a torso lift and two
//     long arms of kLargeArmLinks capsule links each; several thousand
//     checked pairs) among 100 or 1,000 obstacles.
//   MonitorLatency/<loop>/100: the loop's latency distribution over
//     kLatencyIterations cycles of the MovingObstacles scene with 100
//     obstacles, each cycle timed alone (steady_clock), counters p50_ns,
//     p99_ns, p999_ns, max_ns; loop = clearance (the monitor) or null (a
//     pure-arithmetic loop calibrated to the monitor loop's median, to show
//     the machine's own jitter). Counters minor_faults, major_faults,
//     voluntary_switches and involuntary_switches (getrusage over the timed
//     cycles) say where a tail comes from. --latency_histogram=PATH writes
//     both histograms (log-spaced bins) as JSON for `clearance bench --latency`.
// engine = clearance | fcl. Joint values cycle through kConfigurations
// configurations drawn within the joint limits before timing; obstacles are
// spheres, capsules and boxes (2–40 cm) in a 10 x 10 x 2 m room around the
// base, none within kKeepOut of its centre, the same for both engines.

#include <benchmark/benchmark.h>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "clearance/adapters/fcl_monitor.h"
#include "clearance/monitor/gradient.h"
#include "clearance/monitor/monitor.h"
#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"
#include "clearance/validation/large_robot.h"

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

// MonitorLoop/clearance/<obstacles> with, after the class minima, the
// gradient (monitor/gradient.h) of every class minimum found: d/dq and
// d/dbase, the Jacobians on the stack.
void BM_MonitorGradient(benchmark::State& state, int obstacles) {
  LoopScene& s = loop_scene(obstacles);
  Eigen::VectorXd d_dq(s.monitor.model().num_positions());
  Eigen::Vector3d d_dbase;
  std::size_t i = 0;
  int gradients = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % s.q.size();
    s.monitor.update(s.q[k], s.base[k]);
    const clearance::ClassMinimums m = s.monitor.closest_by_class();
    for (const clearance::MonitorPair& pair : m) {
      gradients += clearance::distance_gradient(s.monitor, pair, d_dq, &d_dbase);
      benchmark::DoNotOptimize(d_dq.data());
      benchmark::DoNotOptimize(d_dbase.data());
    }
    benchmark::DoNotOptimize(m);
  }
  benchmark::DoNotOptimize(std::as_const(gradients));
  state.counters["obstacles"] = s.monitor.num_obstacles();
  state.counters["gradients_per_loop"] =
      static_cast<double>(gradients) / static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
}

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

// --- A large generated robot: two long arms on a torso.

constexpr int kLargeArmLinks = 49;
constexpr int kLargeRobotLinks = 2 + 2 * kLargeArmLinks;  // base, torso, two arms
/// Arm link length (m); each link's capsule (radius kLargeArmRadius) spans
/// the middle kLargeArmCore of it, so straight neighbours are 6 mm apart.
constexpr double kLargeArmLink = 0.05;
constexpr double kLargeArmCore = 0.02;
constexpr double kLargeArmRadius = 0.012;
/// Joint range (rad): the arms bend into gentle curves, not knots.
constexpr double kLargeArmJointLimit = 0.3;

/// URDF of the large robot (validation/large_robot.h) with the constants above.
std::string large_robot_urdf() {
  clearance::validation::LargeRobotOptions options;
  options.arm_links = kLargeArmLinks;
  options.link_length = kLargeArmLink;
  options.core = kLargeArmCore;
  options.radius = kLargeArmRadius;
  options.joint_limit = kLargeArmJointLimit;
  return clearance::validation::large_robot_urdf(options);
}

/// The large robot's model, loaded from a temporary copy of its URDF.
clearance::RobotModel large_robot_model() {
  char path[] = "/tmp/clearance-large-robot-XXXXXX.urdf";
  const int fd = mkstemps(path, 5);
  if (fd < 0) throw std::runtime_error("monitor_bench: cannot create a temporary URDF file");
  close(fd);
  {
    std::ofstream out(path);
    out << large_robot_urdf();
    if (!out) throw std::runtime_error(std::string("monitor_bench: cannot write ") + path);
  }
  try {
    clearance::RobotModel model = clearance::load_urdf(path);
    std::remove(path);
    return model;
  } catch (...) {
    std::remove(path);
    throw;
  }
}

LoopScene& large_robot_scene(int obstacles) {
  static std::map<int, std::unique_ptr<LoopScene>> scenes;
  auto& slot = scenes[obstacles];
  if (!slot) {
    slot = std::make_unique<LoopScene>(LoopScene{Monitor(large_robot_model()), {}, {}, nullptr});
    std::mt19937_64 rng(kSeed + 7 * static_cast<std::uint64_t>(obstacles));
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

void BM_LargeRobotLoop(benchmark::State& state, bool fcl, int obstacles) {
  LoopScene* scene = nullptr;
  try {
    scene = &large_robot_scene(obstacles);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  run_loop(state, *scene, fcl);
  state.counters["links"] = scene->monitor.model().num_links();
}

// --- The loop's worst case.

constexpr std::int64_t kLatencyIterations = 1'000'000;
constexpr int kLatencyObstacles = 100;
/// Histogram bins: kBinsPerDecade log-spaced bins from kHistogramLow_ns up
/// to kHistogramHigh_ns; the first and last bins also hold what lies beyond.
constexpr double kHistogramLow_ns = 100.0;
constexpr double kHistogramHigh_ns = 1e8;
constexpr int kBinsPerDecade = 20;
constexpr int kHistogramBins = 6 * kBinsPerDecade;
/// Cycles timed to calibrate the null loop against the monitor's median
/// when MonitorLatency/clearance did not run first.
constexpr int kCalibrationCycles = 20000;

using LatencyClock = std::chrono::steady_clock;

struct LatencyHistogram {
  std::vector<std::uint64_t> counts = std::vector<std::uint64_t>(kHistogramBins, 0);
  double p50_ns = 0.0, p99_ns = 0.0, p999_ns = 0.0, max_ns = 0.0;
};
/// Filled by the MonitorLatency rows (counts summed over repetitions, the
/// percentiles of the last one), written by main.
std::map<std::string, LatencyHistogram>& latency_histograms() {
  static std::map<std::string, LatencyHistogram> histograms;
  return histograms;
}
/// The clearance loop's median cycle (ns) in this process, once measured.
double g_clearance_median_ns = 0.0;

int histogram_bin(double ns) {
  if (!(ns > kHistogramLow_ns)) return 0;
  const int bin = static_cast<int>(std::floor(std::log10(ns / kHistogramLow_ns) * kBinsPerDecade));
  return std::min(bin, kHistogramBins - 1);
}

/// Percentile p (0..1) of sorted samples: the sample at rank ceil(p n).
double percentile(const std::vector<std::int64_t>& sorted, double p) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(p * n)));
  return static_cast<double>(sorted[std::min(rank, sorted.size()) - 1]);
}

/// One cycle of the monitor loop over the moving scene: move every obstacle,
/// update, query every class.
double monitor_cycle(MovingScene& s, std::size_t k) {
  Monitor& monitor = s.loop.monitor;
  const std::vector<clearance::ObstacleHandle>& handles = monitor.obstacle_handles();
  const std::vector<Shape>& frame = s.frames[k % s.frames.size()];
  for (std::size_t o = 0; o < handles.size(); ++o) monitor.move_obstacle(handles[o], frame[o]);
  monitor.update(s.loop.q[k % s.loop.q.size()], s.loop.base[k % s.loop.base.size()]);
  return monitor.closest_by_class()[0].distance();
}

/// The null loop: a chain of `steps` dependent multiply-adds. Its input and
/// output pass through volatile variables, so the compiler can move the
/// arithmetic (which touches no memory) neither before nor after the clock
/// reads around it.
double null_cycle(std::int64_t steps, double x) {
  volatile double in = x;
  double y = in;
  for (std::int64_t i = 0; i < steps; ++i) y = y * 0.999999999 + 1e-9;
  volatile double out = y;
  return out;
}

template <class Cycle>
double median_cycle_ns(int cycles, Cycle&& cycle) {
  std::vector<std::int64_t> t(static_cast<std::size_t>(cycles));
  for (int i = 0; i < cycles; ++i) {
    const auto t0 = LatencyClock::now();
    cycle(static_cast<std::size_t>(i));
    t[static_cast<std::size_t>(i)] =
        std::chrono::duration_cast<std::chrono::nanoseconds>(LatencyClock::now() - t0).count();
  }
  std::sort(t.begin(), t.end());
  return percentile(t, 0.5);
}

/// Null-loop steps whose median cycle is `target_ns`: two rounds of scaling.
std::int64_t calibrate_null_steps(double target_ns) {
  std::int64_t steps = 1000;
  double sink = 1.0;
  for (int round = 0; round < 3; ++round) {
    const double ns = median_cycle_ns(2000, [&](std::size_t) { sink = null_cycle(steps, sink); });
    if (!(ns > 0.0)) throw std::runtime_error("monitor_bench: the null loop's calibration measured no time");
    const double scaled = std::min(1e9, static_cast<double>(steps) * target_ns / ns);
    steps = std::max<std::int64_t>(1, std::llround(scaled));
  }
  benchmark::DoNotOptimize(std::as_const(sink));
  return steps;
}

struct Usage {
  long minor_faults, major_faults, voluntary, involuntary;
};
Usage usage_now() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return {u.ru_minflt, u.ru_majflt, u.ru_nvcsw, u.ru_nivcsw};
}

void BM_MonitorLatency(benchmark::State& state, bool null_loop, const std::string& name) {
  MovingScene& s = moving_scene(kLatencyObstacles);
  std::int64_t steps = 0;
  if (null_loop) {
    if (!(g_clearance_median_ns > 0.0)) {
      g_clearance_median_ns = median_cycle_ns(kCalibrationCycles, [&](std::size_t k) { monitor_cycle(s, k); });
    }
    try {
      steps = calibrate_null_steps(g_clearance_median_ns);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  // One benchmark iteration runs kLatencyIterations cycles (Google
  // Benchmark stops after it: it takes longer than any usual min time), so
  // the row keeps its plain name. The samples are written (their pages
  // faulted in) before the timed cycles.
  std::vector<std::int64_t> samples;
  double sink = 1.0;
  std::size_t k = 0;
  Usage timed{0, 0, 0, 0};  // getrusage counts over the timed cycles
  for (auto _ : state) {
    state.PauseTiming();
    samples.resize(k + static_cast<std::size_t>(kLatencyIterations), 0);
    const Usage before = usage_now();
    state.ResumeTiming();
    for (std::int64_t i = 0; i < kLatencyIterations; ++i) {
      const auto t0 = LatencyClock::now();
      sink = null_loop ? null_cycle(steps, sink) : sink + monitor_cycle(s, k);
      const auto t1 = LatencyClock::now();
      samples[k++] = std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
    }
    state.PauseTiming();
    const Usage after = usage_now();
    timed.minor_faults += after.minor_faults - before.minor_faults;
    timed.major_faults += after.major_faults - before.major_faults;
    timed.voluntary += after.voluntary - before.voluntary;
    timed.involuntary += after.involuntary - before.involuntary;
    state.ResumeTiming();
  }
  benchmark::DoNotOptimize(std::as_const(sink));
  samples.resize(k);
  std::sort(samples.begin(), samples.end());
  LatencyHistogram& h = latency_histograms()[name];
  for (const std::int64_t t : samples) ++h.counts[static_cast<std::size_t>(histogram_bin(static_cast<double>(t)))];
  h.p50_ns = percentile(samples, 0.5);
  h.p99_ns = percentile(samples, 0.99);
  h.p999_ns = percentile(samples, 0.999);
  h.max_ns = static_cast<double>(samples.back());
  if (!null_loop) g_clearance_median_ns = h.p50_ns;
  state.counters["p50_ns"] = h.p50_ns;
  state.counters["p99_ns"] = h.p99_ns;
  state.counters["p999_ns"] = h.p999_ns;
  state.counters["max_ns"] = h.max_ns;
  state.counters["minor_faults"] = static_cast<double>(timed.minor_faults);
  state.counters["major_faults"] = static_cast<double>(timed.major_faults);
  state.counters["voluntary_switches"] = static_cast<double>(timed.voluntary);
  state.counters["involuntary_switches"] = static_cast<double>(timed.involuntary);
  state.counters["cycles"] = static_cast<double>(samples.size());
  if (null_loop) state.counters["null_steps"] = static_cast<double>(steps);
}

/// Writes the MonitorLatency histograms as JSON: {"bins_per_decade",
/// "low_ns", "rows": {name: {"counts": [...], "p50_ns", ...}}}; bin i holds
/// cycles in [low·10^(i/b), low·10^((i+1)/b)) ns.
void write_latency_histograms(const std::string& path) {
  std::ofstream out(path);
  out << "{\n  \"bins_per_decade\": " << kBinsPerDecade << ",\n  \"low_ns\": " << kHistogramLow_ns
      << ",\n  \"rows\": {";
  bool first = true;
  for (const auto& [name, h] : latency_histograms()) {
    out << (first ? "\n" : ",\n") << "    \"" << name << "\": {\"p50_ns\": " << h.p50_ns << ", \"p99_ns\": " << h.p99_ns
        << ", \"p999_ns\": " << h.p999_ns << ", \"max_ns\": " << h.max_ns << ", \"counts\": [";
    for (std::size_t i = 0; i < h.counts.size(); ++i) out << (i ? ", " : "") << h.counts[i];
    out << "]}";
    first = false;
  }
  out << "\n  }\n}\n";
  if (!out) throw std::runtime_error("monitor_bench: cannot write " + path);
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
  benchmark::RegisterBenchmark("MonitorGradient/clearance/100",
                               [](benchmark::State& state) { BM_MonitorGradient(state, 100); });
  for (const int obstacles : {100, 1000}) {
    for (const bool fcl : {false, true}) {
      const std::string name =
          "MovingObstacles/" + std::string(fcl ? "fcl" : "clearance") + "/" + std::to_string(obstacles);
      benchmark::RegisterBenchmark(
          name.c_str(), [fcl, obstacles](benchmark::State& state) { BM_MovingObstacles(state, fcl, obstacles); });
    }
  }
  for (const int obstacles : {100, 1000}) {
    for (const bool fcl : {false, true}) {
      const std::string name =
          "LargeRobotLoop/" + std::string(fcl ? "fcl" : "clearance") + "/" + std::to_string(obstacles);
      benchmark::RegisterBenchmark(
          name.c_str(), [fcl, obstacles](benchmark::State& state) { BM_LargeRobotLoop(state, fcl, obstacles); });
    }
  }
  // The monitor first: the null loop is calibrated to its median.
  for (const bool null_loop : {false, true}) {
    const std::string name =
        "MonitorLatency/" + std::string(null_loop ? "null" : "clearance") + "/" + std::to_string(kLatencyObstacles);
    benchmark::RegisterBenchmark(
        name.c_str(), [null_loop, name](benchmark::State& state) { BM_MonitorLatency(state, null_loop, name); });
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Our one flag, taken out before Google Benchmark reads the rest.
  std::string histogram_path;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const char* flag = "--latency_histogram=";
    if (std::strncmp(argv[i], flag, std::strlen(flag)) == 0) {
      histogram_path = argv[i] + std::strlen(flag);
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_all();
  benchmark::AddCustomContext("clearance_build_type", CLEARANCE_BUILD_TYPE);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!histogram_path.empty()) write_latency_histograms(histogram_path);
  return 0;
}
