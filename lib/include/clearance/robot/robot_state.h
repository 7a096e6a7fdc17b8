#pragma once
// Per-query scratch for one RobotModel (Pinocchio's Data): sized once from the
// model, then written by forward_kinematics without allocating. One model
// serves many threads, each with its own state.

#include <Eigen/Geometry>
#include <vector>

#include "clearance/robot/robot_model.h"

namespace clearance {

struct RobotState {
  RobotState() = default;
  /// Sizes the state for `model`; link poses start at identity.
  explicit RobotState(const RobotModel& model);

  /// X_WL[i]: pose of link i in the world frame, valid after forward_kinematics.
  std::vector<Eigen::Isometry3d> X_WL;
};

}  // namespace clearance
