#pragma once
// The occupied leaves of an in-memory octomap::OcTree. The one public header
// of perception_io that includes liboctomap: a target including it links
// liboctomap itself (CMake target `octomap`).

#include <octomap/OcTree.h>

#include "clearance/perception_io/octomap_file.h"

namespace clearance::perception_io {

/// Every leaf of `tree` that tree.isNodeOccupied() calls occupied, at its own
/// depth (a pruned leaf keeps its coarser size), in the order of
/// tree.begin_leafs(); centres and sizes in metres, in the map frame.
OccupiedVoxels occupied_voxels(const octomap::OcTree& tree);

}  // namespace clearance::perception_io
