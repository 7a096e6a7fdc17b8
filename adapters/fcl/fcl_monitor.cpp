#include "clearance/adapters/fcl_monitor.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "clearance/adapters/fcl_adapter.h"

namespace clearance::fcl_adapter {
namespace {

// As in fcl_adapter.cpp: GJK stops when the distance changes by less than this (m).
constexpr double kDistanceTolerance = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using ObjectPtr = std::unique_ptr<fcl::CollisionObjectd>;

struct Element {
  int link;
  int element;
  int arm;  // -1 base
};

struct RobotPair {
  int a;  // element indices; a is body a of the result
  int b;
  PairClass pair_class;
};

// FCL's answer in our result type (see the header for what each field means).
SignedDistanceResult to_result(const fcl::DistanceResultd& fcl_result) noexcept {
  SignedDistanceResult r;
  r.distance = fcl_result.min_distance;
  r.p_WA = fcl_result.nearest_points[0];
  r.p_WB = fcl_result.nearest_points[1];
  const Eigen::Vector3d d = r.p_WB - r.p_WA;
  const double norm = d.norm();
  if (r.distance > 0.0 && norm > 0.0 && std::isfinite(norm)) {
    r.n_AB_W = d / norm;
  } else {
    r.n_AB_W = Eigen::Vector3d::Constant(kNaN);
  }
  return r;
}

// The bound a search for a minimum prunes against: AABB gap >= bound is
// skipped. Once the best pair overlaps (<= 0), boxes that touch must still be
// searched, as the monitor does, so that the minimum is the least value of
// every pair (FCL prunes a bound <= 0 to nothing: the gap is never negative).
double prune_bound(double best) noexcept { return best > 0.0 ? best : std::numeric_limits<double>::min(); }

}  // namespace

struct FclMonitor::Impl {
  int num_links = 0;
  std::vector<Element> elements;
  std::vector<Eigen::Isometry3d> X_LG;  // element geometry pose in its link frame
  std::vector<ObjectPtr> element_objects;
  std::vector<int> arm_elements;
  std::vector<int> base_elements;
  std::vector<RobotPair> robot_pairs;  // the monitor's, sorted by class

  std::vector<ObjectPtr> obstacle_objects;
  // Handle of obstacle_objects[i]; each object's user data points at its
  // entry, so the vector is sized once per rebuild and never grows after.
  std::vector<ObstacleHandle> obstacle_handles;
  std::vector<ObjectPtr> halfspace_objects;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> manager;

  fcl::DistanceRequestd request;

  explicit Impl(const Monitor& monitor);
  void rebuild_obstacles(const Monitor& monitor);

  Body element_body(int e) const noexcept {
    const Element& el = elements[static_cast<std::size_t>(e)];
    Body body;
    body.kind = BodyKind::kLink;
    body.link = el.link;
    body.element = el.element;
    return body;
  }
  fcl::CollisionObjectd* object(int e) const noexcept { return element_objects[static_cast<std::size_t>(e)].get(); }

  SignedDistanceResult distance(const fcl::CollisionObjectd* a, const fcl::CollisionObjectd* b) const {
    // A fresh result: DistanceResult keeps the smallest value it has seen,
    // and fcl::distance returns at once if that is already <= 0.
    fcl::DistanceResultd result;
    fcl::distance(a, b, request, result);
    return to_result(result);
  }
  MonitorPair robot_pair_result(const RobotPair& p, const SignedDistanceResult& r) const noexcept {
    MonitorPair out;
    out.pair_class = p.pair_class;
    out.a = element_body(p.a);
    out.b = element_body(p.b);
    out.result = r;
    return out;
  }

  void closest_robot_pair(PairClass pair_class, MonitorPair& best) const;
  void closest_obstacle(int e, PairClass pair_class, MonitorPair& best) const;
  void closest_of_class(PairClass pair_class, MonitorPair& best) const;

  // The standard FCL distance callbacks: the tree calls them with (tree
  // object, query object, data); `dist` is the bound the tree prunes
  // against (it descends where the AABB gap is < dist).
  struct MinimumData {
    const Impl* impl;
    int element;  // the query object
    PairClass pair_class;
    MonitorPair* best;
  };
  struct RangeData {
    const Impl* impl;
    int element;
    PairClass pair_class;
    double max_distance;
    double bound;
    std::vector<MonitorPair>* out;
  };
  static Body obstacle_body(const fcl::CollisionObjectd* o) noexcept {
    Body body;
    body.kind = BodyKind::kObstacle;
    body.obstacle = *static_cast<const ObstacleHandle*>(o->getUserData());
    return body;
  }
  static bool keep_minimum(fcl::CollisionObjectd* tree_object, fcl::CollisionObjectd* query, void* cdata,
                           double& dist) {
    MinimumData& data = *static_cast<MinimumData*>(cdata);
    const SignedDistanceResult r = data.impl->distance(query, tree_object);
    MonitorPair& best = *data.best;
    if (r.distance < best.result.distance) {
      best.pair_class = data.pair_class;
      best.a = data.impl->element_body(data.element);
      best.b = obstacle_body(tree_object);
      best.result = r;
    }
    dist = prune_bound(best.result.distance);
    return false;  // never stop early: a later pair may be closer
  }
  static bool keep_within(fcl::CollisionObjectd* tree_object, fcl::CollisionObjectd* query, void* cdata, double& dist) {
    RangeData& data = *static_cast<RangeData*>(cdata);
    const SignedDistanceResult r = data.impl->distance(query, tree_object);
    if (r.distance <= data.max_distance) {
      MonitorPair pair;
      pair.pair_class = data.pair_class;
      pair.a = data.impl->element_body(data.element);
      pair.b = obstacle_body(tree_object);
      pair.result = r;
      data.out->push_back(pair);
    }
    dist = data.bound;
    return false;
  }
};

FclMonitor::Impl::Impl(const Monitor& monitor) {
  const RobotModel& model = monitor.model();
  num_links = model.num_links();
  std::vector<int> first_element(static_cast<std::size_t>(num_links) + 1, 0);
  for (int l = 0; l < num_links; ++l) {
    first_element[static_cast<std::size_t>(l)] = static_cast<int>(elements.size());
    const Link& link = model.links()[static_cast<std::size_t>(l)];
    for (std::size_t c = 0; c < link.collisions.size(); ++c) {
      const Shape& shape_L = link.collisions[c].shape_L;
      const int arm = monitor.arm_of_link(l);
      (arm >= 0 ? arm_elements : base_elements).push_back(static_cast<int>(elements.size()));
      elements.push_back({l, static_cast<int>(c), arm});
      X_LG.push_back(make_pose(shape_L));
      element_objects.push_back(std::make_unique<fcl::CollisionObjectd>(make_geometry(shape_L)));
    }
  }
  first_element[static_cast<std::size_t>(num_links)] = static_cast<int>(elements.size());

  // Exactly the monitor's robot pairs, in its class order and orientation.
  auto element_index = [&](const Body& body) {
    return first_element[static_cast<std::size_t>(body.link)] + body.element;
  };
  for (const RobotElementPair& p : monitor.robot_element_pairs()) {
    robot_pairs.push_back({element_index(p.a), element_index(p.b), p.pair_class});
  }

  request.gjk_solver_type = fcl::GST_INDEP;
  request.enable_signed_distance = false;  // GST_INDEP signed aborts on penetrating capsules
  request.enable_nearest_points = true;
  request.distance_tolerance = kDistanceTolerance;

  rebuild_obstacles(monitor);
}

void FclMonitor::Impl::rebuild_obstacles(const Monitor& monitor) {
  if (monitor.model().num_links() != num_links) {
    throw std::invalid_argument("FclMonitor: the monitor's robot '" + monitor.model().name() + "' has " +
                                std::to_string(monitor.model().num_links()) + " links, the mirror " +
                                std::to_string(num_links));
  }
  manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  obstacle_objects.clear();
  obstacle_handles.clear();
  halfspace_objects.clear();
  for (ObstacleHandle h : monitor.obstacle_handles()) {
    const Shape& shape_W = monitor.obstacle(h);
    auto object = std::make_unique<fcl::CollisionObjectd>(make_geometry(shape_W), make_pose(shape_W));
    if (std::holds_alternative<Halfspace>(shape_W)) {
      halfspace_objects.push_back(std::move(object));
    } else {
      obstacle_objects.push_back(std::move(object));
      obstacle_handles.push_back(h);
    }
  }
  // obstacle_handles is complete: pointers into it stay valid until the next rebuild.
  std::vector<fcl::CollisionObjectd*> registered;
  registered.reserve(obstacle_objects.size());
  for (std::size_t i = 0; i < obstacle_objects.size(); ++i) {
    obstacle_objects[i]->setUserData(&obstacle_handles[i]);
    registered.push_back(obstacle_objects[i].get());
  }
  manager->registerObjects(registered);
  manager->setup();
}

void FclMonitor::Impl::closest_robot_pair(PairClass pair_class, MonitorPair& best) const {
  for (const RobotPair& p : robot_pairs) {
    if (p.pair_class != pair_class) continue;
    const fcl::CollisionObjectd* a = object(p.a);
    const fcl::CollisionObjectd* b = object(p.b);
    // The AABB gap never exceeds the distance: a pair no closer than best is skipped.
    if (!(a->getAABB().distance(b->getAABB()) < prune_bound(best.result.distance))) continue;
    const SignedDistanceResult r = distance(a, b);
    if (r.distance < best.result.distance) best = robot_pair_result(p, r);
  }
}

void FclMonitor::Impl::closest_of_class(PairClass pair_class, MonitorPair& best) const {
  switch (pair_class) {
    case PairClass::kArmObstacle:
      for (int e : arm_elements) closest_obstacle(e, pair_class, best);
      break;
    case PairClass::kBaseObstacle:
      for (int e : base_elements) closest_obstacle(e, pair_class, best);
      break;
    default:
      closest_robot_pair(pair_class, best);
  }
}

void FclMonitor::Impl::closest_obstacle(int e, PairClass pair_class, MonitorPair& best) const {
  MinimumData data{this, e, pair_class, &best};
  manager->distance(object(e), &data, &Impl::keep_minimum);
}

FclMonitor::FclMonitor(const Monitor& monitor) : impl_(std::make_unique<Impl>(monitor)) { sync(monitor); }
FclMonitor::~FclMonitor() = default;
FclMonitor::FclMonitor(FclMonitor&&) noexcept = default;
FclMonitor& FclMonitor::operator=(FclMonitor&&) noexcept = default;

void FclMonitor::sync(const Monitor& monitor) {
  Impl& m = *impl_;
  const std::vector<Eigen::Isometry3d>& X_WL = monitor.state().X_WL;
  for (std::size_t e = 0; e < m.elements.size(); ++e) {
    fcl::CollisionObjectd& object = *m.element_objects[e];
    object.setTransform(X_WL[static_cast<std::size_t>(m.elements[e].link)] * m.X_LG[e]);
    object.computeAABB();
  }
}

void FclMonitor::sync_obstacles(const Monitor& monitor) { impl_->rebuild_obstacles(monitor); }

void FclMonitor::move_obstacles(const Monitor& monitor) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < m.obstacle_objects.size(); ++i) {
    fcl::CollisionObjectd& object = *m.obstacle_objects[i];
    object.setTransform(make_pose(monitor.obstacle(m.obstacle_handles[i])));
    object.computeAABB();
  }
  m.manager->update();
}

MonitorPair FclMonitor::closest(PairClass pair_class) const {
  MonitorPair best;
  best.pair_class = pair_class;
  impl_->closest_of_class(pair_class, best);
  return best;
}

ClassMinimums FclMonitor::closest_by_class() const {
  ClassMinimums out;
  for (int c = 0; c < kNumPairClasses; ++c) out[static_cast<std::size_t>(c)] = closest(static_cast<PairClass>(c));
  return out;
}

MonitorPair FclMonitor::closest() const {
  // One bound shared by every class, as the monitor does.
  MonitorPair best;
  for (int c = 0; c < kNumPairClasses; ++c) impl_->closest_of_class(static_cast<PairClass>(c), best);
  return best;
}

void FclMonitor::closest_per_link(std::vector<MonitorPair>& out) const {
  const Impl& m = *impl_;
  out.resize(static_cast<std::size_t>(m.num_links));
  std::fill(out.begin(), out.end(), MonitorPair{});
  for (const RobotPair& p : m.robot_pairs) {
    const fcl::CollisionObjectd* a = m.object(p.a);
    const fcl::CollisionObjectd* b = m.object(p.b);
    MonitorPair& best_a = out[static_cast<std::size_t>(m.elements[static_cast<std::size_t>(p.a)].link)];
    MonitorPair& best_b = out[static_cast<std::size_t>(m.elements[static_cast<std::size_t>(p.b)].link)];
    const double bound = prune_bound(std::max(best_a.result.distance, best_b.result.distance));
    if (!(a->getAABB().distance(b->getAABB()) < bound)) continue;
    const SignedDistanceResult r = m.distance(a, b);
    if (r.distance < best_a.result.distance) best_a = m.robot_pair_result(p, r);
    if (r.distance < best_b.result.distance) best_b = m.robot_pair_result({p.b, p.a, p.pair_class}, r.swapped());
  }
  for (std::size_t e = 0; e < m.elements.size(); ++e) {
    const PairClass pair_class = m.elements[e].arm >= 0 ? PairClass::kArmObstacle : PairClass::kBaseObstacle;
    m.closest_obstacle(static_cast<int>(e), pair_class, out[static_cast<std::size_t>(m.elements[e].link)]);
  }
}

void FclMonitor::pairs_within(double max_distance, std::vector<MonitorPair>& out) const {
  const Impl& m = *impl_;
  out.clear();
  for (const RobotPair& p : m.robot_pairs) {
    const fcl::CollisionObjectd* a = m.object(p.a);
    const fcl::CollisionObjectd* b = m.object(p.b);
    if (a->getAABB().distance(b->getAABB()) > std::max(max_distance, 0.0)) continue;
    const SignedDistanceResult r = m.distance(a, b);
    if (r.distance <= max_distance) out.push_back(m.robot_pair_result(p, r));
  }
  // The tree descends where the AABB gap is strictly below the bound: nudge
  // it up so that a pair exactly at max_distance is still visited, and keep
  // it positive so that touching boxes are visited for max_distance <= 0.
  const double bound = prune_bound(std::nextafter(max_distance, kInf));
  for (std::size_t e = 0; e < m.elements.size(); ++e) {
    const PairClass pair_class = m.elements[e].arm >= 0 ? PairClass::kArmObstacle : PairClass::kBaseObstacle;
    Impl::RangeData data{&m, static_cast<int>(e), pair_class, max_distance, bound, &out};
    m.manager->distance(m.object(static_cast<int>(e)), &data, &Impl::keep_within);
  }
}

bool FclMonitor::collides_with_halfspaces() const {
  const Impl& m = *impl_;
  const fcl::CollisionRequestd request;
  for (const ObjectPtr& element : m.element_objects) {
    for (const ObjectPtr& halfspace : m.halfspace_objects) {
      fcl::CollisionResultd result;
      fcl::collide(element.get(), halfspace.get(), request, result);
      if (result.isCollision()) return true;
    }
  }
  return false;
}

int FclMonitor::num_mirrored_obstacles() const noexcept { return static_cast<int>(impl_->obstacle_objects.size()); }
int FclMonitor::num_skipped_halfspaces() const noexcept { return static_cast<int>(impl_->halfspace_objects.size()); }
int FclMonitor::num_robot_pairs() const noexcept { return static_cast<int>(impl_->robot_pairs.size()); }

}  // namespace clearance::fcl_adapter
