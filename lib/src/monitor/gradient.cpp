#include "clearance/monitor/gradient.h"

#include <cmath>

#include "clearance/robot/kinematics.h"

namespace clearance {
namespace {

// A side of a pair the gradient can be taken through: a link of this model
// (moves with q and the base), or an obstacle or set element (fixed in W).
bool differentiable_body(const RobotModel& model, const Body& body) noexcept {
  switch (body.kind) {
    case BodyKind::kLink:
      return body.link >= 0 && body.link < model.num_links();
    case BodyKind::kObstacle:
    case BodyKind::kSetElement:
      return true;
    case BodyKind::kNone:
      return false;
  }
  return false;
}

}  // namespace

bool distance_gradient(const Monitor& monitor, const MonitorPair& pair, Eigen::Ref<Eigen::VectorXd> d_dq,
                       Eigen::Vector3d* d_dbase) noexcept {
  const int n = monitor.model().num_positions();
  if (n > kMaxGradientPositions) return false;
  // Fixed capacity: lives on the stack, nothing allocated.
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxGradientPositions> J(6, n);
  return distance_gradient(monitor, J, pair, d_dq, d_dbase);
}

bool distance_gradient(const Monitor& monitor, Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J,
                       const MonitorPair& pair, Eigen::Ref<Eigen::VectorXd> d_dq, Eigen::Vector3d* d_dbase) noexcept {
  const RobotModel& model = monitor.model();
  const RobotState& state = monitor.state();
  const SignedDistanceResult& r = pair.result;
  if (!pair.found() || d_dq.size() != model.num_positions() || J.cols() != model.num_positions()) return false;
  if (!std::isfinite(r.distance) || !r.p_WA.allFinite() || !r.p_WB.allFinite() || !r.n_AB_W.allFinite()) return false;
  if (!differentiable_body(model, pair.a) || !differentiable_body(model, pair.b)) return false;

  // d(d)/dq = nᵀ (J_B(p_WB) − J_A(p_WA)), one side at a time, each side's
  // Jacobian from point_jacobian (as the arm controller takes it). The base's three
  // rates move a link's point p by e_x, e_y and e_z × (p − p_W0), whose
  // components along n are n_x, n_y and (p − p_W0)_x n_y − (p − p_W0)_y n_x.
  const Eigen::Vector3d& n_AB_W = r.n_AB_W;
  const Eigen::Vector3d p_W0 = state.X_WL[0].translation();
  d_dq.setZero();
  Eigen::Vector3d d_base = Eigen::Vector3d::Zero();
  for (int side = 0; side < 2; ++side) {
    const Body& body = side == 0 ? pair.a : pair.b;
    if (body.kind != BodyKind::kLink) continue;  // fixed in W: zero Jacobian
    const double sign = side == 0 ? -1.0 : 1.0;
    const Eigen::Vector3d& p_WQ = side == 0 ? r.p_WA : r.p_WB;
    if (point_jacobian(model, state, body.link, p_WQ, J) != KinematicsStatus::kOk) {
      // Unreachable after the checks above (the monitor's state is sized for
      // its model); NaN rather than a half-written gradient.
      d_dq.setConstant(std::nan(""));
      return false;
    }
    d_dq.noalias() += J.topRows<3>().transpose() * (sign * n_AB_W);
    const Eigen::Vector3d p_0Q_W = p_WQ - p_W0;
    d_base += sign * Eigen::Vector3d(n_AB_W.x(), n_AB_W.y(), p_0Q_W.x() * n_AB_W.y() - p_0Q_W.y() * n_AB_W.x());
  }
  if (d_dbase != nullptr) *d_dbase = d_base;
  return true;
}

}  // namespace clearance
