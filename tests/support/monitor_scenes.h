#pragma once
// Random obstacles around a robot, for broad-phase and mirror tests. The
// oracle that checks every pair is support/monitor_oracle.h.

#include <cmath>
#include <random>
#include <vector>

#include "clearance/geometry/shapes.h"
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

}  // namespace clearance::testing
