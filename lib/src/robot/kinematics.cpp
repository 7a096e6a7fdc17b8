#include "clearance/robot/kinematics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "clearance/kernels/batch.h"

namespace clearance {
namespace {

// Every entry finite: x * 0 is 0 for finite x and NaN otherwise, so one sum
// without branches tells (allFinite branches on every entry).
template <class Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) noexcept {
  return (m.derived().array() * 0.0).sum() == 0.0;
}

KinematicsStatus check_q(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (q.size() != model.num_positions()) return KinematicsStatus::kWrongJointCount;
  if (!all_finite(q)) return KinematicsStatus::kNonFiniteJoint;
  return KinematicsStatus::kOk;
}

}  // namespace

const char* kinematics_status_name(KinematicsStatus status) noexcept {
  switch (status) {
    case KinematicsStatus::kOk:
      return "ok";
    case KinematicsStatus::kWrongJointCount:
      return "wrong joint count";
    case KinematicsStatus::kNonFiniteJoint:
      return "non-finite joint value";
    case KinematicsStatus::kBadLink:
      return "bad link index";
    case KinematicsStatus::kWrongOutputSize:
      return "wrong output size";
    case KinematicsStatus::kNonFinitePose:
      return "non-finite pose or point";
  }
  return "unknown";
}

namespace {

// X's rotation R <- R R_axis(theta) for a unit axis, given c = cos(theta)
// and s = sin(theta). About +-x, +-y or +-z (nearly every joint of a real
// robot) the product mixes two of R's columns, without building the
// rotation: R Rz = [c x + s y, c y - s x, z], R Rx = [x, c y + s z, c z - s y],
// R Ry = [c x - s z, y, s x + c z].
void rotate_about_joint_axis(const Eigen::Vector3d& axis, const JointMotion& motion, double c, double s,
                             Eigen::Isometry3d& X) noexcept {
  auto R = X.linear();
  const int along = motion.axis_along;
  if (along < 0) {
    // Rodrigues: c I + s [axis]x + (1 - c) axis axis^T.
    const Eigen::Vector3d sin_axis = s * axis;
    const Eigen::Vector3d cos1_axis = (1.0 - c) * axis;
    Eigen::Matrix3d R_axis;
    R_axis.diagonal() = cos1_axis.cwiseProduct(axis).array() + c;
    R_axis(0, 1) = cos1_axis.x() * axis.y() - sin_axis.z();
    R_axis(1, 0) = cos1_axis.x() * axis.y() + sin_axis.z();
    R_axis(0, 2) = cos1_axis.x() * axis.z() + sin_axis.y();
    R_axis(2, 0) = cos1_axis.x() * axis.z() - sin_axis.y();
    R_axis(1, 2) = cos1_axis.y() * axis.z() - sin_axis.x();
    R_axis(2, 1) = cos1_axis.y() * axis.z() + sin_axis.x();
    X.linear() = X.linear() * R_axis;
    return;
  }
  if (motion.axis_negative) s = -s;  // about -axis: sin(-theta)
  // Columns (u, v) mixed as u' = c u + s v, v' = c v - s u, the third kept.
  const int u = (along + 1) % 3;
  const int v = (along + 2) % 3;
  const Eigen::Vector3d col_u = R.col(u);
  const Eigen::Vector3d col_v = R.col(v);
  R.col(u) = c * col_u + s * col_v;
  R.col(v) = c * col_v - s * col_u;
}

// Joints whose sines and cosines are computed together (batch_sin_cos).
constexpr std::size_t kJointChunk = 64;

}  // namespace

KinematicsStatus forward_kinematics(const RobotModel& model, RobotState& state,
                                    const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  return forward_kinematics(model, state, Eigen::Isometry3d::Identity(), q);
}

KinematicsStatus forward_kinematics(const RobotModel& model, RobotState& state, const Eigen::Isometry3d& X_W0,
                                    const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (state.X_WL.size() != static_cast<std::size_t>(model.num_links())) return KinematicsStatus::kWrongOutputSize;
  if (!all_finite(X_W0.matrix())) return KinematicsStatus::kNonFinitePose;
  const KinematicsStatus status = check_q(model, q);
  if (status != KinematicsStatus::kOk) return status;

  state.X_WL[0] = X_W0;
  const auto& joints = model.joints();
  // By depth: the joints of one depth on separate chains (two arms) are
  // independent, so their products overlap instead of waiting on one chain.
  const std::vector<int>& order = model.joints_by_depth();
  std::array<double, kJointChunk> angle, sine, cosine;
  for (std::size_t n = 0; n < order.size(); ++n) {
    const std::size_t j = static_cast<std::size_t>(order[n]);
    const Joint& joint = joints[j];
    const std::size_t k = n % kJointChunk;
    if (k == 0) {
      const std::size_t count = std::min(kJointChunk, order.size() - n);
      for (std::size_t i = 0; i < count; ++i) {
        const Joint& next = joints[static_cast<std::size_t>(order[n + i])];
        const bool revolute = next.type == JointType::kRevolute || next.type == JointType::kContinuous;
        angle[i] = revolute ? q[next.q_index] : 0.0;
      }
      batch_sin_cos(angle.data(), count, sine.data(), cosine.data());
    }
    // X_WC = X_WP * X_PJ * X_JC(q), with X_JC a rotation about or a
    // translation along axis_J.
    // Written in place: a link's parent is shallower, so its pose is final
    // and never the child's slot.
    Eigen::Isometry3d& X_WJ = state.X_WL[static_cast<std::size_t>(joint.child_link)];
    const Eigen::Isometry3d& X_WP = state.X_WL[static_cast<std::size_t>(joint.parent_link)];
    const JointMotion& motion = model.joint_motions()[j];
    if (!motion.origin_rotated) {
      // An origin without rpy (most of a chain's): the rotation is the parent's.
      X_WJ.linear() = X_WP.linear();
      X_WJ.translation() = X_WP.translation() + X_WP.linear() * joint.X_PJ.translation();
    } else {
      X_WJ = X_WP * joint.X_PJ;
    }
    switch (joint.type) {
      case JointType::kRevolute:
      case JointType::kContinuous:
        rotate_about_joint_axis(joint.axis_J, motion, cosine[k], sine[k], X_WJ);
        break;
      case JointType::kPrismatic:
        X_WJ.translation() += X_WJ.linear() * (q[joint.q_index] * joint.axis_J);
        break;
      case JointType::kFixed:
        break;
    }
  }
  return KinematicsStatus::kOk;
}

KinematicsStatus point_jacobian(const RobotModel& model, const RobotState& state, int link, const Eigen::Vector3d& p_WQ,
                                Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J) noexcept {
  if (link < 0 || link >= model.num_links()) return KinematicsStatus::kBadLink;
  if (state.X_WL.size() != static_cast<std::size_t>(model.num_links()) || J.cols() != model.num_positions()) {
    return KinematicsStatus::kWrongOutputSize;
  }
  if (!p_WQ.allFinite()) return KinematicsStatus::kNonFinitePose;
  J.setZero();
  const auto& links = model.links();
  const auto& joints = model.joints();
  // Walk from the link to the root. A joint's child frame C has its origin on
  // the joint axis, and the axis a_W = R_WC a_J (a rotation about a_J leaves
  // a_J fixed). Revolute: v_Q = a_W x (p_WQ - p_WC), w = a_W. Prismatic:
  // v_Q = a_W, w = 0.
  for (int j = links[static_cast<std::size_t>(link)].parent_joint; j >= 0;
       j = links[static_cast<std::size_t>(joints[static_cast<std::size_t>(j)].parent_link)].parent_joint) {
    const Joint& joint = joints[static_cast<std::size_t>(j)];
    if (joint.type == JointType::kFixed) continue;
    const Eigen::Isometry3d& X_WC = state.X_WL[static_cast<std::size_t>(joint.child_link)];
    const Eigen::Vector3d a_W = X_WC.linear() * joint.axis_J;
    if (joint.type == JointType::kPrismatic) {
      J.col(joint.q_index).head<3>() = a_W;
    } else {
      J.col(joint.q_index).head<3>() = a_W.cross(p_WQ - X_WC.translation());
      J.col(joint.q_index).tail<3>() = a_W;
    }
  }
  return KinematicsStatus::kOk;
}

void forward_kinematics_checked(const RobotModel& model, RobotState& state,
                                const Eigen::Ref<const Eigen::VectorXd>& q) {
  const std::string where = "forward_kinematics (robot '" + model.name() + "'): ";
  if (q.size() != model.num_positions()) {
    throw std::invalid_argument(where + "q has " + std::to_string(q.size()) + " entries, the model has " +
                                std::to_string(model.num_positions()) + " movable joints");
  }
  for (int i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      throw std::invalid_argument(where + "q[" + std::to_string(i) + "] (joint '" +
                                  model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].name +
                                  "') is not finite");
    }
  }
  if (state.X_WL.size() != static_cast<std::size_t>(model.num_links())) {
    throw std::invalid_argument(where + "state has " + std::to_string(state.X_WL.size()) +
                                " link poses, the model has " + std::to_string(model.num_links()) + " links");
  }
  forward_kinematics(model, state, q);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> point_jacobian_checked(const RobotModel& model, const RobotState& state,
                                                                int link, const Eigen::Vector3d& p_WQ) {
  const std::string where = "point_jacobian (robot '" + model.name() + "'): ";
  if (link < 0 || link >= model.num_links()) {
    throw std::invalid_argument(where + "link index " + std::to_string(link) + " is out of range [0, " +
                                std::to_string(model.num_links()) + ")");
  }
  if (!p_WQ.allFinite()) throw std::invalid_argument(where + "p_WQ is not finite");
  if (state.X_WL.size() != static_cast<std::size_t>(model.num_links())) {
    throw std::invalid_argument(where + "state is not sized for this model");
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.num_positions());
  point_jacobian(model, state, link, p_WQ, J);
  return J;
}

bool within_limits(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (q.size() != model.num_positions()) return false;
  for (int i = 0; i < q.size(); ++i) {
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits;
    if (!(q[i] >= lim.lower && q[i] <= lim.upper)) return false;
  }
  return true;
}

std::vector<int> joints_out_of_limits(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != model.num_positions()) {
    throw std::invalid_argument("joints_out_of_limits (robot '" + model.name() + "'): q has " +
                                std::to_string(q.size()) + " entries, the model has " +
                                std::to_string(model.num_positions()) + " movable joints");
  }
  std::vector<int> out;
  for (int i = 0; i < q.size(); ++i) {
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits;
    if (!(q[i] >= lim.lower && q[i] <= lim.upper)) out.push_back(i);
  }
  return out;
}

}  // namespace clearance
