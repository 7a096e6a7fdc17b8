// Timing of clearance::PointCloud: building the tree from a frame of points,
// and closest-point queries of robot-link-sized shapes against it.
//
// Scene: a room 8 m x 6 m x 3 m scanned on its surfaces (floor, ceiling, four
// walls and five pieces of furniture, each a box's faces), N points spread
// over the surfaces by area, with 5 mm of noise along each surface normal.
//
// Cases:
//   PointCloudBuild/<N>                build() of the N points into a cloud
//                                      reserved for them (the per-frame path);
//                                      counter ns_per_point.
//   PointCloudClosest/<shape>/<N>      closest(shape, +inf) for a pool of
//                                      kPoolSize shapes in the free space of
//                                      the room whose nearest point is 10-50
//                                      cm away; shape = capsule (5 cm radius,
//                                      30 cm long: a robot link), sphere (10
//                                      cm), box (10 x 10 x 30 cm), halfspace
//                                      (a tilted plane 10-50 cm outside the
//                                      room); counter ns_per_query.
//   PointCloudClosest/capsule_brute_force/<N>
//                                      the same capsules, a loop over every
//                                      point with the kernel (N <= 10^5).
//   PointCloudWithin/capsule/<N>       for_each_within(capsule, 0.3 m) on the
//                                      same pool; counter hits_per_query.
//   SelfFilter/<N>                     the per-frame self filter: set_shapes()
//                                      of a 60-shape robot (two 11-link arms,
//                                      grippers, base, torso, head) with 3 cm
//                                      padding, then mask() of N points: the
//                                      room scan of N * 7/10 points with the
//                                      robot standing in it, and N * 3/10
//                                      points on the robot's surfaces (5 mm
//                                      noise); counters ns_per_point and
//                                      near_fraction.
//   SelfFilter/set_shapes              set_shapes() alone (the grid of the
//                                      60 shapes); counters cells and
//                                      cell_size_mm.
//   SelfFilter/brute_force/<N>         the same points, each against every
//                                      shape with the kernel until one is
//                                      near (N <= 10^5).
//   DepthCamera/<width>x<height>       one scan of a 90-degree camera on the
//                                      robot's head (min range 0.2 m, 1 mm
//                                      noise) of the room (six half-spaces
//                                      and the furniture boxes) and the
//                                      robot: 71 shapes; counters
//                                      ns_per_ray and returns.
//
// Inputs are built before the timed loops; each iteration runs the whole
// pool; results pass through benchmark::DoNotOptimize.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "clearance/geometry/aabb.h"
#include "clearance/kernels/signed_distance.h"
#include "clearance/perception/depth_sensor.h"
#include "clearance/perception/point_cloud.h"
#include "clearance/perception/self_filter.h"
#include "room_scan.h"

namespace {

using clearance::Box;
using clearance::Capsule;
using clearance::Halfspace;
using clearance::PointCloud;
using clearance::PointHit;
using clearance::Shape;
using clearance::Sphere;

constexpr std::uint64_t kSeed = 20261217;
/// Query shapes timed per case.
constexpr std::size_t kPoolSize = 64;
constexpr double kInf = std::numeric_limits<double>::infinity();
using clearance::bench::kRoomCentre;
using clearance::bench::kRoomHalf;
using clearance::bench::room_scan;

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}

/// A query shape of `kind` centred at c with a random orientation.
Shape make_shape(const std::string& kind, const Eigen::Vector3d& c, std::mt19937_64& rng) {
  const Eigen::Matrix3d R = random_rotation(rng);
  if (kind == "sphere") return Sphere(c, 0.10);
  if (kind == "box") {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = R;
    X.translation() = c;
    return Box(X, Eigen::Vector3d(0.05, 0.05, 0.15));
  }
  return Capsule(c - 0.15 * R.col(0), c + 0.15 * R.col(0), 0.05);
}

/// kPoolSize shapes whose nearest point of `cloud` is 10-50 cm away.
std::vector<Shape> query_pool(const std::string& kind, const PointCloud& cloud) {
  std::mt19937_64 rng(kSeed + 1);
  std::vector<Shape> pool;
  if (kind == "halfspace") {
    // A tilted plane outside the room: its nearest point is the room's
    // extreme point along the normal.
    std::uniform_real_distribution<double> gap(0.10, 0.50);
    while (pool.size() < kPoolSize) {
      Eigen::Vector3d n = random_rotation(rng).col(2);
      // {x : n . x <= offset} with the room on its far side: the offset lies
      // below the least n . x of the room's corners.
      double least = kInf;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d s((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0, (corner & 4) ? 1.0 : -1.0);
        least = std::min(least, n.dot(kRoomCentre + s.cwiseProduct(kRoomHalf)));
      }
      pool.emplace_back(Halfspace(n, least - gap(rng)));
    }
    return pool;
  }
  std::uniform_real_distribution<double> ux(-3.7, 3.7);
  std::uniform_real_distribution<double> uy(-2.7, 2.7);
  std::uniform_real_distribution<double> uz(0.3, 2.7);
  for (int tries = 0; pool.size() < kPoolSize && tries < 100000; ++tries) {
    Shape s = make_shape(kind, Eigen::Vector3d(ux(rng), uy(rng), uz(rng)), rng);
    PointHit hit;
    if (!cloud.closest(s, kInf, &hit)) continue;
    if (hit.result.distance >= 0.10 && hit.result.distance <= 0.50) pool.push_back(s);
  }
  return pool;
}

struct Scene {
  std::vector<Eigen::Vector3d> points;
  PointCloud cloud;
};

Scene& scene(std::size_t n) {
  static std::map<std::size_t, Scene> scenes;
  auto it = scenes.find(n);
  if (it == scenes.end()) {
    it = scenes.emplace(n, Scene{room_scan(n), PointCloud()}).first;
    it->second.cloud.build(it->second.points, 0.0);
  }
  return it->second;
}

const std::vector<Shape>& pool(const std::string& kind, std::size_t n) {
  static std::map<std::pair<std::string, std::size_t>, std::vector<Shape>> pools;
  auto it = pools.find({kind, n});
  if (it == pools.end()) it = pools.emplace(std::make_pair(kind, n), query_pool(kind, scene(n).cloud)).first;
  return it->second;
}

template <class Query>
void time_pool(benchmark::State& st, const std::vector<Shape>& shapes, Query&& query) {
  if (shapes.empty()) {
    st.SkipWithError("empty query pool");
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    for (const Shape& s : shapes) query(s);
  }
  const auto t1 = std::chrono::steady_clock::now();
  const auto queries = static_cast<std::int64_t>(st.iterations() * shapes.size());
  st.SetItemsProcessed(queries);
  st.counters["ns_per_query"] = std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(queries);
  st.counters["pool"] = static_cast<double>(shapes.size());
}

void register_all() {
  const std::array<std::size_t, 4> sizes = {1000, 10000, 100000, 1000000};
  for (std::size_t n : sizes) {
    benchmark::RegisterBenchmark(("PointCloudBuild/" + std::to_string(n)).c_str(), [n](benchmark::State& st) {
      const std::vector<Eigen::Vector3d>& points = scene(n).points;
      PointCloud cloud;
      cloud.reserve(points.size());
      const auto t0 = std::chrono::steady_clock::now();
      for (auto _ : st) {
        cloud.build(points, 0.0);
        benchmark::DoNotOptimize(std::as_const(cloud).size());
      }
      const auto t1 = std::chrono::steady_clock::now();
      st.counters["ns_per_point"] = std::chrono::duration<double, std::nano>(t1 - t0).count() /
                                    static_cast<double>(st.iterations() * points.size());
    });
  }
  for (const char* kind : {"capsule", "sphere", "box", "halfspace"}) {
    for (std::size_t n : sizes) {
      const std::string name = std::string("PointCloudClosest/") + kind + "/" + std::to_string(n);
      benchmark::RegisterBenchmark(name.c_str(), [kind = std::string(kind), n](benchmark::State& st) {
        const PointCloud& cloud = scene(n).cloud;
        time_pool(st, pool(kind, n), [&](const Shape& s) {
          PointHit hit;
          const bool found = cloud.closest(s, kInf, &hit);
          benchmark::DoNotOptimize(std::as_const(found));
          benchmark::DoNotOptimize(std::as_const(hit));
        });
      });
    }
  }
  for (std::size_t n : {std::size_t{1000}, std::size_t{10000}, std::size_t{100000}}) {
    const std::string name = "PointCloudClosest/capsule_brute_force/" + std::to_string(n);
    benchmark::RegisterBenchmark(name.c_str(), [n](benchmark::State& st) {
      const std::vector<Eigen::Vector3d>& points = scene(n).points;
      time_pool(st, pool("capsule", n), [&](const Shape& s) {
        const Capsule& c = std::get<Capsule>(s);
        double best = kInf;
        std::size_t best_index = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
          Sphere p;
          p.p_WC = points[i];
          const double d = clearance::signed_distance(c, p).distance;
          if (d < best) {
            best = d;
            best_index = i;
          }
        }
        benchmark::DoNotOptimize(std::as_const(best));
        benchmark::DoNotOptimize(std::as_const(best_index));
      });
    });
  }
  for (std::size_t n : sizes) {
    const std::string name = "PointCloudWithin/capsule/" + std::to_string(n);
    benchmark::RegisterBenchmark(name.c_str(), [n](benchmark::State& st) {
      const PointCloud& cloud = scene(n).cloud;
      std::size_t hits = 0;
      time_pool(st, pool("capsule", n), [&](const Shape& s) {
        cloud.for_each_within(s, 0.3, [&](const PointHit& h) {
          ++hits;
          benchmark::DoNotOptimize(std::as_const(h));
        });
      });
      st.counters["hits_per_query"] =
          static_cast<double>(hits) / static_cast<double>(st.iterations() * pool("capsule", n).size());
    });
  }
}

/// A dual-arm mobile manipulator of 60 shapes, standing at the room's
/// centre: base box, two bumpers, two wheels, two casters, torso, shoulder
/// box, head; per arm eleven links (a capsule and a joint sphere each)
/// reaching forward and down, and a gripper of three boxes.
std::vector<Shape> robot_shapes() {
  std::vector<Shape> shapes;
  const auto box = [](const Eigen::Vector3d& c, const Eigen::Vector3d& half, double yaw = 0.0) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = c;
    return Box(X, half);
  };
  shapes.emplace_back(box({0.0, 0.0, 0.2}, {0.3, 0.25, 0.12}));
  shapes.emplace_back(box({0.32, 0.0, 0.12}, {0.02, 0.22, 0.04}));
  shapes.emplace_back(box({-0.32, 0.0, 0.12}, {0.02, 0.22, 0.04}));
  shapes.emplace_back(Capsule({0.0, 0.27, 0.1}, {0.0, 0.33, 0.1}, 0.1));
  shapes.emplace_back(Capsule({0.0, -0.27, 0.1}, {0.0, -0.33, 0.1}, 0.1));
  shapes.emplace_back(Sphere({0.25, 0.18, 0.04}, 0.04));
  shapes.emplace_back(Sphere({-0.25, -0.18, 0.04}, 0.04));
  shapes.emplace_back(Capsule({0.0, 0.0, 0.35}, {0.0, 0.0, 1.2}, 0.12));
  shapes.emplace_back(box({0.0, 0.0, 1.25}, {0.1, 0.25, 0.06}));
  shapes.emplace_back(Sphere({0.05, 0.0, 1.5}, 0.12));
  for (double side : {1.0, -1.0}) {
    Eigen::Vector3d p(0.05, side * 0.28, 1.25);
    for (int link = 0; link < 11; ++link) {
      const double a = 0.25 * link;
      const Eigen::Vector3d step(0.06 * std::cos(0.3 * a), side * 0.02 * std::sin(a), -0.035 * a);
      const Eigen::Vector3d q = p + step.normalized() * 0.09;
      shapes.emplace_back(Capsule(p, q, 0.045 - 0.002 * link));
      shapes.emplace_back(Sphere(q, 0.05 - 0.002 * link));
      p = q;
    }
    shapes.emplace_back(box(p + Eigen::Vector3d(0.05, 0.0, 0.0), {0.04, 0.04, 0.03}));
    shapes.emplace_back(box(p + Eigen::Vector3d(0.11, side * 0.025, 0.0), {0.03, 0.008, 0.02}));
    shapes.emplace_back(box(p + Eigen::Vector3d(0.11, -side * 0.025, 0.0), {0.03, 0.008, 0.02}));
  }
  return shapes;
}

/// The room of room_surfaces() as solids around free space: six half-spaces
/// (floor, ceiling, walls) and the furniture as boxes.
std::vector<Shape> room_solids() {
  std::vector<Shape> solids;
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = -side;  // outward normal of the solid beyond the wall
      solids.emplace_back(Halfspace(n, n.dot(kRoomCentre) - kRoomHalf[axis]));
    }
  }
  const std::vector<clearance::bench::SurfaceBox> boxes = clearance::bench::room_surfaces();
  for (std::size_t i = 1; i < boxes.size(); ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = boxes[i].centre;
    solids.emplace_back(Box(X, boxes[i].half));
  }
  return solids;
}

/// n points on the robot's surfaces: random points near each shape (chosen
/// in turn) moved onto its surface by the kernel's witness, with 5 mm noise.
std::vector<Eigen::Vector3d> robot_scan(const std::vector<Shape>& robot, std::size_t n) {
  std::mt19937_64 rng(kSeed + 2);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> points(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Shape& s = robot[i % robot.size()];
    const clearance::Aabb box = clearance::aabb_of(s);
    Sphere probe;
    probe.p_WC = 0.5 * (box.lower + box.upper) + 0.2 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    const clearance::SignedDistanceResult r = clearance::signed_distance(Shape(probe), s);
    points[i] = r.p_WB + 0.005 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  return points;
}

struct SelfFilterScene {
  std::vector<Shape> robot;
  std::vector<Eigen::Vector3d> points;
};

const SelfFilterScene& self_filter_scene(std::size_t n) {
  static std::map<std::size_t, SelfFilterScene> scenes;
  auto it = scenes.find(n);
  if (it == scenes.end()) {
    SelfFilterScene s;
    s.robot = robot_shapes();
    const std::size_t on_robot = n * 3 / 10;
    s.points = room_scan(n - on_robot);
    const std::vector<Eigen::Vector3d> more = robot_scan(s.robot, on_robot);
    s.points.insert(s.points.end(), more.begin(), more.end());
    // Interleaved, as a camera frame would mix them.
    std::shuffle(s.points.begin(), s.points.end(), std::mt19937_64(kSeed + 3));
    it = scenes.emplace(n, std::move(s)).first;
  }
  return it->second;
}

constexpr double kSelfFilterPadding = 0.03;

void register_sensor_rows() {
  for (std::size_t n : {std::size_t{10000}, std::size_t{100000}, std::size_t{1000000}}) {
    benchmark::RegisterBenchmark(("SelfFilter/" + std::to_string(n)).c_str(), [n](benchmark::State& st) {
      const SelfFilterScene& scene = self_filter_scene(n);
      clearance::SelfFilter filter;
      filter.reserve(scene.robot.size());
      std::vector<std::uint8_t> near(scene.points.size());
      std::size_t count = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (auto _ : st) {
        filter.set_shapes(scene.robot, kSelfFilterPadding);
        count = filter.mask(scene.points.data(), scene.points.size(), near.data());
        benchmark::DoNotOptimize(std::as_const(count));
      }
      const auto t1 = std::chrono::steady_clock::now();
      st.counters["ns_per_point"] = std::chrono::duration<double, std::nano>(t1 - t0).count() /
                                    static_cast<double>(st.iterations() * scene.points.size());
      st.counters["near_fraction"] = static_cast<double>(count) / static_cast<double>(scene.points.size());
      st.counters["shapes"] = static_cast<double>(scene.robot.size());
    });
  }
  benchmark::RegisterBenchmark("SelfFilter/set_shapes", [](benchmark::State& st) {
    const std::vector<Shape> robot = robot_shapes();
    clearance::SelfFilter filter;
    filter.reserve(robot.size());
    for (auto _ : st) {
      filter.set_shapes(robot, kSelfFilterPadding);
      benchmark::DoNotOptimize(std::as_const(filter).cell_size());
    }
    const Eigen::Vector3i dims = filter.grid_dimensions();
    st.counters["cells"] = static_cast<double>(dims.prod());
    st.counters["cell_size_mm"] = 1e3 * filter.cell_size();
  });
  for (std::size_t n : {std::size_t{10000}, std::size_t{100000}}) {
    const std::string name = "SelfFilter/brute_force/" + std::to_string(n);
    benchmark::RegisterBenchmark(name.c_str(), [n](benchmark::State& st) {
      const SelfFilterScene& scene = self_filter_scene(n);
      std::size_t count = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (auto _ : st) {
        count = 0;
        for (const Eigen::Vector3d& p : scene.points) {
          Sphere point;
          point.p_WC = p;
          for (const Shape& s : scene.robot) {
            if (clearance::signed_distance(Shape(point), s).distance <= kSelfFilterPadding) {
              ++count;
              break;
            }
          }
        }
        benchmark::DoNotOptimize(std::as_const(count));
      }
      const auto t1 = std::chrono::steady_clock::now();
      st.counters["ns_per_point"] = std::chrono::duration<double, std::nano>(t1 - t0).count() /
                                    static_cast<double>(st.iterations() * scene.points.size());
      st.counters["near_fraction"] = static_cast<double>(count) / static_cast<double>(scene.points.size());
    });
  }
  const std::array<std::pair<int, int>, 3> resolutions = {{{160, 120}, {320, 240}, {640, 480}}};
  for (const auto& [width, height] : resolutions) {
    const std::string name = "DepthCamera/" + std::to_string(width) + "x" + std::to_string(height);
    benchmark::RegisterBenchmark(name.c_str(), [width = width, height = height](benchmark::State& st) {
      std::vector<Shape> scene = room_solids();
      const std::vector<Shape> robot = robot_shapes();
      scene.insert(scene.end(), robot.begin(), robot.end());
      clearance::DepthCameraSpec spec;
      spec.width = width;
      spec.height = height;
      spec.horizontal_fov = M_PI / 2;
      spec.range.min_range = 0.2;
      spec.range.max_range = 10.0;
      spec.range.noise_sigma = 0.001;
      spec.range.seed = kSeed;
      // On the head, looking along +x and 30 degrees down: z_C forward, x_C
      // right (-y in W), y_C down.
      Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
      Eigen::Matrix3d R_WC;
      R_WC.col(2) = Eigen::Vector3d(std::cos(M_PI / 6), 0.0, -std::sin(M_PI / 6));
      R_WC.col(0) = Eigen::Vector3d(0.0, -1.0, 0.0);
      R_WC.col(1) = R_WC.col(2).cross(R_WC.col(0));
      X_WC.linear() = R_WC;
      X_WC.translation() = Eigen::Vector3d(0.1, 0.0, 1.55);
      clearance::DepthCamera camera(spec, X_WC);
      std::vector<Eigen::Vector3d> points(camera.ray_count());
      std::size_t returns = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (auto _ : st) {
        returns = camera.scan(scene.data(), scene.size(), points.data());
        benchmark::DoNotOptimize(std::as_const(returns));
      }
      const auto t1 = std::chrono::steady_clock::now();
      st.counters["ns_per_ray"] = std::chrono::duration<double, std::nano>(t1 - t0).count() /
                                  static_cast<double>(st.iterations() * camera.ray_count());
      st.counters["returns"] = static_cast<double>(returns);
      st.counters["shapes"] = static_cast<double>(scene.size());
    });
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  register_sensor_rows();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("build_type", CLEARANCE_BUILD_TYPE);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
