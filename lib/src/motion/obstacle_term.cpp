#include "clearance/motion/obstacle_term.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace clearance {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Unit vector along a finite, nonzero a, scaled first so that no square
// overflows or underflows.
Eigen::Vector3d scaled_direction(const Eigen::Vector3d& a, double max_abs) noexcept {
  return (a / max_abs).normalized();
}

}  // namespace

void validate(const ObstacleTermParameters& params) {
  if (!std::isfinite(params.gamma) || params.gamma < 0.0) {
    throw std::invalid_argument("ObstacleTermParameters.gamma must be finite and >= 0");
  }
  if (!std::isfinite(params.beta) || params.beta < 0.0) {
    throw std::invalid_argument("ObstacleTermParameters.beta must be finite and >= 0");
  }
  if (!std::isfinite(params.influence_distance)) {
    throw std::invalid_argument("ObstacleTermParameters.influence_distance must be finite");
  }
}

double obstacle_gate(double distance, double influence_distance) noexcept {
  if (!(influence_distance > 0.0)) return 1.0;
  if (std::isnan(distance)) return distance;
  if (distance <= 0.0) return 1.0;
  if (distance >= influence_distance) return 0.0;
  return 0.5 * (1.0 + std::cos(kPi * distance / influence_distance));
}

Eigen::Vector3d obstacle_term(const Eigen::Vector3d& x, const Eigen::Vector3d& v, const Eigen::Vector3d& o,
                              double distance, const ObstacleTermParameters& params) noexcept {
  if (!x.allFinite() || !v.allFinite() || !o.allFinite() || std::isnan(distance)) {
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  const double gate = obstacle_gate(distance, params.influence_distance);
  if (gate == 0.0) return Eigen::Vector3d::Zero();

  const double v_max_abs = v.cwiseAbs().maxCoeff();
  if (v_max_abs == 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d v_hat = scaled_direction(v, v_max_abs);
  const double speed = v_max_abs * (v / v_max_abs).norm();  // may overflow to +inf; clamped below
  if (speed <= kObstacleTermMinSpeed) return Eigen::Vector3d::Zero();

  // o - x, halved where the difference of two huge points overflows.
  Eigen::Vector3d a = o - x;
  if (!a.allFinite()) a = 0.5 * o - 0.5 * x;
  const double a_max_abs = a.cwiseAbs().maxCoeff();
  if (a_max_abs == 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d a_hat = scaled_direction(a, a_max_abs);

  const Eigen::Vector3d r = a_hat.cross(v_hat);
  const double sine = r.norm();
  const double phi = std::atan2(sine, a_hat.dot(v_hat));

  Eigen::Vector3d r_hat;
  if (sine > kObstacleTermParallelSine) {
    r_hat = r / sine;
  } else if (std::abs(v_hat.z()) < 1.0 - kObstacleTermParallelSine) {
    r_hat = (Eigen::Vector3d::UnitZ() - v_hat.z() * v_hat).normalized();
  } else {
    r_hat = Eigen::Vector3d::UnitX();
  }
  // R v = r_hat x v for r_hat perpendicular to v (rotation by +pi/2 about r_hat).
  const Eigen::Vector3d direction = r_hat.cross(v_hat);

  const double factor = params.gamma * gate * phi * std::exp(-params.beta * phi);
  if (factor == 0.0) return Eigen::Vector3d::Zero();
  const double length = std::min(factor * speed, std::numeric_limits<double>::max());
  return length * direction;
}

}  // namespace clearance
