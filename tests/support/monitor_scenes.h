#pragma once
// Random obstacles around a robot, and a brute-force oracle that checks every
// pair the monitor is meant to check, for broad-phase and mirror tests.

#include <cmath>
#include <random>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/monitor.h"
#include "support/random_motion.h"

namespace clearance::testing {

/// A sphere, capsule or box (sizes 2–40 cm, any orientation) centred
/// uniformly in the cube |p - centre|_inf <= half_side (m).
inline Shape random_obstacle(std::mt19937_64& rng, const Eigen::Vector3d& centre, double half_side) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> size(0.01, 0.2);
  const Eigen::Vector3d p = centre + half_side * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
    case 0:
      return Sphere(p, size(rng));
    case 1: {
      const Eigen::Vector3d axis = random_isometry(rng, 0.0).linear().col(0) * size(rng);
      return Capsule(p - axis, p + axis, size(rng));
    }
    default: {
      Eigen::Isometry3d X = random_isometry(rng, 0.0);
      X.translation() = p;
      return Box(X, Eigen::Vector3d(size(rng), size(rng), size(rng)));
    }
  }
}

/// The pair class the monitor should give two links (a != b), from its
/// grouping alone.
inline PairClass expected_class(const Monitor& m, int link_a, int link_b) {
  const int a = m.arm_of_link(link_a);
  const int b = m.arm_of_link(link_b);
  if (a >= 0 && b >= 0) return a == b ? PairClass::kSelf : PairClass::kArmArm;
  if (a < 0 && b < 0) return PairClass::kSelf;
  return PairClass::kArmBase;
}

/// Minimum signed distance of every class by checking every pair: the
/// robot pairs of m.checked_link_pairs() and every element against every
/// obstacle. +inf where a class has no pair.
inline std::array<double, kNumPairClasses> brute_force_minimums(const Monitor& m) {
  std::array<double, kNumPairClasses> best;
  best.fill(std::numeric_limits<double>::infinity());
  const auto& links = m.model().links();
  for (const auto& [la, lb] : m.checked_link_pairs()) {
    const auto c = static_cast<std::size_t>(expected_class(m, la, lb));
    for (std::size_t ea = 0; ea < links[static_cast<std::size_t>(la)].collisions.size(); ++ea) {
      for (std::size_t eb = 0; eb < links[static_cast<std::size_t>(lb)].collisions.size(); ++eb) {
        const double d =
            signed_distance(m.element_shape(la, static_cast<int>(ea)), m.element_shape(lb, static_cast<int>(eb)))
                .distance;
        best[c] = std::min(best[c], d);
      }
    }
  }
  for (int l = 0; l < m.model().num_links(); ++l) {
    const auto c = static_cast<std::size_t>(m.arm_of_link(l) >= 0 ? PairClass::kArmObstacle : PairClass::kBaseObstacle);
    for (std::size_t e = 0; e < links[static_cast<std::size_t>(l)].collisions.size(); ++e) {
      for (ObstacleHandle h : m.obstacle_handles()) {
        best[c] = std::min(best[c], signed_distance(m.element_shape(l, static_cast<int>(e)), m.obstacle(h)).distance);
      }
    }
  }
  return best;
}

}  // namespace clearance::testing
