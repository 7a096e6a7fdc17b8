#include "clearance/kernels/signed_distance.h"

#include <type_traits>

namespace clearance {
namespace {

template <typename A, typename B>
constexpr bool kBothHalfspaces = std::is_same_v<A, Halfspace> && std::is_same_v<B, Halfspace>;

}  // namespace

bool is_supported_pair(const Shape& a, const Shape& b) noexcept {
  return !(std::holds_alternative<Halfspace>(a) && std::holds_alternative<Halfspace>(b));
}

SignedDistanceResult signed_distance(const Shape& a, const Shape& b) noexcept {
  return std::visit(
      [](const auto& sa, const auto& sb) -> SignedDistanceResult {
        using A = std::decay_t<decltype(sa)>;
        using B = std::decay_t<decltype(sb)>;
        if constexpr (kBothHalfspaces<A, B>) {
          return {};
        } else {
          return signed_distance(sa, sb);
        }
      },
      a, b);
}

bool overlaps(const Shape& a, const Shape& b, double margin) noexcept {
  if (const auto* ha = std::get_if<Halfspace>(&a)) {
    if (const auto* hb = std::get_if<Halfspace>(&b)) {
      // Disjoint only when the boundaries face away from each other: n_b = -n_a
      // and the gap between the planes, -(offset_a + offset_b), is >= margin.
      const bool opposite = ha->n_W == -hb->n_W;
      return !(opposite && -(ha->offset + hb->offset) >= margin);
    }
  }
  return signed_distance(a, b).distance < margin;
}

}  // namespace clearance
