#pragma once
// Joint configurations sampled within limits, and the angle between two
// rotations, for kinematics checks against independent truths.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>

#include "clearance/robot/robot_model.h"

namespace clearance::testing {

/// q uniform within each joint's limits; an unlimited joint in [-2 pi, 2 pi].
inline Eigen::VectorXd random_q(const RobotModel& model, std::mt19937_64& rng) {
  constexpr double kPi = 3.14159265358979323846;
  Eigen::VectorXd q(model.num_positions());
  for (int i = 0; i < q.size(); ++i) {
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits;
    const double lo = std::isfinite(lim.lower) ? lim.lower : -2.0 * kPi;
    const double hi = std::isfinite(lim.upper) ? lim.upper : 2.0 * kPi;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// Angle of R_a^T R_b without acos: ||R_a - R_b||_F = 2 sqrt(2) |sin(theta/2)|.
inline double rotation_angle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return 2.0 * std::asin(std::min(1.0, (R_a - R_b).norm() / (2.0 * std::sqrt(2.0))));
}

}  // namespace clearance::testing
