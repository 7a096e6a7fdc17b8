#pragma once
// Velocity control of one arm of a Monitor's robot: the end effector follows
// a commanded Cartesian velocity (damped least squares), and every link near
// an obstacle, the other arm or the base is pushed away through its closest
// point's Jacobian inside the null space of the end-effector task, so the
// elbow and wrist avoid too. Joint position and velocity limits are kept.
//
// Frames and units: W world; velocities in m/s (points) and rad/s (joints);
// the end-effector point is the origin of the end-effector link frame.
// The base is not moved by this controller: its motion is given as the
// velocity it already imparts to the end effector, which is subtracted.
//
// Real time: step() allocates nothing (fixed-capacity matrices, up to
// kMaxArmJoints joints), throws nothing and reports bad input by status.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "clearance/monitor/monitor.h"

namespace clearance {

inline constexpr int kMaxArmJoints = 12;

struct ArmControllerParameters {
  /// Damping of the least-squares inverse (m): larger is steadier near
  /// singularities and less exact.
  double damping = 0.05;
  /// Damping (m) of the inverse that maps a push to joint velocities: a
  /// witness point on a joint axis has a rank-deficient Jacobian, which an
  /// undamped inverse would answer with huge joint speeds.
  double repulsion_damping = 0.1;
  /// Links closer than this (m) to anything are pushed away.
  double repulsion_distance = 0.12;
  /// Push speed (m/s) at contact, falling to 0 at repulsion_distance as
  /// (1 - d / repulsion_distance)^2.
  double repulsion_speed = 0.4;
  /// Joints are slowed to stop this far (rad or m) inside their limits.
  double joint_limit_margin = 0.02;
};

enum class ArmStatus { kOk, kBadInput, kJointLimited };

class ArmController {
 public:
  /// @throws std::invalid_argument naming the arm, link or field: unknown
  ///         arm or link, a link not in the arm, more than kMaxArmJoints
  ///         movable joints of the arm up to the end effector, a movable
  ///         joint of the arm with velocity limit 0 (named: the arm could
  ///         never move, yet step() would report kOk), or a
  ///         non-positive or non-finite parameter.
  ArmController(const Monitor& monitor, const std::string& arm, const std::string& end_effector_link,
                const ArmControllerParameters& parameters = {});

  /// Joint velocities (rad/s) for this arm's joints, written into qdot at
  /// their q indices (other entries untouched), from the monitor's last
  /// update (q is the configuration it was given).
  /// @param v_W_desired   wanted end-effector velocity (m/s, W)
  /// @param v_W_carried   end-effector velocity the base motion already gives (m/s, W)
  /// @param near          pairs within repulsion_distance (Monitor::pairs_within)
  /// @param dt            control period (s), for the joint limits
  ArmStatus step(const Monitor& monitor, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Vector3d& v_W_desired,
                 const Eigen::Vector3d& v_W_carried, const std::vector<MonitorPair>& near, double dt,
                 Eigen::Ref<Eigen::VectorXd> qdot) noexcept;

  /// End-effector point (m, W) at the monitor's last update.
  Eigen::Vector3d end_effector_position(const Monitor& monitor) const noexcept;
  int end_effector_link() const noexcept { return ee_link_; }
  int arm() const noexcept { return arm_; }
  /// Indices into q of this arm's joints (those whose child link is in the
  /// arm: a torso lift below the arm is the base side's), root to tip.
  const std::vector<int>& q_indices() const noexcept { return q_indices_; }
  /// Speed (m/s) of the strongest single push of the last step, for plots
  /// (the two pushes of a pair inside one arm would cancel in a sum).
  double last_repulsion_speed() const noexcept { return last_repulsion_speed_; }

 private:
  using ArmJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxArmJoints>;
  using ArmVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxArmJoints, 1>;
  using ArmMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxArmJoints, kMaxArmJoints>;

  // Position rows of the Jacobian of point p_WQ on `link`, arm columns only.
  bool arm_jacobian(const Monitor& monitor, int link, const Eigen::Vector3d& p_WQ, ArmJacobian& J) noexcept;
  static ArmVector damped_inverse_times(const ArmJacobian& J, const Eigen::Vector3d& v, double damping) noexcept;

  ArmControllerParameters params_;
  int arm_ = -1;
  int ee_link_ = -1;
  std::vector<int> q_indices_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_full_;  // sized once: 6 x num_positions
  double last_repulsion_speed_ = 0.0;
};

}  // namespace clearance
