// The FCL mirror of an OctoMap (fcl_octree.h) against the same map as our
// ShapeSet of voxel boxes: FCL's sphere–box is a closed form, so separated
// spheres agree to rounding; capsules and boxes go through FCL's GJK, which
// only over-estimates (never below the exact distance, within centimetres).

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <memory>
#include <random>

#include "clearance/adapters/fcl_octree.h"
#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/shape_set.h"
#include "clearance/perception_io/octomap_tree.h"

namespace clearance {
namespace {

std::shared_ptr<octomap::OcTree> small_map() {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  // A wall of voxels and a few loose ones (x, y, z in m).
  for (double y = -0.5; y <= 0.5; y += 0.1) {
    for (double z = 0.05; z <= 0.8; z += 0.1) tree->updateNode(octomap::point3d(1.05f, float(y), float(z)), true);
  }
  tree->updateNode(octomap::point3d(-0.75f, 0.35f, 0.45f), true);
  tree->updateNode(octomap::point3d(0.25f, -0.85f, 1.25f), true);
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

TEST(FclOcTree, AgreesWithTheVoxelBoxes) {
  const auto tree = small_map();
  ShapeSet voxels;
  voxels.build(perception_io::voxel_boxes(perception_io::occupied_voxels(*tree)));
  ASSERT_GT(voxels.size(), 50u);
  const fcl_adapter::FclOcTree mirror(tree);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  int spheres = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d c(u(rng), u(rng), 0.6 + u(rng));
    const Shape probe = i % 2 == 0 ? Shape(Sphere(c, 0.05)) : Shape(Capsule(c, c + Eigen::Vector3d(0.1, 0.05, 0.2), 0.04));
    ShapeHit hit;
    ASSERT_TRUE(voxels.closest(probe, std::numeric_limits<double>::infinity(), &hit));
    if (hit.result.distance <= 1e-3) continue;  // FCL's unsigned answer is a verdict there
    const double fcl = mirror.distance(probe).distance;
    if (std::holds_alternative<Sphere>(probe)) {
      EXPECT_NEAR(fcl, hit.result.distance, 1e-9) << "probe " << i;
      ++spheres;
    } else {
      EXPECT_GE(fcl, hit.result.distance - 1e-9) << "probe " << i;
      EXPECT_LE(fcl, hit.result.distance + 0.05) << "probe " << i;
    }
  }
  EXPECT_GT(spheres, 50);
}

TEST(FclOcTree, EmptyMapAndBadInput) {
  auto empty = std::make_shared<octomap::OcTree>(0.1);
  const fcl_adapter::FclOcTree mirror(empty);
  EXPECT_TRUE(std::isinf(mirror.distance(Sphere(Eigen::Vector3d::Zero(), 0.1)).distance));
  EXPECT_THROW(fcl_adapter::FclOcTree(nullptr), std::invalid_argument);
  EXPECT_THROW(mirror.distance(Halfspace(Eigen::Vector3d::UnitZ(), 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace clearance
