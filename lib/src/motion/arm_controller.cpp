#include "clearance/motion/arm_controller.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace clearance {
namespace {

void require_positive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("arm controller: ") + field + " must be positive and finite");
  }
}

}  // namespace

ArmController::ArmController(const Monitor& monitor, const std::string& arm, const std::string& end_effector_link,
                             const ArmControllerParameters& parameters)
    : params_(parameters) {
  require_positive(params_.damping, "damping");
  require_positive(params_.repulsion_damping, "repulsion_damping");
  require_positive(params_.repulsion_distance, "repulsion_distance");
  require_positive(params_.repulsion_speed, "repulsion_speed");
  if (!(params_.joint_limit_margin >= 0.0) || !std::isfinite(params_.joint_limit_margin)) {
    throw std::invalid_argument("arm controller: joint_limit_margin must be >= 0 and finite");
  }
  const auto& names = monitor.arm_names();
  const auto it = std::find(names.begin(), names.end(), arm);
  if (it == names.end()) throw std::invalid_argument("arm controller: the robot has no arm '" + arm + "'");
  arm_ = static_cast<int>(it - names.begin());
  const RobotModel& model = monitor.model();
  ee_link_ = model.find_link(end_effector_link);
  if (ee_link_ < 0) {
    throw std::invalid_argument("arm controller for arm '" + arm + "': end_effector_link '" + end_effector_link +
                                "' is not a link");
  }
  if (monitor.arm_of_link(ee_link_) != arm_) {
    throw std::invalid_argument("arm controller for arm '" + arm + "': end_effector_link '" + end_effector_link +
                                "' is not in that arm");
  }
  // The arm's own movable joints from its root to the end effector, root
  // first. Joints of the base side (a torso lift both arms ride on) are not
  // this arm's to drive: they stay as the caller sets them.
  for (int l = ee_link_; l > 0 && monitor.arm_of_link(l) == arm_;) {
    const Joint& joint =
        model.joints()[static_cast<std::size_t>(model.links()[static_cast<std::size_t>(l)].parent_joint)];
    if (joint.q_index >= 0) {
      // A zero limit (velocity="0", or urdfdom's default for an omitted
      // velocity= in versions that accept the omission) would
      // clamp every command to 0: the arm would stand still while step()
      // reports success. Refused here rather than treated as locked, so the
      // file is fixed instead of a joint silently dropped from the arm.
      if (!(joint.limits.velocity > 0.0)) {
        throw std::invalid_argument("arm controller for arm '" + arm + "': joint '" + joint.name +
                                    "' has velocity limit 0 (URDF <limit velocity>): it could never "
                                    "move; give it a positive velocity limit or make it fixed");
      }
      q_indices_.insert(q_indices_.begin(), joint.q_index);
    }
    l = joint.parent_link;
  }
  if (q_indices_.empty() || static_cast<int>(q_indices_.size()) > kMaxArmJoints) {
    throw std::invalid_argument("arm controller for arm '" + arm + "': " + std::to_string(q_indices_.size()) +
                                " movable joints to the end effector (1 to " + std::to_string(kMaxArmJoints) +
                                " supported)");
  }
  J_full_.setZero(6, model.num_positions());
}

Eigen::Vector3d ArmController::end_effector_position(const Monitor& monitor) const noexcept {
  return monitor.state().X_WL[static_cast<std::size_t>(ee_link_)].translation();
}

bool ArmController::arm_jacobian(const Monitor& monitor, int link, const Eigen::Vector3d& p_WQ,
                                 ArmJacobian& J) noexcept {
  if (point_jacobian(monitor.model(), monitor.state(), link, p_WQ, J_full_) != KinematicsStatus::kOk) return false;
  J.resize(3, static_cast<Eigen::Index>(q_indices_.size()));
  for (std::size_t k = 0; k < q_indices_.size(); ++k) {
    J.col(static_cast<Eigen::Index>(k)) = J_full_.block<3, 1>(0, q_indices_[k]);
  }
  return true;
}

// J^T (J J^T + lambda^2 I)^-1 v: the damped least-squares solution
// (Wampler 1986; Nakamura and Hanafusa 1986).
ArmController::ArmVector ArmController::damped_inverse_times(const ArmJacobian& J, const Eigen::Vector3d& v,
                                                             double damping) noexcept {
  Eigen::Matrix3d A = J * J.transpose();
  A.diagonal().array() += damping * damping;
  return J.transpose() * A.ldlt().solve(v);
}

ArmStatus ArmController::step(const Monitor& monitor, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Vector3d& v_W_desired, const Eigen::Vector3d& v_W_carried,
                              const std::vector<MonitorPair>& near, double dt,
                              Eigen::Ref<Eigen::VectorXd> qdot) noexcept {
  const RobotModel& model = monitor.model();
  last_repulsion_speed_ = 0.0;
  if (q.size() != model.num_positions() || qdot.size() != model.num_positions() || !q.allFinite() ||
      !v_W_desired.allFinite() || !v_W_carried.allFinite() || !(dt > 0.0) || !std::isfinite(dt)) {
    return ArmStatus::kBadInput;
  }
  const Eigen::Index n = static_cast<Eigen::Index>(q_indices_.size());

  // Task: the end effector's velocity relative to what the base gives it.
  ArmJacobian J_ee;
  if (!arm_jacobian(monitor, ee_link_, end_effector_position(monitor), J_ee)) return ArmStatus::kBadInput;
  // J^+ = J^T (J J^T + lambda^2 I)^-1, factored once for the task and its
  // null space N = I - J^+ J.
  Eigen::Matrix3d A = J_ee * J_ee.transpose();
  A.diagonal().array() += params_.damping * params_.damping;
  const Eigen::LDLT<Eigen::Matrix3d> A_ldlt(A);
  ArmVector qdot_arm = J_ee.transpose() * A_ldlt.solve(v_W_desired - v_W_carried);
  ArmMatrix N = ArmMatrix::Identity(n, n);
  N.noalias() -= J_ee.transpose() * A_ldlt.solve(J_ee);

  // Repulsion: every near pair touching one of this arm's links pushes
  // that link's witness point away from the other body.
  ArmVector qdot_repulsion = ArmVector::Zero(n);
  ArmJacobian J_point;
  for (const MonitorPair& pair : near) {
    for (int side = 0; side < 2; ++side) {
      const Body& body = side == 0 ? pair.a : pair.b;
      if (body.kind != BodyKind::kLink || monitor.arm_of_link(body.link) != arm_) continue;
      const double d = pair.result.distance;
      if (!(d < params_.repulsion_distance)) continue;
      // n_AB_W points from a to b: a moves along -n, b along +n.
      const Eigen::Vector3d away = side == 0 ? -pair.result.n_AB_W : pair.result.n_AB_W;
      const Eigen::Vector3d& point = side == 0 ? pair.result.p_WA : pair.result.p_WB;
      if (!away.allFinite() || !point.allFinite()) continue;
      const double closeness = std::min(1.0, 1.0 - d / params_.repulsion_distance);
      const Eigen::Vector3d v_push = params_.repulsion_speed * closeness * closeness * away;
      if (!arm_jacobian(monitor, body.link, point, J_point)) continue;
      qdot_repulsion += damped_inverse_times(J_point, v_push, params_.repulsion_damping);
      last_repulsion_speed_ = std::max(last_repulsion_speed_, v_push.norm());
    }
  }
  qdot_arm.noalias() += N * qdot_repulsion;

  // Velocity limits by one common factor (keeps the direction), then each
  // joint slowed so that it stops at its limit margin within dt.
  double scale = 1.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Joint& joint =
        model.joints()[static_cast<std::size_t>(model.joint_of_position(q_indices_[static_cast<std::size_t>(k)]))];
    const double vmax = joint.limits.velocity;
    if (std::isfinite(vmax) && std::abs(qdot_arm[k]) > vmax) scale = std::min(scale, vmax / std::abs(qdot_arm[k]));
  }
  qdot_arm *= scale;
  ArmStatus status = ArmStatus::kOk;
  for (Eigen::Index k = 0; k < n; ++k) {
    const int qi = q_indices_[static_cast<std::size_t>(k)];
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(model.joint_of_position(qi))].limits;
    const double lo = lim.lower + params_.joint_limit_margin;
    const double hi = lim.upper - params_.joint_limit_margin;
    double v = qdot_arm[k];
    if (std::isfinite(lim.upper) && q[qi] + v * dt > hi) v = std::min(v, std::max(0.0, (hi - q[qi]) / dt));
    if (std::isfinite(lim.lower) && q[qi] + v * dt < lo) v = std::max(v, std::min(0.0, (lo - q[qi]) / dt));
    if (v != qdot_arm[k]) status = ArmStatus::kJointLimited;
    qdot[qi] = v;
  }
  return status;
}

}  // namespace clearance
