#pragma once
// Result of a signed-distance query between shapes A and B.

#include <Eigen/Core>
#include <limits>

namespace clearance {

/// Signed distance between shapes A and B, all in the world frame W.
///
/// - `distance` (m): positive when separated, zero when touching, and minus
///   the penetration depth (the length of the shortest translation of B that
///   separates the shapes) when they overlap.
/// - `p_WA`, `p_WB` (m): a witness point on the surface of A and of B: the
///   closest points when separated, the deepest points when overlapping.
/// - `n_AB_W`: unit normal from A to B. Translating B by -distance · n_AB_W
///   makes the shapes touch.
///
/// Invariant: p_WB − p_WA = distance · n_AB_W.
/// Every field starts as NaN so a field a kernel forgot to set is loud.
struct SignedDistanceResult {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

  double distance = kUnset;
  Eigen::Vector3d p_WA = Eigen::Vector3d::Constant(kUnset);
  Eigen::Vector3d p_WB = Eigen::Vector3d::Constant(kUnset);
  Eigen::Vector3d n_AB_W = Eigen::Vector3d::Constant(kUnset);

  /// The same answer with the roles of A and B exchanged.
  [[nodiscard]] SignedDistanceResult swapped() const noexcept {
    SignedDistanceResult r;
    r.distance = distance;
    r.p_WA = p_WB;
    r.p_WB = p_WA;
    r.n_AB_W = -n_AB_W;
    return r;
  }
};

}  // namespace clearance
