#include "clearance/geometry/aabb.h"

#include <type_traits>
#include <variant>

namespace clearance {

Aabb aabb_of(const Shape& shape) noexcept {
  return std::visit([](const auto& s) { return aabb_of(s); }, shape);
}

}  // namespace clearance
