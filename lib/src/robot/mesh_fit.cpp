#include "clearance/robot/mesh_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>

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

// Splits triangles at the midpoint of their longest edge until no edge is
// longer than h (m), appending the midpoints to points (one per edge). The
// pieces tile the original triangles, so covering every piece covers them.
void subdivide(std::vector<Eigen::Vector3d>& points, std::vector<int>& triangles, double h) {
  std::unordered_map<std::uint64_t, int> midpoints;
  const auto midpoint = [&](int a, int b) {
    const std::uint64_t key =
        (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
    const auto [it, added] = midpoints.try_emplace(key, static_cast<int>(points.size()));
    if (added) points.push_back(0.5 * (points[static_cast<std::size_t>(a)] + points[static_cast<std::size_t>(b)]));
    return it->second;
  };
  std::vector<int> out;
  std::vector<std::array<int, 3>> stack;
  const double h2 = h * h;
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
    stack.push_back({triangles[t], triangles[t + 1], triangles[t + 2]});
    while (!stack.empty()) {
      const std::array<int, 3> tri = stack.back();
      stack.pop_back();
      // Longest edge (k, k + 1).
      int k = 0;
      double longest = -1.0;
      for (int e = 0; e < 3; ++e) {
        const double len2 = (points[static_cast<std::size_t>(tri[static_cast<std::size_t>(e)])] -
                             points[static_cast<std::size_t>(tri[static_cast<std::size_t>((e + 1) % 3)])])
                                .squaredNorm();
        if (len2 > longest) {
          longest = len2;
          k = e;
        }
      }
      if (longest <= h2) {
        out.insert(out.end(), tri.begin(), tri.end());
        continue;
      }
      const int a = tri[static_cast<std::size_t>(k)], b = tri[static_cast<std::size_t>((k + 1) % 3)],
                c = tri[static_cast<std::size_t>((k + 2) % 3)];
      const int m = midpoint(a, b);
      stack.push_back({a, m, c});
      stack.push_back({m, b, c});
    }
  }
  triangles = std::move(out);
}

// The points with exact repeats merged (first occurrence kept, in order)
// and the triangles renumbered to them.
void merge_repeated(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& triangles,
                    std::vector<Eigen::Vector3d>& merged, std::vector<int>& merged_triangles) {
  struct Hash {
    std::size_t operator()(const Eigen::Vector3d& p) const {
      std::size_t h = 0;
      for (int k = 0; k < 3; ++k) h = h * 1000003u ^ std::hash<double>{}(p[k]);
      return h;
    }
  };
  std::unordered_map<Eigen::Vector3d, int, Hash> index;
  index.reserve(points.size());
  std::vector<int> to(points.size());
  merged.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [it, added] = index.try_emplace(points[i], static_cast<int>(merged.size()));
    if (added) merged.push_back(points[i]);
    to[i] = it->second;
  }
  merged_triangles.resize(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) merged_triangles[i] = to[static_cast<std::size_t>(triangles[i])];
}

// fit_enclosing_primitive's volume, nearly, for the cut search: the same
// boxes, and the capsules through the box centres only (no least circle).
double estimate_volume(const std::vector<Eigen::Vector3d>& points) {
  double best = kInf;
  for (const Eigen::Matrix3d& R : candidate_axes(points)) {
    const Box box = fit_box(points, R);
    best = std::min(best, shape_volume(box));
    for (int axis = 0; axis < 3; ++axis) {
      best = std::min(best, shape_volume(fit_capsule(points, box.X_WB.translation(), R.col(axis))));
    }
  }
  return best;
}

// The pieces fit_enclosing_parts deals out whole: each triangle (its three
// vertex indices) and each vertex no triangle uses (alone), with the point
// that decides its slab (the centroid).
struct Elements {
  std::vector<int> vertex;  // vertex indices, element e's at [start[e], start[e + 1])
  std::vector<int> start;
  std::vector<Eigen::Vector3d> key;
  int size() const { return static_cast<int>(key.size()); }
};

Elements make_elements(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& triangles) {
  Elements e;
  std::vector<char> used(points.size(), 0);
  e.start.push_back(0);
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < 3; ++k) {
      const int v = triangles[t + k];
      e.vertex.push_back(v);
      used[static_cast<std::size_t>(v)] = 1;
      sum += points[static_cast<std::size_t>(v)];
    }
    e.start.push_back(static_cast<int>(e.vertex.size()));
    e.key.push_back(sum / 3.0);
  }
  for (std::size_t v = 0; v < points.size(); ++v) {
    if (used[v]) continue;
    e.vertex.push_back(static_cast<int>(v));
    e.start.push_back(static_cast<int>(e.vertex.size()));
    e.key.push_back(points[v]);
  }
  return e;
}

// The directions whose extreme vertices stand for a bin in the cost estimate:
// the 26 face, edge and corner directions of each candidate frame.
std::vector<Eigen::Vector3d> support_directions(const std::array<Eigen::Matrix3d, 2>& frames) {
  std::vector<Eigen::Vector3d> directions;
  for (const Eigen::Matrix3d& R : frames) {
    for (int x = -1; x <= 1; ++x) {
      for (int y = -1; y <= 1; ++y) {
        for (int z = -1; z <= 1; ++z) {
          if (x == 0 && y == 0 && z == 0) continue;
          directions.push_back((R * Eigen::Vector3d(x, y, z)).normalized());
        }
      }
    }
  }
  return directions;
}

// The vertices of a set of elements, each once (stamp marks the ones taken).
std::vector<Eigen::Vector3d> gather(const std::vector<Eigen::Vector3d>& points, const Elements& e,
                                    const std::vector<int>& members, std::vector<int>& stamp, int mark) {
  std::vector<Eigen::Vector3d> out;
  for (const int m : members) {
    for (int i = e.start[static_cast<std::size_t>(m)]; i < e.start[static_cast<std::size_t>(m) + 1]; ++i) {
      const auto v = static_cast<std::size_t>(e.vertex[static_cast<std::size_t>(i)]);
      if (stamp[v] == mark) continue;
      stamp[v] = mark;
      out.push_back(points[v]);
    }
  }
  return out;
}

// One split of the elements into slabs along an axis: the parts' fits on
// every vertex of their elements.
struct Split {
  std::vector<MeshFit> parts;
  double volume = kInf;
};

// The best cuts along one axis for each count: the elements of each bin, and
// per count k (index k - 1) the runs of bins [first, second) and their
// estimated total volume.
struct AxisPlan {
  std::vector<std::vector<int>> members;
  std::vector<std::vector<std::pair<int, int>>> runs;
  std::vector<double> estimate;
};

// Best cuts of the elements into at most max_parts slabs along axis a, for
// each count 1..max_parts. Bins hold the elements by their key's position on
// a; the cost of a run of bins is the fit of the run's extreme vertices in
// each support direction; dynamic programming over the runs gives the
// cheapest k runs.
AxisPlan plan_along(const std::vector<Eigen::Vector3d>& points, const Elements& e, const Eigen::Vector3d& a,
                    const std::vector<Eigen::Vector3d>& directions, int max_parts, std::vector<int>& stamp, int& mark) {
  constexpr int B = kPartBins;
  const int n = e.size();
  std::vector<double> t(static_cast<std::size_t>(n));
  double lo = kInf, hi = -kInf;
  for (int i = 0; i < n; ++i) {
    t[static_cast<std::size_t>(i)] = a.dot(e.key[static_cast<std::size_t>(i)]);
    lo = std::min(lo, t[static_cast<std::size_t>(i)]);
    hi = std::max(hi, t[static_cast<std::size_t>(i)]);
  }
  std::vector<int> bin(static_cast<std::size_t>(n), 0);
  std::vector<std::vector<int>> members(B);
  for (int i = 0; i < n; ++i) {
    const double u = hi > lo ? (t[static_cast<std::size_t>(i)] - lo) / (hi - lo) : 0.0;
    bin[static_cast<std::size_t>(i)] = std::clamp(static_cast<int>(u * B), 0, B - 1);
    members[static_cast<std::size_t>(bin[static_cast<std::size_t>(i)])].push_back(i);
  }
  // Extreme vertices of each bin.
  std::vector<std::vector<Eigen::Vector3d>> extremes(B);
  for (int b = 0; b < B; ++b) {
    const auto& m = members[static_cast<std::size_t>(b)];
    if (m.empty()) continue;
    const std::vector<Eigen::Vector3d> vertices = gather(points, e, m, stamp, ++mark);
    for (const Eigen::Vector3d& d : directions) {
      std::size_t best = 0;
      double best_support = d.dot(vertices[0]);
      for (std::size_t v = 1; v < vertices.size(); ++v) {
        const double s = d.dot(vertices[v]);
        if (s > best_support) {
          best_support = s;
          best = v;
        }
      }
      auto& x = extremes[static_cast<std::size_t>(b)];
      if (std::find(x.begin(), x.end(), vertices[best]) == x.end()) x.push_back(vertices[best]);
    }
  }
  // cost[i][j]: estimated volume of one part over bins [i, j), fitted on the
  // run's extreme vertex in each support direction (the most extreme of its
  // bins' ones), at most directions.size() points however long the run.
  std::vector<std::vector<double>> cost(B + 1, std::vector<double>(B + 1, 0.0));
  const std::size_t D = directions.size();
  std::vector<Eigen::Vector3d> run_extreme(D);
  std::vector<double> run_support(D);
  std::vector<Eigen::Vector3d> run;
  for (int i = 0; i < B; ++i) {
    std::fill(run_support.begin(), run_support.end(), -kInf);
    for (int j = i + 1; j <= B; ++j) {
      for (const Eigen::Vector3d& x : extremes[static_cast<std::size_t>(j - 1)]) {
        for (std::size_t d = 0; d < D; ++d) {
          const double s = directions[d].dot(x);
          if (s > run_support[d]) {
            run_support[d] = s;
            run_extreme[d] = x;
          }
        }
      }
      run.clear();
      for (std::size_t d = 0; d < D; ++d) {
        if (run_support[d] == -kInf) continue;
        if (std::find(run.begin(), run.end(), run_extreme[d]) == run.end()) run.push_back(run_extreme[d]);
      }
      cost[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = run.empty() ? 0.0 : estimate_volume(run);
    }
  }
  // best[k][j]: least total cost of bins [0, j) in k runs; cut[k][j] where
  // the last run starts.
  const auto K = static_cast<std::size_t>(max_parts);
  std::vector<std::vector<double>> best(K + 1, std::vector<double>(B + 1, kInf));
  std::vector<std::vector<int>> cut(K + 1, std::vector<int>(B + 1, 0));
  best[0][0] = 0.0;
  for (std::size_t k = 1; k <= K; ++k) {
    for (int j = 1; j <= B; ++j) {
      for (int i = static_cast<int>(k) - 1; i < j; ++i) {
        const double c =
            best[k - 1][static_cast<std::size_t>(i)] + cost[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
        if (c < best[k][static_cast<std::size_t>(j)]) {
          best[k][static_cast<std::size_t>(j)] = c;
          cut[k][static_cast<std::size_t>(j)] = i;
        }
      }
    }
  }
  AxisPlan plan;
  for (std::size_t k = 1; k <= K; ++k) {
    std::vector<std::pair<int, int>> runs;  // walked back from the end
    for (int j = B, kk = static_cast<int>(k); kk > 0; --kk) {
      const int i = cut[static_cast<std::size_t>(kk)][static_cast<std::size_t>(j)];
      runs.emplace_back(i, j);
      j = i;
    }
    plan.runs.push_back(std::move(runs));
    plan.estimate.push_back(best[k][B]);
  }
  plan.members = std::move(members);
  return plan;
}

// The runs of a plan fitted on every vertex of their elements (empty runs
// dropped).
Split fit_runs(const std::vector<Eigen::Vector3d>& points, const Elements& e, const AxisPlan& plan,
               const std::vector<std::pair<int, int>>& runs, std::vector<int>& stamp, int& mark) {
  Split split;
  split.volume = 0.0;
  for (auto r = runs.rbegin(); r != runs.rend(); ++r) {
    std::vector<int> part_members;
    for (int b = r->first; b < r->second; ++b) {
      const auto& m = plan.members[static_cast<std::size_t>(b)];
      part_members.insert(part_members.end(), m.begin(), m.end());
    }
    if (part_members.empty()) continue;
    split.parts.push_back(fit_enclosing_primitive(gather(points, e, part_members, stamp, ++mark)));
    split.volume += split.parts.back().volume;
  }
  return split;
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

MeshPartsFit fit_enclosing_parts(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& triangles,
                                 double hull_volume, const PartFitOptions& options) {
  if (options.max_parts < 1) {
    throw std::invalid_argument("fit_enclosing_parts: max_parts is " + std::to_string(options.max_parts) +
                                ", must be at least 1");
  }
  if (!std::isfinite(options.volume_target) || options.volume_target <= 0.0) {
    throw std::invalid_argument("fit_enclosing_parts: volume_target must be finite and positive");
  }
  MeshPartsFit result;
  result.parts.push_back(fit_enclosing_primitive(points));
  result.volume = result.parts[0].volume;
  const double goal = options.volume_target * hull_volume;
  const auto met = [&](double volume) { return hull_volume > 0.0 && volume <= goal; };
  if (options.max_parts == 1 || met(result.volume)) return result;

  // Pieces no longer than a bin of the longest axis: a coarse mesh's long
  // triangles would otherwise hold one part across every cut.
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Repeated vertices (an STL's corners, shared by several triangles) merged:
  // the cut search and the part fits depend on the point set only.
  std::vector<Eigen::Vector3d> pieces_points;
  std::vector<int> pieces;
  merge_repeated(points, triangles, pieces_points, pieces);
  subdivide(pieces_points, pieces, (hi - lo).maxCoeff() / kPartBins);
  const Elements e = make_elements(pieces_points, pieces);
  const std::array<Eigen::Matrix3d, 2> frames = candidate_axes(points);
  const std::vector<Eigen::Vector3d> directions = support_directions(frames);
  std::vector<Eigen::Vector3d> axes;
  for (const Eigen::Matrix3d& R : frames) {
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d a = R.col(c);
      // Near-parallel axes give the same slabs.
      const bool repeated =
          std::any_of(axes.begin(), axes.end(), [&](const Eigen::Vector3d& b) { return std::abs(a.dot(b)) > 0.999; });
      if (!repeated) axes.push_back(a);
    }
  }
  std::vector<int> stamp(pieces_points.size(), 0);
  int mark = 0;
  std::vector<AxisPlan> plans;
  for (const Eigen::Vector3d& a : axes) {
    plans.push_back(plan_along(pieces_points, e, a, directions, options.max_parts, stamp, mark));
  }
  // For each count, every axis's best cuts are fitted on every vertex; the
  // least count that meets the goal wins, else the least volume.
  Split chosen;
  chosen.volume = result.volume;
  for (std::size_t k = 2; k <= static_cast<std::size_t>(options.max_parts); ++k) {
    for (const AxisPlan& plan : plans) {
      Split split = fit_runs(pieces_points, e, plan, plan.runs[k - 1], stamp, mark);
      if (split.volume < chosen.volume) chosen = std::move(split);
    }
    if (met(chosen.volume)) break;
  }
  if (chosen.parts.empty()) return result;
  result.parts = std::move(chosen.parts);
  result.volume = chosen.volume;
  return result;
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
