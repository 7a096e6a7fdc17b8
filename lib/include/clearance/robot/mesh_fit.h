#pragma once
// Conservative primitive fits of a point set (mesh vertices), in the frame the
// points are given in.
//
// Candidates: the box on the principal axes (PCA of the vertices), the box on
// the frame's own axes, and for each of those six axes the capsule along it
// (core line through the box centre, radius = largest distance from the line,
// segment ends the least that cover every point, Ericson 4.5 style bound). The
// smallest volume wins. Every size is inflated by kFitMargin so rounding never
// puts a vertex outside.

#include <Eigen/Core>
#include <vector>

#include "clearance/geometry/shapes.h"

namespace clearance {

/// Added to every fitted radius and half extent (m): far above the rounding of
/// metre-scale coordinates (~1e-16 m), far below any geometric tolerance.
inline constexpr double kFitMargin = 1e-9;

struct MeshFit {
  Shape shape;          ///< Capsule or Box, in the points' frame
  double volume = 0.0;  ///< of `shape`, m^3
  double best_box_volume = 0.0;
  double best_capsule_volume = 0.0;
};

/// The least-volume box candidate (principal or frame axes) holding every
/// point, half extents inflated by kFitMargin.
/// @pre points non-empty and finite.
Box fit_enclosing_box(const std::vector<Eigen::Vector3d>& points);

/// The least-volume capsule candidate (core along one of the six axes, through
/// the box centre or the centre of the least enclosing circle) holding every
/// point, radius inflated by kFitMargin. A zero-length core (a sphere) is
/// possible for compact point sets.
/// @pre points non-empty and finite.
Capsule fit_enclosing_capsule(const std::vector<Eigen::Vector3d>& points);

/// Whichever of fit_enclosing_box and fit_enclosing_capsule has less volume
/// (the box on a tie).
/// @pre points non-empty and finite (the loader checks).
MeshFit fit_enclosing_primitive(const std::vector<Eigen::Vector3d>& points);

/// Volume enclosed by a closed triangle mesh (absolute value of the divergence
/// theorem sum); `triangles` holds vertex indices, three per triangle.
double enclosed_volume(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& triangles);

}  // namespace clearance
