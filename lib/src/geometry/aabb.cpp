#include "clearance/geometry/aabb.h"

#include <type_traits>
#include <variant>

namespace clearance {

Aabb aabb_of(const Shape& shape) noexcept {
  return std::visit(
      [](const auto& s) -> Aabb {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Sphere>) {
          return {s.p_WC.array() - s.radius, s.p_WC.array() + s.radius};
        } else if constexpr (std::is_same_v<T, Capsule>) {
          return {s.p_WP.cwiseMin(s.p_WQ).array() - s.radius, s.p_WP.cwiseMax(s.p_WQ).array() + s.radius};
        } else if constexpr (std::is_same_v<T, Box>) {
          // Half extent along world axis i: sum_j |R_ij| h_j.
          const Eigen::Vector3d reach = s.X_WB.linear().cwiseAbs() * s.half_extents;
          return {s.X_WB.translation() - reach, s.X_WB.translation() + reach};
        } else {
          constexpr double kInf = std::numeric_limits<double>::infinity();
          return {Eigen::Vector3d::Constant(-kInf), Eigen::Vector3d::Constant(kInf)};
        }
      },
      shape);
}

}  // namespace clearance
