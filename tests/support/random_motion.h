#pragma once
// Test helpers: rigid motions applied to shapes.

#include <random>

#include "clearance/geometry/shapes.h"

namespace clearance::testing {

inline Eigen::Isometry3d random_isometry(std::mt19937_64& rng, double spread) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = spread * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  return X;
}

/// The shape moved by X (applied in the world frame).
inline Shape transformed(const Shape& s, const Eigen::Isometry3d& X) {
  if (const auto* sp = std::get_if<Sphere>(&s)) return Sphere(X * sp->p_WC, sp->radius);
  if (const auto* c = std::get_if<Capsule>(&s)) return Capsule(X * c->p_WP, X * c->p_WQ, c->radius);
  if (const auto* b = std::get_if<Box>(&s)) {
    Box moved = *b;
    moved.X_WB = X * b->X_WB;
    return moved;
  }
  const auto& h = std::get<Halfspace>(s);
  const Eigen::Vector3d n = X.linear() * h.n_W;
  return Halfspace(n, h.offset + n.dot(X.translation()));
}

/// The shape translated by v (m, world frame).
inline Shape translated(const Shape& s, const Eigen::Vector3d& v) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = v;
  return transformed(s, X);
}

/// The shape with its radius grown by delta (spheres and capsules only).
inline Shape inflated(const Shape& s, double delta) {
  if (const auto* sp = std::get_if<Sphere>(&s)) return Sphere(sp->p_WC, sp->radius + delta);
  if (const auto* c = std::get_if<Capsule>(&s)) return Capsule(c->p_WP, c->p_WQ, c->radius + delta);
  return s;
}

}  // namespace clearance::testing
