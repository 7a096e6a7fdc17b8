#pragma once
// Forward kinematics and point Jacobians, free functions in Pinocchio order
// (const model, state, inputs). The unchecked functions are the real-time
// path: noexcept, no allocation, errors through KinematicsStatus. The
// *_checked variants are for setup code and throw.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "clearance/robot/robot_model.h"
#include "clearance/robot/robot_state.h"

namespace clearance {

enum class KinematicsStatus {
  kOk,
  kWrongJointCount,  ///< q.size() != model.num_positions()
  kNonFiniteJoint,   ///< some q[i] is NaN or infinite
  kBadLink,          ///< link index out of range
  kWrongOutputSize,  ///< state or Jacobian not sized for the model
  kNonFinitePose,    ///< root pose or point not finite
};

const char* kinematics_status_name(KinematicsStatus status) noexcept;

/// Writes state.X_WL for every link, with the root link at X_W0 (identity in
/// the first overload). q: one value per movable joint (rad or m), in model
/// order. Values outside the limits are used as given (see
/// joints_out_of_limits). On any status but kOk the state is left unchanged.
/// Joint angles' sines and cosines come from batch_sin_cos (within 3 ULP;
/// a joint at 0 rad is exactly the identity).
KinematicsStatus forward_kinematics(const RobotModel& model, RobotState& state,
                                    const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;
KinematicsStatus forward_kinematics(const RobotModel& model, RobotState& state, const Eigen::Isometry3d& X_W0,
                                    const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

/// Geometric Jacobian of the point Q (p_WQ, m, world frame) rigidly attached
/// to link `link`, at the configuration last given to forward_kinematics:
/// [v_WQ; w_WL] = J * qdot, rows 0-2 the linear velocity of Q, rows 3-5 the
/// angular velocity of the link, both in W. J must be 6 x num_positions();
/// columns of joints not between the root and `link` are zero.
KinematicsStatus point_jacobian(const RobotModel& model, const RobotState& state, int link, const Eigen::Vector3d& p_WQ,
                                Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J) noexcept;

/// As forward_kinematics, for setup code.
/// @throws std::invalid_argument naming the field: "q" (wrong size, with both
///         sizes) or "q[i] (joint NAME)" (not finite).
void forward_kinematics_checked(const RobotModel& model, RobotState& state, const Eigen::Ref<const Eigen::VectorXd>& q);

/// As point_jacobian, returning J by value.
/// @throws std::invalid_argument naming "link", "p_WQ" or the state.
Eigen::Matrix<double, 6, Eigen::Dynamic> point_jacobian_checked(const RobotModel& model, const RobotState& state,
                                                                int link, const Eigen::Vector3d& p_WQ);

/// True if q has the model's size and every value lies within its joint's
/// position limits (inclusive). Never clamps.
bool within_limits(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

/// Indices i into q whose value is outside [lower, upper] of joint
/// joint_of_position(i) (a NaN counts as outside). Allocates: for reports.
/// @throws std::invalid_argument if q has the wrong size.
std::vector<int> joints_out_of_limits(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace clearance
