#pragma once
// A whole Monitor scene mirrored in FCL 0.7, answering the monitor's queries
// through FCL: for benchmarks that time FCL doing the monitor's job, and for
// tests that compare the two. FCL headers stay out of this header (pimpl).
//
// Mirror:
//   - one fcl::CollisionObjectd per robot collision element, its geometry
//     make_geometry(shape_L) built once (fcl_adapter.h), placed at
//     X_WL * make_pose(shape_L) by sync();
//   - every obstacle but the half-spaces in an
//     fcl::DynamicAABBTreeCollisionManagerd, rebuilt by sync_obstacles().
// Pairs: exactly the monitor's (monitor.h): the robot-internal pairs are
// Monitor::robot_element_pairs(), with their classes and orientation; every
// element against every obstacle (kArmObstacle or kBaseObstacle). Body a is
// always the element.
//
// Distances are FCL's, unchanged: fcl::distance with GST_INDEP, unsigned
// (enable_signed_distance off), nearest points on, distance_tolerance 1e-9.
// So:
//   - separated pairs: FCL's distance (> 0); sphere–sphere, sphere–capsule,
//     capsule–capsule and sphere–box are FCL's closed forms, every other
//     pair (capsule–box, box–box) is GJK and only approximately right;
//   - overlapping pairs: FCL's value passed through, which is -1 for every
//     pair but capsule–capsule (minus the segment distance shortfall, the
//     true penetration depth), and GJK may also give -1 for touching pairs.
//     It is a verdict (<= 0), not our signed distance; minima among
//     overlapping pairs are FCL's minima of those values (the searches keep
//     descending into touching AABBs once the best value is <= 0, as the
//     monitor does, so a minimum is always the least value of every pair).
//   - p_WA, p_WB: FCL's nearest points, in W (FCL 0.7 returns world-frame
//     points on the closed-form and GJK shape paths; fcl_monitor_test checks
//     it by hand). On overlapping pairs they are whatever FCL left there
//     (often zero): meaningless.
//   - n_AB_W = (p_WB - p_WA) / |p_WB - p_WA| when distance > 0 and the points
//     differ; NaN otherwise (overlap, touching): FCL gives no normal there.
//
// Half-space obstacles are skipped by every distance query: FCL 0.7's
// distance on half-spaces is broken (fcl_adapter.h). collides_with_halfspaces()
// reports their contacts through fcl::collide instead.
//
// Threads: queries are const but NOT thread-safe: FCL promises nothing about
// concurrent queries on one manager. Run one query at a time (the Monitor's
// own queries are thread-safe; these are not).

#include <memory>
#include <vector>

#include "clearance/monitor/monitor.h"

namespace clearance::fcl_adapter {

class FclMonitor {
 public:
  /// Mirrors the monitor's robot elements, pair lists and obstacles, and
  /// places the elements at the monitor's current link poses.
  /// @throws std::invalid_argument if a shape cannot be mirrored (invalid).
  explicit FclMonitor(const Monitor& monitor);
  ~FclMonitor();
  FclMonitor(FclMonitor&&) noexcept;
  FclMonitor& operator=(FclMonitor&&) noexcept;
  FclMonitor(const FclMonitor&) = delete;
  FclMonitor& operator=(const FclMonitor&) = delete;

  /// The per-cycle work of a control loop: copies the monitor's current link
  /// poses onto the element objects (setTransform + computeAABB each).
  /// Precondition: `monitor` is the one this mirror was built from (or holds
  /// the same robot model); not checked, as this is the timed path.
  void sync(const Monitor& monitor);
  /// Re-mirrors the obstacle set (added, moved, removed obstacles) by
  /// rebuilding the manager: setup-time work.
  /// @throws std::invalid_argument if the monitor's robot has a different
  ///         number of links than the mirrored one.
  void sync_obstacles(const Monitor& monitor);
  /// The per-cycle work for moving obstacles, FCL's way: sets each mirrored
  /// obstacle's pose from the monitor (setTransform + computeAABB) and
  /// refits the manager (update()). Precondition: since the last
  /// sync_obstacles the monitor's obstacles were only moved rigidly (same
  /// handles, order, types and sizes); not checked, as this is the timed path.
  void move_obstacles(const Monitor& monitor);

  /// The closest pair over every class (half-spaces skipped).
  MonitorPair closest() const;
  /// The closest pair of one class.
  MonitorPair closest(PairClass pair_class) const;
  /// The closest pair of every class.
  ClassMinimums closest_by_class() const;
  /// out[l]: the closest pair with link l as body a, as
  /// Monitor::closest_per_link. out is resized to the number of links.
  void closest_per_link(std::vector<MonitorPair>& out) const;
  /// Every checked pair whose FCL distance is <= max_distance (m), in no
  /// particular order (half-spaces skipped). out is cleared first.
  void pairs_within(double max_distance, std::vector<MonitorPair>& out) const;
  /// True when fcl::collide reports contact between any robot element and
  /// any half-space obstacle.
  bool collides_with_halfspaces() const;

  /// Obstacles in the manager (the monitor's, less its half-spaces).
  int num_mirrored_obstacles() const noexcept;
  /// Half-space obstacles skipped by the distance queries.
  int num_skipped_halfspaces() const noexcept;
  /// Robot-internal element pairs checked (equals Monitor::num_robot_pairs()).
  int num_robot_pairs() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clearance::fcl_adapter
