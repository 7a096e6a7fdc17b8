#include "clearance/adapters/ccd_adapter.h"

#include <ccd/ccd.h>

#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

namespace clearance::ccd_adapter {
namespace {

Eigen::Vector3d to_eigen(const ccd_vec3_t& v) noexcept { return {v.v[0], v.v[1], v.v[2]}; }

void to_ccd(const Eigen::Vector3d& p, ccd_vec3_t* out) noexcept {
  out->v[0] = p.x();
  out->v[1] = p.y();
  out->v[2] = p.z();
}

// libccd calls back with a `const void*`: the Shape itself (never a
// half-space, the constructor rejects those).
void support_callback(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Shape& shape = *static_cast<const Shape*>(obj);
  to_ccd(support(shape, to_eigen(*dir)).value_or(Eigen::Vector3d::Zero()), out);
}

void centre_callback(const void* obj, ccd_vec3_t* out) {
  const Shape& shape = *static_cast<const Shape*>(obj);
  to_ccd(centre(shape).value_or(Eigen::Vector3d::Zero()), out);
}

}  // namespace

Eigen::Vector3d support(const Sphere& sphere, const Eigen::Vector3d& dir) noexcept {
  const double norm = dir.norm();
  if (!(norm > 0.0)) return sphere.p_WC;
  return sphere.p_WC + (sphere.radius / norm) * dir;
}

Eigen::Vector3d support(const Capsule& capsule, const Eigen::Vector3d& dir) noexcept {
  const Eigen::Vector3d& end = dir.dot(capsule.p_WQ - capsule.p_WP) > 0.0 ? capsule.p_WQ : capsule.p_WP;
  const double norm = dir.norm();
  if (!(norm > 0.0)) return end;
  return end + (capsule.radius / norm) * dir;
}

Eigen::Vector3d support(const Box& box, const Eigen::Vector3d& dir) noexcept {
  const Eigen::Vector3d dir_B = box.X_WB.linear().transpose() * dir;
  Eigen::Vector3d p_B;
  for (int i = 0; i < 3; ++i) p_B[i] = dir_B[i] < 0.0 ? -box.half_extents[i] : box.half_extents[i];
  return box.X_WB * p_B;
}

std::optional<Eigen::Vector3d> support(const Shape& shape, const Eigen::Vector3d& dir) noexcept {
  return std::visit(
      [&dir](const auto& s) -> std::optional<Eigen::Vector3d> {
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, Halfspace>) {
          return std::nullopt;
        } else {
          return support(s, dir);
        }
      },
      shape);
}

std::optional<Eigen::Vector3d> centre(const Shape& shape) noexcept {
  return std::visit(
      [](const auto& s) -> std::optional<Eigen::Vector3d> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Sphere>) {
          return s.p_WC;
        } else if constexpr (std::is_same_v<T, Capsule>) {
          return 0.5 * (s.p_WP + s.p_WQ);
        } else if constexpr (std::is_same_v<T, Box>) {
          return s.X_WB.translation();
        } else {
          return std::nullopt;
        }
      },
      shape);
}

bool is_supported(const Shape& shape) noexcept { return !std::holds_alternative<Halfspace>(shape); }

struct CcdPair::Impl {
  // Stable addresses: libccd keeps `const void*` to these during a query.
  Shape a;
  Shape b;
  ccd_t ccd;
};

CcdPair::CcdPair(const Shape& a, const Shape& b) : impl_(std::make_unique<Impl>()) {
  for (const Shape* s : {&a, &b}) {
    validate(*s);
    if (!is_supported(*s)) {
      throw std::invalid_argument(std::string("CcdPair: libccd does not support shape '") + shape_name(*s) + "'");
    }
  }
  impl_->a = a;
  impl_->b = b;
  ccd_t& ccd = impl_->ccd;
  CCD_INIT(&ccd);
  ccd.support1 = support_callback;
  ccd.support2 = support_callback;
  ccd.center1 = centre_callback;
  ccd.center2 = centre_callback;
  ccd.max_iterations = kMaxIterations;
  ccd.epa_tolerance = kEpaTolerance;
  ccd.mpr_tolerance = kMprTolerance;
  ccd.dist_tolerance = kDistTolerance;
}

CcdPair::~CcdPair() = default;
CcdPair::CcdPair(CcdPair&&) noexcept = default;
CcdPair& CcdPair::operator=(CcdPair&&) noexcept = default;

bool CcdPair::gjk_intersect() const { return ccdGJKIntersect(&impl_->a, &impl_->b, &impl_->ccd) != 0; }

namespace {

using Penetration = CcdPair::Penetration;
using PenetrationFn = int (*)(const void*, const void*, const ccd_t*, ccd_real_t*, ccd_vec3_t*, ccd_vec3_t*);

Penetration run_penetration(PenetrationFn fn, const Shape& a, const Shape& b, const ccd_t& ccd) {
  ccd_real_t depth = 0.0;
  ccd_vec3_t dir;
  ccd_vec3_t pos;
  ccdVec3Set(&dir, 0.0, 0.0, 0.0);
  ccdVec3Set(&pos, 0.0, 0.0, 0.0);
  Penetration p;
  // 0: intersecting; -1: separated; -2 (EPA only): allocation failure.
  const int status = fn(&a, &b, &ccd, &depth, &dir, &pos);
  if (status == -2) throw std::bad_alloc();
  if (status != 0) return p;
  p.intersect = true;
  p.depth = depth;
  p.direction = to_eigen(dir);
  p.position = to_eigen(pos);
  return p;
}

}  // namespace

CcdPair::Penetration CcdPair::gjk_penetration() const {
  return run_penetration(ccdGJKPenetration, impl_->a, impl_->b, impl_->ccd);
}

CcdPair::Penetration CcdPair::mpr_penetration() const {
  return run_penetration(ccdMPRPenetration, impl_->a, impl_->b, impl_->ccd);
}

}  // namespace clearance::ccd_adapter
