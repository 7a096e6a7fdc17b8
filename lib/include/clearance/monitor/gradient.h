#pragma once
// Gradients of a monitor pair's signed distance with respect to the joint
// vector and the planar base pose, for optimisers (model-predictive
// control, trajectory optimisation) and controllers.
//
// For a pair (bodies a and b, signed distance d, witnesses p_WA and p_WB,
// unit normal n_AB_W from a to b, all in W, as reported by the monitor):
//
//   d(d)/dq     = n_AB_Wᵀ (J_B(p_WB) − J_A(p_WA))
//   d(d)/dbase  = n_AB_Wᵀ (G_B(p_WB) − G_A(p_WA))
//
// J_X(p) (3 x num_positions) is the translational Jacobian of the point p
// held fixed on body X (robot/kinematics.h, point_jacobian); G_X(p) (3 x 3)
// is the velocity of that point per unit rate of the base's x (m), y (m) and
// yaw (rad about +z through the root link's origin p_W0): columns e_x, e_y
// and e_z × (p − p_W0). An obstacle or an element of an obstacle set does
// not move with q or the base: its J and G are zero. Every link moves with
// the base, so for a pair of two links the base gradient is zero (the
// invariant p_WB − p_WA = d · n makes e_z × (p_WB − p_WA) normal to n).
//
// Sign convention: positive entries mean that increasing that coordinate
// increases the signed distance (moves the bodies apart); units are m/rad
// for revolute joints and the yaw, m/m for prismatic joints, x and y.
//
// Where the gradient is defined: the signed distance is differentiable where
// the kernel's witnesses are locally unique and move smoothly. It is not
// differentiable, and only one-sided derivatives exist, where
//   - the closest (or, overlapping, the deepest) features are not unique:
//     parallel faces of two boxes or of a box and a half-space, a capsule's
//     segment parallel to another segment, to a box face or to a half-space,
//     parallel box edges, a sphere's centre inside a box equidistant from two
//     faces. A separated pair's normal is still unique, so translations keep
//     an exact derivative; rotations do not;
//   - the normal is not defined: coincident sphere centres, a sphere centre
//     on a capsule's segment, touching shapes (d = 0, where the kernel
//     switches between the separated and the overlapping formula);
//   - two pairs tie for a class minimum (the minimum of both is not
//     differentiable); the gradient is then that of the pair reported.
// What is returned there: the same formula through the witnesses and normal
// the kernel chose (its headers, kernels/*.h, document each degenerate
// answer). That is the gradient of one smooth branch: exact for motions
// that keep those witnesses closest. A separated distance is a minimum over
// witness pairs, so along any motion its rate of change is at most the one
// the returned gradient predicts.
//
// The pair must come from the monitor's last update: the Jacobians are taken
// at the configuration the monitor holds. The base gradient assumes the
// base moves as BasePose does (a root pose given to update() as a full
// isometry gets the derivative of world-frame x, y translations and a
// rotation about +z through its origin).
//
// Real time: noexcept, allocates nothing, reads only the monitor, so any
// number of threads may call it between two updates.

#include <Eigen/Core>

#include "clearance/monitor/monitor.h"

namespace clearance {

/// Most joint positions (RobotModel::num_positions) the overload without
/// scratch handles: it keeps one 6 x kMaxGradientPositions Jacobian (6 KiB)
/// on the stack. Larger robots pass their own scratch.
inline constexpr int kMaxGradientPositions = 128;

/// Writes d(signed distance)/dq of `pair` to d_dq (num_positions entries,
/// model order; m/rad or m/m) and, when d_dbase is not null, d(signed
/// distance)/d(x, y, yaw) of the base to *d_dbase (m/m, m/m, m/rad). See
/// the header notes for the formula, the sign and where it is not defined.
/// Returns false, writing nothing, when the gradient cannot be given: no
/// pair (found() false), d_dq not of size num_positions, a non-finite
/// distance, witness or normal, a link index out of range, or more than
/// kMaxGradientPositions joint positions.
bool distance_gradient(const Monitor& monitor, const MonitorPair& pair, Eigen::Ref<Eigen::VectorXd> d_dq,
                       Eigen::Vector3d* d_dbase) noexcept;

/// As above for robots of any size, with the caller's Jacobian scratch J
/// (6 x num_positions, sized once at setup; its contents are overwritten).
/// Returns false, writing nothing to d_dq or d_dbase, also when J is not
/// 6 x num_positions.
bool distance_gradient(const Monitor& monitor, Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J,
                       const MonitorPair& pair, Eigen::Ref<Eigen::VectorXd> d_dq, Eigen::Vector3d* d_dbase) noexcept;

}  // namespace clearance
