#include "scene_page.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "clearance/robot/kinematics.h"
#include "clearance/robot/mesh_loader.h"
#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"
#include "viewer_bundle.h"

namespace clearance::viewer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
/// Slider range of a prismatic joint without limits (m).
constexpr double kUnlimitedPrismaticRange = 1.0;
/// Rows of the log the clearance plot and the paths keep.
constexpr int kMaxPlotRows = 2000;

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

/// A pose as {"p": [x, y, z], "quat": [x, y, z, w]} (three.js's quaternion order).
json pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond quat(X.linear());
  return {{"p", vec3(X.translation())}, {"quat", {quat.x(), quat.y(), quat.z(), quat.w()}}};
}

/// A shape in whatever frame its fields are in (W for obstacles, L for a
/// link's elements).
json shape_json(const Shape& shape) {
  if (const auto* s = std::get_if<Sphere>(&shape)) {
    return {{"type", "sphere"}, {"center", vec3(s->p_WC)}, {"radius", s->radius}};
  }
  if (const auto* c = std::get_if<Capsule>(&shape)) {
    return {{"type", "capsule"}, {"p", vec3(c->p_WP)}, {"q", vec3(c->p_WQ)}, {"radius", c->radius}};
  }
  if (const auto* b = std::get_if<Box>(&shape)) {
    json j = pose_json(b->X_WB);
    return {{"type", "box"}, {"center", j["p"]}, {"quat", j["quat"]}, {"half_extents", vec3(b->half_extents)}};
  }
  const auto& h = std::get<Halfspace>(shape);
  return {{"type", "halfspace"}, {"normal", vec3(h.n_W)}, {"offset", h.offset}};
}

std::string base64(const void* data, std::size_t size) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < size ? bytes[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < size ? bytes[i + 2] : 0;
    const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += kDigits[(triple >> 18) & 63];
    out += kDigits[(triple >> 12) & 63];
    out += i + 1 < size ? kDigits[(triple >> 6) & 63] : '=';
    out += i + 2 < size ? kDigits[triple & 63] : '=';
  }
  return out;
}

/// How tight an element's fit is: its volume over the least a convex shape
/// holding its source can have (the mesh's hull, the cylinder itself); 1 for
/// spheres and boxes given as such.
json tightness(const CollisionElement& e) {
  if (e.source == GeometrySource::kMesh) {
    return e.mesh_hull_volume > 0.0 ? json(e.primitive_volume / e.mesh_hull_volume) : json(nullptr);
  }
  if (e.source == GeometrySource::kCylinder) {
    return e.source_volume > 0.0 ? json(e.primitive_volume / e.source_volume) : json(nullptr);
  }
  return 1.0;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

/// The URDF `<collision>` origins X_LC of each link's elements, for placing
/// their meshes: origins[link][element], NaN-translated where unknown.
/// Elements follow the URDF's collisions in order, part_count per collision
/// (urdf_loader.h).
std::vector<std::vector<Eigen::Isometry3d>> collision_origins(const RobotModel& model, const std::string& urdf_path,
                                                              std::vector<std::string>& notes) {
  Eigen::Isometry3d unknown = Eigen::Isometry3d::Identity();
  unknown.translation().setConstant(std::numeric_limits<double>::quiet_NaN());
  std::vector<std::vector<Eigen::Isometry3d>> out;
  for (const Link& link : model.links()) out.emplace_back(link.collisions.size(), unknown);
  if (urdf_path.empty()) return out;
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDFFile(urdf_path);
  } catch (const std::exception&) {
    urdf = nullptr;
  }
  if (!urdf) {
    notes.push_back(urdf_path + ": could not be read again to place the collision meshes; primitives only");
    return out;
  }
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const Link& link = model.links()[l];
    const urdf::LinkConstSharedPtr u = urdf->getLink(link.name);
    if (!u) continue;
    std::size_t e = 0;
    for (const auto& c : u->collision_array) {
      if (e >= link.collisions.size() || !c) break;
      const int parts = std::max(1, link.collisions[e].part_count);
      for (int p = 0; p < parts && e < link.collisions.size(); ++p, ++e) out[l][e] = to_isometry(c->origin);
    }
  }
  return out;
}

/// One mesh for the page: vertices in the link frame as little-endian
/// float32, triangles as uint32, both base64.
json mesh_json(const TriangleMesh& mesh, const Eigen::Isometry3d& X_LC) {
  std::vector<float> positions;
  positions.reserve(mesh.vertices.size() * 3);
  for (const Eigen::Vector3d& p_C : mesh.vertices) {
    const Eigen::Vector3d p_L = X_LC * p_C;
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(p_L[k]));
  }
  std::vector<std::uint32_t> indices(mesh.triangles.begin(), mesh.triangles.end());
  return {{"positions", base64(positions.data(), positions.size() * sizeof(float))},
          {"indices", base64(indices.data(), indices.size() * sizeof(std::uint32_t))},
          {"triangles", indices.size() / 3}};
}

/// The robot's links, joints, body groups and meshes: what the page needs to
/// draw the robot at any configuration (its own forward kinematics).
json robot_json(const Monitor& monitor, const std::string& urdf_path, long max_mesh_triangles,
                std::vector<std::string>& notes) {
  const RobotModel& model = monitor.model();
  const auto origins = collision_origins(model, urdf_path, notes);
  json groups = json::array({"base"});
  for (const std::string& arm : monitor.arm_names()) groups.push_back(arm);
  json meshes = json::array();
  long triangles_left = max_mesh_triangles;
  json links = json::array();
  int elements_total = 0;
  for (int l = 0; l < model.num_links(); ++l) {
    const Link& link = model.links()[static_cast<std::size_t>(l)];
    json elements = json::array();
    int mesh_of_collision = -1;
    for (std::size_t e = 0; e < link.collisions.size(); ++e) {
      const CollisionElement& c = link.collisions[e];
      json j = {{"name", c.name},
                {"shape", shape_json(c.shape_L)},
                {"source", geometry_source_name(c.source)},
                {"tightness", tightness(c)},
                {"mesh", -1}};
      if (c.source == GeometrySource::kMesh) {
        j["mesh_file"] = c.mesh_file;
        if (c.part_index == 0) {
          mesh_of_collision = -1;
          const Eigen::Isometry3d& X_LC = origins[static_cast<std::size_t>(l)][e];
          std::string why;
          if (!X_LC.translation().allFinite()) {
            why = "its <collision> origin is unknown";
          } else {
            try {
              const TriangleMesh mesh = load_mesh(c.mesh_file, c.mesh_scale);
              const long count = static_cast<long>(mesh.triangles.size() / 3);
              if (count > triangles_left) {
                why = std::to_string(count) + " triangles would pass the page's limit of " +
                      std::to_string(max_mesh_triangles);
              } else {
                triangles_left -= count;
                mesh_of_collision = static_cast<int>(meshes.size());
                json m = mesh_json(mesh, X_LC);
                m["file"] = c.mesh_file;
                meshes.push_back(std::move(m));
              }
            } catch (const std::exception& error) {
              why = error.what();
            }
          }
          if (!why.empty()) {
            const std::string collision = c.part_count > 1 ? c.name.substr(0, c.name.rfind('#')) : c.name;
            notes.push_back("link '" + link.name + "' collision '" + collision + "': mesh " + c.mesh_file +
                            " not drawn (" + why + "); its primitive is");
          }
        }
        // The parts of one mesh fit share it: drawn once, under part 0.
        j["mesh"] = c.part_index == 0 ? mesh_of_collision : -1;
      }
      elements.push_back(std::move(j));
      ++elements_total;
    }
    const int arm = monitor.arm_of_link(l);
    links.push_back({{"name", link.name},
                     {"parent_joint", link.parent_joint},
                     {"group", arm + 1},
                     {"elements", std::move(elements)}});
  }
  json joints = json::array();
  for (const Joint& j : model.joints()) {
    joints.push_back({{"name", j.name},
                      {"type", joint_type_name(j.type)},
                      {"parent", j.parent_link},
                      {"child", j.child_link},
                      {"origin", pose_json(j.X_PJ)},
                      {"axis", vec3(j.axis_J)},
                      {"q_index", j.q_index},
                      {"lower", number_or_null(j.limits.lower)},
                      {"upper", number_or_null(j.limits.upper)}});
  }
  return {{"name", model.name()},
          {"groups", groups},
          {"links", links},
          {"joints", joints},
          {"meshes", meshes},
          {"num_elements", elements_total},
          {"num_positions", model.num_positions()}};
}

/// Names the page shows for a body: "link / element" or the obstacle's name.
class BodyNames {
 public:
  explicit BodyNames(const Monitor& monitor) : monitor_(monitor) {}
  void add_obstacle(ObstacleHandle handle, const std::string& name) { obstacles_[handle.id] = name; }
  std::string operator()(const Body& body) const {
    if (body.kind == BodyKind::kLink) {
      const Link& link = monitor_.model().links()[static_cast<std::size_t>(body.link)];
      if (link.collisions.size() == 1) return link.name;
      return link.name + " / " + link.collisions[static_cast<std::size_t>(body.element)].name;
    }
    if (body.kind == BodyKind::kObstacle) {
      const auto it = obstacles_.find(body.obstacle.id);
      return it == obstacles_.end() ? monitor_.body_name(body) : "obstacle " + it->second;
    }
    return "none";
  }

 private:
  const Monitor& monitor_;
  std::map<int, std::string> obstacles_;
};

/// The closest pair of each class at the monitor's current state; null for a
/// class without pairs.
json pairs_json(const Monitor& monitor, const BodyNames& names) {
  json pairs = json::array();
  for (const MonitorPair& p : monitor.closest_by_class()) {
    if (!p.found() || !std::isfinite(p.distance())) {
      pairs.push_back(nullptr);
      continue;
    }
    pairs.push_back({{"d", p.distance()},
                     {"a", vec3(p.result.p_WA)},
                     {"b", vec3(p.result.p_WB)},
                     {"na", names(p.a)},
                     {"nb", names(p.b)}});
  }
  return pairs;
}

json classes_json() {
  json classes = json::array();
  for (int c = 0; c < kNumPairClasses; ++c) classes.push_back(pair_class_name(static_cast<PairClass>(c)));
  return classes;
}

/// The monitor's link poses, for the page's check of its own kinematics.
json link_poses_json(const Monitor& monitor) {
  json poses = json::array();
  for (const Eigen::Isometry3d& X_WL : monitor.state().X_WL) poses.push_back(pose_json(X_WL));
  return poses;
}

json q_json(const Eigen::VectorXd& q) {
  json out = json::array();
  for (Eigen::Index i = 0; i < q.size(); ++i) out.push_back(q[i]);
  return out;
}

std::string html_page(const std::string& title, const json& scene) {
  if (!bundle_available()) {
    throw ViewerError(
        "the viewer's script bundle was not built (Node or web/node_modules missing when clearance was "
        "configured: run scripts/install-deps.sh and configure again)");
  }
  std::string data = scene.dump(-1, ' ', false, json::error_handler_t::replace);
  // Inside <script>, "</" could end the element early; "<\/" is the same JSON.
  for (std::size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 3)) {
    data.replace(at, 2, "<\\/");
  }
  std::string escaped_title;
  for (const char ch : title) {
    switch (ch) {
      case '<':
        escaped_title += "&lt;";
        break;
      case '>':
        escaped_title += "&gt;";
        break;
      case '&':
        escaped_title += "&amp;";
        break;
      default:
        escaped_title += ch;
    }
  }
  std::string html;
  html.reserve(data.size() + viewer_bundle_size() + 1024);
  html +=
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      // Nothing but what the page holds: no request leaves it.
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
      "style-src 'unsafe-inline'; img-src data: blob:\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>";
  html += escaped_title;
  html += "</title>\n</head>\n<body>\n<script id=\"clearance-scene\" type=\"application/json\">";
  html += data;
  html += "</script>\n<script>\n";
  html.append(viewer_bundle(), viewer_bundle_size());
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

/// Where the simulator puts a moving obstacle's path (its reference point,
/// as simulator.cpp's reference_point): sphere centre, capsule core middle,
/// box centre.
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

/// Column lookup of a log, naming the missing column.
class Columns {
 public:
  explicit Columns(const TrajectoryLog& log) : log_(log) {
    for (std::size_t c = 0; c < log.columns.size(); ++c) index_[log.columns[c]] = static_cast<int>(c);
  }
  int find(const std::string& name) const {
    const auto it = index_.find(name);
    return it == index_.end() ? -1 : it->second;
  }
  int require(const std::string& name) const {
    const int c = find(name);
    if (c < 0) throw ViewerError("trajectory: no column '" + name + "'");
    return c;
  }
  double at(int row, int column) const {
    return log_.values[static_cast<std::size_t>(row) * log_.columns.size() + static_cast<std::size_t>(column)];
  }

 private:
  const TrajectoryLog& log_;
  std::map<std::string, int> index_;
};

/// Rows kept for the plot and paths: every stride-th and the last.
std::vector<int> plot_rows(int rows) {
  std::vector<int> out;
  const int stride = std::max(1, (rows + kMaxPlotRows - 1) / kMaxPlotRows);
  for (int r = 0; r < rows; r += stride) out.push_back(r);
  if (out.empty() || out.back() != rows - 1) out.push_back(rows - 1);
  return out;
}

std::vector<int> frame_rows(const TrajectoryLog& log, const Columns& columns, int max_frames) {
  const int rows = log.rows();
  std::vector<int> out;
  const int count = std::min(rows, std::max(2, max_frames));
  for (int k = 0; k < count; ++k) {
    out.push_back(count == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(k) * (rows - 1) / (count - 1))));
  }
  const int min_column = columns.find("clearance_min");
  if (min_column >= 0) {
    int best = -1;
    for (int r = 0; r < rows; ++r) {
      const double v = columns.at(r, min_column);
      if (std::isfinite(v) && (best < 0 || v < columns.at(best, min_column))) best = r;
    }
    if (best >= 0) out.push_back(best);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

bool bundle_available() noexcept { return viewer_bundle_size() > 0; }

std::string robot_page(const RobotModel& model, const MonitorOptions& monitor_options,
                       const RobotPageOptions& options) {
  if (options.samples_per_joint < 2) {
    throw ViewerError("samples_per_joint: " + std::to_string(options.samples_per_joint) + " (at least 2)");
  }
  Monitor monitor(model, monitor_options);
  const RobotModel& m = monitor.model();
  Eigen::VectorXd q0 = options.q.size() == 0 ? m.home_configuration() : options.q;
  if (q0.size() != m.num_positions()) {
    throw ViewerError("q: " + std::to_string(q0.size()) + " values for robot '" + m.name() + "' with " +
                      std::to_string(m.num_positions()) + " movable joints");
  }
  for (Eigen::Index i = 0; i < q0.size(); ++i) {
    if (!std::isfinite(q0[i])) {
      throw ViewerError("q[" + std::to_string(i) + "] (joint " +
                        m.joints()[static_cast<std::size_t>(m.joint_of_position(static_cast<int>(i)))].name +
                        "): not finite");
    }
  }
  std::vector<std::string> notes;
  json scene = {{"format", "clearance-scene"}, {"version", 1}, {"kind", "robot"}};
  scene["title"] = options.title.empty() ? "clearance: " + m.name() : options.title;
  scene["robot"] = robot_json(monitor, options.urdf_path, options.max_mesh_triangles, notes);
  scene["classes"] = classes_json();
  scene["obstacles"] = json::array();
  const BodyNames names(monitor);

  json frames = json::array();
  const auto add_frame = [&](const Eigen::VectorXd& q) {
    monitor.update_checked(q, BasePose{});
    frames.push_back({{"t", nullptr},
                      {"q", q_json(q)},
                      {"base", {0.0, 0.0, 0.0}},
                      {"obstacles", json::array()},
                      {"pairs", pairs_json(monitor, names)},
                      {"points", json::array()}});
    return static_cast<int>(frames.size()) - 1;
  };
  add_frame(q0);
  scene["check"] = {{"frame", 0}, {"X_WL", link_poses_json(monitor)}};

  json sliders = json::array();
  for (int i = 0; i < m.num_positions(); ++i) {
    const Joint& joint = m.joints()[static_cast<std::size_t>(m.joint_of_position(i))];
    double lower = joint.limits.lower, upper = joint.limits.upper;
    if (!std::isfinite(lower) || !std::isfinite(upper)) {
      const double half = joint.type == JointType::kPrismatic ? kUnlimitedPrismaticRange : kPi;
      lower = std::isfinite(lower) ? lower : std::min(q0[i], 0.0) - half;
      upper = std::isfinite(upper) ? upper : std::max(q0[i], 0.0) + half;
    }
    std::vector<double> values;
    for (int k = 0; k < options.samples_per_joint; ++k) {
      values.push_back(lower + (upper - lower) * k / (options.samples_per_joint - 1));
    }
    values.push_back(q0[i]);
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    json frame_of = json::array();
    int initial = 0;
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (values[k] == q0[i]) {
        initial = static_cast<int>(k);
        frame_of.push_back(0);
        continue;
      }
      Eigen::VectorXd q = q0;
      q[i] = values[k];
      frame_of.push_back(add_frame(q));
    }
    sliders.push_back({{"joint", joint.name},
                       {"q_index", i},
                       {"type", joint_type_name(joint.type)},
                       {"values", values},
                       {"frames", frame_of},
                       {"initial", initial}});
  }
  scene["frames"] = std::move(frames);
  scene["sliders"] = std::move(sliders);
  scene["paths"] = json::object();
  scene["plot"] = nullptr;
  scene["collision"] = nullptr;
  scene["notes"] = notes;
  return html_page(scene["title"].get<std::string>(), scene);
}

TrajectoryLog read_trajectory_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ViewerError(path + ": cannot be read (no trajectory: run `clearance simulate` first)");
  TrajectoryLog log;
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw ViewerError(path + ": empty (no header line)");
  {
    std::stringstream header(line);
    std::string name;
    while (std::getline(header, name, ',')) log.columns.push_back(name);
  }
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::size_t cells = 0;
    std::size_t start = 0;
    while (true) {
      const std::size_t end = line.find(',', start);
      const std::string cell = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!cell.empty()) {
        char* stop = nullptr;
        v = std::strtod(cell.c_str(), &stop);
        if (stop == cell.c_str() || *stop != '\0') {
          throw ViewerError(path + ":" + std::to_string(line_number) + ": '" + cell + "' is not a number");
        }
      }
      log.values.push_back(v);
      ++cells;
      if (end == std::string::npos) break;
      start = end + 1;
    }
    if (cells != log.columns.size()) {
      throw ViewerError(path + ":" + std::to_string(line_number) + ": " + std::to_string(cells) +
                        " cells, the header has " + std::to_string(log.columns.size()));
    }
  }
  if (log.rows() == 0) throw ViewerError(path + ": no rows after the header");
  return log;
}

std::string simulation_page(const Scenario& scenario, const TrajectoryLog& log, const json& summary,
                            const SimulationPageOptions& options) {
  if (log.rows() == 0) throw ViewerError("trajectory: no rows");
  RobotModel model = load_urdf(scenario.urdf, UrdfOptions{scenario.package_paths});
  if (!scenario.srdf.empty()) model = apply_srdf(model, scenario.srdf);
  Monitor monitor(std::move(model), scenario.monitor);
  const RobotModel& m = monitor.model();
  BodyNames names(monitor);

  const Columns columns(log);
  const int t_column = columns.require("t");
  const int base_columns[3] = {columns.require("base_x"), columns.require("base_y"), columns.require("base_yaw")};
  std::vector<int> q_columns;
  for (int i = 0; i < m.num_positions(); ++i) {
    q_columns.push_back(columns.require("q_" + m.joints()[static_cast<std::size_t>(m.joint_of_position(i))].name));
  }

  json obstacles = json::array();
  std::vector<ObstacleHandle> moving_handles;
  std::vector<const ObstacleSpec*> moving_specs;
  std::vector<std::array<int, 3>> moving_columns;
  for (const ObstacleSpec& o : scenario.obstacles) {
    const ObstacleHandle h = monitor.add_obstacle(o.shape_W);
    names.add_obstacle(h, o.name);
    int moving = -1;
    if (!o.path.empty()) {
      moving = static_cast<int>(moving_handles.size());
      const std::string prefix = "obstacle" + std::to_string(moving);
      moving_columns.push_back(
          {columns.require(prefix + "_x"), columns.require(prefix + "_y"), columns.require(prefix + "_z")});
      moving_handles.push_back(h);
      moving_specs.push_back(&o);
    }
    json shape = shape_json(o.shape_W);
    obstacles.push_back(
        {{"name", o.name}, {"shape", shape}, {"moving", moving}, {"reference", vec3(reference_point(o.shape_W))}});
  }

  std::vector<std::string> notes;
  json scene = {{"format", "clearance-scene"}, {"version", 1}, {"kind", "simulation"}};
  scene["title"] = "clearance simulate: " + scenario.name;
  scene["description"] = scenario.description;
  scene["robot"] = robot_json(monitor, scenario.urdf, options.max_mesh_triangles, notes);
  scene["classes"] = classes_json();
  scene["obstacles"] = obstacles;

  if (!scenario.obstacle_files.empty()) {
    notes.push_back(
        "the scenario's obstacle files (point clouds, OctoMaps) are not drawn, and the distances shown "
        "leave them out");
  }
  // The last scan at or before time t, as a flat [x, y, z, ...] list.
  const auto points_at = [&options](double t) {
    json flat = json::array();
    const SensorFrame* scan = nullptr;
    for (const SensorFrame& f : options.sensor_frames) {
      if (f.t <= t + 1e-9) scan = &f;
    }
    if (!scan || scan->points_W.empty()) return flat;
    const std::size_t stride = (scan->points_W.size() + kMaxPointsPerFrame - 1) / kMaxPointsPerFrame;
    for (std::size_t i = 0; i < scan->points_W.size(); i += stride) {
      for (int k = 0; k < 3; ++k) flat.push_back(static_cast<float>(scan->points_W[i][k]));
    }
    return flat;
  };

  json frames = json::array();
  Eigen::VectorXd q(m.num_positions());
  bool first = true;
  for (const int r : frame_rows(log, columns, options.max_frames)) {
    for (int i = 0; i < m.num_positions(); ++i) q[i] = columns.at(r, q_columns[static_cast<std::size_t>(i)]);
    const BasePose base{columns.at(r, base_columns[0]), columns.at(r, base_columns[1]), columns.at(r, base_columns[2])};
    json positions = json::array();
    for (std::size_t k = 0; k < moving_handles.size(); ++k) {
      const Eigen::Vector3d p(columns.at(r, moving_columns[k][0]), columns.at(r, moving_columns[k][1]),
                              columns.at(r, moving_columns[k][2]));
      if (!p.allFinite())
        throw ViewerError("trajectory row " + std::to_string(r + 1) + ": obstacle position not finite");
      monitor.move_obstacle(moving_handles[k],
                            translated_by(moving_specs[k]->shape_W, p - reference_point(moving_specs[k]->shape_W)));
      positions.push_back(vec3(p));
    }
    try {
      monitor.update_checked(q, base);
    } catch (const std::invalid_argument& e) {
      throw ViewerError("trajectory row " + std::to_string(r + 1) + ": " + e.what());
    }
    frames.push_back({{"t", columns.at(r, t_column)},
                      {"row", r},
                      {"q", q_json(q)},
                      {"base", {base.x, base.y, base.yaw}},
                      {"obstacles", positions},
                      {"pairs", pairs_json(monitor, names)},
                      // Point-cloud obstacles: a flat [x, y, z, ...] list per frame (W, m).
                      {"points", points_at(columns.at(r, t_column))}});
    if (first) {
      scene["check"] = {{"frame", 0}, {"X_WL", link_poses_json(monitor)}};
      first = false;
    }
  }
  scene["frames"] = std::move(frames);
  scene["sliders"] = json::array();

  const std::vector<int> rows = plot_rows(log.rows());
  json plot_t = json::array();
  for (const int r : rows) plot_t.push_back(columns.at(r, t_column));
  json series = json::object();
  for (int c = 0; c < kNumPairClasses; ++c) {
    const std::string name = pair_class_name(static_cast<PairClass>(c));
    const int column = columns.find("clearance_" + name);
    if (column < 0) continue;
    json values = json::array();
    for (const int r : rows) values.push_back(number_or_null(columns.at(r, column)));
    series[name] = std::move(values);
  }
  scene["plot"] = {{"t", plot_t}, {"series", series}};

  json paths = json::object();
  json base_path = json::array();
  for (const int r : rows) base_path.push_back({columns.at(r, base_columns[0]), columns.at(r, base_columns[1]), 0.0});
  paths["base"] = std::move(base_path);
  json ee = json::object();
  for (const ArmGoalSpec& arm : scenario.arms) {
    const int x = columns.find(arm.arm + "_ee_x"), y = columns.find(arm.arm + "_ee_y"),
              z = columns.find(arm.arm + "_ee_z");
    if (x < 0 || y < 0 || z < 0) continue;
    json path = json::array();
    for (const int r : rows) path.push_back({columns.at(r, x), columns.at(r, y), columns.at(r, z)});
    ee[arm.arm] = std::move(path);
  }
  paths["end_effectors"] = std::move(ee);
  scene["paths"] = std::move(paths);

  const bool collided = summary.value("collided", false);
  if (collided) {
    scene["collision"] = {{"t", summary.value("collision_time_s", json(nullptr))},
                          {"pair", summary.value("collision_pair", json(""))}};
  } else {
    scene["collision"] = nullptr;
  }
  json outcome = json::object();
  for (const char* key : {"reached_goal", "collided", "min_clearance_m", "final_error_m", "steps", "simulated_s"}) {
    if (summary.contains(key)) outcome[key] = summary[key];
  }
  scene["summary"] = outcome;
  scene["notes"] = notes;
  return html_page(scene["title"].get<std::string>(), scene);
}

std::string run_directory_page(const std::string& run_dir, const std::string& scenario_path,
                               const SimulationPageOptions& options) {
  const fs::path dir(run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ViewerError(run_dir + ": not a directory");
  const fs::path csv = dir / "trajectory.csv";
  const fs::path summary_file = dir / "summary.json";
  if (!fs::is_regular_file(csv, ec)) {
    throw ViewerError(run_dir + ": no trajectory.csv (write one with `clearance simulate SCENARIO --out " + run_dir +
                      "`)");
  }
  if (!fs::is_regular_file(summary_file, ec)) throw ViewerError(run_dir + ": no summary.json");
  json summary;
  {
    std::ifstream in(summary_file);
    try {
      summary = json::parse(in);
    } catch (const json::exception& e) {
      throw ViewerError(summary_file.string() + ": " + e.what());
    }
  }
  std::string scenario_file = scenario_path;
  if (scenario_file.empty()) {
    if (!summary.contains("file") || !summary["file"].is_string()) {
      throw ViewerError(summary_file.string() + ": no \"file\" naming the scenario (give it with --scenario)");
    }
    scenario_file = summary["file"].get<std::string>();
  }
  const Scenario scenario = load_scenario(scenario_file);
  SimulationPageOptions with_scans = options;
  const fs::path cloud = dir / "cloud.csv";
  if (fs::is_regular_file(cloud, ec)) {
    const TrajectoryLog scans = read_trajectory_csv(cloud.string());
    const Columns c(scans);
    const int t = c.require("t"), x = c.require("x"), y = c.require("y"), z = c.require("z");
    for (int r = 0; r < scans.rows(); ++r) {
      if (with_scans.sensor_frames.empty() || with_scans.sensor_frames.back().t != c.at(r, t)) {
        with_scans.sensor_frames.push_back(SensorFrame{c.at(r, t), {}});
      }
      with_scans.sensor_frames.back().points_W.emplace_back(c.at(r, x), c.at(r, y), c.at(r, z));
    }
  }
  return simulation_page(scenario, read_trajectory_csv(csv.string()), summary, with_scans);
}

void write_page(const std::string& path, const std::string& html) {
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  std::ofstream out(p, std::ios::binary);
  if (!out) throw ViewerError(path + ": cannot be written");
  out.write(html.data(), static_cast<std::streamsize>(html.size()));
  if (!out) throw ViewerError(path + ": failed writing");
}

}  // namespace clearance::viewer
