#include "clearance/robot/mesh_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "clearance/robot/robot_model.h"

namespace clearance {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Tightest box with axes R (columns, a proper rotation) containing points.
Box fit_box(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& R) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d p_B = R.transpose() * p;
    lo = lo.cwiseMin(p_B);
    hi = hi.cwiseMax(p_B);
  }
  Eigen::Isometry3d X_LB = Eigen::Isometry3d::Identity();
  X_LB.linear() = R;
  X_LB.translation() = R * (0.5 * (lo + hi));
  return Box(X_LB, (0.5 * (hi - lo)).array() + kFitMargin);
}

// Capsule whose core lies on the line c + t a (a unit). Radius: largest
// distance r from the line. A point at axial t, distance d is inside iff the
// segment [t0, t1] comes within sqrt(r^2 - d^2) of t, so t1 >= max(t - h) and
// t0 <= min(t + h); if max(t - h) <= min(t + h) a single point (a sphere)
// covers everything. The radius is inflated after the ends are set, so the
// margin is not spent on the caps.
Capsule fit_capsule(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& c, const Eigen::Vector3d& a) {
  double r = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d v = p - c;
    r = std::max(r, (v - a.dot(v) * a).norm());
  }
  double t_hi = -kInf, t_lo = kInf;  // max(t - h), min(t + h)
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d v = p - c;
    const double t = a.dot(v);
    const double d = (v - t * a).norm();
    const double h = std::sqrt(std::max(0.0, r * r - d * d));
    t_hi = std::max(t_hi, t - h);
    t_lo = std::min(t_lo, t + h);
  }
  double t0 = t_lo, t1 = t_hi;
  if (t_hi <= t_lo) t0 = t1 = 0.5 * (t_lo + t_hi);
  return Capsule(c + t0 * a, c + t1 * a, r + kFitMargin);
}

// Centre of the smallest circle holding the 2-D points (Welzl's algorithm,
// iterative form, on a fixed shuffle). Only the centre is used: the capsule
// radius is recomputed from it, so containment never rests on this routine's
// rounding.
Eigen::Vector2d min_enclosing_circle_centre(std::vector<Eigen::Vector2d> pts) {
  std::mt19937 rng(12345);
  std::shuffle(pts.begin(), pts.end(), rng);
  // Relative slack for "inside the current circle": rounding, not geometry.
  constexpr double kSlack = 1e-12;
  const auto inside = [](const Eigen::Vector2d& c, double r, const Eigen::Vector2d& p) {
    return (p - c).norm() <= r * (1.0 + kSlack) + kSlack;
  };
  const auto circumcentre = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                               Eigen::Vector2d* centre) {
    const Eigen::Vector2d ab = b - a, ac = c - a;
    const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
    if (std::abs(d) <= 1e-300) return false;  // collinear
    const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
    *centre = a + Eigen::Vector2d(ac.y() * ab2 - ab.y() * ac2, ab.x() * ac2 - ac.x() * ab2) / d;
    return centre->allFinite();
  };
  Eigen::Vector2d c = pts[0];
  double r = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (inside(c, r, pts[i])) continue;
    c = pts[i];
    r = 0.0;
    for (std::size_t j = 0; j < i; ++j) {
      if (inside(c, r, pts[j])) continue;
      c = 0.5 * (pts[i] + pts[j]);
      r = 0.5 * (pts[i] - pts[j]).norm();
      for (std::size_t k = 0; k < j; ++k) {
        if (inside(c, r, pts[k])) continue;
        Eigen::Vector2d centre;
        if (circumcentre(pts[i], pts[j], pts[k], &centre)) {
          c = centre;
          r = (pts[i] - c).norm();
        }
      }
    }
  }
  return c;
}

// Capsule along a with its core line through the centre of the smallest
// circle holding the points projected on the plane normal to a: the least
// radius for that direction.
Capsule fit_capsule_min_radius(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& a) {
  const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
  std::vector<Eigen::Vector2d> projected;
  projected.reserve(points.size());
  for (const Eigen::Vector3d& p : points) projected.emplace_back(u.dot(p), v.dot(p));
  const Eigen::Vector2d c = min_enclosing_circle_centre(std::move(projected));
  return fit_capsule(points, c.x() * u + c.y() * v, a);
}

// The two frames every candidate is built on: the principal axes of the
// points (PCA, made a proper rotation) and the points' own frame.
std::array<Eigen::Matrix3d, 2> candidate_axes(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) covariance += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Matrix3d R_pca = eigen.eigenvectors();
  if (R_pca.determinant() < 0.0) R_pca.col(0) *= -1.0;
  return {R_pca, Eigen::Matrix3d::Identity()};
}

}  // namespace

Box fit_enclosing_box(const std::vector<Eigen::Vector3d>& points) {
  Box best;
  double best_volume = kInf;
  for (const Eigen::Matrix3d& R : candidate_axes(points)) {
    const Box box = fit_box(points, R);
    const double volume = shape_volume(box);
    if (volume < best_volume) {
      best_volume = volume;
      best = box;
    }
  }
  return best;
}

Capsule fit_enclosing_capsule(const std::vector<Eigen::Vector3d>& points) {
  Capsule best;
  double best_volume = kInf;
  for (const Eigen::Matrix3d& R : candidate_axes(points)) {
    const Eigen::Vector3d centre = fit_box(points, R).X_WB.translation();
    for (int axis = 0; axis < 3; ++axis) {
      for (const Capsule& capsule :
           {fit_capsule(points, centre, R.col(axis)), fit_capsule_min_radius(points, R.col(axis))}) {
        const double volume = shape_volume(capsule);
        if (volume < best_volume) {
          best_volume = volume;
          best = capsule;
        }
      }
    }
  }
  return best;
}

MeshFit fit_enclosing_primitive(const std::vector<Eigen::Vector3d>& points) {
  const Box box = fit_enclosing_box(points);
  const Capsule capsule = fit_enclosing_capsule(points);
  MeshFit fit;
  fit.best_box_volume = shape_volume(box);
  fit.best_capsule_volume = shape_volume(capsule);
  if (fit.best_capsule_volume < fit.best_box_volume) {
    fit.shape = capsule;
    fit.volume = fit.best_capsule_volume;
  } else {
    fit.shape = box;
    fit.volume = fit.best_box_volume;
  }
  return fit;
}

double enclosed_volume(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& triangles) {
  double six_volume = 0.0;
  for (std::size_t i = 0; i + 2 < triangles.size(); i += 3) {
    const Eigen::Vector3d& a = points[static_cast<std::size_t>(triangles[i])];
    const Eigen::Vector3d& b = points[static_cast<std::size_t>(triangles[i + 1])];
    const Eigen::Vector3d& c = points[static_cast<std::size_t>(triangles[i + 2])];
    six_volume += a.dot(b.cross(c));
  }
  return std::abs(six_volume) / 6.0;
}

}  // namespace clearance
