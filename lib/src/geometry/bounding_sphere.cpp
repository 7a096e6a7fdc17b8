#include "clearance/geometry/bounding_sphere.h"

#include <limits>
#include <type_traits>
#include <variant>

namespace clearance {

BoundingSphere bounding_sphere_of(const Shape& shape) noexcept {
  return std::visit([](const auto& s) { return bounding_sphere_of(s); }, shape);
}

}  // namespace clearance
