#include "clearance/adapters/fcl_octree.h"

#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "clearance/adapters/fcl_adapter.h"

namespace clearance::fcl_adapter {
namespace {

// As fcl_adapter.cpp and fcl_monitor.cpp: the tightest GJK tolerance
// measured to converge on every separated pair we test (m).
constexpr double kDistanceTolerance = 1e-9;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

struct FclOcTree::Impl {
  std::shared_ptr<const octomap::OcTree> tree;
  std::unique_ptr<fcl::CollisionObjectd> map_object;
  fcl::DistanceRequestd request;
};

FclOcTree::FclOcTree(std::shared_ptr<const octomap::OcTree> tree) : impl_(std::make_unique<Impl>()) {
  if (!tree) throw std::invalid_argument("FclOcTree: null octomap::OcTree");
  impl_->tree = tree;
  auto geometry = std::make_shared<fcl::OcTreed>(tree);
  impl_->map_object = std::make_unique<fcl::CollisionObjectd>(geometry, Eigen::Isometry3d::Identity());
  impl_->map_object->computeAABB();
  impl_->request.gjk_solver_type = fcl::GST_INDEP;
  impl_->request.enable_signed_distance = false;  // as fcl_monitor: GST_INDEP signed aborts on some pairs
  impl_->request.enable_nearest_points = true;
  impl_->request.distance_tolerance = kDistanceTolerance;
}

FclOcTree::~FclOcTree() = default;
FclOcTree::FclOcTree(FclOcTree&&) noexcept = default;
FclOcTree& FclOcTree::operator=(FclOcTree&&) noexcept = default;

SignedDistanceResult FclOcTree::distance(const Shape& shape_W) const {
  if (std::holds_alternative<Halfspace>(shape_W)) {
    throw std::invalid_argument("FclOcTree::distance: half-space shapes are not supported (FCL 0.7's half-space "
                                "distance is broken)");
  }
  fcl::CollisionObjectd shape_object(make_geometry(shape_W), make_pose(shape_W));
  shape_object.computeAABB();
  SignedDistanceResult r;
  // FCL 0.7 dereferences the root of an empty tree (a segfault): no leaf,
  // no obstacle.
  if (impl_->tree->getRoot() == nullptr) {
    r.distance = std::numeric_limits<double>::infinity();
    return r;
  }
  // A fresh result: DistanceResult keeps the smallest value it has seen.
  fcl::DistanceResultd result;
  fcl::distance(impl_->map_object.get(), &shape_object, impl_->request, result);

  if (result.min_distance == std::numeric_limits<double>::max()) {
    r.distance = std::numeric_limits<double>::infinity();  // no occupied leaf
    return r;
  }
  r.distance = result.min_distance;
  r.p_WA = result.nearest_points[0];
  r.p_WB = result.nearest_points[1];
  const Eigen::Vector3d d = r.p_WB - r.p_WA;
  const double norm = d.norm();
  r.n_AB_W = r.distance > 0.0 && norm > 0.0 && std::isfinite(norm) ? Eigen::Vector3d(d / norm)
                                                                    : Eigen::Vector3d::Constant(kNaN);
  return r;
}

}  // namespace clearance::fcl_adapter
