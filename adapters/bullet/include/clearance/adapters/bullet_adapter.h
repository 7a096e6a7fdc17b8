#pragma once
// Mirror of clearance shapes in Bullet 3.24 (Debian's double-precision build,
// `pkg-config bullet-float64`), for cross-checks and benchmarks: the engine
// PyBullet users get. Bullet headers stay out of this header (pimpl), so its
// BT_USE_DOUBLE_PRECISION stays inside the adapter.
//
// Shape mapping (each shape in its local frame, placed by a btTransform):
//   Sphere            -> btSphereShape(radius) at p_WC. Bullet keeps the
//                        radius as the shape's margin: its core is the centre.
//   Capsule P–Q       -> btCapsuleShapeZ(radius, |Q − P|), centred at
//                        (P + Q)/2 with local z along (Q − P)/|Q − P|; its
//                        core is the segment, the radius its margin. A
//                        zero-length segment becomes btSphereShape(radius).
//   Box               -> btBoxShape(half_extents) at X_WB, with its margin
//                        set to 0 (Bullet's default 0.04 m margin would round
//                        the corners): the core is the box itself.
//   Halfspace         -> not mirrored: Bullet's plane (btStaticPlaneShape) is
//                        not a convex shape, so neither query below takes
//                        it. is_supported() is false and BulletPair throws.
//
// Two queries, both returned in our convention (SignedDistanceResult):
//   - signed_distance(): btGjkEpaSolver2::SignedDistance on the cores (GJK
//     when they are apart, EPA when they overlap; that overload ignores
//     margins), then the radii are taken off along the normal:
//       distance = core distance − r_A − r_B,
//       p_WA = core witness of A + r_A · n_AB_W, p_WB = core witness of B − r_B · n_AB_W,
//     which holds exactly for rounded shapes (a sphere or capsule is its
//     core grown by its radius), so every error is Bullet's GJK/EPA on the
//     cores.
//   - pair_detector(): btGjkPairDetector with a btVoronoiSimplexSolver and a
//     btGjkEpaPenetrationDepthSolver, the margins as above (the collision
//     world's narrow phase for convex pairs, as in PyBullet's
//     getClosestPoints), read through a btPointCollector.
// signed_distance()'s n_AB_W is (core witness of B − core witness of A) over
// the core distance when that exceeds kNormalFromWitnesses, else Bullet's own
// normal; pair_detector()'s is minus Bullet's normal on B. When Bullet
// answers nothing (GJK and EPA both fail) the result stays all NaN.
//
// Bullet's GJK and EPA run a bounded number of iterations and allocate
// nothing on the heap (bullet_adapter_test checks it); the validation runs
// them in child processes like FCL all the same.

#include <memory>

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance::bullet_adapter {

/// False for a half-space, true otherwise.
bool is_supported(const Shape& shape) noexcept;

/// |distance| (m) above which the normal is derived from the witnesses.
inline constexpr double kNormalFromWitnesses = 1e-12;

/// A pair of shapes mirrored into Bullet once (shapes and transforms built in
/// the constructor), so that a benchmark times only the query. Queries are
/// const and allocate nothing; one pair may be queried from several threads.
class BulletPair {
 public:
  /// @throws std::invalid_argument if a shape is invalid or a half-space.
  BulletPair(const Shape& a, const Shape& b);
  ~BulletPair();
  BulletPair(BulletPair&&) noexcept;
  BulletPair& operator=(BulletPair&&) noexcept;
  BulletPair(const BulletPair&) = delete;
  BulletPair& operator=(const BulletPair&) = delete;

  /// btGjkEpaSolver2::SignedDistance on the cores, radii taken off (see the
  /// header notes). All NaN when Bullet returns false.
  SignedDistanceResult signed_distance() const;
  /// btGjkPairDetector (GJK, EPA penetration solver) with the shapes'
  /// margins. All NaN when it reports no point.
  SignedDistanceResult pair_detector() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clearance::bullet_adapter
