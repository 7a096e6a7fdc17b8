#pragma once
// Mirror of clearance shapes in libccd 2.1 (support and centre functions),
// for cross-checks of overlap and penetration depth. libccd headers stay out
// of this header.
//
// libccd works on bounded convex sets through their support mapping, so a
// half-space (unbounded) is not supported: is_supported() is false for it,
// support() returns std::nullopt and CcdPair throws.
//
// Direction convention: libccd's `dir` is the unit direction in which B must
// be translated by `depth` to separate the shapes, i.e. exactly our n_AB_W
// (translating B by −distance · n_AB_W = depth · n_AB_W makes them touch).
// The adapter passes it through unchanged as Penetration::direction; the
// tests check this on spheres. `position` is libccd's contact point: on
// curved shapes the midpoint between the two deepest points; where the
// deepest points are not unique (face–face contact of boxes) it is whatever
// libccd's barycentric recovery gives, not necessarily inside the overlap.

#include <limits>
#include <memory>
#include <optional>

#include "clearance/geometry/shapes.h"

namespace clearance::ccd_adapter {

/// Support point of each shape in world direction `dir` (need not be unit):
/// a point of the shape maximising dir · x. Ties go to endpoint P and to the
/// +half extent; a zero `dir` gives the sphere's centre, endpoint P and the
/// box's (+,+,+) vertex.
Eigen::Vector3d support(const Sphere& sphere, const Eigen::Vector3d& dir) noexcept;
Eigen::Vector3d support(const Capsule& capsule, const Eigen::Vector3d& dir) noexcept;
Eigen::Vector3d support(const Box& box, const Eigen::Vector3d& dir) noexcept;
/// std::nullopt for a half-space (not supported by libccd).
std::optional<Eigen::Vector3d> support(const Shape& shape, const Eigen::Vector3d& dir) noexcept;

/// Interior point used by MPR: sphere centre, capsule segment midpoint, box
/// centre. std::nullopt for a half-space.
std::optional<Eigen::Vector3d> centre(const Shape& shape) noexcept;

/// False for a half-space, true otherwise.
bool is_supported(const Shape& shape) noexcept;

/// Tolerances of the ccd_t CcdPair builds. libccd's EPA compares this with
/// a squared gap (m²), so its depth error on curved shapes goes like its
/// square root: measured on unit spheres 2e-5 m at 1e-9, 2.6e-7 m at 1e-12
/// (60 µs), 8e-8 m at 1e-14 (75 µs); 1e-12 is the chosen balance.
inline constexpr double kEpaTolerance = 1e-12;
/// MPR boundary tolerance (m).
inline constexpr double kMprTolerance = 1e-9;
/// GJK distance stop (unused by the queries above, set for completeness).
inline constexpr double kDistTolerance = 1e-12;
/// Iteration cap of GJK and MPR.
inline constexpr unsigned long kMaxIterations = 1000;

/// A pair of shapes bound to a ccd_t configured once in the constructor
/// with the tolerances below.
class CcdPair {
 public:
  /// Penetration as libccd reports it, mapped to our names (see the header
  /// notes for the convention). When `intersect` is false the other fields
  /// are NaN.
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  struct Penetration {
    bool intersect = false;
    double depth = kNaN;                                          ///< m, >= 0
    Eigen::Vector3d direction = Eigen::Vector3d::Constant(kNaN);  ///< unit, our n_AB_W
    Eigen::Vector3d position = Eigen::Vector3d::Constant(kNaN);   ///< m, W, libccd's contact point
  };

  /// @throws std::invalid_argument if a shape is a half-space or invalid.
  CcdPair(const Shape& a, const Shape& b);
  ~CcdPair();
  CcdPair(CcdPair&&) noexcept;
  CcdPair& operator=(CcdPair&&) noexcept;
  CcdPair(const CcdPair&) = delete;
  CcdPair& operator=(const CcdPair&) = delete;

  /// ccdGJKIntersect: true when the shapes overlap (touching is libccd's call).
  bool gjk_intersect() const;
  /// ccdGJKPenetration (GJK + EPA).
  Penetration gjk_penetration() const;
  /// ccdMPRPenetration (Minkowski portal refinement, uses the centres).
  Penetration mpr_penetration() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clearance::ccd_adapter
