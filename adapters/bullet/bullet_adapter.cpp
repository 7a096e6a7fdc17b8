#include "clearance/adapters/bullet_adapter.h"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

static_assert(std::is_same_v<btScalar, double>, "the Bullet adapter needs Bullet's double-precision build");

namespace clearance::bullet_adapter {
namespace {

btVector3 to_bullet(const Eigen::Vector3d& v) noexcept { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d to_eigen(const btVector3& v) noexcept { return {v.x(), v.y(), v.z()}; }

btTransform to_bullet(const Eigen::Isometry3d& X) noexcept {
  const Eigen::Matrix3d& R = X.linear();
  const btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(basis, to_bullet(X.translation()));
}

// One shape in Bullet: the convex shape, its pose in W and the radius that
// Bullet keeps as its margin (0 for a box).
struct Mirrored {
  std::unique_ptr<btConvexShape> shape;
  btTransform X_WS;
  double radius = 0.0;
};

Mirrored mirror(const Sphere& s) {
  Mirrored m;
  m.shape = std::make_unique<btSphereShape>(s.radius);
  m.X_WS = btTransform(btMatrix3x3::getIdentity(), to_bullet(s.p_WC));
  m.radius = s.radius;
  return m;
}

Mirrored mirror(const Capsule& c) {
  const Eigen::Vector3d axis = c.p_WQ - c.p_WP;
  const double length = axis.norm();
  if (!(length > 0.0)) return mirror(Sphere(c.p_WP, c.radius));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length).toRotationMatrix();
  X.translation() = 0.5 * (c.p_WP + c.p_WQ);
  Mirrored m;
  m.shape = std::make_unique<btCapsuleShapeZ>(c.radius, length);
  m.X_WS = to_bullet(X);
  m.radius = c.radius;
  return m;
}

Mirrored mirror(const Box& b) {
  Mirrored m;
  auto box = std::make_unique<btBoxShape>(to_bullet(b.half_extents));
  // btBoxShape::setMargin keeps the full extents: the core becomes the box.
  box->setMargin(0.0);
  m.shape = std::move(box);
  m.X_WS = to_bullet(b.X_WB);
  m.radius = 0.0;
  return m;
}

Mirrored mirror(const Shape& shape) {
  return std::visit(
      [](const auto& s) -> Mirrored {
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, Halfspace>) {
          throw std::invalid_argument("BulletPair: Bullet has no convex half-space");
        } else {
          return mirror(s);
        }
      },
      shape);
}

// Unit vector along v, NaN when v is zero or not finite.
Eigen::Vector3d unit_or_nan(const Eigen::Vector3d& v) noexcept {
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return Eigen::Vector3d::Constant(SignedDistanceResult::kUnset);
  return v / n;
}

}  // namespace

bool is_supported(const Shape& shape) noexcept { return !std::holds_alternative<Halfspace>(shape); }

struct BulletPair::Impl {
  Mirrored a;
  Mirrored b;
};

BulletPair::BulletPair(const Shape& a, const Shape& b) : impl_(std::make_unique<Impl>()) {
  for (const Shape* s : {&a, &b}) {
    validate(*s);
    if (!is_supported(*s)) {
      throw std::invalid_argument(std::string("BulletPair: Bullet's GJK/EPA does not support shape '") +
                                  shape_name(*s) + "'");
    }
  }
  impl_->a = mirror(a);
  impl_->b = mirror(b);
}

BulletPair::~BulletPair() = default;
BulletPair::BulletPair(BulletPair&&) noexcept = default;
BulletPair& BulletPair::operator=(BulletPair&&) noexcept = default;

SignedDistanceResult BulletPair::signed_distance() const {
  const Mirrored& a = impl_->a;
  const Mirrored& b = impl_->b;
  // The first search direction btGjkEpaPenetrationDepthSolver uses too.
  const btVector3 guess = b.X_WS.getOrigin() - a.X_WS.getOrigin();
  btGjkEpaSolver2::sResults r;
  SignedDistanceResult out;
  if (!btGjkEpaSolver2::SignedDistance(a.shape.get(), a.X_WS, b.shape.get(), b.X_WS, guess, r)) return out;
  const Eigen::Vector3d w_A = to_eigen(r.witnesses[0]);
  const Eigen::Vector3d w_B = to_eigen(r.witnesses[1]);
  const double core = r.distance;
  // Bullet's normal points from B to A in A's local frame (GJK: w_A − w_B;
  // EPA: minus the separating direction).
  const Eigen::Vector3d n = std::abs(core) > kNormalFromWitnesses
                                ? Eigen::Vector3d((w_B - w_A) / core)
                                : unit_or_nan(-to_eigen(a.X_WS.getBasis() * r.normal));
  out.distance = core - a.radius - b.radius;
  out.n_AB_W = n;
  out.p_WA = a.radius > 0.0 ? Eigen::Vector3d(w_A + a.radius * n) : w_A;
  out.p_WB = b.radius > 0.0 ? Eigen::Vector3d(w_B - b.radius * n) : w_B;
  return out;
}

SignedDistanceResult BulletPair::pair_detector() const {
  const Mirrored& a = impl_->a;
  const Mirrored& b = impl_->b;
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver penetration;
  btGjkPairDetector detector(a.shape.get(), b.shape.get(), &simplex, &penetration);
  btGjkPairDetector::ClosestPointInput input;
  input.m_transformA = a.X_WS;
  input.m_transformB = b.X_WS;
  btPointCollector points;
  detector.getClosestPoints(input, points, nullptr);
  SignedDistanceResult out;
  if (!points.m_hasResult) return out;
  // Bullet's contact: m_pointInWorld on B, the normal from B to A, and the
  // point on A at m_pointInWorld + m_distance · normal.
  const Eigen::Vector3d n_BA = to_eigen(points.m_normalOnBInWorld);
  out.distance = points.m_distance;
  out.n_AB_W = -n_BA;
  out.p_WB = to_eigen(points.m_pointInWorld);
  out.p_WA = out.p_WB + points.m_distance * n_BA;
  return out;
}

}  // namespace clearance::bullet_adapter
