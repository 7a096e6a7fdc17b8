#pragma once
// Mirror of clearance shapes in FCL 0.7 (Debian's libfcl), for cross-checks
// and benchmarks. FCL headers stay out of this header: the objects live in
// the .cpp behind a pimpl.
//
// Shape mapping (FCL takes FULL lengths):
//   Sphere            -> fcl::Sphere(radius), pose = translation p_WC.
//   Capsule P–Q       -> fcl::Capsule(radius, |Q − P|), centred on its local
//                        origin along local z, so the pose puts the origin at
//                        (P + Q)/2 and z along (Q − P)/|Q − P|. A zero-length
//                        segment becomes fcl::Sphere(radius).
//   Box               -> fcl::Box(2 · half_extents), pose = X_WB. Zero half
//                        extents are passed as they are (FCL accepts them).
//   Halfspace         -> fcl::Halfspace(n_W, offset) = {x : n_W · x <= offset},
//                        identity pose.
//
// Known limits of FCL 0.7 that callers must respect (measured on Debian's
// build, whose asserts are on):
//   - FCL's distance() on a half-space pair segfaults (GST_LIBCCD) or
//     measures to the world origin (GST_INDEP): is_distance_supported() is
//     false for half-space pairs and FclPair::distance throws; use collide().
//   - GST_INDEP with signed distance aborts on penetrating capsules: that
//     combination is not supported either.
//   - GST_LIBCCD with signed distance can crash, abort or stall on
//     penetrating pairs and never returns for coincident sphere centres. Run
//     it through clearance::validation::evaluate_with_fcl (child processes)
//     unless the pair is known to be separated.

#include <memory>

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace fcl {
template <typename S>
class CollisionGeometry;
}  // namespace fcl

namespace clearance::fcl_adapter {

/// FCL's two narrow-phase solvers (fcl::GST_LIBCCD, fcl::GST_INDEP).
enum class Solver { kLibccd, kIndep };

/// FCL geometry of `shape` in its local frame (see the mapping above).
/// @throws std::invalid_argument if the shape is invalid (clearance::validate).
std::shared_ptr<fcl::CollisionGeometry<double>> make_geometry(const Shape& shape);

/// Pose in W of the geometry make_geometry(shape) returns (fcl::Transform3d
/// is Eigen::Isometry3d).
/// @throws std::invalid_argument if the shape is invalid.
Eigen::Isometry3d make_pose(const Shape& shape);

/// True when FclPair::distance may be called for this pair and mode: false
/// for any half-space pair and for (kIndep, signed) — see the header notes.
bool is_distance_supported(const Shape& a, const Shape& b, Solver solver, bool signed_distance) noexcept;

/// A pair of shapes mirrored into FCL once (objects and requests built in
/// the constructor) so that a benchmark times only the query.
class FclPair {
 public:
  /// @throws std::invalid_argument if either shape is invalid.
  FclPair(const Shape& a, const Shape& b);
  ~FclPair();
  FclPair(FclPair&&) noexcept;
  FclPair& operator=(FclPair&&) noexcept;
  FclPair(const FclPair&) = delete;
  FclPair& operator=(const FclPair&) = delete;

  /// fcl::distance with nearest points on and distance_tolerance 1e-9.
  /// signed_distance = true: GST_LIBCCD only (enable_signed_distance on).
  /// signed_distance = false: either solver, FCL's unsigned distance; on
  /// overlapping shapes FCL's own value (−1 or a non-positive number and
  /// unspecified points) is passed through.
  ///
  /// Returned in our convention: p_WA, p_WB are FCL's nearest points (world
  /// frame; deepest points when penetrating), and n_AB_W is derived from them
  /// as (p_WB − p_WA) / distance, normalised. When that is undefined (the
  /// points coincide, e.g. touching shapes, or distance is zero) n_AB_W
  /// falls back to the unit vector from A's centre to B's centre, and to +z
  /// if those coincide too; it is never NaN for finite FCL output. The
  /// invariant p_WB − p_WA = distance · n_AB_W then holds only as well as
  /// FCL's points allow.
  ///
  /// May crash, abort or never return inside FCL (see the header notes).
  /// @throws std::invalid_argument if !is_distance_supported(a, b, solver,
  ///         signed_distance); whatever FCL throws passes through.
  SignedDistanceResult distance(Solver solver, bool signed_distance);

  /// fcl::collide with a default CollisionRequest: true when FCL reports a
  /// contact. Supported for every pair, half-spaces included.
  bool collide();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clearance::fcl_adapter
