#include "clearance/simulation/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>

namespace clearance {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// A YAML node with the path that led to it, so every error names its field.
class Field {
 public:
  Field(YAML::Node node, std::string path, const std::string* file)
      : node_(node), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& what) const {
    std::ostringstream s;
    s << *file_;
    if (node_.IsDefined() && node_.Mark().line >= 0) s << ":" << node_.Mark().line + 1;
    s << ": " << (path_.empty() ? "document" : path_) << ": " << what;
    throw ScenarioError(s.str());
  }
  bool has(const char* key) const {
    if (!node_.IsDefined() || !node_.IsMap()) return false;
    const YAML::Node child = node_[key];
    return child && !child.IsNull();
  }
  Field operator[](const char* key) const {
    const std::string path = path_.empty() ? key : path_ + "." + key;
    // Copy-construct, never assign: YAML::Node::operator= merges the whole
    // document's node set into the target's (memory::merge), which made a
    // lookup O(document) and loading a long list quadratic. A missing key
    // gives an undefined (yet valid) node: yaml-cpp's own lookup result for
    // it throws on any later use.
    if (node_.IsDefined() && node_.IsMap()) {
      const YAML::Node child = node_[key];
      if (child) return Field(child, path, file_);
    }
    return Field(YAML::Node(YAML::NodeType::Undefined), path, file_);
  }
  Field at(std::size_t i) const { return Field(node_[i], path_ + "[" + std::to_string(i) + "]", file_); }
  std::size_t size() const { return node_.size(); }
  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }

  void expect_map(std::initializer_list<const char*> allowed) const {
    if (!node_.IsDefined()) fail("is missing");
    if (!node_.IsMap()) fail("must be a mapping");
    const std::set<std::string> keys(allowed.begin(), allowed.end());
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!keys.count(key)) {
        std::string list;
        for (const char* k : allowed) list += std::string(list.empty() ? "" : ", ") + k;
        Field(kv.first, path_.empty() ? key : path_ + "." + key, file_).fail("unknown key (known: " + list + ")");
      }
    }
  }
  void expect_sequence() const {
    if (!node_.IsDefined() || !node_.IsSequence()) fail(node_.IsDefined() ? "must be a list" : "is missing");
  }
  double number() const {
    if (!node_.IsDefined()) fail("is missing");
    if (!node_.IsScalar()) fail("must be a number");
    double value = 0.0;
    if (!YAML::convert<double>::decode(node_, value)) fail("must be a number (got '" + node_.Scalar() + "')");
    if (!std::isfinite(value)) fail("must be finite");
    return value;
  }
  bool given() const { return node_.IsDefined() && !node_.IsNull(); }
  double number_or(double fallback) const { return given() ? number() : fallback; }
  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("must be positive (got " + std::to_string(v) + ")");
    return v;
  }
  double positive_or(double fallback) const { return given() ? positive() : fallback; }
  double non_negative() const {
    const double v = number();
    if (!(v >= 0.0)) fail("must be >= 0 (got " + std::to_string(v) + ")");
    return v;
  }
  double non_negative_or(double fallback) const { return given() ? non_negative() : fallback; }
  /// A coordinate of a position (m): within ±kMaxCoordinate, the shapes' range.
  double coordinate() const {
    const double v = number();
    if (!(std::abs(v) <= kMaxCoordinate)) {
      std::ostringstream s;
      s << "must be within +-" << kMaxCoordinate << " m (got " << v << ")";
      fail(s.str());
    }
    return v;
  }
  double coordinate_or(double fallback) const { return given() ? coordinate() : fallback; }
  /// An integer in [low, high].
  int integer(int low, int high) const {
    const double v = number();
    if (v != std::floor(v)) fail("must be an integer");
    if (v < low || v > high) {
      fail("must be from " + std::to_string(low) + " to " + std::to_string(high) + " (got " + node_.Scalar() + ")");
    }
    return static_cast<int>(v);
  }
  bool boolean_or(bool fallback) const {
    if (!given()) return fallback;
    bool value = false;
    if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) fail("must be true or false");
    return value;
  }
  std::string text() const {
    if (!node_.IsDefined()) fail("is missing");
    if (!node_.IsScalar()) fail("must be a string");
    return node_.Scalar();
  }
  std::string text_or(const std::string& fallback) const { return given() ? text() : fallback; }
  Eigen::Vector3d vector3() const {
    if (!node_.IsDefined()) fail("is missing");
    if (!node_.IsSequence() || node_.size() != 3) fail("must be a list of 3 numbers");
    return {at(0).number(), at(1).number(), at(2).number()};
  }
  /// A position (m): three coordinates, each within ±kMaxCoordinate.
  Eigen::Vector3d position3() const {
    if (!node_.IsDefined()) fail("is missing");
    if (!node_.IsSequence() || node_.size() != 3) fail("must be a list of 3 numbers");
    return {at(0).coordinate(), at(1).coordinate(), at(2).coordinate()};
  }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* file_;
};

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string resolve(const std::string& relative_to_file, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(relative_to_file).parent_path() / path).lexically_normal().string();
}

Eigen::Isometry3d pose_from(const Field& f) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = f["center"].vector3();
  if (f.has("rpy")) {
    const Eigen::Vector3d rpy = f["rpy"].vector3();
    X.linear() =
        (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  }
  return X;
}

template <typename Build>
Shape checked_shape(const Field& f, Build&& build) {
  try {
    return build();
  } catch (const ScenarioError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    f.fail(e.what());
  }
}

Shape read_shape(const Field& o) {
  int kinds = 0;
  for (const char* k : {"sphere", "capsule", "box", "halfspace"}) kinds += o.has(k);
  if (kinds != 1) o.fail("needs exactly one of sphere, capsule, box, halfspace");
  if (o.has("sphere")) {
    const Field s = o["sphere"];
    s.expect_map({"center", "radius"});
    return checked_shape(s, [&] { return Shape(Sphere(s["center"].vector3(), s["radius"].number())); });
  }
  if (o.has("capsule")) {
    const Field c = o["capsule"];
    c.expect_map({"p", "q", "radius"});
    return checked_shape(c, [&] { return Shape(Capsule(c["p"].vector3(), c["q"].vector3(), c["radius"].number())); });
  }
  if (o.has("box")) {
    const Field b = o["box"];
    b.expect_map({"center", "rpy", "size"});
    return checked_shape(b, [&] { return Shape(Box(pose_from(b), 0.5 * b["size"].vector3())); });
  }
  const Field h = o["halfspace"];
  h.expect_map({"normal", "offset"});
  return checked_shape(h, [&] { return Shape(Halfspace(h["normal"].vector3(), h["offset"].number())); });
}

BasePose read_base_pose(const Field& f) {
  f.expect_map({"x", "y", "yaw", "yaw_deg"});
  BasePose pose{f["x"].coordinate_or(0.0), f["y"].coordinate_or(0.0), f["yaw"].number_or(0.0)};
  if (f.has("yaw_deg")) {
    if (f.has("yaw")) f.fail("give yaw or yaw_deg, not both");
    pose.yaw = f["yaw_deg"].number() * kPi / 180.0;
  }
  return pose;
}

void read_dmp(const Field& f, DmpParameters& p) {
  f.expect_map({"K", "D", "alpha", "basis_functions"});
  p.K = f["K"].positive_or(p.K);
  p.D = f.has("D") ? f["D"].number() : 2.0 * std::sqrt(p.K);  // critically damped unless given
  if (p.D < 0) f["D"].fail("must be >= 0");
  p.alpha = f["alpha"].positive_or(p.alpha);
  if (f.has("basis_functions")) p.basis_functions = f["basis_functions"].integer(1, kDmpMaxBasisFunctions);
}

void read_obstacle_term(const Field& f, ObstacleTermParameters& p) {
  f.expect_map({"gamma", "beta", "influence_distance"});
  p.gamma = f["gamma"].non_negative_or(p.gamma);
  p.beta = f["beta"].non_negative_or(p.beta);
  p.influence_distance = f["influence_distance"].positive_or(p.influence_distance);
}

void read_arm_controller(const Field& f, ArmControllerParameters& p, double& tracking_gain) {
  f.expect_map(
      {"damping", "repulsion_damping", "repulsion_distance", "repulsion_speed", "joint_limit_margin", "tracking_gain"});
  p.damping = f["damping"].positive_or(p.damping);
  p.repulsion_damping = f["repulsion_damping"].positive_or(p.repulsion_damping);
  p.repulsion_distance = f["repulsion_distance"].positive_or(p.repulsion_distance);
  p.repulsion_speed = f["repulsion_speed"].positive_or(p.repulsion_speed);
  p.joint_limit_margin = f["joint_limit_margin"].non_negative_or(p.joint_limit_margin);
  tracking_gain = f["tracking_gain"].positive_or(tracking_gain);
}

void read_base_controller(const Field& f, BaseControllerParameters& p) {
  f.expect_map({"attraction_gain", "repulsion_gain", "influence_distance", "heading_gain", "max_linear_velocity",
                "max_angular_velocity", "max_linear_acceleration", "max_angular_acceleration", "position_tolerance",
                "angle_tolerance_deg", "final_approach_distance", "tangential_angle"});
  p.attraction_gain = f["attraction_gain"].positive_or(p.attraction_gain);
  p.repulsion_gain = f["repulsion_gain"].non_negative_or(p.repulsion_gain);
  p.influence_distance = f["influence_distance"].positive_or(p.influence_distance);
  p.heading_gain = f["heading_gain"].positive_or(p.heading_gain);
  p.max_linear_velocity = f["max_linear_velocity"].positive_or(p.max_linear_velocity);
  p.max_angular_velocity = f["max_angular_velocity"].positive_or(p.max_angular_velocity);
  p.max_linear_acceleration = f["max_linear_acceleration"].positive_or(p.max_linear_acceleration);
  p.max_angular_acceleration = f["max_angular_acceleration"].positive_or(p.max_angular_acceleration);
  p.position_tolerance = f["position_tolerance"].positive_or(p.position_tolerance);
  if (f.has("angle_tolerance_deg")) p.angle_tolerance = f["angle_tolerance_deg"].positive() * kPi / 180.0;
  p.final_approach_distance = f["final_approach_distance"].positive_or(p.final_approach_distance);
  p.tangential_angle = f["tangential_angle"].non_negative_or(p.tangential_angle);
  if (!(p.tangential_angle < kPi / 2)) f["tangential_angle"].fail("must be below pi/2 rad");
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  Scenario sc;
  sc.file = path;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(path + ": cannot open the scenario file");
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  const Field doc(root, "", &sc.file);
  doc.expect_map({"name", "description", "robot", "simulation", "start", "obstacles", "obstacle_files", "sensor", "arms",
                  "base", "tolerances"});
  sc.name = doc["name"].text_or(fs::path(path).stem().string());
  sc.description = doc["description"].text_or("");

  const Field robot = doc["robot"];
  robot.expect_map({"urdf", "srdf", "package_paths", "arms"});
  sc.urdf = resolve(path, robot["urdf"].text());
  if (!fs::is_regular_file(sc.urdf)) robot["urdf"].fail("no such file: " + sc.urdf);
  if (robot.has("srdf")) {
    sc.srdf = resolve(path, robot["srdf"].text());
    if (!fs::is_regular_file(sc.srdf)) robot["srdf"].fail("no such file: " + sc.srdf);
  }
  if (robot.has("package_paths")) {
    const Field package_paths = robot["package_paths"];
    package_paths.expect_sequence();
    for (std::size_t i = 0; i < package_paths.size(); ++i) {
      sc.package_paths.push_back(resolve(path, package_paths.at(i).text()));
    }
  }
  if (robot.has("arms")) {
    const Field arms = robot["arms"];
    arms.expect_sequence();
    for (std::size_t i = 0; i < arms.size(); ++i) {
      const Field a = arms.at(i);
      a.expect_map({"name", "root_link"});
      sc.monitor.arms.push_back({a["name"].text(), a["root_link"].text()});
    }
  }

  if (doc.has("simulation")) {
    const Field sim = doc["simulation"];
    sim.expect_map({"dt", "duration", "settle_time", "stop_on_collision"});
    sc.dt = sim["dt"].positive_or(sc.dt);
    sc.duration = sim["duration"].positive_or(sc.duration);
    sc.settle_time = sim["settle_time"].number_or(sc.settle_time);
    if (sc.settle_time < 0) sim["settle_time"].fail("must be >= 0");
    sc.stop_on_collision = sim["stop_on_collision"].boolean_or(sc.stop_on_collision);
    if (sc.duration / sc.dt > 1e7) sim.fail("duration / dt exceeds 1e7 steps");
  }

  if (doc.has("start")) {
    const Field start = doc["start"];
    start.expect_map({"base", "joints"});
    if (start.has("base")) sc.start_base = read_base_pose(start["base"]);
    if (start.has("joints")) {
      const Field joints = start["joints"];
      if (!joints.node().IsDefined() || !joints.node().IsMap()) {
        joints.fail("must be a mapping of joint name to value (rad or m)");
      }
      for (const auto& kv : joints.node()) {
        // The value from the iterator: a lookup by name would make this
        // quadratic in the number of joints.
        const std::string name = kv.first.as<std::string>();
        sc.start_joints[name] = Field(kv.second, joints.path() + "." + name, &sc.file).number();
      }
    }
  }

  if (doc.has("obstacles")) {
    const Field list = doc["obstacles"];
    list.expect_sequence();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Field o = list.at(i);
      o.expect_map({"name", "sphere", "capsule", "box", "halfspace", "path"});
      ObstacleSpec spec;
      spec.name = o["name"].text_or("obstacle " + std::to_string(i));
      spec.shape_W = read_shape(o);
      if (o.has("path")) {
        const Field p = o["path"];
        p.expect_map({"waypoints", "speed", "loop"});
        if (std::holds_alternative<Halfspace>(spec.shape_W)) p.fail("a half-space cannot move");
        p["waypoints"].expect_sequence();
        const Field waypoints = p["waypoints"];
        for (std::size_t k = 0; k < waypoints.size(); ++k) spec.path.push_back(waypoints.at(k).position3());
        if (spec.path.empty()) p["waypoints"].fail("needs at least one waypoint");
        spec.speed = p["speed"].positive();
        spec.loop = p["loop"].boolean_or(false);
      }
      sc.obstacles.push_back(std::move(spec));
    }
  }

  if (doc.has("obstacle_files")) {
    const Field list = doc["obstacle_files"];
    list.expect_sequence();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Field o = list.at(i);
      o.expect_map({"name", "file", "radius"});
      ObstacleFileSpec spec;
      spec.file = resolve(sc.file, o["file"].text());
      const std::string extension = lowercase(fs::path(spec.file).extension().string());
      if (extension == ".bt" || extension == ".ot") {
        spec.octomap = true;
        if (o.has("radius")) o["radius"].fail("is for point clouds, not OctoMaps");
      } else if (extension != ".pcd" && extension != ".ply") {
        o["file"].fail("must end in .pcd, .ply (point clouds), .bt or .ot (OctoMaps), got '" + spec.file + "'");
      }
      std::error_code ec;
      if (!fs::is_regular_file(spec.file, ec)) o["file"].fail("'" + spec.file + "' is not a readable file");
      spec.radius = o["radius"].non_negative_or(0.0);
      if (!(spec.radius <= kMaxShapeSize)) o["radius"].fail("must be at most 10000 m");
      spec.name = o["name"].text_or(fs::path(spec.file).filename().string());
      for (const ObstacleFileSpec& other : sc.obstacle_files) {
        if (other.name == spec.name) o["name"].fail("'" + spec.name + "' is used twice");
      }
      if (spec.name == "sensor") o["name"].fail("'sensor' is the name of the sensor's set");
      sc.obstacle_files.push_back(std::move(spec));
    }
  }

  if (doc.has("sensor")) {
    const Field f = doc["sensor"];
    f.expect_map({"type", "link", "xyz", "rpy", "width", "height", "fov", "beams", "angle_min", "angle_max",
                  "max_range", "noise", "rate", "radius", "self_filter_padding", "seed"});
    SensorSpec& s = sc.sensor;
    s.enabled = true;
    const std::string type = f["type"].text();
    if (type != "camera" && type != "lidar") f["type"].fail("must be camera or lidar (got '" + type + "')");
    s.lidar = type == "lidar";
    s.link = f["link"].text();
    if (f.has("xyz")) s.X_LS.translation() = f["xyz"].position3();
    if (f.has("rpy")) {
      const Eigen::Vector3d rpy = f["rpy"].vector3();
      s.X_LS.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
    }
    static const char* const kCameraKeys[] = {"width", "height", "fov"};
    static const char* const kLidarKeys[] = {"beams", "angle_min", "angle_max"};
    for (const char* key : s.lidar ? kCameraKeys : kLidarKeys) {
      if (f.has(key)) f[key].fail(std::string("is not a ") + (s.lidar ? "lidar" : "camera") + " setting");
    }
    if (f.has("width")) s.width = f["width"].integer(1, 4096);
    if (f.has("height")) s.height = f["height"].integer(1, 4096);
    s.fov = f["fov"].positive_or(s.fov);
    if (!(s.fov < kPi)) f["fov"].fail("must be below pi rad");
    if (f.has("beams")) s.beams = f["beams"].integer(1, 100000);
    s.angle_min = f["angle_min"].number_or(s.angle_min);
    s.angle_max = f["angle_max"].number_or(s.angle_max);
    if (!(s.angle_min <= s.angle_max) || !(s.angle_max - s.angle_min <= 2.0 * kPi)) {
      f["angle_max"].fail("must be at least angle_min and at most 2 pi rad beyond it");
    }
    s.max_range = f["max_range"].positive_or(s.max_range);
    if (!(s.max_range <= kMaxCoordinate)) f["max_range"].fail("must be at most 100000 m");
    s.noise = f["noise"].non_negative_or(s.noise);
    s.rate = f["rate"].positive_or(s.rate);
    s.radius = f["radius"].non_negative_or(s.radius);
    if (!(s.radius <= kMaxShapeSize)) f["radius"].fail("must be at most 10000 m");
    s.self_filter_padding = f["self_filter_padding"].non_negative_or(s.self_filter_padding);
    if (f.has("seed")) s.seed = f["seed"].integer(0, 2147483647);
  }

  if (doc.has("arms")) {
    const Field list = doc["arms"];
    list.expect_sequence();
    std::map<std::string, std::size_t> first_entry;  // arm name -> index in the list
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Field a = list.at(i);
      a.expect_map({"arm", "end_effector_link", "hold", "goal", "frame", "via", "duration", "dmp", "obstacle_term",
                    "controller"});
      ArmGoalSpec spec;
      spec.arm = a["arm"].text();
      const auto [it, inserted] = first_entry.emplace(spec.arm, i);
      if (!inserted) {
        const Field first = list.at(it->second);
        const int line = first.node().Mark().line;
        a["arm"].fail("arm '" + spec.arm + "' is already given by arms[" + std::to_string(it->second) + "]" +
                      (line >= 0 ? " (line " + std::to_string(line + 1) + ")" : "") +
                      "; list each arm once (one goal per arm)");
      }
      spec.end_effector_link = a["end_effector_link"].text();
      spec.hold = a["hold"].boolean_or(false);
      if (!spec.hold) {
        spec.goal = a["goal"].position3();
        const std::string frame = a["frame"].text_or("world");
        if (frame != "world" && frame != "base") a["frame"].fail("must be 'world' or 'base'");
        spec.goal_in_base_frame = frame == "base";
        if (a.has("via")) {
          const Field via = a["via"];
          via.expect_sequence();
          for (std::size_t k = 0; k < via.size(); ++k) spec.via.push_back(via.at(k).position3());
        }
        spec.duration = a["duration"].positive_or(spec.duration);
      }
      if (a.has("dmp")) read_dmp(a["dmp"], spec.dmp);
      if (a.has("obstacle_term")) read_obstacle_term(a["obstacle_term"], spec.obstacle_term);
      if (a.has("controller")) read_arm_controller(a["controller"], spec.controller, spec.tracking_gain);
      sc.arms.push_back(std::move(spec));
    }
  }

  if (doc.has("base")) {
    const Field b = doc["base"];
    b.expect_map({"goal", "controller"});
    sc.base.enabled = true;
    sc.base.goal = read_base_pose(b["goal"]);
    if (b.has("controller")) read_base_controller(b["controller"], sc.base.controller);
  }

  if (doc.has("tolerances")) {
    const Field t = doc["tolerances"];
    t.expect_map({"arm", "base_position", "base_angle_deg"});
    sc.arm_tolerance = t["arm"].positive_or(sc.arm_tolerance);
    sc.base_position_tolerance = t["base_position"].positive_or(sc.base_position_tolerance);
    if (t.has("base_angle_deg")) sc.base_angle_tolerance = t["base_angle_deg"].positive() * kPi / 180.0;
  }
  return sc;
}

}  // namespace clearance
