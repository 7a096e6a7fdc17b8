#include "clearance/robot/convex_hull.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>
#include <unordered_map>
#include <utility>

namespace clearance {
namespace {

// A hull triangle, counter-clockwise seen from outside, with its plane
// {x : n.x = offset}, n the unit outward normal (zero only for a face of zero
// area, which the horizon rule below never creates after the tetrahedron).
struct Face {
  std::array<int, 3> v;
  Eigen::Vector3d n;
  double offset;
};

Face make_face(const std::vector<Eigen::Vector3d>& points, int a, int b, int c) {
  const Eigen::Vector3d& pa = points[static_cast<std::size_t>(a)];
  const Eigen::Vector3d m = (points[static_cast<std::size_t>(b)] - pa).cross(points[static_cast<std::size_t>(c)] - pa);
  const double norm = m.norm();
  const Eigen::Vector3d n = norm > 0.0 ? Eigen::Vector3d(m / norm) : Eigen::Vector3d::Zero();
  return Face{{a, b, c}, n, n.dot(pa)};
}

// Index of the point farthest from the line through a and b (direction u unit).
std::pair<int, double> farthest_from_line(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& u) {
  std::pair<int, double> best{-1, -1.0};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d v = points[i] - a;
    const double d = (v - v.dot(u) * u).norm();
    if (d > best.second) best = {static_cast<int>(i), d};
  }
  return best;
}

}  // namespace

double convex_hull_volume(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) return 0.0;

  // Extreme points on each axis; the farthest-apart pair starts the tetrahedron.
  std::array<int, 6> extreme{};
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (points[i][k] < points[static_cast<std::size_t>(extreme[2 * k])][k]) extreme[2 * k] = static_cast<int>(i);
      if (points[i][k] > points[static_cast<std::size_t>(extreme[2 * k + 1])][k]) {
        extreme[2 * k + 1] = static_cast<int>(i);
      }
    }
  }
  const auto at = [&points](int i) -> const Eigen::Vector3d& { return points[static_cast<std::size_t>(i)]; };
  Eigen::Vector3d lo = at(extreme[0]), hi = at(extreme[1]);
  for (int k = 0; k < 3; ++k) {
    lo[k] = at(extreme[2 * k])[k];
    hi[k] = at(extreme[2 * k + 1])[k];
  }
  const double tol = kHullPlaneTolerance * (hi - lo).norm();
  if (!(tol > 0.0)) return 0.0;  // all points equal

  int i0 = extreme[0], i1 = extreme[1];
  for (int k = 1; k < 3; ++k) {
    if ((at(extreme[2 * k + 1]) - at(extreme[2 * k])).norm() > (at(i1) - at(i0)).norm()) {
      i0 = extreme[2 * k];
      i1 = extreme[2 * k + 1];
    }
  }
  const Eigen::Vector3d u = (at(i1) - at(i0)).normalized();
  const auto [i2, line_distance] = farthest_from_line(points, at(i0), u);
  if (line_distance <= tol) return 0.0;  // collinear
  const Eigen::Vector3d n012 = (at(i1) - at(i0)).cross(at(i2) - at(i0)).normalized();
  int i3 = -1;
  double plane_distance = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = std::abs(n012.dot(points[i] - at(i0)));
    if (d > plane_distance) {
      plane_distance = d;
      i3 = static_cast<int>(i);
    }
  }
  if (plane_distance <= tol) return 0.0;  // coplanar

  // The tetrahedron's centroid stays strictly inside every later hull.
  const Eigen::Vector3d c = 0.25 * (at(i0) + at(i1) + at(i2) + at(i3));
  std::vector<Face> faces;
  faces.reserve(2 * points.size());
  const auto add_outward = [&](int a, int b, int d) {
    Face f = make_face(points, a, b, d);
    if (f.n.dot(c) > f.offset) f = make_face(points, a, d, b);
    faces.push_back(f);
  };
  add_outward(i0, i1, i2);
  add_outward(i0, i1, i3);
  add_outward(i0, i2, i3);
  add_outward(i1, i2, i3);

  // Faces are never erased (indices stay valid); edge_face maps each directed
  // edge a->b of a live face to that face.
  std::vector<char> alive(faces.size(), 1);
  std::unordered_map<std::uint64_t, int> edge_face;
  edge_face.reserve(8 * points.size() / 4 + 64);
  const auto edge_key = [](int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
  };
  const auto twin = [&](int a, int b) { return edge_face.at(edge_key(b, a)); };
  const auto link = [&](int f) {
    const auto& v = faces[static_cast<std::size_t>(f)].v;
    for (int e = 0; e < 3; ++e)
      edge_face[edge_key(v[static_cast<std::size_t>(e)], v[static_cast<std::size_t>((e + 1) % 3)])] = f;
  };
  for (int f = 0; f < 4; ++f) link(f);

  // Random insertion order (fixed seed, so the answer is reproducible): mesh
  // files list vertices along the surface, which in file order grows the hull
  // by slivers; random order keeps the expected work O(n log n) and the faces
  // well shaped (de Berg 11.2).
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(0x5eed));

  // Conflicts (Quickhull's outside sets, Barber et al. 1996): every point not
  // yet added is listed by one live face it lies more than tol beyond, the
  // one it lies farthest beyond among those it was tested against; conflict[p]
  // is that face, or -1 once p is known to be inside (or on) the hull. When a
  // face is replaced, its points are tested against the new faces only: a
  // point beyond a replaced face and beyond none of the new ones is inside the
  // grown hull (the replaced region lies under the new fan).
  std::vector<int> conflict(points.size(), -1);
  std::vector<std::vector<int>> outside(faces.size());
  const auto height_of = [&](int f, int q) {
    const Face& face = faces[static_cast<std::size_t>(f)];
    return face.n.dot(at(q)) - face.offset;
  };
  const auto assign = [&](int q, int first_face, int end_face) {
    int best_face = -1;
    double best = tol;
    for (int f = first_face; f < end_face; ++f) {
      const double h = height_of(f, q);
      if (h > best) {
        best = h;
        best_face = f;
      }
    }
    conflict[static_cast<std::size_t>(q)] = best_face;
    if (best_face >= 0) outside[static_cast<std::size_t>(best_face)].push_back(q);
  };
  for (const int q : order) {
    if (q == i0 || q == i1 || q == i2 || q == i3) continue;
    assign(q, 0, 4);
  }

  std::vector<int> visible, stack, horizon_starts;
  std::vector<char> seen;
  std::vector<std::pair<int, int>> horizon;
  for (const int p : order) {
    const int start = conflict[static_cast<std::size_t>(p)];
    if (start < 0) continue;  // inside or on the hull
    conflict[static_cast<std::size_t>(p)] = -1;
    const auto height = [&](int f) { return height_of(f, p); };

    // The region to replace: the face p was found beyond and, connected to
    // it, every face p is not clearly behind (height >= -tol; coplanar ones
    // too). So every horizon edge borders a face p lies more than tol behind,
    // and p is more than tol from that edge's line: no new face is a sliver
    // with a meaningless normal (the collinear and coplanar vertices of CAD
    // meshes would make them). Connected, so rounding cannot cut the surface
    // elsewhere.
    seen.assign(faces.size(), 0);
    visible.clear();
    horizon.clear();
    stack.assign(1, start);
    seen[static_cast<std::size_t>(start)] = 1;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      visible.push_back(f);
      const auto v = faces[static_cast<std::size_t>(f)].v;
      for (int e = 0; e < 3; ++e) {
        const int a = v[static_cast<std::size_t>(e)], b = v[static_cast<std::size_t>((e + 1) % 3)];
        const int g = twin(a, b);
        if (seen[static_cast<std::size_t>(g)] == 1) continue;
        if (seen[static_cast<std::size_t>(g)] == 0 && height(g) >= -tol) {
          seen[static_cast<std::size_t>(g)] = 1;
          stack.push_back(g);
        } else {
          seen[static_cast<std::size_t>(g)] = 2;  // not visible: a->b is on the horizon
        }
      }
    }
    // Horizon edges: edges of visible faces whose twin face is not visible.
    for (const int f : visible) {
      const auto& v = faces[static_cast<std::size_t>(f)].v;
      for (int e = 0; e < 3; ++e) {
        const int a = v[static_cast<std::size_t>(e)], b = v[static_cast<std::size_t>((e + 1) % 3)];
        if (seen[static_cast<std::size_t>(twin(a, b))] != 1) horizon.emplace_back(a, b);
      }
    }
    // A region pinched at a vertex would give p two edges to it; rounding
    // could only cause that for p within ~tol of the hull, so skip p (the
    // hull and every other point's conflict stay as they were).
    horizon_starts.clear();
    for (const auto& edge : horizon) horizon_starts.push_back(edge.first);
    std::sort(horizon_starts.begin(), horizon_starts.end());
    if (std::adjacent_find(horizon_starts.begin(), horizon_starts.end()) != horizon_starts.end()) continue;
    for (const int f : visible) {
      alive[static_cast<std::size_t>(f)] = 0;
      const auto& v = faces[static_cast<std::size_t>(f)].v;
      for (int e = 0; e < 3; ++e)
        edge_face.erase(edge_key(v[static_cast<std::size_t>(e)], v[static_cast<std::size_t>((e + 1) % 3)]));
    }
    // The region's boundary is a set of cycles, so joining each edge a->b to
    // p as (a, b, p) closes the surface again.
    const int first_new = static_cast<int>(faces.size());
    for (const auto& [a, b] : horizon) {
      faces.push_back(make_face(points, a, b, p));
      alive.push_back(1);
      outside.emplace_back();
      link(static_cast<int>(faces.size()) - 1);
    }
    const int end_new = static_cast<int>(faces.size());
    for (const int f : visible) {
      std::vector<int>& list = outside[static_cast<std::size_t>(f)];
      for (const int q : list) {
        if (conflict[static_cast<std::size_t>(q)] == f) assign(q, first_new, end_new);
      }
      list.clear();
      list.shrink_to_fit();
    }
  }

  // Signed tetrahedra from the interior point c: exact for any closed surface.
  double six_volume = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (!alive[f]) continue;
    const Face& face = faces[f];
    six_volume += (at(face.v[0]) - c).dot((at(face.v[1]) - c).cross(at(face.v[2]) - c));
  }
  return six_volume / 6.0;
}

}  // namespace clearance
