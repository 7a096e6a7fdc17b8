#pragma once
// Potential-field control of a differential-drive (unicycle) mobile base:
// attraction to a goal pose, Khatib repulsion from the obstacles the monitor
// reports, and a unicycle heading law that turns the desired planar velocity
// into a forward speed and a yaw rate, within velocity and acceleration limits.
//
// Frames and units: W world (z up); the base frame B sits at (x, y) in W,
// rotated by yaw about +z (BasePose); metres, seconds, radians. A command is
// the forward speed along B's +x (m/s) and the yaw rate about +z (rad/s).
//
// The field (desired planar velocity u, m/s, in W), each step:
//   u = sat(k_att (p_goal − p), v_max) + Σ_i R(±δ) η (1/d_i − 1/d0) / d_i² · s_i
// over obstacles with d_i < d0 (influence_distance), s_i the planar part of
// the unit push direction (from the obstacle to the base), η repulsion_gain,
// δ tangential_angle. The attraction is capped at max_linear_velocity (a
// conic potential beyond) so a far goal does not drown the repulsion.
// Repulsion follows Khatib, "Real-time obstacle avoidance for manipulators
// and mobile robots", IJRR 5(1), 1986, eq. (19), with d clamped below at
// kMinRepulsionDistance so contact gives a large, finite push.
//
// Local minima. A pure field stalls where attraction and repulsion cancel:
// an obstacle exactly on the line to the goal gives u = 0 in front of it.
// Each push is therefore rotated by δ toward the side the goal is on (the
// rotation that shrinks the angle between push and goal direction), and
// counter-clockwise when push and goal direction are exactly (anti)parallel,
// so the base then passes a dead-ahead obstacle keeping it on its left. The
// rotated push no longer cancels the attraction; several obstacles can still
// form a trap (a U-shaped pocket), which a field controller cannot escape:
// there u -> 0, so the base comes to rest short of the goal with status
// kDriving; detecting that (no progress for a while) is the caller's job.
//
// Heading law (driving): heading error e = wrap(atan2(u) − yaw). The base
// drives forwards when |e| < pi/2 and backwards when |e| > pi/2 (so a goal
// just behind is reached by reversing, not by a U-turn), with a hysteresis of
// kDirectionHysteresis on the switch: it stays in its current direction until
// |e| crosses pi/2 by that margin. With e' the error of the driving end (e
// forwards, wrap(e − pi) backwards):
//   v = u · x_B = |u| cos(e)           (the part of u the base can follow now)
//   ω = heading_gain · e' · min(1, |p_goal − p| / final_approach_distance)
// The last factor is the final approach: the bearing to a point is singular
// at the point, so inside final_approach_distance the steering toward the
// goal fades linearly and the base creeps onto the goal along its own axis.
// It is continuous, so it needs no hysteresis.
//
// Near the goal (phases, with hysteresis so they do not chatter):
//   driving  → turning  when |p_goal − p| <= kSettleFraction · position_tolerance,
//                       or when |p_goal − p| <= position_tolerance and its part
//                       along the base's x axis is <= kSettleFraction ·
//                       position_tolerance (what is left is sideways, which a
//                       unicycle cannot remove on the spot):
//                       v = 0, ω = heading_gain · wrap(goal.yaw − yaw), turn in place;
//   turning  → driving  when |p_goal − p| >  position_tolerance;
//   turning  → reached  when |yaw error| <= kSettleFraction · angle_tolerance:
//                       command zero (decelerating within the limits);
//   reached  → turning/driving when the yaw or position error exceeds its tolerance.
// A zero tolerance is met only exactly, so such a goal is in practice never
// reached (the base keeps converging).
//
// Limits, in this order: braking caps |v| <= sqrt(2 a_max |p_goal − p|) and,
// turning in place, |ω| <= min(sqrt(2 α_max |yaw error|), |yaw error| / dt),
// so the base can always stop on the goal; then |v| <= v_max, |ω| <= ω_max;
// then |v − v_prev| <= a_max dt and |ω − ω_prev| <= α_max dt relative to the
// previous command (reset() sets it). The acceleration limits are kept
// exactly, so a sudden obstacle is braked for, never stopped for abruptly;
// only bad input stops the base at once.
//
// Real time: step() allocates nothing, throws nothing and reports bad input
// by status. The controller holds the previous command and phase: one
// controller per base, not shared between threads.

#include <Eigen/Core>

#include "clearance/monitor/monitor.h"

namespace clearance {

/// A velocity command for a unicycle base.
struct BaseCommand {
  double linear = 0.0;   ///< v (m/s) along the base's +x axis; negative reverses
  double angular = 0.0;  ///< ω (rad/s) about +z (counter-clockwise seen from above)
};

/// The pose after driving `command` for `dt` (s) from `pose`: the exact
/// unicycle motion, an arc of radius v/ω (a straight line when ω = 0). The
/// arc is written as p += v dt sinc(ω dt / 2) (cos, sin)(yaw + ω dt / 2) so
/// small ω needs no division (series for sinc near 0). The returned yaw is
/// wrapped into (−pi, pi]. Non-finite input gives non-finite output.
BasePose integrate_unicycle(const BasePose& pose, const BaseCommand& command, double dt) noexcept;

/// One repulsion input: the closest pair between the base and one obstacle,
/// as the monitor reports it (a MonitorPair of class kBaseObstacle), in W.
/// The push on the base goes from p_W_obstacle to p_W_base while separated;
/// touching or penetrating (distance <= kTouchingDistance) the witness points
/// coincide or point the wrong way (p_WB − p_WA = distance · n_AB_W), so the
/// push is −n_W_base_to_obstacle there. A distance of +inf (no pair) or at
/// least influence_distance is ignored without reading the points. Only the
/// horizontal part of the push acts (the base moves in the plane).
struct BaseRepulsion {
  double distance = 0.0;                                   ///< signed distance (m); negative = penetration depth
  Eigen::Vector3d p_W_base = Eigen::Vector3d::Zero();      ///< witness point on the base (m, W)
  Eigen::Vector3d p_W_obstacle = Eigen::Vector3d::Zero();  ///< witness point on the obstacle (m, W)
  Eigen::Vector3d n_W_base_to_obstacle = Eigen::Vector3d::Zero();  ///< unit normal, base to obstacle (W)
};

/// The repulsion input for a monitor pair whose body a is a base link and b
/// an obstacle (PairClass::kBaseObstacle); a pair not found gives distance +inf.
BaseRepulsion base_repulsion(const MonitorPair& pair) noexcept;

struct BaseControllerParameters {
  double attraction_gain = 1.0;  ///< 1/s: desired planar speed per metre of goal error
  /// m^4/s: Khatib's η; the push speed (m/s) is η (1/d − 1/d0) / d².
  double repulsion_gain = 0.05;
  double influence_distance = 0.6;        ///< d0 (m): obstacles at least this far do not push
  double heading_gain = 2.5;              ///< 1/s: yaw rate per radian of heading error
  double max_linear_velocity = 0.5;       ///< m/s
  double max_angular_velocity = 1.0;      ///< rad/s
  double max_linear_acceleration = 0.5;   ///< m/s^2
  double max_angular_acceleration = 2.0;  ///< rad/s^2
  double position_tolerance = 0.01;       ///< m: goal position reached
  double angle_tolerance = 0.0175;        ///< rad (1 deg): goal yaw reached
  /// m: inside this goal distance the steering toward the goal point fades
  /// to zero (see the header notes); 0 disables the fade.
  double final_approach_distance = 0.05;
  /// rad, in [0, pi/2): rotation of each push toward the goal's side, against
  /// local minima (see the header notes); 0 gives the plain Khatib field.
  double tangential_angle = 0.3;
};

enum class BaseControllerStatus {
  kDriving,       ///< following the field
  kTurning,       ///< on the goal position, turning in place to the goal yaw
  kReached,       ///< within both tolerances; commanding zero
  kInvalidInput,  ///< non-finite pose, goal, dt or repulsion, negative dt or count, null repulsions: zero command
};

/// Distance (m) at or below which a pair counts as touching (push along −n).
inline constexpr double kTouchingDistance = 1e-9;
/// Repulsion distances are clamped to at least this (m): finite push at contact.
inline constexpr double kMinRepulsionDistance = 1e-3;
/// Margin (rad) past pi/2 the heading error must exceed to switch between
/// driving forwards and backwards; wide enough for a few steps of turning.
inline constexpr double kDirectionHysteresis = 0.2;
/// Fraction of a tolerance at which a phase is entered (left at the full tolerance).
inline constexpr double kSettleFraction = 0.5;

class BaseController {
 public:
  /// @throws std::invalid_argument naming the field: a gain, influence
  ///         distance or limit that is not positive and finite, a tolerance or
  ///         final_approach_distance that is negative or non-finite, or a
  ///         tangential_angle outside [0, pi/2).
  explicit BaseController(const BaseControllerParameters& parameters = {});

  /// Sets the command the base executes now (the start of the acceleration
  /// limits; non-finite entries count as 0) and the phase back to driving forwards.
  void reset(const BaseCommand& current = {}) noexcept;

  /// One control step (see the header notes) toward `goal` from `pose`, both
  /// in W. `repulsions` holds `count` entries (may be null when count is 0),
  /// one per obstacle near the base. `dt` (s) is the time since the previous
  /// command; dt = 0 returns the previous command unchanged.
  /// Bad input (see BaseControllerStatus::kInvalidInput) gives {0, 0} at once
  /// and makes that the previous command.
  BaseCommand step(const BasePose& pose, const BasePose& goal, const BaseRepulsion* repulsions, int count,
                   double dt) noexcept;

  /// Whether pose is within position_tolerance and angle_tolerance of goal
  /// (a pure function of the two poses; false for non-finite ones).
  bool reached(const BasePose& pose, const BasePose& goal) const noexcept;

  /// The desired planar velocity u (m/s, W) of the last step, before the
  /// heading law and the limits; zero after reset() or bad input. For plots.
  Eigen::Vector2d last_field() const noexcept { return last_field_; }
  BaseControllerStatus status() const noexcept { return status_; }
  /// Whether the last step drove (or would drive) backwards.
  bool driving_backwards() const noexcept { return backwards_; }
  /// The previous command (the last step's output, or reset()'s).
  BaseCommand last_command() const noexcept { return previous_; }
  const BaseControllerParameters& parameters() const noexcept { return params_; }

 private:
  // The field u (m/s, W) at p toward p_goal; false on bad repulsion input.
  bool field(const Eigen::Vector2d& p_W, const Eigen::Vector2d& p_W_goal, const BaseRepulsion* repulsions, int count,
             Eigen::Vector2d& u_W) const noexcept;
  BaseCommand limit(BaseCommand desired, double dt) const noexcept;

  BaseControllerParameters params_;
  BaseCommand previous_;
  BaseControllerStatus status_ = BaseControllerStatus::kDriving;
  bool backwards_ = false;
  Eigen::Vector2d last_field_ = Eigen::Vector2d::Zero();
};

}  // namespace clearance
