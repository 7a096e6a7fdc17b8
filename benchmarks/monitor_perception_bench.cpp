// Rows of monitor_bench for perceived obstacles: the dual-arm mobile
// manipulator's loop (update + the minimum of every pair class) against a
// point cloud or an OctoMap of a scanned room (room_scan.h), and FCL's
// answer to the same scene in the same run.
//
// Cases:
//   PointCloud/clearance/<points>   the cloud attached as an obstacle set
//                                   (radius 1 cm), 10^3 to 10^6 points.
//   PointCloud/fcl/<points>         the points as FCL spheres in the
//                                   FclMonitor mirror (DynamicAABBTree), up
//                                   to 10^5 points (10^6 FCL objects do not
//                                   fit the benchmark's setup time).
//   Octomap/clearance/<leaves>      the occupied leaves of an OcTree (5 cm)
//                                   built from the scan, as a ShapeSet of
//                                   boxes attached to the monitor.
//   Octomap/fcl/<leaves>            robot pairs through FclMonitor, and each
//                                   element's distance to the fcl::OcTreed
//                                   mirror of the same tree (FclOcTree; it
//                                   builds each element's FCL geometry per
//                                   call, a small part of its cost).
//   OctomapBuild/<leaves>           load the map's .bt file, take its
//                                   occupied leaves and build the ShapeSet.
// The base stands at kBaseStation in the room's free space; joint values and
// base offsets cycle as in MonitorLoop.

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "clearance/adapters/fcl_monitor.h"
#include "clearance/adapters/fcl_octree.h"
#include "clearance/monitor/monitor.h"
#include "clearance/monitor/shape_set.h"
#include "clearance/perception/point_cloud.h"
#include "clearance/perception_io/octomap_file.h"
#include "clearance/perception_io/octomap_tree.h"
#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"
#include "room_scan.h"

namespace {

using clearance::BasePose;
using clearance::Monitor;
using clearance::PairClass;
using clearance::fcl_adapter::FclMonitor;

constexpr std::uint64_t kSeed = 20261218;
constexpr int kConfigurations = 64;
constexpr double kPointRadius = 0.01;
constexpr double kOctomapResolution = 0.05;
/// Where the base stands (m, world frame): clear of the furniture.
const Eigen::Vector2d kBaseStation(-0.6, 0.9);

std::string robot_path(const char* file) { return std::string(CLEARANCE_SOURCE_DIR) + "/robots/" + file; }

const clearance::RobotModel& robot() {
  static const clearance::RobotModel model = clearance::apply_srdf(
      clearance::load_urdf(robot_path("mobile_manipulator.urdf")), robot_path("mobile_manipulator.srdf"));
  return model;
}

struct Motion {
  std::vector<Eigen::VectorXd> q;
  std::vector<BasePose> base;
};

const Motion& motion() {
  static const Motion m = [] {
    Motion out;
    std::mt19937_64 rng(kSeed);
    const clearance::RobotModel& model = robot();
    std::uniform_real_distribution<double> offset(-0.2, 0.2);
    for (int k = 0; k < kConfigurations; ++k) {
      Eigen::VectorXd q(model.num_positions());
      for (int i = 0; i < q.size(); ++i) {
        const auto& lim = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits;
        const double lo = std::isfinite(lim.lower) ? lim.lower : -M_PI;
        const double hi = std::isfinite(lim.upper) ? lim.upper : M_PI;
        q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      out.q.push_back(q);
      out.base.push_back(BasePose{kBaseStation.x() + offset(rng), kBaseStation.y() + offset(rng), 3.0 * offset(rng)});
    }
    return out;
  }();
  return m;
}

template <typename Query>
void run(benchmark::State& state, Monitor& monitor, Query&& query) {
  const Motion& m = motion();
  std::size_t i = 0;
  double closest = 0.0;
  for (auto _ : state) {
    const std::size_t k = i++ % m.q.size();
    monitor.update(m.q[k], m.base[k]);
    const clearance::ClassMinimums minima = query();
    closest = minima[0].distance();
    benchmark::DoNotOptimize(minima);
  }
  benchmark::DoNotOptimize(std::as_const(closest));
}

// --- Point clouds.

struct CloudScene {
  clearance::PointCloud cloud;
  Monitor monitor{robot()};
  std::unique_ptr<Monitor> fcl_monitor;  // the points as sphere obstacles
  std::unique_ptr<FclMonitor> fcl;
};

CloudScene& cloud_scene(std::size_t points, bool fcl) {
  static std::map<std::size_t, std::unique_ptr<CloudScene>> scenes;
  auto& slot = scenes[points];
  if (!slot) {
    slot = std::make_unique<CloudScene>();
    const std::vector<Eigen::Vector3d> scan = clearance::bench::room_scan(points, kSeed);
    slot->cloud.build(scan, kPointRadius);
    slot->monitor.attach_point_cloud(slot->monitor.add_obstacle_set("room"), &slot->cloud);
  }
  if (fcl && !slot->fcl) {
    slot->fcl_monitor = std::make_unique<Monitor>(robot());
    slot->fcl_monitor->reserve_obstacles(static_cast<int>(points));
    for (const Eigen::Vector3d& p : clearance::bench::room_scan(points, kSeed)) {
      slot->fcl_monitor->add_obstacle(clearance::Sphere(p, kPointRadius));
    }
    slot->fcl = std::make_unique<FclMonitor>(*slot->fcl_monitor);
  }
  return *slot;
}

void BM_PointCloud(benchmark::State& state, bool fcl, std::size_t points) {
  CloudScene& s = cloud_scene(points, fcl);
  if (fcl) {
    run(state, *s.fcl_monitor, [&] {
      s.fcl->sync(*s.fcl_monitor);
      return s.fcl->closest_by_class();
    });
  } else {
    run(state, s.monitor, [&] { return s.monitor.closest_by_class(); });
  }
  state.counters["points"] = static_cast<double>(points);
}

// --- OctoMaps.

struct MapScene {
  std::shared_ptr<octomap::OcTree> tree;
  std::string bt_path;
  clearance::ShapeSet voxels;
  Monitor monitor{robot()};
  std::unique_ptr<clearance::fcl_adapter::FclOcTree> fcl_map;
  std::unique_ptr<Monitor> robot_only;
  std::unique_ptr<FclMonitor> fcl_robot;
  std::vector<std::pair<int, int>> elements;  // (link, element)
};

/// The OcTree of a scan of `points` points, built by octomap's own updates.
MapScene& map_scene(std::size_t points) {
  static std::map<std::size_t, std::unique_ptr<MapScene>> scenes;
  auto& slot = scenes[points];
  if (!slot) {
    slot = std::make_unique<MapScene>();
    slot->tree = std::make_shared<octomap::OcTree>(kOctomapResolution);
    for (const Eigen::Vector3d& p : clearance::bench::room_scan(points, kSeed)) {
      slot->tree->updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                              static_cast<float>(p.z())),
                             true);
    }
    slot->tree->updateInnerOccupancy();
    slot->tree->prune();
    slot->bt_path = (std::filesystem::temp_directory_path() /
                     ("clearance_bench_room_" + std::to_string(points) + ".bt"))
                        .string();
    slot->tree->writeBinary(slot->bt_path);
    const clearance::perception_io::OccupiedVoxels voxels = clearance::perception_io::occupied_voxels(*slot->tree);
    slot->voxels.build(clearance::perception_io::voxel_boxes(voxels));
    slot->monitor.attach_shape_set(slot->monitor.add_obstacle_set("octomap"), &slot->voxels);
  }
  return *slot;
}

/// The FCL side of a map scene, made on first use (the rows are registered
/// from map_scene's leaf counts before any runs).
void mirror_in_fcl(MapScene& s) {
  if (s.fcl_map) return;
  s.fcl_map = std::make_unique<clearance::fcl_adapter::FclOcTree>(s.tree);
  s.robot_only = std::make_unique<Monitor>(robot());
  s.fcl_robot = std::make_unique<FclMonitor>(*s.robot_only);
  const clearance::RobotModel& model = robot();
  for (int l = 0; l < model.num_links(); ++l) {
    const int n = static_cast<int>(model.links()[static_cast<std::size_t>(l)].collisions.size());
    for (int e = 0; e < n; ++e) s.elements.emplace_back(l, e);
  }
}

void BM_Octomap(benchmark::State& state, bool fcl, std::size_t points) {
  MapScene& s = map_scene(points);
  if (fcl) {
    mirror_in_fcl(s);
    run(state, *s.robot_only, [&] {
      s.fcl_robot->sync(*s.robot_only);
      clearance::ClassMinimums minima = s.fcl_robot->closest_by_class();
      for (const auto& [link, element] : s.elements) {
        const clearance::SignedDistanceResult r = s.fcl_map->distance(s.robot_only->element_shape(link, element));
        const PairClass c = s.robot_only->arm_of_link(link) >= 0 ? PairClass::kArmObstacle : PairClass::kBaseObstacle;
        clearance::MonitorPair& best = minima[static_cast<std::size_t>(c)];
        if (r.distance < best.result.distance) best.result = r;
      }
      return minima;
    });
  } else {
    run(state, s.monitor, [&] { return s.monitor.closest_by_class(); });
  }
  state.counters["leaves"] = static_cast<double>(s.voxels.size());
}

void BM_OctomapBuild(benchmark::State& state, std::size_t points) {
  MapScene& s = map_scene(points);
  clearance::ShapeSet voxels;
  voxels.reserve(s.voxels.size());
  for (auto _ : state) {
    const clearance::perception_io::OccupiedVoxels leaves = clearance::perception_io::load_octomap(s.bt_path);
    voxels.build(clearance::perception_io::voxel_boxes(leaves));
    benchmark::DoNotOptimize(voxels.size());
  }
  state.counters["leaves"] = static_cast<double>(voxels.size());
}

const bool registered = [] {
  for (const std::size_t points : {std::size_t{1000}, std::size_t{10000}, std::size_t{100000}, std::size_t{1000000}}) {
    for (const bool fcl : {false, true}) {
      if (fcl && points > 100000) continue;
      const std::string name =
          "PointCloud/" + std::string(fcl ? "fcl" : "clearance") + "/" + std::to_string(points);
      benchmark::RegisterBenchmark(name.c_str(),
                                   [fcl, points](benchmark::State& state) { BM_PointCloud(state, fcl, points); });
    }
  }
  // Maps from scans of 10^4 and 10^5 points; rows are named by leaf count.
  for (const std::size_t points : {std::size_t{10000}, std::size_t{100000}}) {
    const std::string leaves = std::to_string(map_scene(points).voxels.size());
    for (const bool fcl : {false, true}) {
      const std::string name = "Octomap/" + std::string(fcl ? "fcl" : "clearance") + "/" + leaves;
      benchmark::RegisterBenchmark(name.c_str(),
                                   [fcl, points](benchmark::State& state) { BM_Octomap(state, fcl, points); });
    }
    benchmark::RegisterBenchmark(("OctomapBuild/" + leaves).c_str(),
                                 [points](benchmark::State& state) { BM_OctomapBuild(state, points); });
  }
  return true;
}();

}  // namespace
