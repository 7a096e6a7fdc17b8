#include "clearance/motion/base_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "clearance/motion/angles.h"

namespace clearance {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Below this |ω dt / 2| sinc uses its series 1 − x²/6: the next term, x⁴/120,
// is under 1e-18 there, and sin(x)/x would lose digits.
constexpr double kSincSeriesBound = 1e-4;
// Planar push directions and fields shorter than this (unitless / m/s) have
// no usable direction.
constexpr double kTinyDirection = 1e-12;

double sinc(double x) noexcept { return std::abs(x) < kSincSeriesBound ? 1.0 - x * x / 6.0 : std::sin(x) / x; }

bool finite(const BasePose& pose) noexcept {
  return std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.yaw);
}

double clamp_abs(double value, double bound) noexcept { return std::clamp(value, -bound, bound); }

void require(bool ok, const char* field, double value, const char* what) {
  if (ok) return;
  std::ostringstream message;
  message << "BaseControllerParameters::" << field << " must be " << what << " (got " << value << ")";
  throw std::invalid_argument(message.str());
}

void require_positive(double value, const char* field) {
  require(std::isfinite(value) && value > 0.0, field, value, "positive and finite");
}

void require_non_negative(double value, const char* field) {
  require(std::isfinite(value) && value >= 0.0, field, value, "non-negative and finite");
}

}  // namespace

BasePose integrate_unicycle(const BasePose& pose, const BaseCommand& command, double dt) noexcept {
  // x1 − x0 = v/ω (sin θ1 − sin θ0) = v dt sinc(φ) cos(θ0 + φ), φ = ω dt / 2,
  // by sin a − sin b = 2 cos((a + b)/2) sin((a − b)/2); y likewise with sin.
  const double half_turn = 0.5 * command.angular * dt;
  const double chord = command.linear * dt * sinc(half_turn);
  const double mid_yaw = pose.yaw + half_turn;
  BasePose out;
  out.x = pose.x + chord * std::cos(mid_yaw);
  out.y = pose.y + chord * std::sin(mid_yaw);
  out.yaw = wrap_angle(pose.yaw + command.angular * dt);
  return out;
}

BaseRepulsion base_repulsion(const MonitorPair& pair) noexcept {
  BaseRepulsion r;
  r.distance = pair.found() ? pair.result.distance : std::numeric_limits<double>::infinity();
  r.p_W_base = pair.result.p_WA;
  r.p_W_obstacle = pair.result.p_WB;
  r.n_W_base_to_obstacle = pair.result.n_AB_W;
  return r;
}

BaseController::BaseController(const BaseControllerParameters& p) : params_(p) {
  require_positive(p.attraction_gain, "attraction_gain");
  require_positive(p.repulsion_gain, "repulsion_gain");
  require_positive(p.influence_distance, "influence_distance");
  require_positive(p.heading_gain, "heading_gain");
  require_positive(p.max_linear_velocity, "max_linear_velocity");
  require_positive(p.max_angular_velocity, "max_angular_velocity");
  require_positive(p.max_linear_acceleration, "max_linear_acceleration");
  require_positive(p.max_angular_acceleration, "max_angular_acceleration");
  require_non_negative(p.position_tolerance, "position_tolerance");
  require_non_negative(p.angle_tolerance, "angle_tolerance");
  require_non_negative(p.final_approach_distance, "final_approach_distance");
  require(std::isfinite(p.tangential_angle) && p.tangential_angle >= 0.0 && p.tangential_angle < 0.5 * kPi,
          "tangential_angle", p.tangential_angle, "in [0, pi/2)");
}

void BaseController::reset(const BaseCommand& current) noexcept {
  previous_.linear = std::isfinite(current.linear) ? current.linear : 0.0;
  previous_.angular = std::isfinite(current.angular) ? current.angular : 0.0;
  status_ = BaseControllerStatus::kDriving;
  backwards_ = false;
  last_field_.setZero();
}

bool BaseController::reached(const BasePose& pose, const BasePose& goal) const noexcept {
  if (!finite(pose) || !finite(goal)) return false;
  const double distance = std::hypot(goal.x - pose.x, goal.y - pose.y);
  return distance <= params_.position_tolerance && std::abs(wrap_angle(goal.yaw - pose.yaw)) <= params_.angle_tolerance;
}

bool BaseController::field(const Eigen::Vector2d& p_W, const Eigen::Vector2d& p_W_goal, const BaseRepulsion* repulsions,
                           int count, Eigen::Vector2d& u_W) const noexcept {
  const Eigen::Vector2d e_W = p_W_goal - p_W;
  u_W = params_.attraction_gain * e_W;
  const double attraction = u_W.norm();
  if (attraction > params_.max_linear_velocity) u_W *= params_.max_linear_velocity / attraction;

  const double d0 = params_.influence_distance;
  const double cos_delta = std::cos(params_.tangential_angle);
  const double sin_delta = std::sin(params_.tangential_angle);
  for (int i = 0; i < count; ++i) {
    const BaseRepulsion& r = repulsions[i];
    if (std::isnan(r.distance)) return false;
    if (r.distance >= d0) continue;  // includes +inf: no pair
    if (!r.p_W_base.allFinite() || !r.p_W_obstacle.allFinite() || !r.n_W_base_to_obstacle.allFinite()) return false;

    // Unit push on the base, in 3-D (see BaseRepulsion for the choice).
    Eigen::Vector3d push = r.p_W_base - r.p_W_obstacle;
    const double separation = push.norm();
    if (r.distance <= kTouchingDistance || separation <= kTinyDirection) {
      push = -r.n_W_base_to_obstacle;
    }
    const double push_norm = push.norm();
    if (push_norm <= kTinyDirection) continue;               // no direction given: nothing to push along
    const Eigen::Vector2d s_W = push.head<2>() / push_norm;  // planar part, |s| <= 1
    if (s_W.norm() <= kTinyDirection) continue;              // a purely vertical push

    // Khatib 1986: |F| = η (1/d − 1/d0) / d².
    const double d = std::max(r.distance, kMinRepulsionDistance);
    const double magnitude = params_.repulsion_gain * (1.0 / d - 1.0 / d0) / (d * d);
    // Toward the goal's side: the rotation sign that turns s toward e; cross
    // = 0 (dead ahead, or on the goal) rotates counter-clockwise.
    const double cross = s_W.x() * e_W.y() - s_W.y() * e_W.x();
    const double sin_signed = cross >= 0.0 ? sin_delta : -sin_delta;
    const Eigen::Vector2d rotated(cos_delta * s_W.x() - sin_signed * s_W.y(),
                                  sin_signed * s_W.x() + cos_delta * s_W.y());
    u_W += magnitude * rotated;
  }
  return true;
}

BaseCommand BaseController::limit(BaseCommand desired, double dt) const noexcept {
  desired.linear = clamp_abs(desired.linear, params_.max_linear_velocity);
  desired.angular = clamp_abs(desired.angular, params_.max_angular_velocity);
  const double dv = params_.max_linear_acceleration * dt;
  const double dw = params_.max_angular_acceleration * dt;
  BaseCommand out;
  out.linear = std::clamp(desired.linear, previous_.linear - dv, previous_.linear + dv);
  out.angular = std::clamp(desired.angular, previous_.angular - dw, previous_.angular + dw);
  return out;
}

BaseCommand BaseController::step(const BasePose& pose, const BasePose& goal, const BaseRepulsion* repulsions, int count,
                                 double dt) noexcept {
  const bool bad_repulsions = count < 0 || (count > 0 && repulsions == nullptr);
  if (!finite(pose) || !finite(goal) || !std::isfinite(dt) || dt < 0.0 || bad_repulsions) {
    status_ = BaseControllerStatus::kInvalidInput;
    previous_ = BaseCommand{};
    last_field_.setZero();
    return previous_;
  }
  if (dt == 0.0) return previous_;

  const Eigen::Vector2d p_W(pose.x, pose.y);
  const Eigen::Vector2d p_W_goal(goal.x, goal.y);
  Eigen::Vector2d u_W;
  if (!field(p_W, p_W_goal, repulsions, count, u_W)) {
    status_ = BaseControllerStatus::kInvalidInput;
    previous_ = BaseCommand{};
    last_field_.setZero();
    return previous_;
  }
  last_field_ = u_W;

  const double distance = (p_W_goal - p_W).norm();
  const double yaw_error = wrap_angle(goal.yaw - pose.yaw);
  const double position_settle = kSettleFraction * params_.position_tolerance;
  const double angle_settle = kSettleFraction * params_.angle_tolerance;

  // Phase transitions (header notes); after bad input the base starts over.
  if (status_ == BaseControllerStatus::kInvalidInput) status_ = BaseControllerStatus::kDriving;
  if (status_ == BaseControllerStatus::kReached) {
    if (distance > params_.position_tolerance) {
      status_ = BaseControllerStatus::kDriving;
    } else if (std::abs(yaw_error) > params_.angle_tolerance) {
      status_ = BaseControllerStatus::kTurning;
    }
  }
  if (status_ == BaseControllerStatus::kTurning && distance > params_.position_tolerance) {
    status_ = BaseControllerStatus::kDriving;
  }
  // Within tolerance, a residual error across the base's axis cannot be
  // driven out (a unicycle cannot move sideways): settle once the part along
  // the axis is gone.
  const double along = (p_W_goal - p_W).dot(Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw)));
  if (status_ == BaseControllerStatus::kDriving &&
      (distance <= position_settle || (distance <= params_.position_tolerance && std::abs(along) <= position_settle))) {
    status_ = BaseControllerStatus::kTurning;
  }
  if (status_ == BaseControllerStatus::kTurning && std::abs(yaw_error) <= angle_settle) {
    status_ = BaseControllerStatus::kReached;
  }

  BaseCommand desired;
  if (status_ == BaseControllerStatus::kTurning) {
    desired.angular = params_.heading_gain * yaw_error;
    const double brake =
        std::min(std::sqrt(2.0 * params_.max_angular_acceleration * std::abs(yaw_error)), std::abs(yaw_error) / dt);
    desired.angular = clamp_abs(desired.angular, brake);
  } else if (status_ == BaseControllerStatus::kDriving) {
    const double speed = u_W.norm();
    if (speed > kTinyDirection) {
      const double heading_error = wrap_angle(std::atan2(u_W.y(), u_W.x()) - pose.yaw);
      const double magnitude = std::abs(heading_error);
      if (backwards_ && magnitude < 0.5 * kPi - kDirectionHysteresis) backwards_ = false;
      if (!backwards_ && magnitude > 0.5 * kPi + kDirectionHysteresis) backwards_ = true;
      const double steer_error = backwards_ ? wrap_angle(heading_error - kPi) : heading_error;

      desired.linear = u_W.x() * std::cos(pose.yaw) + u_W.y() * std::sin(pose.yaw);
      desired.linear = clamp_abs(desired.linear, std::sqrt(2.0 * params_.max_linear_acceleration * distance));

      const double fade =
          params_.final_approach_distance > 0.0 ? std::min(1.0, distance / params_.final_approach_distance) : 1.0;
      desired.angular = params_.heading_gain * steer_error * fade;
      const double brake = std::min(std::sqrt(2.0 * params_.max_angular_acceleration * std::abs(steer_error)),
                                    std::abs(steer_error) / dt);
      desired.angular = clamp_abs(desired.angular, brake);
    }
  }
  // kReached: desired stays zero.

  previous_ = limit(desired, dt);
  return previous_;
}

}  // namespace clearance
