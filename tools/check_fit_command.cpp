// `clearance check-fit`: how the fitted primitives compare with the real
// geometry. On random configurations within the joint limits, the monitor
// (on the fitted primitives) is compared with FCL on the URDF's own geometry
// (meshes as fcl::BVHModel<fcl::OBBRSS>): the robot-internal pairs the
// monitor checks, and every reference link against random boxes placed near
// the robot.
//
// Reference geometry of a link, read from the URDF with urdfdom:
//   - a link with at least one <collision> mesh: all of its <collision>
//     elements (meshes as BVH models, boxes, spheres and real cylinders as
//     FCL primitives);
//   - else a link with at least one <visual> mesh: all of its <visual>
//     elements (its collision primitives were written for that mesh);
//   - else (primitives only, or a visual mesh that cannot be read): skipped
//     and counted, as comparing a primitive with itself checks the kernels,
//     not the fit.
//
// Verdicts. FCL decides overlap with fcl::collide() and measures only
// separated pairs with fcl::distance() (unsigned, exhaustive BVH search),
// as its signed path is unreliable. FCL sees triangles, not solids: a box
// obstacle wholly inside a closed mesh touches no triangle, so a box whose
// centre a ray-parity test puts inside a mesh counts as overlapping.
// A mesh wholly inside another link's mesh is not detected (real links do
// not nest). Ours: the monitor's signed distance, <= 0 colliding.
//   miss:         ours > 0 and FCL overlapping (the fit failed to enclose);
//   false alarm:  ours <= 0 and FCL at least kFalseAlarmDistance apart;
//   gap:          ours − FCL's where both are separated (<= 0 when the fit
//                 encloses the reference).
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <urdf_parser/urdf_parser.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "clearance/adapters/fcl_adapter.h"
#include "clearance/adapters/fcl_mesh.h"
#include "clearance/monitor/monitor.h"
#include "clearance/robot/mesh_loader.h"
#include "clearance/robot/urdf_loader.h"
#include "commands.h"
#include "progress_bar.h"
#include "robot_args.h"

namespace clearance::tools {
namespace {

using nlohmann::json;

// A pair we call colliding whose reference geometry is at least this far
// apart (m) is a false alarm: closer than this, a conservative fit is doing
// its job.
constexpr double kFalseAlarmDistance = 0.01;
// FCL's GJK stops when the distance changes by less than this (m), as in
// adapters/fcl.
constexpr double kFclDistanceTolerance = 1e-9;
// Obstacles: boxes with half extents in [kMinHalfExtent, kMaxHalfExtent]
// (m), centred within kObstacleOffset (m, per axis) of a random collision
// element of a random reference link, so that both overlapping and nearby
// separated pairs occur.
constexpr double kMinHalfExtent = 0.01;
constexpr double kMaxHalfExtent = 0.08;
constexpr double kObstacleOffset = 0.2;
// A joint bound that is not finite (continuous joints) is sampled from
// [-kUnboundedRange, kUnboundedRange] (rad, or m for a prismatic joint).
constexpr double kUnboundedRange = EIGEN_PI;

struct CheckFitArgs {
  RobotArgs robot;
  int samples = 0;
  std::uint64_t seed = 1;
  int obstacles = 4;
  std::string json_path;
  bool quiet = false;
};

enum class ReferenceSource { kNone, kCollision, kVisual };

// A mesh loaded once however many links use it.
struct ReferenceMesh {
  TriangleMesh mesh;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::AlignedBox3d box_M;
};

// One URDF geometry of a link, in the link frame L.
struct ReferencePiece {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  const ReferenceMesh* mesh = nullptr;  // null for a primitive (FCL's primitives are solids)
};

struct LinkReference {
  ReferenceSource source = ReferenceSource::kNone;
  std::vector<ReferencePiece> pieces;
  // pieces[i] as an FCL object, placed by place(): built once, as FCL's
  // constructor recomputes a mesh's local bounding box from every vertex.
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::string unavailable;  // why a visual mesh could not be read, when it could not
};

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

class ReferenceBuilder {
 public:
  explicit ReferenceBuilder(const RobotArgs& args) : args_(args) {}

  ReferencePiece piece(const urdf::Geometry& geometry, const urdf::Pose& origin, const std::string& where) {
    ReferencePiece out;
    out.X_LG = to_isometry(origin);
    switch (geometry.type) {
      case urdf::Geometry::SPHERE:
        out.geometry = std::make_shared<fcl::Sphered>(static_cast<const urdf::Sphere&>(geometry).radius);
        break;
      case urdf::Geometry::BOX: {
        const urdf::Vector3& d = static_cast<const urdf::Box&>(geometry).dim;
        out.geometry = std::make_shared<fcl::Boxd>(d.x, d.y, d.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(geometry);
        out.geometry = std::make_shared<fcl::Cylinderd>(c.radius, c.length);
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(geometry);
        out.mesh = &mesh(resolve_mesh_filename(m.filename, args_.urdf, UrdfOptions{args_.package_paths}, where),
                         Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z));
        out.geometry = out.mesh->geometry;
        break;
      }
      default:
        throw std::invalid_argument(where + ": unknown geometry type");
    }
    return out;
  }

 private:
  const ReferenceMesh& mesh(const std::string& path, const Eigen::Vector3d& scale) {
    std::ostringstream key;
    key.precision(17);
    key << path << '|' << scale.x() << ' ' << scale.y() << ' ' << scale.z();
    auto it = meshes_.find(key.str());
    if (it != meshes_.end()) return it->second;
    ReferenceMesh m;
    m.mesh = load_mesh(path, scale);
    m.geometry = fcl_adapter::make_mesh_geometry(m.mesh);
    for (const Eigen::Vector3d& p : m.mesh.vertices) m.box_M.extend(p);
    return meshes_.emplace(key.str(), std::move(m)).first->second;
  }

  const RobotArgs& args_;
  std::map<std::string, ReferenceMesh> meshes_;  // nodes stay put: pieces point into them
};

bool has_mesh(const std::vector<urdf::CollisionSharedPtr>& elements) {
  return std::any_of(elements.begin(), elements.end(),
                     [](const auto& c) { return c && c->geometry && c->geometry->type == urdf::Geometry::MESH; });
}
bool has_mesh(const std::vector<urdf::VisualSharedPtr>& elements) {
  return std::any_of(elements.begin(), elements.end(),
                     [](const auto& v) { return v && v->geometry && v->geometry->type == urdf::Geometry::MESH; });
}

// The reference geometry of every link of `model`, by link index (see the
// file notes). Meshes are owned by `builder`.
std::vector<LinkReference> read_references(const RobotModel& model, const RobotArgs& args, ReferenceBuilder& builder) {
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDFFile(args.urdf);
  if (!urdf_model) throw std::invalid_argument(args.urdf + ": urdfdom cannot parse the file");
  std::vector<LinkReference> out(static_cast<std::size_t>(model.num_links()));
  for (int l = 0; l < model.num_links(); ++l) {
    const Link& link = model.links()[static_cast<std::size_t>(l)];
    if (link.collisions.empty()) continue;
    const urdf::LinkConstSharedPtr u = urdf_model->getLink(link.name);
    if (!u) throw std::invalid_argument(args.urdf + ": urdfdom finds no link '" + link.name + "'");
    LinkReference& ref = out[static_cast<std::size_t>(l)];
    const std::string where = args.urdf + ": link '" + link.name + "'";
    if (has_mesh(u->collision_array)) {
      ref.source = ReferenceSource::kCollision;
      for (const auto& c : u->collision_array) {
        if (c && c->geometry) ref.pieces.push_back(builder.piece(*c->geometry, c->origin, where + " <collision>"));
      }
    } else if (has_mesh(u->visual_array)) {
      // Visual meshes are often not shipped (packages keep only the
      // collision ones): such a link is skipped, with the reason.
      try {
        for (const auto& v : u->visual_array) {
          if (v && v->geometry) ref.pieces.push_back(builder.piece(*v->geometry, v->origin, where + " <visual>"));
        }
        ref.source = ReferenceSource::kVisual;
      } catch (const std::invalid_argument& e) {
        ref.pieces.clear();
        ref.unavailable = e.what();
      }
    }
  }
  return out;
}

// Ray-parity test: is p_M inside the closed mesh? The ray leaves along a
// direction no real mesh is aligned with; Möller–Trumbore per triangle.
bool inside_mesh(const ReferenceMesh& m, const Eigen::Vector3d& p_M) {
  if (!m.box_M.contains(p_M)) return false;
  const Eigen::Vector3d d = Eigen::Vector3d(0.3141, 0.5927, 0.7412).normalized();
  int crossings = 0;
  const std::vector<int>& t = m.mesh.triangles;
  for (std::size_t i = 0; i + 2 < t.size(); i += 3) {
    const Eigen::Vector3d& a = m.mesh.vertices[static_cast<std::size_t>(t[i])];
    const Eigen::Vector3d e1 = m.mesh.vertices[static_cast<std::size_t>(t[i + 1])] - a;
    const Eigen::Vector3d e2 = m.mesh.vertices[static_cast<std::size_t>(t[i + 2])] - a;
    const Eigen::Vector3d h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-18) continue;  // ray parallel to the triangle's plane
    const Eigen::Vector3d s = p_M - a;
    const double u = s.dot(h) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d qv = s.cross(e1);
    const double v = d.dot(qv) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    if (e2.dot(qv) / det > 0.0) ++crossings;
  }
  return crossings % 2 == 1;
}

struct FclVerdict {
  bool overlap = false;
  bool contained = false;  // overlap found by inside_mesh, not by collide()
  double distance = std::numeric_limits<double>::infinity();
};

// Places a link's FCL objects at X_WL.
void place(LinkReference& ref, const Eigen::Isometry3d& X_WL) {
  if (ref.objects.size() != ref.pieces.size()) {
    ref.objects.clear();
    for (const ReferencePiece& p : ref.pieces) {
      ref.objects.push_back(std::make_unique<fcl::CollisionObjectd>(p.geometry, X_WL * p.X_LG));
    }
    return;
  }
  for (std::size_t i = 0; i < ref.pieces.size(); ++i) {
    ref.objects[i]->setTransform(X_WL * ref.pieces[i].X_LG);
    ref.objects[i]->computeAABB();
  }
}

// FCL between two sets of placed objects: overlap by collide() on any pair,
// else the least distance() over them.
FclVerdict fcl_between(const std::vector<std::unique_ptr<fcl::CollisionObjectd>>& a,
                       const std::vector<std::unique_ptr<fcl::CollisionObjectd>>& b) {
  FclVerdict out;
  fcl::CollisionRequestd collision_request;
  collision_request.gjk_solver_type = fcl::GST_INDEP;
  for (const auto& oa : a) {
    for (const auto& ob : b) {
      fcl::CollisionResultd collision_result;
      fcl::collide(oa.get(), ob.get(), collision_request, collision_result);
      if (collision_result.isCollision()) {
        out.overlap = true;
        return out;
      }
    }
  }
  fcl::DistanceRequestd request;
  request.enable_nearest_points = false;
  request.enable_signed_distance = false;
  request.rel_err = 0.0;
  request.abs_err = 0.0;
  request.distance_tolerance = kFclDistanceTolerance;
  request.gjk_solver_type = fcl::GST_INDEP;
  for (const auto& oa : a) {
    for (const auto& ob : b) {
      fcl::DistanceResultd result;
      result.clear();  // a result keeps the smallest value it has seen
      out.distance = std::min(out.distance, fcl::distance(oa.get(), ob.get(), request, result));
    }
  }
  return out;
}

// FCL between a placed link reference and a box obstacle (world frame), with
// the inside test for a box wholly inside a closed mesh.
FclVerdict fcl_against_box(const LinkReference& ref, const Box& box) {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacle;
  obstacle.push_back(
      std::make_unique<fcl::CollisionObjectd>(fcl_adapter::make_geometry(box), fcl_adapter::make_pose(box)));
  FclVerdict out = fcl_between(ref.objects, obstacle);
  if (out.overlap) return out;
  for (std::size_t i = 0; i < ref.pieces.size(); ++i) {
    const ReferencePiece& p = ref.pieces[i];
    if (p.mesh && inside_mesh(*p.mesh, ref.objects[i]->getTransform().inverse() * box.X_WB.translation())) {
      out.overlap = out.contained = true;
      out.distance = std::numeric_limits<double>::infinity();
      return out;
    }
  }
  return out;
}

// Figures of one family of pairs (robot-internal, arm–obstacle, base–obstacle).
struct Tally {
  long pairs = 0;
  long ours_colliding = 0;
  long fcl_colliding = 0;
  long contained = 0;
  long misses = 0;
  double worst_miss = 0.0;  // our largest distance on a miss (m)
  long fcl_apart = 0;       // FCL at least kFalseAlarmDistance apart
  long false_alarms = 0;
  std::vector<double> gaps;  // ours − FCL's (m), both separated

  void add(double ours, const FclVerdict& fcl) {
    ++pairs;
    if (ours <= 0.0) ++ours_colliding;
    if (fcl.overlap) ++fcl_colliding;
    if (fcl.contained) ++contained;
    if (ours > 0.0 && fcl.overlap) {
      ++misses;
      worst_miss = std::max(worst_miss, ours);
    }
    if (!fcl.overlap && fcl.distance >= kFalseAlarmDistance) {
      ++fcl_apart;
      if (ours <= 0.0) ++false_alarms;
    }
    if (ours > 0.0 && !fcl.overlap) gaps.push_back(ours - fcl.distance);
  }
};

// Nearest-rank quantile of sorted values; NaN when empty.
double quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double rank = std::ceil(p * static_cast<double>(sorted.size()));
  const std::size_t i = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(sorted.size()))) - 1;
  return sorted[i];
}

double share(long part, long whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : std::numeric_limits<double>::quiet_NaN();
}

json nullable(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// Prints one family and returns it as JSON. The gap's p95 is the gap 95% of
// pairs do better than: the 5th percentile of ours − FCL's (<= 0).
json report(const char* label, Tally& t) {
  std::sort(t.gaps.begin(), t.gaps.end());
  const double median = quantile(t.gaps, 0.5);
  const double p95 = quantile(t.gaps, 0.05);
  const double largest = t.gaps.empty() ? std::numeric_limits<double>::quiet_NaN() : t.gaps.back();
  std::printf(
      "%s: %ld pairs; colliding: ours %ld, FCL %ld (%ld boxes inside a mesh)\n"
      "  misses %ld (worst: we said %.6f m apart)\n"
      "  false alarms %ld of %ld pairs FCL puts >= %.3f m apart (%.2f%%)\n"
      "  gap ours - FCL's over %zu separated pairs: median %.4f m, p95 %.4f m (95%% lose less), largest %.2e m\n",
      label, t.pairs, t.ours_colliding, t.fcl_colliding, t.contained, t.misses, t.worst_miss, t.false_alarms,
      t.fcl_apart, kFalseAlarmDistance, 100.0 * share(t.false_alarms, t.fcl_apart), t.gaps.size(), median, p95,
      largest);
  return json{{"pairs", t.pairs},
              {"ours_colliding", t.ours_colliding},
              {"fcl_colliding", t.fcl_colliding},
              {"boxes_inside_mesh", t.contained},
              {"misses", t.misses},
              {"worst_miss_distance", t.worst_miss},
              {"fcl_apart_at_least", kFalseAlarmDistance},
              {"fcl_apart", t.fcl_apart},
              {"false_alarms", t.false_alarms},
              {"false_alarm_rate", nullable(share(t.false_alarms, t.fcl_apart))},
              {"separated_pairs", t.gaps.size()},
              {"gap_median", nullable(median)},
              {"gap_p95", nullable(p95)},
              {"gap_largest", nullable(largest)}};
}

Eigen::Vector3d centre_of(const Shape& shape) {
  return std::visit(
      [](const auto& s) -> Eigen::Vector3d {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere>) {
          return s.p_WC;
        } else if constexpr (std::is_same_v<S, Capsule>) {
          return 0.5 * (s.p_WP + s.p_WQ);
        } else if constexpr (std::is_same_v<S, Box>) {
          return s.X_WB.translation();
        } else {
          return s.offset * s.n_W;
        }
      },
      shape);
}

Eigen::VectorXd random_configuration(const RobotModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.num_positions());
  for (int i = 0; i < model.num_positions(); ++i) {
    const JointLimits& limits = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits;
    const double lower = std::isfinite(limits.lower) ? limits.lower : -kUnboundedRange;
    const double upper = std::isfinite(limits.upper) ? limits.upper : kUnboundedRange;
    q[i] = std::uniform_real_distribution<double>(lower, upper)(rng);
  }
  return q;
}

Box random_box_near(const Eigen::Vector3d& p_WA, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> offset(-kObstacleOffset, kObstacleOffset);
  std::uniform_real_distribution<double> half(kMinHalfExtent, kMaxHalfExtent);
  std::normal_distribution<double> gauss;
  const Eigen::Quaterniond rotation = Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = rotation.toRotationMatrix();
  X_WB.translation() = p_WA + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
  return Box(X_WB, Eigen::Vector3d(half(rng), half(rng), half(rng)));
}

std::string link_list(const RobotModel& model, const std::vector<int>& links) {
  std::string out;
  for (int l : links) out += (out.empty() ? "" : ", ") + model.links()[static_cast<std::size_t>(l)].name;
  return out.empty() ? "none" : out;
}

int run(const CheckFitArgs& args) {
  try {
    if (args.samples < 1) throw std::invalid_argument("--samples must be at least 1");
    if (args.obstacles < 0) throw std::invalid_argument("--obstacles must be at least 0");
    const auto start = std::chrono::steady_clock::now();
    const LoadedRobot robot = load_robot(args.robot);
    ReferenceBuilder builder(args.robot);
    std::vector<LinkReference> refs = read_references(robot.model, args.robot, builder);
    Monitor monitor(robot.model, robot.monitor_options);
    const RobotModel& model = monitor.model();

    std::vector<int> by_collision, by_visual, skipped, reference_links;
    for (int l = 0; l < model.num_links(); ++l) {
      const ReferenceSource source = refs[static_cast<std::size_t>(l)].source;
      if (source == ReferenceSource::kCollision) by_collision.push_back(l);
      if (source == ReferenceSource::kVisual) by_visual.push_back(l);
      if (source == ReferenceSource::kNone && !model.links()[static_cast<std::size_t>(l)].collisions.empty()) {
        skipped.push_back(l);
        const std::string& why = refs[static_cast<std::size_t>(l)].unavailable;
        if (!why.empty())
          std::fprintf(stderr, "note: skipping link '%s': %s\n",
                       model.links()[static_cast<std::size_t>(l)].name.c_str(), why.c_str());
      }
      if (source != ReferenceSource::kNone) reference_links.push_back(l);
    }
    const auto has_ref = [&](int l) { return refs[static_cast<std::size_t>(l)].source != ReferenceSource::kNone; };
    const std::vector<std::pair<int, int>> checked = monitor.checked_link_pairs();
    std::vector<std::pair<int, int>> compared;
    for (const auto& p : checked) {
      if (has_ref(p.first) && has_ref(p.second)) compared.push_back(p);
    }
    const int obstacles = reference_links.empty() ? 0 : args.obstacles;
    std::vector<ObstacleHandle> handles;
    for (int k = 0; k < obstacles; ++k) handles.push_back(monitor.add_obstacle(Box()));
    const double setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::printf(
        "robot '%s' loaded in %.2f s; reference geometry: collision meshes on %zu links (%s); visual meshes on "
        "%zu links, their collision geometry being primitives (%s); skipped (primitives only, or visual mesh "
        "unreadable): %zu links (%s)\n"
        "robot-internal pairs: %zu checked by the monitor, %zu compared; %d box obstacles per configuration\n",
        model.name().c_str(), setup_seconds, by_collision.size(), link_list(model, by_collision).c_str(),
        by_visual.size(), link_list(model, by_visual).c_str(), skipped.size(), link_list(model, skipped).c_str(),
        checked.size(), compared.size(), obstacles);

    std::mt19937_64 rng(args.seed);
    std::uniform_int_distribution<std::size_t> pick_link(0, reference_links.empty() ? 0 : reference_links.size() - 1);
    Tally self, arm_obstacle, base_obstacle;
    long ours_self_colliding = 0, ours_all_self_colliding = 0, fcl_self_colliding = 0;
    DistanceMatrices matrices;
    std::vector<Box> boxes(static_cast<std::size_t>(obstacles));
    ProgressBar bar("checking " + std::to_string(args.samples) + " configurations", args.samples, args.quiet);
    for (int s = 0; s < args.samples; ++s) {
      monitor.update_checked(random_configuration(model, rng), BasePose{});
      for (int k = 0; k < obstacles; ++k) {
        const int l = reference_links[pick_link(rng)];
        const int elements = static_cast<int>(model.links()[static_cast<std::size_t>(l)].collisions.size());
        const int e = std::uniform_int_distribution<int>(0, elements - 1)(rng);
        boxes[static_cast<std::size_t>(k)] = random_box_near(centre_of(monitor.element_shape(l, e)), rng);
        monitor.move_obstacle(handles[static_cast<std::size_t>(k)], boxes[static_cast<std::size_t>(k)]);
      }
      monitor.distance_matrices(matrices);
      const std::vector<Eigen::Isometry3d>& X_WL = monitor.state().X_WL;
      for (int l : reference_links) place(refs[static_cast<std::size_t>(l)], X_WL[static_cast<std::size_t>(l)]);

      bool ours_any = false, ours_all_any = false, fcl_any = false;
      for (const auto& [i, j] : checked) ours_all_any |= matrices.link_link(i, j) <= 0.0;
      for (const auto& [i, j] : compared) {
        const double ours = matrices.link_link(i, j);
        const FclVerdict fcl =
            fcl_between(refs[static_cast<std::size_t>(i)].objects, refs[static_cast<std::size_t>(j)].objects);
        self.add(ours, fcl);
        ours_any |= ours <= 0.0;
        fcl_any |= fcl.overlap;
      }
      ours_self_colliding += ours_any;
      ours_all_self_colliding += ours_all_any;
      fcl_self_colliding += fcl_any;

      for (int l : reference_links) {
        Tally& tally = monitor.arm_of_link(l) >= 0 ? arm_obstacle : base_obstacle;
        for (int k = 0; k < obstacles; ++k) {
          const FclVerdict fcl = fcl_against_box(refs[static_cast<std::size_t>(l)], boxes[static_cast<std::size_t>(k)]);
          tally.add(matrices.link_obstacle(l, k), fcl);
        }
      }
      bar.update(s + 1);
    }
    bar.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::printf("%d configurations (seed %llu) in %.1f s\n", args.samples, static_cast<unsigned long long>(args.seed),
                seconds);
    std::printf(
        "self-colliding configurations (compared pairs): ours %.2f%%, FCL %.2f%%; ours over every checked pair "
        "%.2f%%\n",
        100.0 * share(ours_self_colliding, args.samples), 100.0 * share(fcl_self_colliding, args.samples),
        100.0 * share(ours_all_self_colliding, args.samples));
    json figures = {{"robot", model.name()},
                    {"urdf", args.robot.urdf},
                    {"srdf", args.robot.srdf},
                    {"samples", args.samples},
                    {"seed", args.seed},
                    {"obstacles_per_configuration", obstacles},
                    {"links_by_collision_mesh", by_collision.size()},
                    {"links_by_visual_mesh", by_visual.size()},
                    {"links_skipped", skipped.size()},
                    {"checked_pairs", checked.size()},
                    {"compared_pairs", compared.size()},
                    {"self_colliding_share_ours", share(ours_self_colliding, args.samples)},
                    {"self_colliding_share_fcl", share(fcl_self_colliding, args.samples)},
                    {"self_colliding_share_ours_all_checked", share(ours_all_self_colliding, args.samples)}};
    figures["robot_internal"] = report("robot-internal pairs", self);
    figures["arm_obstacle"] = report("arm-obstacle pairs", arm_obstacle);
    figures["base_obstacle"] = report("base-obstacle pairs", base_obstacle);
    const long misses = self.misses + arm_obstacle.misses + base_obstacle.misses;
    figures["misses"] = misses;
    figures["seconds"] = seconds;
    std::printf("misses: %ld%s\n", misses, misses > 0 ? " (the fit fails to enclose the reference)" : "");
    if (!args.json_path.empty()) {
      std::ofstream out(args.json_path);
      out << figures.dump(2) << "\n";
      if (!out) throw std::invalid_argument("--json: cannot write '" + args.json_path + "'");
    }
    return misses > 0 ? 1 : 0;
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "clearance check-fit: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void add_check_fit_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CheckFitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check-fit",
      "Compare the monitor on the fitted primitives with FCL on the real meshes, on random configurations");
  add_robot_options(*cmd, args->robot);
  cmd->add_option("--samples", args->samples, "Random configurations within the joint limits")->required();
  cmd->add_option("--seed", args->seed, "Seed of the sampler")->capture_default_str();
  cmd->add_option("--obstacles", args->obstacles, "Random boxes near the robot per configuration")
      ->capture_default_str();
  cmd->add_option("--json", args->json_path, "Write the figures to this JSON file");
  cmd->add_flag("--quiet", args->quiet, "No progress bar");
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace clearance::tools
