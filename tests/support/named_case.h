#pragma once
// Hand-derived configurations replayed under random rigid motions.

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "clearance/kernels/signed_distance.h"
#include "support/random_motion.h"

namespace clearance::testing {

struct NamedCase {
  std::string name;
  Shape a;
  Shape b;
  double distance;                         ///< m, derived by hand
  std::optional<Eigen::Vector3d> normal;   ///< n_AB_W when unique (or chosen by contract)
  std::optional<Eigen::Vector3d> p_WA;     ///< when unique
  std::optional<Eigen::Vector3d> p_WB;     ///< when unique
};

/// Checks the case as written and moved by `motions` random rigid motions.
/// Normal and witnesses are checked only where the case gives them. Where
/// they come from a tie-break (a world-fixed fallback axis, a point exactly on
/// an edge, a face exactly parallel), a motion's rounding breaks the tie, so
/// `ties_checked_unmoved_only` checks them in the written pose alone.
inline void expect_case(const NamedCase& c, int motions = 20, bool ties_checked_unmoved_only = false, double tol = 1e-12) {
  SCOPED_TRACE("case " + c.name);
  std::mt19937_64 rng(std::hash<std::string>{}(c.name));
  for (int m = 0; m <= motions; ++m) {
    const Eigen::Isometry3d X = m == 0 ? Eigen::Isometry3d::Identity() : random_isometry(rng, 3.0);
    SCOPED_TRACE("motion " + std::to_string(m));
    const SignedDistanceResult r = signed_distance(transformed(c.a, X), transformed(c.b, X));
    EXPECT_NEAR(r.distance, c.distance, tol);
    if (c.normal && (m == 0 || !ties_checked_unmoved_only)) {
      EXPECT_LE((r.n_AB_W - X.linear() * *c.normal).norm(), tol) << r.n_AB_W.transpose();
    }
    if (c.p_WA && (m == 0 || !ties_checked_unmoved_only)) {
      EXPECT_LE((r.p_WA - X * *c.p_WA).norm(), tol) << r.p_WA.transpose();
    }
    if (c.p_WB && (m == 0 || !ties_checked_unmoved_only)) {
      EXPECT_LE((r.p_WB - X * *c.p_WB).norm(), tol) << r.p_WB.transpose();
    }
    EXPECT_LE((r.p_WB - r.p_WA - r.distance * r.n_AB_W).norm(), tol);
  }
}

inline Box axis_box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = centre;
  return Box(X, half);
}

}  // namespace clearance::testing
