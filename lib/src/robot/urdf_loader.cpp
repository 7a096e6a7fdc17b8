#include "clearance/robot/urdf_loader.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "clearance/robot/convex_hull.h"
#include "clearance/robot/mesh_fit.h"
#include "clearance/robot/mesh_loader.h"

namespace clearance {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// Collects urdfdom's errors. It reports through console_bridge and may still
// return a model (a collision element whose radius is "nan" is logged and
// dropped), so any error fails the load, with urdfdom's words in our message.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

class Loader {
 public:
  Loader(std::string path, const UrdfOptions& options) : path_(std::move(path)), options_(options) {}

  RobotModel load() {
    const std::string xml = read_file();
    // urdfdom's TinyXML recurses per nesting level and its tree accepts a link
    // with two parents, a joint from a link to itself and detached cycles:
    // tinyxml2 reads the text first, with a bounded depth, and the joint
    // graph is checked on its document.
    check_joint_graph(*parse_bounded(xml));
    urdf_ = parse(xml);
    visit_tree();
    return RobotModel(urdf_->getName(), std::move(links_), std::move(joints_));
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw UrdfError("load_urdf: " + path_ + ": " + what); }

  std::string read_file() const {
    std::error_code ec;
    const std::uintmax_t bytes = fs::file_size(path_, ec);
    if (!ec && bytes > kMaxUrdfFileBytes) {
      fail("the file is " + std::to_string(bytes) + " bytes, over the limit of " + std::to_string(kMaxUrdfFileBytes) +
           " (kMaxUrdfFileBytes)");
    }
    std::ifstream in(path_, std::ios::binary);
    if (!in || fs::is_directory(path_, ec)) fail("cannot open the file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  }

  // tinyxml2 stops at kMaxXmlDepth nested elements, before any recursive
  // parser sees the text.
  std::unique_ptr<tinyxml2::XMLDocument> parse_bounded(const std::string& xml) const {
    auto doc = std::make_unique<tinyxml2::XMLDocument>();
    const tinyxml2::XMLError status = doc->Parse(xml.data(), xml.size());
    if (status == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED) {
      fail("malformed URDF: XML nested deeper than " + std::to_string(kMaxXmlDepth) + " elements (line " +
           std::to_string(doc->ErrorLineNum()) + ")");
    }
    if (status != tinyxml2::XML_SUCCESS) fail("malformed XML (tinyxml2: " + std::string(doc->ErrorStr()) + ")");
    return doc;
  }

  // A URDF is a tree: no joint from a link to itself, no link with two parent
  // joints, and every link reachable from the one root. Joints naming links
  // that do not exist, and several roots, are left to urdfdom's messages.
  void check_joint_graph(const tinyxml2::XMLDocument& doc) const {
    const tinyxml2::XMLElement* robot = doc.RootElement();
    if (robot == nullptr || std::string(robot->Name()) != "robot") return;
    std::vector<std::string> links;
    std::set<std::string> known;
    for (const tinyxml2::XMLElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
      if (const char* name = e->Attribute("name"); name != nullptr && known.insert(name).second) links.push_back(name);
    }
    struct ParentJoint {
      std::string joint, parent;
      int line;
    };
    std::map<std::string, ParentJoint> parent_of;  // by child link
    std::map<std::string, std::vector<std::string>> children;
    bool all_known = true;
    for (const tinyxml2::XMLElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
      const tinyxml2::XMLElement* parent = e->FirstChildElement("parent");
      const tinyxml2::XMLElement* child = e->FirstChildElement("child");
      const char* name = e->Attribute("name");
      const char* parent_link = parent ? parent->Attribute("link") : nullptr;
      const char* child_link = child ? child->Attribute("link") : nullptr;
      if (name == nullptr || parent_link == nullptr || child_link == nullptr) continue;  // urdfdom says which
      const std::string where = "joint '" + std::string(name) + "' (line " + std::to_string(e->GetLineNum()) + ")";
      if (std::string(parent_link) == child_link) {
        fail(where + ": parent and child are the same link '" + child_link + "'");
      }
      const auto [it, inserted] = parent_of.insert({child_link, {name, parent_link, e->GetLineNum()}});
      if (!inserted) {
        fail("link '" + std::string(child_link) + "' has two parent joints: joint '" + it->second.joint + "' (line " +
             std::to_string(it->second.line) + ") from '" + it->second.parent + "' and " + where + " from '" +
             parent_link + "'; a URDF is a tree");
      }
      children[parent_link].push_back(child_link);
      all_known = all_known && known.count(parent_link) && known.count(child_link);
    }
    if (!all_known || links.empty()) return;
    std::vector<std::string> roots;
    for (const std::string& link : links) {
      if (!parent_of.count(link)) roots.push_back(link);
    }
    if (roots.size() > 1) return;
    std::set<std::string> reached;
    std::vector<std::string> stack = roots;
    while (!stack.empty()) {
      const std::string link = stack.back();
      stack.pop_back();
      reached.insert(link);
      for (const std::string& child : children[link]) stack.push_back(child);
    }
    std::string unreached;
    for (const std::string& link : links) {
      if (!reached.count(link)) unreached += (unreached.empty() ? "'" : ", '") + link + "'";
    }
    if (unreached.empty()) return;
    // Each unreached link has one parent, so following parents from one of
    // them ends in a cycle.
    std::string link = links[0];
    for (const std::string& l : links) {
      if (!reached.count(l)) {
        link = l;
        break;
      }
    }
    std::set<std::string> seen;
    while (seen.insert(link).second) link = parent_of.at(link).parent;
    std::string cycle = link;
    for (std::string l = parent_of.at(link).parent; l != link; l = parent_of.at(l).parent) cycle = l + " -> " + cycle;
    cycle = link + " -> " + cycle;
    fail(roots.empty() ? "no root link: every link has a parent joint (joint cycle " + cycle + ")"
                       : "links " + unreached + " are not reachable from the root link '" + roots[0] +
                             "' (joint cycle " + cycle + ")");
  }

  urdf::ModelInterfaceSharedPtr parse(const std::string& xml) {
    static std::mutex mutex;  // console_bridge's handler is process-wide
    std::lock_guard<std::mutex> lock(mutex);
    CaptureHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf::ModelInterfaceSharedPtr model;
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.errors += std::string(handler.errors.empty() ? "" : "; ") + e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    if (!model || !model->getRoot() || !handler.errors.empty()) {
      fail("malformed URDF (urdfdom: " + (handler.errors.empty() ? std::string("no message") : handler.errors) + ")");
    }
    return model;
  }

  static Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                     .normalized()
                     .toRotationMatrix();
    X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
    return X;
  }

  // Depth first from the root with an explicit stack (a chain of 12,000
  // links overflowed the call stack when this recursed), a link's children
  // in urdfdom's order; each joint is made just before its child link, so
  // joint j moves link j + 1. check_joint_graph made every link reachable
  // once; a second visit would still be refused.
  void visit_tree() {
    struct Pending {
      urdf::LinkConstSharedPtr link;
      urdf::JointConstSharedPtr joint;  // null for the root
      int parent_link;
    };
    std::vector<Pending> stack{{urdf_->getRoot(), nullptr, -1}};
    std::set<std::string> visited;
    while (!stack.empty()) {
      Pending next = std::move(stack.back());
      stack.pop_back();
      if (next.link == nullptr || !visited.insert(next.link->name).second) {
        fail("joint '" + next.joint->name + "': child link '" + next.joint->child_link_name +
             "' is missing or reached twice; a URDF is a tree");
      }
      int parent_joint = -1;
      if (next.joint != nullptr) {
        joints_.push_back(joint(*next.joint, next.parent_link));
        parent_joint = static_cast<int>(joints_.size()) - 1;
      }
      const int index = add_link(next.link, parent_joint);
      const std::vector<urdf::JointSharedPtr>& child_joints = next.link->child_joints;
      for (auto j = child_joints.rbegin(); j != child_joints.rend(); ++j) {
        stack.push_back({urdf_->getLink((*j)->child_link_name), *j, index});
      }
    }
  }

  int add_link(const urdf::LinkConstSharedPtr& urdf_link, int parent_joint) {
    Link link;
    link.name = urdf_link->name;
    link.parent_joint = parent_joint;
    const int index = static_cast<int>(links_.size());
    for (std::size_t i = 0; i < urdf_link->collision_array.size(); ++i) {
      const std::string fallback = link.name + "/collision_" + std::to_string(i);
      std::vector<CollisionElement> parts;
      try {
        parts = collision(*urdf_link, *urdf_link->collision_array[i], fallback);
      } catch (const UrdfError&) {
        throw;
      } catch (const std::invalid_argument& e) {
        // A shape constructor's range check (shapes.h): an origin beyond
        // kMaxCoordinate, say. Its message names the field, not the link.
        fail("link '" + link.name + "' collision " + std::to_string(i) + ": " + e.what());
      }
      for (CollisionElement& part : parts) {
        link.collisions.push_back(std::move(part));  // a mesh may become several parts
      }
    }
    links_.push_back(std::move(link));
    return index;
  }

  Joint joint(const urdf::Joint& j, int parent_link) const {
    const std::string where = "joint '" + j.name + "'";
    Joint out;
    out.name = j.name;
    out.parent_link = parent_link;
    out.child_link = static_cast<int>(links_.size());  // visited next, depth first
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
        out.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        out.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        out.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        out.type = JointType::kFixed;
        break;
      default:
        fail(where + ": joint type is not supported (revolute, continuous, prismatic, fixed only)");
    }
    out.X_PJ = to_isometry(j.parent_to_joint_origin_transform);
    if (!out.X_PJ.matrix().allFinite()) fail(where + ": origin is not finite");
    out.axis_J = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
    if (out.type != JointType::kFixed && !(out.axis_J.allFinite() && out.axis_J.norm() > 0.0)) {
      fail(where + ": axis is zero or not finite");
    }
    out.limits.velocity = std::numeric_limits<double>::infinity();
    if (j.limits) {
      out.limits.lower = j.limits->lower;
      out.limits.upper = j.limits->upper;
      // URDF's velocity attribute is required by the spec but urdfdom reads a
      // missing one as 0; 0 is kept (no motion allowed) as the file says.
      out.limits.velocity = j.limits->velocity;
    }
    if (out.type == JointType::kRevolute || out.type == JointType::kPrismatic) {
      if (!j.limits) fail(where + ": <limit> is missing");
      if (!std::isfinite(out.limits.lower)) fail(where + ": limit lower is not finite");
      if (!std::isfinite(out.limits.upper)) fail(where + ": limit upper is not finite");
      if (out.limits.lower > out.limits.upper) fail(where + ": limit lower > upper");
    }
    if (out.type != JointType::kFixed && (std::isnan(out.limits.velocity) || out.limits.velocity < 0.0)) {
      fail(where + ": limit velocity is negative or not a number");
    }
    return out;
  }

  // `max` (m) is the shapes' valid range (shapes.h): kMaxShapeSize for a
  // radius, twice it for a full length (box size, cylinder length). Beyond
  // it the kernels' error bound does not hold (a 1e100 m cylinder gave a
  // wrong distance, 1e308 an infinite core that hid a collision).
  static void check_dimension(double value, const std::string& field, const std::string& where,
                              const std::function<void(const std::string&)>& on_error, double max) {
    if (!std::isfinite(value)) on_error(where + ": " + field + " is not finite");
    if (value <= 0.0) {
      std::ostringstream text;
      text << where << ": " << field << " is zero or negative (" << value << ")";
      on_error(text.str());
    }
    if (value > max) {
      std::ostringstream text;
      text << where << ": " << field << " is " << value << " m, over the limit of " << max << " m";
      on_error(text.str());
    }
  }

  // A negative component mirrors the mesh; zero or non-finite has no meaning.
  void check_mesh_scale(const urdf::Mesh& m, const std::string& where) const {
    const double scale[3] = {m.scale.x, m.scale.y, m.scale.z};
    for (int k = 0; k < 3; ++k) {
      const char* problem = !std::isfinite(scale[k]) ? "not finite" : scale[k] == 0.0 ? "zero" : nullptr;
      if (problem == nullptr) continue;
      const char axis = "xyz"[k];
      std::ostringstream text;
      text << where << ": mesh scale " << axis << " is " << problem << " (scale " << scale[0] << " " << scale[1] << " "
           << scale[2] << ", mesh '" << m.filename << "')";
      fail(text.str());
    }
  }

  std::vector<CollisionElement> collision(const urdf::Link& link, const urdf::Collision& c,
                                          const std::string& fallback) const {
    CollisionElement out;
    out.name = c.name.empty() ? fallback : c.name;
    const std::string where = "link '" + link.name + "' collision '" + out.name + "'";
    const auto on_error = [this](const std::string& what) { fail(what); };
    if (!c.geometry) fail(where + ": no geometry");
    const Eigen::Isometry3d X_LC = to_isometry(c.origin);
    if (!X_LC.matrix().allFinite()) fail(where + ": origin is not finite");
    switch (c.geometry->type) {
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(*c.geometry);
        check_dimension(s.radius, "sphere radius", where, on_error, kMaxShapeSize);
        out.source = GeometrySource::kSphere;
        out.shape_L = Sphere(X_LC.translation(), s.radius);
        out.source_volume = shape_volume(out.shape_L);
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*c.geometry);
        check_dimension(b.dim.x, "box size x", where, on_error, 2.0 * kMaxShapeSize);
        check_dimension(b.dim.y, "box size y", where, on_error, 2.0 * kMaxShapeSize);
        check_dimension(b.dim.z, "box size z", where, on_error, 2.0 * kMaxShapeSize);
        out.source = GeometrySource::kBox;
        out.shape_L = Box(X_LC, 0.5 * Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z));
        out.source_volume = shape_volume(out.shape_L);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*c.geometry);
        check_dimension(cyl.radius, "cylinder radius", where, on_error, kMaxShapeSize);
        check_dimension(cyl.length, "cylinder length", where, on_error, 2.0 * kMaxShapeSize);
        out.source = GeometrySource::kCylinder;
        const Eigen::Vector3d half(0.0, 0.0, 0.5 * cyl.length);
        out.shape_L = Capsule(X_LC * (-half), X_LC * half, cyl.radius);
        out.source_volume = kPi * cyl.radius * cyl.radius * cyl.length;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*c.geometry);
        check_mesh_scale(m, where);
        return mesh(m, X_LC, where, out);
      }
      default:
        fail(where + ": unknown geometry type");
    }
    if (out.source != GeometrySource::kMesh) out.primitive_volume = shape_volume(out.shape_L);
    return {out};
  }

  std::string resolve(const std::string& filename, const std::string& where) const {
    return resolve_mesh_filename(filename, path_, options_, where);
  }

  // The mesh fitted with one primitive or several (fit_enclosing_parts): one
  // element per part, `base` (name, source) completed. The mesh's enclosed,
  // hull and AABB volumes are shared out in proportion to the parts' volumes
  // (robot_model.h), so they sum to the mesh's and each part shows the whole
  // fit's tightness.
  std::vector<CollisionElement> mesh(const urdf::Mesh& m, const Eigen::Isometry3d& X_LC, const std::string& where,
                                     CollisionElement base) const {
    if (options_.mesh_fit_max_parts < 1) {
      fail(where + ": UrdfOptions::mesh_fit_max_parts is " + std::to_string(options_.mesh_fit_max_parts) +
           ", must be at least 1");
    }
    if (!std::isfinite(options_.mesh_fit_volume_target) || options_.mesh_fit_volume_target <= 0.0) {
      fail(where + ": UrdfOptions::mesh_fit_volume_target must be finite and positive");
    }
    base.source = GeometrySource::kMesh;
    base.mesh_file = resolve(m.filename, where);
    base.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
    TriangleMesh mesh;
    try {
      mesh = load_mesh(base.mesh_file, base.mesh_scale);
    } catch (const MeshError& e) {
      fail(where + ": " + e.reason());
    }
    std::vector<Eigen::Vector3d> p_L;
    p_L.reserve(mesh.vertices.size());
    for (const Eigen::Vector3d& p_C : mesh.vertices) p_L.push_back(X_LC * p_C);
    base.mesh_vertices = static_cast<int>(p_L.size());
    const double enclosed = enclosed_volume(p_L, mesh.triangles);
    const double hull = convex_hull_volume(p_L);
    Eigen::Vector3d lo = p_L[0], hi = p_L[0];
    for (const Eigen::Vector3d& p : p_L) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double aabb = (hi - lo).prod();
    const MeshPartsFit fit = fit_enclosing_parts(
        p_L, mesh.triangles, hull, PartFitOptions{options_.mesh_fit_volume_target, options_.mesh_fit_max_parts});
    std::vector<CollisionElement> parts;
    const int count = static_cast<int>(fit.parts.size());
    for (int i = 0; i < count; ++i) {
      const MeshFit& part = fit.parts[static_cast<std::size_t>(i)];
      CollisionElement out = base;
      if (count > 1) out.name += "#" + std::to_string(i);
      out.part_index = i;
      out.part_count = count;
      out.shape_L = part.shape;
      out.primitive_volume = part.volume;
      const double share = fit.volume > 0.0 ? part.volume / fit.volume : 1.0 / count;
      out.source_volume = share * enclosed;
      out.mesh_hull_volume = share * hull;
      out.mesh_aabb_volume = share * aabb;
      parts.push_back(std::move(out));
    }
    return parts;
  }

  std::string path_;
  const UrdfOptions& options_;
  urdf::ModelInterfaceSharedPtr urdf_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
};

}  // namespace

namespace {
[[noreturn]] void fail_resolving(const std::string& urdf_path, const std::string& what) {
  throw UrdfError("load_urdf: " + urdf_path + ": " + what);
}
}  // namespace

std::string resolve_mesh_filename(const std::string& filename, const std::string& urdf_path, const UrdfOptions& options,
                                  const std::string& where) {
  const std::string package_scheme = "package://", file_scheme = "file://";
  if (filename.empty()) fail_resolving(urdf_path, where + ": mesh filename is empty");
  if (filename.rfind(package_scheme, 0) == 0) {
    const std::string rest = filename.substr(package_scheme.size());
    const std::size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string relative = slash == std::string::npos ? std::string() : rest.substr(slash + 1);
    std::vector<std::string> roots = options.package_paths;
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::stringstream list(env);
      for (std::string root; std::getline(list, root, ':');) {
        if (!root.empty()) roots.push_back(root);
      }
    }
    bool package_found = false;
    std::string searched;
    for (const std::string& root : roots) {
      searched += (searched.empty() ? "" : ", ") + root;
      std::error_code ec;
      for (const fs::path& package_dir : {fs::path(root) / package, fs::path(root)}) {
        if (package_dir == fs::path(root) && fs::path(root).filename() != package) continue;
        if (!fs::is_directory(package_dir, ec)) continue;
        package_found = true;
        const fs::path candidate = package_dir / relative;
        if (fs::is_regular_file(candidate, ec)) return candidate.string();
      }
    }
    if (!package_found) {
      fail_resolving(urdf_path,
                     where + ": unknown package '" + package + "' in mesh filename '" + filename +
                         "' (package roots searched: " + (searched.empty() ? std::string("none") : searched) +
                         "; set UrdfOptions::package_paths or ROS_PACKAGE_PATH)");
    }
    fail_resolving(urdf_path,
                   where + ": mesh file not found: '" + filename + "' (package '" + package + "' found, file missing)");
  }
  fs::path path =
      filename.rfind(file_scheme, 0) == 0 ? fs::path(filename.substr(file_scheme.size())) : fs::path(filename);
  if (path.is_relative()) path = fs::path(urdf_path).parent_path() / path;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    fail_resolving(urdf_path, where + ": mesh file not found: '" + path.string() + "'");
  return path.string();
}

RobotModel load_urdf(const std::string& path, const UrdfOptions& options) {
  RobotModel model = Loader(path, options).load();
  return model;
}

}  // namespace clearance
