#include "clearance/adapters/fcl_adapter.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace clearance::fcl_adapter {
namespace {

// FCL's GJK stops when the distance changes by less than this (m); 1e-9 is
// the tightest value measured to converge on every separated pair we test.
constexpr double kDistanceTolerance = 1e-9;

bool is_halfspace(const Shape& s) noexcept { return std::holds_alternative<Halfspace>(s); }

bool is_point_capsule(const Capsule& c) noexcept { return c.p_WP == c.p_WQ; }

// A representative interior point, for the fallback normal.
Eigen::Vector3d centre_of(const Shape& s) noexcept {
  return std::visit(
      [](const auto& shape) -> Eigen::Vector3d {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, Sphere>) {
          return shape.p_WC;
        } else if constexpr (std::is_same_v<T, Capsule>) {
          return 0.5 * (shape.p_WP + shape.p_WQ);
        } else if constexpr (std::is_same_v<T, Box>) {
          return shape.X_WB.translation();
        } else {
          return shape.offset * shape.n_W;  // closest boundary point to the origin
        }
      },
      s);
}

fcl::GJKSolverType to_fcl(Solver solver) noexcept {
  return solver == Solver::kLibccd ? fcl::GST_LIBCCD : fcl::GST_INDEP;
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometry<double>> make_geometry(const Shape& shape) {
  validate(shape);
  return std::visit(
      [](const auto& s) -> std::shared_ptr<fcl::CollisionGeometry<double>> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Sphere>) {
          return std::make_shared<fcl::Sphered>(s.radius);
        } else if constexpr (std::is_same_v<T, Capsule>) {
          if (is_point_capsule(s)) return std::make_shared<fcl::Sphered>(s.radius);
          return std::make_shared<fcl::Capsuled>(s.radius, (s.p_WQ - s.p_WP).norm());
        } else if constexpr (std::is_same_v<T, Box>) {
          const Eigen::Vector3d sides = 2.0 * s.half_extents;
          return std::make_shared<fcl::Boxd>(sides);
        } else {
          return std::make_shared<fcl::Halfspaced>(s.n_W, s.offset);
        }
      },
      shape);
}

Eigen::Isometry3d make_pose(const Shape& shape) {
  validate(shape);
  return std::visit(
      [](const auto& s) -> Eigen::Isometry3d {
        using T = std::decay_t<decltype(s)>;
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        if constexpr (std::is_same_v<T, Sphere>) {
          X.translation() = s.p_WC;
        } else if constexpr (std::is_same_v<T, Capsule>) {
          X.translation() = 0.5 * (s.p_WP + s.p_WQ);
          if (!is_point_capsule(s)) {
            // FromTwoVectors copes with the antiparallel case (rotation by pi).
            X.linear() =
                Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), s.p_WQ - s.p_WP).toRotationMatrix();
          }
        } else if constexpr (std::is_same_v<T, Box>) {
          X = s.X_WB;
        }
        return X;
      },
      shape);
}

bool is_distance_supported(const Shape& a, const Shape& b, Solver solver, bool signed_distance) noexcept {
  if (is_halfspace(a) || is_halfspace(b)) return false;
  return !(signed_distance && solver == Solver::kIndep);
}

struct FclPair::Impl {
  Shape a;
  Shape b;
  fcl::CollisionObjectd object_a;
  fcl::CollisionObjectd object_b;
  fcl::CollisionRequestd collision_request;
  fcl::CollisionResultd collision_result;
  fcl::DistanceRequestd distance_request;
  fcl::DistanceResultd distance_result;

  Impl(const Shape& shape_a, const Shape& shape_b)
      : a(shape_a),
        b(shape_b),
        object_a(make_geometry(shape_a), make_pose(shape_a)),
        object_b(make_geometry(shape_b), make_pose(shape_b)) {
    distance_request.enable_nearest_points = true;
    distance_request.distance_tolerance = kDistanceTolerance;
  }
};

FclPair::FclPair(const Shape& a, const Shape& b) : impl_(std::make_unique<Impl>(a, b)) {}
FclPair::~FclPair() = default;
FclPair::FclPair(FclPair&&) noexcept = default;
FclPair& FclPair::operator=(FclPair&&) noexcept = default;

SignedDistanceResult FclPair::distance(Solver solver, bool signed_distance) {
  Impl& m = *impl_;
  if (!is_distance_supported(m.a, m.b, solver, signed_distance)) {
    throw std::invalid_argument(std::string("FclPair::distance: FCL distance is not usable for ") + shape_name(m.a) +
                                "-" + shape_name(m.b) +
                                (signed_distance && solver == Solver::kIndep ? " with GST_INDEP signed" : ""));
  }
  m.distance_request.enable_signed_distance = signed_distance;
  m.distance_request.gjk_solver_type = to_fcl(solver);
  // DistanceResult keeps the smallest value ever seen.
  m.distance_result.clear();
  fcl::distance(&m.object_a, &m.object_b, m.distance_request, m.distance_result);

  SignedDistanceResult r;
  r.distance = m.distance_result.min_distance;
  r.p_WA = m.distance_result.nearest_points[0];
  r.p_WB = m.distance_result.nearest_points[1];
  const Eigen::Vector3d d = r.p_WB - r.p_WA;
  const double norm = d.norm();
  if (norm > 0.0 && r.distance != 0.0 && std::isfinite(norm)) {
    // p_WB − p_WA = distance · n: penetration flips the direction.
    r.n_AB_W = (r.distance > 0.0 ? 1.0 : -1.0) * d / norm;
  } else {
    const Eigen::Vector3d c = centre_of(m.b) - centre_of(m.a);
    const double c_norm = c.norm();
    r.n_AB_W = c_norm > 0.0 ? Eigen::Vector3d(c / c_norm) : Eigen::Vector3d::UnitZ();
  }
  return r;
}

bool FclPair::collide() {
  Impl& m = *impl_;
  m.collision_result.clear();
  fcl::collide(&m.object_a, &m.object_b, m.collision_request, m.collision_result);
  return m.collision_result.isCollision();
}

}  // namespace clearance::fcl_adapter
