#pragma once
// OctoMap occupancy trees read from files, as axis-aligned voxel boxes.
//
// Formats (liboctomap 1.9, octomap::OcTree only; ColorOcTree, OcTreeStamped
// and other tree types are rejected by their header id):
//   - ".bt", OcTree::writeBinary: first line "# Octomap OcTree binary file",
//     header lines "id OcTree", "size N", "res R", "data", then the
//     maximum-likelihood tree, 2 bytes per inner node;
//   - ".ot", AbstractOcTree::write: first line "# Octomap OcTree file", the
//     same header, then every node's log-odds (float) and child byte.
// Lines starting with '#' in the header are comments. The older .bt format
// without a header is not supported.
//
// What is checked before liboctomap sees the data (liboctomap's readers do
// not check their stream and recurse without a depth bound, so a corrupt
// file could otherwise read uninitialised bytes, build an unbounded tree or
// overflow the stack):
//   - the first line, a header of exactly the keys id, size, res, data (and
//     comments), id "OcTree", size <= kMaxOctomapNodes, res positive and
//     finite;
//   - the node stream itself, walked without recursion: no node below the
//     tree's depth of 16, exactly `size` nodes, exactly the file's bytes
//     (none missing, none left over), and (.ot) every log-odds finite.
// What liboctomap itself cannot protect against, and this does not check:
// a file changed between the check and the read (both read the same bytes
// here: the file is read into memory once), and occupancy values that are
// valid but meaningless (a .ot tree whose inner nodes disagree with their
// children: the leaves' values are used as stored).
//
// Bad input throws std::invalid_argument naming the file and the field.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "clearance/geometry/shapes.h"

namespace clearance::perception_io {

/// Largest node count an OctoMap file may declare (5e7 nodes, ~2 GB in
/// liboctomap's memory).
inline constexpr std::size_t kMaxOctomapNodes = 50'000'000;

/// The occupied leaves of an octree, each a cube.
struct OccupiedVoxels {
  /// Centre of each occupied leaf (m, in the map frame W).
  std::vector<Eigen::Vector3d> centres;
  /// Edge length of each (m): the resolution for a finest-level leaf, a
  /// power-of-two multiple of it for a pruned (coarser) leaf.
  std::vector<double> sizes;
  /// The tree's resolution: edge length of its finest voxels (m).
  double resolution = 0.0;
};

/// Loads a ".bt" or ".ot" OctoMap (by extension, case-insensitive) and
/// returns its occupied leaves (see occupied_voxels in octomap_tree.h).
/// @throws std::invalid_argument naming the file and field (see above).
OccupiedVoxels load_octomap(const std::string& path);

/// One axis-aligned Box per voxel (half extents size / 2, centred on the
/// voxel), in the order of `voxels`, for any consumer of obstacles.
/// @throws std::invalid_argument if a voxel is not a valid Box (centre
///         beyond kMaxCoordinate, size beyond 2 kMaxShapeSize, non-finite),
///         or centres and sizes differ in length.
std::vector<Shape> voxel_boxes(const OccupiedVoxels& voxels);

}  // namespace clearance::perception_io
