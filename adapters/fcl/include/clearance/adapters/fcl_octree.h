#pragma once
// An OctoMap mirrored as FCL 0.7's fcl::OcTreed, for cross-checks against
// our kernels over voxel_boxes() (perception_io) and for timing FCL's octree
// traversal. FCL headers stay out of this header (pimpl); octomap::OcTree is
// only declared.
//
// Distances are FCL's, unchanged: fcl::distance(map, shape) with GST_INDEP,
// unsigned (enable_signed_distance off), nearest points on,
// distance_tolerance 1e-9, a fresh fcl::DistanceResultd per call (it keeps
// the smallest value it has seen). FCL treats each occupied leaf (log-odds
// at or above the tree's occupancy threshold, as octomap's isNodeOccupied)
// as an axis-aligned box of the leaf's size, and descends only through
// occupied inner nodes (octomap keeps an inner node's log-odds at the
// maximum of its children's, so no occupied leaf is missed on trees built by
// octomap's update functions or read from files). So:
//   - separated: the distance to the nearest occupied leaf; sphere–box is a
//     closed form in FCL, capsule–box and box–box are GJK (approximate);
//   - overlapping a voxel: FCL's value passed through (-1 on its
//     sphere–box path, a non-positive number otherwise): a verdict, not our
//     signed distance; points and normal are then meaningless (normal NaN);
//   - no occupied leaf at all (an empty tree included, which FCL 0.7 itself
//     would dereference): distance +infinity, points and normal NaN.
// Result roles: A is the map (p_WA on the nearest voxel), B the shape
// (p_WB on it); n_AB_W = (p_WB - p_WA) / |p_WB - p_WA| when the distance is
// positive and the points differ, NaN otherwise. The map's frame is W.

#include <memory>

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace octomap {
class OcTree;
}  // namespace octomap

namespace clearance::fcl_adapter {

class FclOcTree {
 public:
  /// Wraps `tree` (shared, not copied: FCL reads it in every query, so it
  /// must not change while this object lives) as an fcl::OcTreed at the
  /// identity pose.
  /// @throws std::invalid_argument if `tree` is null.
  explicit FclOcTree(std::shared_ptr<const octomap::OcTree> tree);
  ~FclOcTree();
  FclOcTree(FclOcTree&&) noexcept;
  FclOcTree& operator=(FclOcTree&&) noexcept;
  FclOcTree(const FclOcTree&) = delete;
  FclOcTree& operator=(const FclOcTree&) = delete;

  /// FCL's distance from the map (A) to `shape_W` (B), see the header notes.
  /// Builds the shape's FCL object on every call (make_geometry): setup
  /// work, not a real-time query. Not promised thread-safe (FCL promises
  /// nothing about concurrent queries on one tree).
  /// @throws std::invalid_argument if the shape is invalid or a half-space
  ///         (FCL 0.7's half-space distance is broken, see fcl_adapter.h).
  SignedDistanceResult distance(const Shape& shape_W) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clearance::fcl_adapter
