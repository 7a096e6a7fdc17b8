#include "clearance/simulation/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "clearance/motion/angles.h"
#include "clearance/motion/obstacle_term.h"
#include "clearance/monitor/shape_set.h"
#include "clearance/perception/depth_sensor.h"
#include "clearance/perception/point_cloud.h"
#include "clearance/perception/self_filter.h"
#include "clearance/perception_io/octomap_file.h"
#include "clearance/perception_io/point_cloud_file.h"
#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"

namespace clearance {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Sampling period of the synthetic demonstration the DMPs learn (s).
constexpr double kDemonstrationDt = 0.01;
// Capacity of the near-pair buffer; more pairs in range only allocate.
constexpr std::size_t kNearPairCapacity = 4096;

// Minimum-jerk segments through the waypoints (rest at each), one sample
// every kDemonstrationDt over `duration` s, segment times proportional to
// their lengths (Flash and Hogan 1985).
Eigen::MatrixXd minimum_jerk_demonstration(const std::vector<Eigen::Vector3d>& points, double duration) {
  std::vector<double> lengths;
  double total = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    lengths.push_back((points[i] - points[i - 1]).norm());
    total += lengths.back();
  }
  const int samples = std::max(3, static_cast<int>(std::ceil(duration / kDemonstrationDt)) + 1);
  Eigen::MatrixXd demo(samples, 3);
  for (int k = 0; k < samples; ++k) {
    const double t = std::min(duration, k * kDemonstrationDt);
    // Which segment: by time share of length (equal shares when all are 0).
    double start = 0.0;
    std::size_t seg = 0;
    double seg_time = duration / static_cast<double>(lengths.size());
    for (; seg < lengths.size(); ++seg) {
      seg_time = total > 0.0 ? duration * lengths[seg] / total : duration / static_cast<double>(lengths.size());
      if (t <= start + seg_time || seg + 1 == lengths.size()) break;
      start += seg_time;
    }
    const double u = seg_time > 0.0 ? std::clamp((t - start) / seg_time, 0.0, 1.0) : 1.0;
    const double s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    demo.row(k) = (points[seg] + s * (points[seg + 1] - points[seg])).transpose();
  }
  return demo;
}

Eigen::Vector3d reference_point(const Shape& shape) {
  if (const auto* s = std::get_if<Sphere>(&shape)) return s->p_WC;
  if (const auto* c = std::get_if<Capsule>(&shape)) return 0.5 * (c->p_WP + c->p_WQ);
  if (const auto* b = std::get_if<Box>(&shape)) return b->X_WB.translation();
  return Eigen::Vector3d::Zero();
}

Shape translated_by(const Shape& shape, const Eigen::Vector3d& offset) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = offset;
  return transformed(X, shape);
}

// The nearest link at or above `link` that has collision geometry.
int collision_link_at_or_above(const RobotModel& model, int link) {
  for (int l = link; l >= 0;) {
    if (!model.links()[static_cast<std::size_t>(l)].collisions.empty()) return l;
    const int j = model.links()[static_cast<std::size_t>(l)].parent_joint;
    l = j < 0 ? -1 : model.joints()[static_cast<std::size_t>(j)].parent_link;
  }
  return -1;
}

double micros_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

// Sensor scans kept for the plots per simulated second.
constexpr double kKeptFramesPerSecond = 2.0;

// The base controller pushes once per obstacle; a whole obstacle set counts
// as one obstacle (its nearest element), keyed by a handle no obstacle has.
ObstacleHandle repulsion_key(const Body& b) noexcept {
  if (b.kind == BodyKind::kSetElement) return ObstacleHandle{-2 - b.obstacle_set, 0};
  return b.obstacle;
}

}  // namespace

struct Simulator::Arm {
  const ArmGoalSpec* spec = nullptr;
  std::unique_ptr<ArmController> controller;
  std::unique_ptr<Dmp> dmp;
  int tip_link = -1;  // the link whose pairs feed the obstacle term
  Eigen::Vector3d coupling = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_ee_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_velocity_W = Eigen::Vector3d::Zero();
  bool reached = false;
  double error = 0.0;
};

struct Simulator::MovingObstacle {
  ObstacleHandle handle;
  const ObstacleSpec* spec = nullptr;
  std::vector<Eigen::Vector3d> points;  // reference point at t = 0, then the waypoints (and back, if looping)
  std::vector<double> cumulative;       // path length at each point (m)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct Simulator::Perception {
  std::vector<std::unique_ptr<PointCloud>> file_clouds;
  std::vector<std::unique_ptr<ShapeSet>> file_maps;
  // The sensor (at most one of the two).
  std::unique_ptr<DepthCamera> camera;
  std::unique_ptr<PlanarLidar> lidar;
  int link = -1;  // the link carrying it
  int set = -1;   // its obstacle set in the controllers' monitor
  std::vector<Shape> scene;  // what the rays see: obstacles and the robot less `link`
  std::vector<Shape> robot;  // every robot element, for the self filter
  std::vector<Eigen::Vector3d> points;
  std::vector<std::uint8_t> near;
  SelfFilter filter;
  PointCloud clouds[2];  // one attached, the other rebuilt
  int attached = -1;
  double next_scan_t = 0.0;
  double next_kept_t = 0.0;
  std::vector<SensorFrame> frame_pool;  // reserved frames handed to kept_frames_
  // keep_nearest_set_pairs' scratch: per (link, set), the slot of its pair.
  std::vector<int> nearest;
};

Simulator::Simulator(const Scenario& scenario) : scenario_(scenario) {
  const Scenario& sc = scenario_;
  RobotModel model = load_urdf(sc.urdf, UrdfOptions{sc.package_paths});
  if (!sc.srdf.empty()) model = apply_srdf(model, sc.srdf);
  try {
    monitor_ = std::make_unique<Monitor>(std::move(model), sc.monitor);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(sc.file + ": robot.arms: " + e.what());
  }
  const RobotModel& m = monitor_->model();

  q_ = Eigen::VectorXd::Zero(m.num_positions());
  qdot_ = Eigen::VectorXd::Zero(m.num_positions());
  for (const auto& [name, value] : sc.start_joints) {
    const int j = m.find_joint(name);
    if (j < 0 || m.joints()[static_cast<std::size_t>(j)].q_index < 0) {
      throw ScenarioError(sc.file + ": start.joints." + name + ": the robot has no movable joint of that name");
    }
    q_[m.joints()[static_cast<std::size_t>(j)].q_index] = value;
  }
  base_ = sc.start_base;
  perception_ = std::make_unique<Perception>();
  if (sc.sensor.enabled) {
    perceived_ = std::make_unique<Monitor>(monitor_->model(), sc.monitor);
  }
  load_obstacle_files();

  for (const ObstacleSpec& o : sc.obstacles) {
    const ObstacleHandle h = monitor_->add_obstacle(o.shape_W);
    if (obstacle_names_.size() <= static_cast<std::size_t>(h.id)) obstacle_names_.resize(h.id + 1);
    obstacle_names_[static_cast<std::size_t>(h.id)] = o.name;
    if (o.path.empty()) continue;
    MovingObstacle mo;
    mo.handle = h;
    mo.spec = &o;
    mo.points.push_back(reference_point(o.shape_W));
    for (const auto& p : o.path) mo.points.push_back(p);
    if (o.loop) mo.points.push_back(mo.points.front());
    mo.cumulative.push_back(0.0);
    for (std::size_t i = 1; i < mo.points.size(); ++i) {
      mo.cumulative.push_back(mo.cumulative.back() + (mo.points[i] - mo.points[i - 1]).norm());
    }
    mo.position = mo.points.front();
    moving_.push_back(std::move(mo));
  }

  monitor_->update_checked(q_, base_);
  if (perceived_) perceived_->update_checked(q_, base_);
  if (sc.sensor.enabled) mount_sensor();
  {
    const int sets = control().num_obstacle_sets();
    perception_->nearest.assign(static_cast<std::size_t>(m.num_links()) * static_cast<std::size_t>(sets), -1);
  }
  near_range_ = 0.0;
  for (std::size_t i = 0; i < sc.arms.size(); ++i) {
    const ArmGoalSpec& spec = sc.arms[i];
    const std::string where = sc.file + ": arms[" + std::to_string(i) + "]";
    auto arm = std::make_unique<Arm>();
    arm->spec = &spec;
    try {
      arm->controller = std::make_unique<ArmController>(control(), spec.arm, spec.end_effector_link, spec.controller);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(where + ": " + e.what());
    }
    arm->tip_link = collision_link_at_or_above(m, arm->controller->end_effector_link());
    arm->last_ee_W = arm->controller->end_effector_position(*monitor_);
    if (!spec.hold) {
      const Eigen::Isometry3d X_FW =
          spec.goal_in_base_frame ? base_.to_isometry().inverse() : Eigen::Isometry3d::Identity();
      std::vector<Eigen::Vector3d> points = {X_FW * arm->last_ee_W};
      for (const auto& v : spec.via) points.push_back(v);
      points.push_back(spec.goal);
      try {
        arm->dmp = std::make_unique<Dmp>(3, spec.dmp);
        arm->dmp->learn(minimum_jerk_demonstration(points, spec.duration), kDemonstrationDt);
        arm->dmp->reset(points.front(), spec.goal);
      } catch (const std::invalid_argument& e) {
        throw ScenarioError(where + ".dmp: " + e.what());
      }
      near_range_ = std::max(near_range_, spec.obstacle_term.influence_distance);
    }
    near_range_ = std::max(near_range_, spec.controller.repulsion_distance);
    arms_.push_back(std::move(arm));
  }
  if (sc.base.enabled) {
    try {
      base_controller_ = std::make_unique<BaseController>(sc.base.controller);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(sc.file + ": base.controller: " + e.what());
    }
    near_range_ = std::max(near_range_, sc.base.controller.influence_distance);
  }
  near_.reserve(kNearPairCapacity);
  repulsions_.reserve(kNearPairCapacity);
  repulsion_obstacles_.reserve(kNearPairCapacity);

  columns_ = {"t", "base_x", "base_y", "base_yaw", "base_v", "base_omega"};
  for (const auto& arm : arms_) {
    const std::string a = arm->spec->arm + "_";
    for (const char* c : {"ee_x", "ee_y", "ee_z", "target_x", "target_y", "target_z", "ee_vx", "ee_vy", "ee_vz",
                          "potential", "repulsion"}) {
      columns_.push_back(a + c);
    }
  }
  for (int c = 0; c < kNumPairClasses; ++c) {
    columns_.push_back(std::string("clearance_") + pair_class_name(static_cast<PairClass>(c)));
  }
  columns_.push_back("clearance_min");
  if (perceived_) columns_.push_back("perceived_clearance_min");
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    for (const char* c : {"_x", "_y", "_z"}) columns_.push_back("obstacle" + std::to_string(i) + c);
  }
  for (int i = 0; i < m.num_positions(); ++i) {
    columns_.push_back("q_" + m.joints()[static_cast<std::size_t>(m.joint_of_position(i))].name);
  }
  log_capacity_rows_ = static_cast<std::size_t>(std::ceil(sc.duration / sc.dt)) + 2;
  log_.reserve(log_capacity_rows_ * columns_.size());

  summary_.scenario = sc.name;
  summary_.min_clearance_m = kInf;
  summary_.min_clearance_by_class.fill(kInf);
  summary_.min_perceived_clearance_m = kInf;
  sense();
  current_ = monitor_->closest_by_class();
  {
    const ClassMinimums perceived = control().closest_by_class();
    perceived_min_ = std::min(perceived[static_cast<std::size_t>(PairClass::kArmObstacle)].distance(),
                              perceived[static_cast<std::size_t>(PairClass::kBaseObstacle)].distance());
  }
  record();
}

void Simulator::load_obstacle_files() {
  const Scenario& sc = scenario_;
  for (std::size_t i = 0; i < sc.obstacle_files.size(); ++i) {
    const ObstacleFileSpec& f = sc.obstacle_files[i];
    const std::string where = sc.file + ": obstacle_files[" + std::to_string(i) + "] (" + f.file + ")";
    std::vector<Monitor*> monitors = {monitor_.get()};
    if (perceived_) monitors.push_back(perceived_.get());
    try {
      if (f.octomap) {
        auto map = std::make_unique<ShapeSet>();
        map->build(perception_io::voxel_boxes(perception_io::load_octomap(f.file)));
        for (Monitor* monitor : monitors) monitor->attach_shape_set(monitor->add_obstacle_set(f.name), map.get());
        perception_->file_maps.push_back(std::move(map));
      } else {
        const perception_io::PointCloudFile file = perception_io::read_point_cloud(f.file);
        auto cloud = std::make_unique<PointCloud>();
        cloud->build(file.xyz.data(), file.count, file.X_WS, f.radius);
        for (Monitor* monitor : monitors) monitor->attach_point_cloud(monitor->add_obstacle_set(f.name), cloud.get());
        perception_->file_clouds.push_back(std::move(cloud));
      }
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(where + ": " + e.what());
    }
  }
}

void Simulator::mount_sensor() {
  const Scenario& sc = scenario_;
  const SensorSpec& s = sc.sensor;
  Perception& p = *perception_;
  const RobotModel& model = monitor_->model();
  p.link = model.find_link(s.link);
  if (p.link < 0) throw ScenarioError(sc.file + ": sensor.link: the robot has no link '" + s.link + "'");
  const Eigen::Isometry3d X_WS = monitor_->state().X_WL[static_cast<std::size_t>(p.link)] * s.X_LS;
  RangeSpec range;
  range.max_range = s.max_range;
  range.noise_sigma = s.noise;
  range.seed = static_cast<std::uint64_t>(s.seed);
  try {
    if (s.lidar) {
      p.lidar = std::make_unique<PlanarLidar>(PlanarLidarSpec{s.beams, s.angle_min, s.angle_max, range}, X_WS);
    } else {
      p.camera = std::make_unique<DepthCamera>(DepthCameraSpec{s.width, s.height, s.fov, range}, X_WS);
    }
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(sc.file + ": sensor: " + e.what());
  }
  const std::size_t rays = p.lidar ? p.lidar->ray_count() : p.camera->ray_count();
  std::size_t elements = 0;
  for (const Link& link : model.links()) elements += link.collisions.size();
  p.scene.reserve(sc.obstacles.size() + elements);
  p.robot.reserve(elements);
  p.points.resize(rays);
  p.near.resize(rays);
  p.filter.reserve(elements);
  for (PointCloud& cloud : p.clouds) cloud.reserve(rays);
  p.set = perceived_->add_obstacle_set("sensor");
  const std::size_t kept = static_cast<std::size_t>(std::ceil(sc.duration * kKeptFramesPerSecond)) + 2;
  p.frame_pool.resize(kept);
  for (SensorFrame& f : p.frame_pool) f.points_W.reserve(rays);
  kept_frames_.reserve(kept);
}

// Scans when a frame is due: the rays see the true obstacles (monitor_) and
// the robot less the sensor's own link; the robot's points are removed and
// the rest becomes the controllers' "sensor" set.
void Simulator::sense() noexcept {
  Perception& p = *perception_;
  if (!p.camera && !p.lidar) return;
  if (t_ + 1e-9 < p.next_scan_t) return;
  const SensorSpec& s = scenario_.sensor;
  p.next_scan_t = std::max(p.next_scan_t + 1.0 / s.rate, t_);
  const Eigen::Isometry3d X_WS = monitor_->state().X_WL[static_cast<std::size_t>(p.link)] * s.X_LS;
  try {
    if (p.lidar) {
      p.lidar->set_pose(X_WS);
    } else {
      p.camera->set_pose(X_WS);
    }
  } catch (const std::invalid_argument&) {
    return;  // a pose forward kinematics made is rigid; nothing to scan otherwise
  }
  p.scene.clear();
  p.robot.clear();
  for (const ObstacleHandle h : monitor_->obstacle_handles()) p.scene.push_back(monitor_->obstacle(h));
  const RobotModel& model = monitor_->model();
  for (int l = 0; l < model.num_links(); ++l) {
    const int count = static_cast<int>(model.links()[static_cast<std::size_t>(l)].collisions.size());
    for (int e = 0; e < count; ++e) {
      const Shape& shape = monitor_->element_shape(l, e);
      p.robot.push_back(shape);
      if (l != p.link) p.scene.push_back(shape);
    }
  }
  const std::size_t n = p.points.size();
  if (p.lidar) {
    p.lidar->scan(p.scene.data(), p.scene.size(), p.points.data());
  } else {
    p.camera->scan(p.scene.data(), p.scene.size(), p.points.data());
  }
  try {
    p.filter.set_shapes(p.robot.data(), p.robot.size(), s.self_filter_padding);
    p.filter.mask(p.points.data(), n, p.near.data());
    for (std::size_t i = 0; i < n; ++i) {
      if (p.near[i]) p.points[i] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    const int next = p.attached == 0 ? 1 : 0;
    p.clouds[next].build(p.points.data()->data(), n, s.radius);
    perceived_->attach_point_cloud(p.set, &p.clouds[next]);
    p.attached = next;
  } catch (const std::exception&) {
    return;  // validated at setup: not reached
  }
  ++summary_.sensor_frames;
  if (t_ + 1e-9 >= p.next_kept_t && kept_frames_.size() < p.frame_pool.size()) {
    p.next_kept_t = t_ + 1.0 / kKeptFramesPerSecond;
    kept_frames_.emplace_back();
    SensorFrame& f = kept_frames_.back();
    f.t = t_;
    f.points_W.swap(p.frame_pool[kept_frames_.size() - 1].points_W);
    for (const Eigen::Vector3d& q : p.points) {
      if (q.allFinite()) f.points_W.push_back(q);
    }
  }
}

// One pair per (link, obstacle set) reaches the controllers: its nearest.
void Simulator::keep_nearest_set_pairs() noexcept {
  const int sets = control().num_obstacle_sets();
  if (sets == 0) return;
  std::vector<int>& nearest = perception_->nearest;
  std::fill(nearest.begin(), nearest.end(), -1);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < near_.size(); ++i) {
    const MonitorPair& pair = near_[i];
    if (pair.b.kind != BodyKind::kSetElement) {
      near_[kept++] = pair;
      continue;
    }
    const std::size_t slot = static_cast<std::size_t>(pair.a.link) * static_cast<std::size_t>(sets) +
                             static_cast<std::size_t>(pair.b.obstacle_set);
    if (nearest[slot] < 0) {
      nearest[slot] = static_cast<int>(kept);
      near_[kept++] = pair;
    } else if (pair.distance() < near_[static_cast<std::size_t>(nearest[slot])].distance()) {
      near_[static_cast<std::size_t>(nearest[slot])] = pair;
    }
  }
  near_.resize(kept);
}

Simulator::~Simulator() = default;

std::string Simulator::body_label(const Body& body) const {
  if (body.kind == BodyKind::kObstacle && body.obstacle.id >= 0 &&
      static_cast<std::size_t>(body.obstacle.id) < obstacle_names_.size()) {
    return "obstacle '" + obstacle_names_[static_cast<std::size_t>(body.obstacle.id)] + "'";
  }
  return monitor_->body_name(body);
}

const Monitor& Simulator::monitor() const noexcept { return *monitor_; }
const Monitor& Simulator::control_monitor() const noexcept { return perceived_ ? *perceived_ : *monitor_; }

int Simulator::rows() const noexcept {
  return static_cast<int>(log_.size() / std::max<std::size_t>(1, columns_.size()));
}

bool Simulator::goals_reached() noexcept {
  bool all = true;
  const Eigen::Isometry3d X_W0 = base_.to_isometry();
  for (auto& arm : arms_) {
    if (arm->spec->hold) continue;
    const Eigen::Vector3d goal_W = arm->spec->goal_in_base_frame ? X_W0 * arm->spec->goal : arm->spec->goal;
    arm->error = (arm->controller->end_effector_position(*monitor_) - goal_W).norm();
    arm->reached = arm->error <= scenario_.arm_tolerance;
    all = all && arm->reached;
  }
  if (base_controller_) {
    const BasePose& g = scenario_.base.goal;
    summary_.base_position_error_m = std::hypot(base_.x - g.x, base_.y - g.y);
    summary_.base_angle_error_rad = std::abs(wrap_angle(base_.yaw - g.yaw));
    all = all && summary_.base_position_error_m <= scenario_.base_position_tolerance &&
          summary_.base_angle_error_rad <= scenario_.base_angle_tolerance;
  }
  return all;
}

void Simulator::place_moving_obstacles() noexcept {
  for (MovingObstacle& mo : moving_) {
    const double length = mo.cumulative.back();
    double s = mo.spec->speed * t_;
    s = mo.spec->loop && length > 0.0 ? std::fmod(s, length) : std::min(s, length);
    std::size_t i = 1;
    while (i + 1 < mo.points.size() && mo.cumulative[i] < s) ++i;
    const double seg = mo.cumulative[i] - mo.cumulative[i - 1];
    const double u = seg > 0.0 ? std::clamp((s - mo.cumulative[i - 1]) / seg, 0.0, 1.0) : 1.0;
    mo.position = mo.points[i - 1] + u * (mo.points[i] - mo.points[i - 1]);
    monitor_->move_obstacle(mo.handle, translated_by(mo.spec->shape_W, mo.position - mo.points.front()));
  }
}

bool Simulator::step() noexcept {
  if (finished_) return false;
  const Scenario& sc = scenario_;
  const double dt = sc.dt;

  // The monitor already holds this state (placed at the end of the last
  // step, or by the constructor): the controllers' range query remains.
  const auto range_start = std::chrono::steady_clock::now();
  // Fixed capacity (kNearPairCapacity, reserved at setup): step() is
  // noexcept and must not allocate; beyond it the closest pairs are kept.
  if (control().pairs_within(near_range_, near_, Monitor::OutCapacity::kFixed) > near_.size()) {
    ++summary_.near_pairs_truncated_steps;
  }
  keep_nearest_set_pairs();
  double monitor_us = micros_since(range_start);

  double overall = kInf;
  const MonitorPair* closest = nullptr;
  for (int c = 0; c < kNumPairClasses; ++c) {
    const MonitorPair& p = current_[static_cast<std::size_t>(c)];
    summary_.min_clearance_by_class[static_cast<std::size_t>(c)] =
        std::min(summary_.min_clearance_by_class[static_cast<std::size_t>(c)], p.distance());
    if (p.distance() < overall) {
      overall = p.distance();
      closest = &p;
    }
  }
  summary_.min_clearance_m = std::min(summary_.min_clearance_m, overall);
  summary_.min_perceived_clearance_m = std::min(summary_.min_perceived_clearance_m, perceived_min_);
  if (overall < 0.0 && !summary_.collided) {
    summary_.collided = true;
    summary_.collision_time_s = t_;
    // Formatting allocates, once, when the run is decided.
    summary_.collision_pair = body_label(closest->a) + " - " + body_label(closest->b);
    if (sc.stop_on_collision) {
      finished_ = true;
      goals_reached();
      return false;
    }
  }

  // Controllers: base first, so the arms know what it carries them by.
  auto controller_start = std::chrono::steady_clock::now();
  const Eigen::Isometry3d X_W0 = base_.to_isometry();
  if (base_controller_) {
    // One push per obstacle, from its nearest base body: a base side of
    // many links (torso, wheels, head) must not push harder than one box.
    repulsions_.clear();
    repulsion_obstacles_.clear();
    for (const MonitorPair& p : near_) {
      if (p.pair_class != PairClass::kBaseObstacle) continue;
      const ObstacleHandle key = repulsion_key(p.b);
      const auto seen = std::find(repulsion_obstacles_.begin(), repulsion_obstacles_.end(), key);
      if (seen == repulsion_obstacles_.end()) {
        repulsions_.push_back(base_repulsion(p));
        repulsion_obstacles_.push_back(key);
      } else if (p.distance() < repulsions_[static_cast<std::size_t>(seen - repulsion_obstacles_.begin())].distance) {
        repulsions_[static_cast<std::size_t>(seen - repulsion_obstacles_.begin())] = base_repulsion(p);
      }
    }
    base_command_ =
        base_controller_->step(base_, sc.base.goal, repulsions_.data(), static_cast<int>(repulsions_.size()), dt);
  }
  const Eigen::Vector3d v_base_W(base_command_.linear * std::cos(base_.yaw), base_command_.linear * std::sin(base_.yaw),
                                 0.0);
  qdot_.setZero();
  for (auto& arm_ptr : arms_) {
    Arm& arm = *arm_ptr;
    if (arm.spec->hold) continue;
    const ArmGoalSpec& spec = *arm.spec;
    const Eigen::Vector3d p_ee_W = arm.controller->end_effector_position(control());
    const Eigen::Vector3d v_carried =
        v_base_W + Eigen::Vector3d(0, 0, base_command_.angular).cross(p_ee_W - X_W0.translation());
    const Eigen::Isometry3d X_WF = spec.goal_in_base_frame ? X_W0 : Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d X_FW = X_WF.inverse();
    const Eigen::Vector3d x_F = X_FW * p_ee_W;

    // Hoffmann's term from every body near the end effector's link that is
    // not part of this arm.
    arm.coupling.setZero();
    for (const MonitorPair& p : near_) {
      const bool a_tip = p.a.kind == BodyKind::kLink && p.a.link == arm.tip_link;
      const bool b_tip = p.b.kind == BodyKind::kLink && p.b.link == arm.tip_link;
      if (a_tip == b_tip) continue;
      const Body& other = a_tip ? p.b : p.a;
      if (other.kind == BodyKind::kLink && control().arm_of_link(other.link) == arm.controller->arm()) continue;
      const Eigen::Vector3d o_F = X_FW * (a_tip ? p.result.p_WB : p.result.p_WA);
      arm.coupling += obstacle_term(x_F, arm.dmp->scaled_velocity(), o_F, p.distance(), spec.obstacle_term);
    }
    arm.dmp->step(dt, arm.coupling);
    const Eigen::Vector3d v_F = arm.dmp->velocity() + spec.tracking_gain * (arm.dmp->position() - x_F);
    const Eigen::Vector3d v_W = X_WF.linear() * v_F + (spec.goal_in_base_frame ? v_carried : Eigen::Vector3d::Zero());
    arm.controller->step(control(), q_, v_W, v_carried, near_, dt, qdot_);
  }
  const double controller_us = micros_since(controller_start);

  // Integrate.
  q_ += dt * qdot_;
  if (base_controller_) base_ = integrate_unicycle(base_, base_command_, dt);
  t_ += dt;
  ++steps_;
  controller_us_sum_ += controller_us;
  summary_.controller_us_max = std::max(summary_.controller_us_max, controller_us);

  // The next state: obstacles to their place at the new t, the robot, the
  // class minima (logged now, checked for collision by the next step).
  const auto monitor_start = std::chrono::steady_clock::now();
  place_moving_obstacles();
  monitor_->update(q_, base_);
  if (perceived_) perceived_->update(q_, base_);
  sense();
  current_ = monitor_->closest_by_class();
  if (perceived_) {
    perceived_min_ = std::min(perceived_->closest(PairClass::kArmObstacle).distance(),
                              perceived_->closest(PairClass::kBaseObstacle).distance());
  } else {
    perceived_min_ = std::min(current_[static_cast<std::size_t>(PairClass::kArmObstacle)].distance(),
                              current_[static_cast<std::size_t>(PairClass::kBaseObstacle)].distance());
  }
  monitor_us += micros_since(monitor_start);
  monitor_us_sum_ += monitor_us;
  summary_.monitor_us_max = std::max(summary_.monitor_us_max, monitor_us);

  for (auto& arm : arms_) {
    const Eigen::Vector3d p = arm->controller->end_effector_position(*monitor_);
    arm->ee_velocity_W = (p - arm->last_ee_W) / dt;
    arm->last_ee_W = p;
  }
  record();
  settled_s_ = goals_reached() ? settled_s_ + dt : 0.0;
  if (settled_s_ >= sc.settle_time || t_ >= sc.duration - 0.5 * dt) finished_ = true;
  return !finished_;
}

void Simulator::record() noexcept {
  if (log_.size() + columns_.size() > log_capacity_rows_ * columns_.size()) return;  // full: never reallocate
  const Eigen::Isometry3d X_W0 = base_.to_isometry();
  log_.push_back(t_);
  log_.push_back(base_.x);
  log_.push_back(base_.y);
  log_.push_back(base_.yaw);
  log_.push_back(base_command_.linear);
  log_.push_back(base_command_.angular);
  for (const auto& arm : arms_) {
    const Eigen::Vector3d ee = arm->controller->end_effector_position(*monitor_);
    Eigen::Vector3d target = ee;
    if (arm->dmp) {
      const Eigen::Vector3d x_F = arm->dmp->position();
      target = arm->spec->goal_in_base_frame ? Eigen::Vector3d(X_W0 * x_F) : x_F;
    }
    for (int k = 0; k < 3; ++k) log_.push_back(ee[k]);
    for (int k = 0; k < 3; ++k) log_.push_back(target[k]);
    for (int k = 0; k < 3; ++k) log_.push_back(arm->ee_velocity_W[k]);
    log_.push_back(arm->coupling.norm());
    log_.push_back(arm->controller->last_repulsion_speed());
  }
  double overall = kInf;
  for (const MonitorPair& p : current_) {
    log_.push_back(p.distance());
    overall = std::min(overall, p.distance());
  }
  log_.push_back(overall);
  if (perceived_) log_.push_back(perceived_min_);
  for (const MovingObstacle& mo : moving_) {
    for (int k = 0; k < 3; ++k) log_.push_back(mo.position[k]);
  }
  for (int i = 0; i < q_.size(); ++i) log_.push_back(q_[i]);
}

SimulationSummary Simulator::run(void (*progress)(double, double, void*), void* context) {
  double next_report = 0.0;
  while (step()) {
    if (progress && t_ >= next_report) {
      progress(t_, summary_.min_clearance_m, context);
      next_report += 0.1;
    }
  }
  if (progress) progress(t_, summary_.min_clearance_m, context);
  return summary();
}

SimulationSummary Simulator::summary() const {
  SimulationSummary s = summary_;
  s.steps = steps_;
  s.simulated_s = t_;
  s.monitor_us_mean = steps_ > 0 ? monitor_us_sum_ / steps_ : 0.0;
  s.controller_us_mean = steps_ > 0 ? controller_us_sum_ / steps_ : 0.0;
  s.final_error_m = 0.0;
  bool all = true;
  for (const auto& arm : arms_) {
    ArmOutcome o{arm->spec->arm, arm->spec->hold, arm->spec->hold || arm->reached, arm->error};
    if (!arm->spec->hold) s.final_error_m = std::max(s.final_error_m, arm->error);
    all = all && o.reached;
    s.arms.push_back(o);
  }
  if (base_controller_) {
    all = all && s.base_position_error_m <= scenario_.base_position_tolerance &&
          s.base_angle_error_rad <= scenario_.base_angle_tolerance;
  }
  s.reached_goal = all && !s.collided;
  return s;
}

}  // namespace clearance
