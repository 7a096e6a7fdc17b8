#include "clearance/geometry/bounding_sphere.h"

#include <limits>
#include <type_traits>
#include <variant>

namespace clearance {

BoundingSphere bounding_sphere_of(const Shape& shape) noexcept {
  return std::visit(
      [](const auto& s) -> BoundingSphere {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Sphere>) {
          return {s.p_WC, s.radius};
        } else if constexpr (std::is_same_v<T, Capsule>) {
          return {0.5 * (s.p_WP + s.p_WQ), 0.5 * (s.p_WQ - s.p_WP).norm() + s.radius};
        } else if constexpr (std::is_same_v<T, Box>) {
          return {s.X_WB.translation(), s.half_extents.norm()};
        } else {
          return {Eigen::Vector3d::Zero(), std::numeric_limits<double>::infinity()};
        }
      },
      shape);
}

}  // namespace clearance
