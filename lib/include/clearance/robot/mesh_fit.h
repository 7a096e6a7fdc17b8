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

/// How fit_enclosing_parts chooses its number of parts.
struct PartFitOptions {
  /// Parts are added until their summed volume is at most volume_target times
  /// the convex hull's volume (dimensionless, > 0).
  double volume_target = 1.2;
  /// The most parts one mesh may become (>= 1); each part is one more shape
  /// in every query against its link.
  int max_parts = 4;
};

/// A mesh fitted with several primitives whose union covers its surface.
struct MeshPartsFit {
  std::vector<MeshFit> parts;  ///< each a fit_enclosing_primitive, in the points' frame
  double volume = 0.0;         ///< sum of the parts' volumes (m^3), an upper bound of their union's
};

/// Fits a triangle mesh with 1..max_parts primitives whose union holds every
/// vertex and every point of every triangle. The solid the surface encloses
/// need not be held (a link hollowed like a cup could hold a small object in
/// no part), as with FCL's triangle meshes.
///
/// Coverage: triangles are first cut at the midpoint of their longest edge
/// until no edge is longer than 1/kPartBins of the mesh's largest AABB extent;
/// each piece is then given whole to one part (all three corners inside it,
/// so, a part being convex, the whole piece), and the pieces tile the
/// triangle. A vertex no triangle uses is given to one part alone.
///
/// Repeated points (an STL's corners) are merged first. Parts are slabs of
/// the pieces along one axis (the principal axes of the points and the
/// frame's axes are tried): a piece goes to the slab holding its centroid.
/// The cuts are placed by dynamic programming over kPartBins equal bins of the
/// axis, each contiguous run of bins costed by the fit of the run's extreme
/// vertex in each of 52 support directions (a cheap estimate); for each count
/// and axis the best cuts are then fitted on every vertex of their pieces, and
/// the least total wins. The count is the least whose summed volume is at most
/// volume_target * hull_volume, or, when no count reaches it (or hull_volume
/// <= 0), the count with the least summed volume (the fewer on a tie). One
/// part is fit_enclosing_primitive(points) itself.
/// @pre points non-empty and finite, triangles index into points, three per
///      triangle (load_mesh output; may be empty).
/// @throws std::invalid_argument: max_parts < 1, volume_target not finite and
///         positive.
MeshPartsFit fit_enclosing_parts(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& triangles,
                                 double hull_volume, const PartFitOptions& options = {});

/// Number of equal bins along the splitting axis where fit_enclosing_parts may
/// cut: the cut positions are resolved to 1/kPartBins of the mesh's extent.
inline constexpr int kPartBins = 24;

/// Volume enclosed by a closed triangle mesh (absolute value of the divergence
/// theorem sum); `triangles` holds vertex indices, three per triangle.
double enclosed_volume(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& triangles);

}  // namespace clearance
