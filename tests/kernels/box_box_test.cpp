// Tests for the box–box kernel: named hand-derived configurations replayed
// under rigid motions, and random pairs against two independent oracles
// (an unpruned brute force over all features, and support functions along
// sampled directions).
#include "clearance/kernels/box_box.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace clearance {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// Scenes span about 10 m; results are compared to 1e-12 of that.
constexpr double kSceneSize = 10.0;
constexpr double kTol = 1e-12 * kSceneSize;
// Unit vectors (normals) are compared to this.
constexpr double kUnitTol = 1e-9;

// --- Oracles, written independently of the kernel --------------------------

std::array<Vector3d, 8> Vertices(const Box& box) {
  std::array<Vector3d, 8> v;
  for (int k = 0; k < 8; ++k) {
    const Vector3d local((k & 1) ? box.half_extents.x() : -box.half_extents.x(),
                         (k & 2) ? box.half_extents.y() : -box.half_extents.y(),
                         (k & 4) ? box.half_extents.z() : -box.half_extents.z());
    v[k] = box.X_WB * local;
  }
  return v;
}

// The 12 edges: vertex pairs whose indices differ in one bit.
std::vector<std::pair<Vector3d, Vector3d>> Edges(const Box& box) {
  const auto v = Vertices(box);
  std::vector<std::pair<Vector3d, Vector3d>> edges;
  for (int k = 0; k < 8; ++k) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (!(k & bit)) edges.emplace_back(v[k], v[k | bit]);
    }
  }
  return edges;
}

double DistancePointBox(const Vector3d& p_W, const Box& box) {
  const Vector3d p = box.X_WB.inverse() * p_W;
  const Vector3d h = box.half_extents;
  return (p - p.cwiseMax(-h).cwiseMin(h)).norm();
}

// Signed distance from p_W to the box surface (< 0 inside).
double SignedDistanceToSurface(const Vector3d& p_W, const Box& box) {
  const Vector3d p = box.X_WB.inverse() * p_W;
  const Vector3d q = p.cwiseAbs() - box.half_extents;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double PointSegmentDistance(const Vector3d& x, const Vector3d& p, const Vector3d& q) {
  const Vector3d d = q - p;
  const double dd = d.squaredNorm();
  const double s = dd > 0.0 ? std::clamp((x - p).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p + s * d - x).norm();
}

// Least of the four endpoint-to-segment distances and, when the lines'
// common perpendicular meets both segments inside, its length.
double SegmentSegmentDistance(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2, const Vector3d& q2) {
  double best = std::min({PointSegmentDistance(p1, p2, q2), PointSegmentDistance(q1, p2, q2),
                          PointSegmentDistance(p2, p1, q1), PointSegmentDistance(q2, p1, q1)});
  const Vector3d d1 = q1 - p1;
  const Vector3d d2 = q2 - p2;
  const Vector3d r = p2 - p1;
  // Solve [d1·d1  −d1·d2; d1·d2  −d2·d2] [s; t] = [d1·r; d2·r].
  const double a = d1.dot(d1), b = d1.dot(d2), e = d2.dot(d2);
  const double det = b * b - a * e;
  if (std::abs(det) > 1e-12 * a * e) {
    const double c = d1.dot(r), f = d2.dot(r);
    const double s = (b * f - e * c) / det;
    const double t = (a * f - b * c) / det;
    if (s > 0.0 && s < 1.0 && t > 0.0 && t < 1.0) {
      best = std::min(best, (p1 + s * d1 - p2 - t * d2).norm());
    }
  }
  return best;
}

// Unpruned: all 16 vertex–box and all 144 edge–edge pairs.
double BruteForceDistance(const Box& a, const Box& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vector3d& v : Vertices(a)) best = std::min(best, DistancePointBox(v, b));
  for (const Vector3d& v : Vertices(b)) best = std::min(best, DistancePointBox(v, a));
  for (const auto& ea : Edges(a)) {
    for (const auto& eb : Edges(b)) {
      best = std::min(best, SegmentSegmentDistance(ea.first, ea.second, eb.first, eb.second));
    }
  }
  return best;
}

double Support(const Box& box, const Vector3d& u) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Vector3d& v : Vertices(box)) best = std::max(best, u.dot(v));
  return best;
}

// Gap between A and B along u (min_B u·x − max_A u·x); a lower bound on the
// distance for every unit u.
double Separation(const Box& a, const Box& b, const Vector3d& u) { return -Support(b, -u) - Support(a, u); }

// Shortest move of B along +u or −u that clears A: an upper bound on the
// penetration depth for every unit u.
double TranslationToSeparate(const Box& a, const Box& b, const Vector3d& u) {
  return std::min(Support(a, u) + Support(b, -u), Support(a, -u) + Support(b, u));
}

// The 15 box-box separating axes in W (nearly parallel edge pairs skipped).
std::vector<Vector3d> SatAxes(const Box& a, const Box& b) {
  std::vector<Vector3d> axes;
  const Matrix3d Ra = a.X_WB.linear();
  const Matrix3d Rb = b.X_WB.linear();
  for (int i = 0; i < 3; ++i) {
    axes.push_back(Ra.col(i));
    axes.push_back(Rb.col(i));
    for (int j = 0; j < 3; ++j) {
      const Vector3d c = Ra.col(i).cross(Rb.col(j));
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  }
  return axes;
}

bool SatSeparated(const Box& a, const Box& b) {
  for (const Vector3d& u : SatAxes(a, b)) {
    if (Separation(a, b, u) > 0.0 || Separation(a, b, -u) > 0.0) return true;
  }
  return false;
}

Box Moved(const Isometry3d& X, const Box& box) { return Box(X * box.X_WB, box.half_extents); }

Box Translated(const Vector3d& d, const Box& box) {
  Isometry3d X = box.X_WB;
  X.translation() += d;
  return Box(X, box.half_extents);
}

Isometry3d Pose(const Matrix3d& R, const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Isometry3d At(const Vector3d& p) { return Pose(Matrix3d::Identity(), p); }

Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Vector3d u(normal(rng), normal(rng), normal(rng));
  return u.normalized();
}

Isometry3d RandomMotion(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
  return Pose(RandomRotation(rng), Vector3d(coordinate(rng), coordinate(rng), coordinate(rng)));
}

// Contract checks that hold for every pair.
void ExpectInvariants(const Box& a, const Box& b, const SignedDistanceResult& r) {
  ASSERT_TRUE(std::isfinite(r.distance));
  ASSERT_TRUE(r.p_WA.allFinite() && r.p_WB.allFinite() && r.n_AB_W.allFinite());
  EXPECT_NEAR(r.n_AB_W.norm(), 1.0, kUnitTol);
  EXPECT_LT((r.p_WB - r.p_WA - r.distance * r.n_AB_W).norm(), kTol);
  EXPECT_NEAR((r.p_WB - r.p_WA).norm(), std::abs(r.distance), kTol);
  EXPECT_NEAR(SignedDistanceToSurface(r.p_WA, a), 0.0, kTol) << "p_WA off A's surface";
  EXPECT_NEAR(SignedDistanceToSurface(r.p_WB, b), 0.0, kTol) << "p_WB off B's surface";
  if (r.distance > 0.0) {
    // The normal direction separates by exactly the distance.
    EXPECT_NEAR(Separation(a, b, r.n_AB_W), r.distance, kTol);
  } else {
    // Moving B by depth along n makes the shapes touch, so the witnesses are
    // the support points along n.
    EXPECT_NEAR(Support(a, r.n_AB_W) + Support(b, -r.n_AB_W), -r.distance, kTol);
    EXPECT_NEAR(r.n_AB_W.dot(r.p_WA), Support(a, r.n_AB_W), kTol);
    EXPECT_NEAR(-r.n_AB_W.dot(r.p_WB), Support(b, -r.n_AB_W), kTol);
  }
  const SignedDistanceResult s = signed_distance(b, a);
  EXPECT_NEAR(s.distance, r.distance, kTol) << "swapping A and B";
}

// --- Named configurations --------------------------------------------------

// A configuration in its own frame; the expected normal and witnesses are
// optional (only where the answer is unique or fixed by a documented rule).
struct Config {
  std::string name;
  Box a;
  Box b;
  double distance;
  bool check_normal = false;
  Vector3d n = Vector3d::Zero();
  bool check_witnesses = false;
  Vector3d p_A = Vector3d::Zero();
  Vector3d p_B = Vector3d::Zero();
};

Config Make(std::string name, Box a, Box b, double distance) {
  Config c;
  c.name = std::move(name);
  c.a = a;
  c.b = b;
  c.distance = distance;
  return c;
}

Config WithNormal(Config c, const Vector3d& n) {
  c.check_normal = true;
  c.n = n;
  return c;
}

Config WithWitnesses(Config c, const Vector3d& n, const Vector3d& p_A, const Vector3d& p_B) {
  c = WithNormal(c, n);
  c.check_witnesses = true;
  c.p_A = p_A;
  c.p_B = p_B;
  return c;
}

// Replays each configuration as given and under 8 random rigid motions of
// both boxes together: the distance is invariant, normal and witnesses move.
void RunConfigs(const std::vector<Config>& configs) {
  std::mt19937_64 rng(20240601);
  for (const Config& c : configs) {
    for (int m = 0; m <= 8; ++m) {
      const Isometry3d X = m == 0 ? Isometry3d::Identity() : RandomMotion(rng);
      SCOPED_TRACE(c.name + ", motion " + std::to_string(m));
      const Box a = Moved(X, c.a);
      const Box b = Moved(X, c.b);
      const SignedDistanceResult r = signed_distance(a, b);
      EXPECT_NEAR(r.distance, c.distance, kTol);
      if (c.check_normal) {
        EXPECT_LT((r.n_AB_W - X.linear() * c.n).norm(), kUnitTol) << r.n_AB_W.transpose();
      }
      if (c.check_witnesses) {
        EXPECT_LT((r.p_WA - X * c.p_A).norm(), kTol) << r.p_WA.transpose();
        EXPECT_LT((r.p_WB - X * c.p_B).norm(), kTol) << r.p_WB.transpose();
      }
      ExpectInvariants(a, b, r);
    }
  }
}

const Vector3d kX = Vector3d::UnitX();
const Vector3d kY = Vector3d::UnitY();
const Vector3d kZ = Vector3d::UnitZ();

TEST(BoxBox, AlignedFaceToFace) {
  const Box a(At(Vector3d::Zero()), Vector3d(1, 2, 3));
  const Box cube(At(Vector3d::Zero()), Vector3d(1, 1, 1));
  const Vector3d h(0.5, 0.5, 0.5);
  RunConfigs({
      // Gap 3 − 1 − 0.5 along x; the face-face closest points are not unique.
      WithNormal(Make("separated", a, Box(At({3, 0.2, 0.1}), h), 1.5), kX),
      // Flush in x and z: B's side faces lie in the planes of A's, so which
      // features face each other is decided by equalities (and rounding).
      WithNormal(Make("separated_flush", cube, Box(At({0, 3, 0}), Vector3d(1, 1, 1)), 1.0), kY),
      WithNormal(Make("separated_flush_corner", cube, Box(At({2, 3, 2}), Vector3d(1, 1, 1)), 1.0), kY),
      // Overlap along x: 1 + 0.5 − 1.3 = 0.2 (y: 2.3, z: 3.4). B's −x face
      // lies inside A's +x face: its centre is the witness.
      WithWitnesses(Make("overlapping", a, Box(At({1.3, 0.2, 0.1}), h), -0.2), kX, {1, 0.2, 0.1}, {0.8, 0.2, 0.1}),
      // Overlap along −y: 2 + 0.5 − 2.3 = 0.2.
      WithWitnesses(Make("overlapping_minus_y", a, Box(At({0.2, -2.3, 0.1}), h), -0.2), -kY, {0.2, -2, 0.1},
                    {0.2, -1.8, 0.1}),
      // B's face sticks out of A's face: the witness is the centre of the
      // overlap [−0.3, 0.7] × [−0.5, 1] of the two face rectangles.
      WithWitnesses(Make("partial_face_overlap", Box(At(Vector3d::Zero()), Vector3d(1, 1, 1)),
                         Box(At({2.8, 0.2, 1.5}), Vector3d(2, 0.5, 2)), -0.2),
                    kX, {1, 0.2, 0.25}, {0.8, 0.2, 0.25}),
  });
}

TEST(BoxBox, IdenticalCoincident) {
  // The shortest separating move of two coincident copies is 2 · min h, along
  // the axis of the smallest half extent (from A's centre: +axis).
  const Box a(At(Vector3d::Zero()), Vector3d(1, 2, 3));
  const Box cube(At(Vector3d::Zero()), Vector3d(1, 1, 1));
  RunConfigs({
      WithWitnesses(Make("box_123", a, a, -2.0), kX, {1, 0, 0}, {-1, 0, 0}),
      // Three equal axes: the normal is any of them; only the depth is fixed.
      Make("cube", cube, cube, -2.0),
  });
}

TEST(BoxBox, BoxInsideBox) {
  RunConfigs({
      // B (0.5, 1, 1) at (2, 0.5, 0) inside A (3, 3, 3): out through A's +x
      // face, 3 − 2 + 0.5 = 1.5; B's −x face ends on A's +x face.
      WithWitnesses(Make("small_b_inside", Box(At(Vector3d::Zero()), Vector3d(3, 3, 3)),
                         Box(At({2, 0.5, 0}), Vector3d(0.5, 1, 1)), -1.5),
                    kX, {3, 0.5, 0}, {1.5, 0.5, 0}),
      // Roles exchanged: A sits at (2, 0.5, 0) of B, so B moves along −x; A's
      // −x face (centre (−0.5, 0, 0)) meets B's +x face.
      WithWitnesses(Make("small_a_inside", Box(At(Vector3d::Zero()), Vector3d(0.5, 1, 1)),
                         Box(At({-2, -0.5, 0}), Vector3d(3, 3, 3)), -1.5),
                    -kX, {-0.5, 0, 0}, {1, 0, 0}),
  });
}

// Cube B (h = 1) turned so that its corner (−1, −1, −1) points along −x,
// with that corner at (1 + gap, 0.2, 0.3), over A's +x face.
Box CornerDownCube(double gap) {
  const Matrix3d R = Quaterniond::FromTwoVectors(Vector3d(-1, -1, -1).normalized(), -kX).toRotationMatrix();
  return Box(Pose(R, Vector3d(1 + std::sqrt(3.0) + gap, 0.2, 0.3)), Vector3d(1, 1, 1));
}

TEST(BoxBox, VertexOnFace) {
  const Box a(At(Vector3d::Zero()), Vector3d(1, 1, 1));
  const Vector3d corner(1, 0.2, 0.3);
  RunConfigs({
      WithWitnesses(Make("touching", a, CornerDownCube(0.0), 0.0), kX, corner, corner),
      WithWitnesses(Make("above", a, CornerDownCube(0.1), 0.1), kX, corner, corner + 0.1 * kX),
      WithWitnesses(Make("into", a, CornerDownCube(-0.1), -0.1), kX, corner, corner - 0.1 * kX),
  });
}

// A = unit cube. Its edge y = z = 1 (along x) and an edge of cube B along
// c0 = x × n, n = (0, 1, 1)/√2, cross at 90° over X = (0.3, 1, 1), B's edge
// being `gap` away along n. B's frame: c0, c1 = (n + x)/√2, c2 = (n − x)/√2
// (right-handed); the edge is at −c1 − c2, so B's centre is X + (gap + √2) n.
// B lies in n · (p − X) >= gap and A in n · (p − X) <= 0, so the distance is
// gap (for gap < 0 the depth is −gap: the overlap along every other axis is
// larger, see the sampled check in ExpectInvariants).
TEST(BoxBox, EdgeEdgeCrossing) {
  const Vector3d n = Vector3d(0, 1, 1).normalized();
  Matrix3d R;
  R.col(0) = kX.cross(n);
  R.col(1) = (n + kX) / std::sqrt(2.0);
  R.col(2) = (n - kX) / std::sqrt(2.0);
  const Vector3d X(0.3, 1, 1);
  const Box a(At(Vector3d::Zero()), Vector3d(1, 1, 1));
  auto b = [&](double gap) { return Box(Pose(R, X + (gap + std::sqrt(2.0)) * n), Vector3d(1, 1, 1)); };
  RunConfigs({
      WithWitnesses(Make("separated", a, b(0.25), 0.25), n, X, X + 0.25 * n),
      WithWitnesses(Make("touching", a, b(0.0), 0.0), n, X, X),
      WithWitnesses(Make("crossing_into", a, b(-0.05), -0.05), n, X, X - 0.05 * n),
  });
}

TEST(BoxBox, Touching) {
  const Box cube(At(Vector3d::Zero()), Vector3d(1, 1, 1));
  RunConfigs({
      // Face on face, exact in binary: gap 1.5 − 1 − 0.5 = 0; witness at the
      // centre of B's face.
      WithWitnesses(Make("face_face", Box(At(Vector3d::Zero()), Vector3d(1, 2, 3)),
                         Box(At({1.5, 0.25, 0.125}), Vector3d(0.5, 0.5, 0.5)), 0.0),
                    kX, {1, 0.25, 0.125}, {1, 0.25, 0.125}),
      // Stacked diagonally, touching along the line x = y = 1 (the normal is
      // x or y: a tie).
      Make("edge_line", cube, Box(At({2, 2, 0.5}), Vector3d(1, 1, 0.5)), 0.0),
      // Corner on corner.
      Make("corner_corner", cube, Box(At({2, 2, 2}), Vector3d(1, 1, 1)), 0.0),
  });
}

TEST(BoxBox, ZeroHalfExtents) {
  const Vector3d half(0.5, 0.5, 0.5);
  const Box rectangle(At(Vector3d::Zero()), Vector3d(1, 1, 0));
  const Box segment_x(At(Vector3d::Zero()), Vector3d(1, 0, 0));
  const Box point(At(Vector3d::Zero()), Vector3d::Zero());
  RunConfigs({
      WithNormal(Make("rectangle_box_separated", rectangle, Box(At({0.2, 0.1, 0.7}), half), 0.2), kZ),
      // B's −z face (z = −0.2) lies over the rectangle; the witness is the
      // centre of the face.
      WithWitnesses(Make("rectangle_box_overlapping", rectangle, Box(At({0.2, 0.1, 0.3}), half), -0.2), kZ,
                    {0.2, 0.1, 0}, {0.2, 0.1, -0.2}),
      WithNormal(Make("segment_box_separated", segment_x, Box(At({0.3, 0, 0.8}), half), 0.3), kZ),
      // Overlaps: z 0.5 − 0.4, y 0.5 − 0.1, x 1.5 − 0.3; the segment part
      // x in [−0.2, 0.8] is under B: its midpoint is the witness.
      WithWitnesses(Make("segment_box_overlapping", segment_x, Box(At({0.3, 0.1, 0.4}), half), -0.1), kZ, {0.3, 0, 0},
                    {0.3, 0, -0.1}),
      WithWitnesses(Make("point_box_outside", point, Box(At({0.8, 0.1, 0.2}), half), 0.3), kX, {0, 0, 0}, {0.3, 0, 0}),
      // The point is 0.2 from B's −x face (0.4 from y, 0.3 from z).
      WithWitnesses(Make("point_inside_box", point, Box(At({0.3, 0.1, 0.2}), half), -0.2), kX, {0, 0, 0}, {-0.2, 0, 0}),
      WithWitnesses(Make("point_point", point, Box(At({1, 2, 2}), Vector3d::Zero()), 3.0), Vector3d(1, 2, 2) / 3.0,
                    {0, 0, 0}, {1, 2, 2}),
      // Coincident points: distance 0, the normal is A's x axis (documented).
      WithWitnesses(Make("coincident_points", point, point, 0.0), kX, {0, 0, 0}, {0, 0, 0}),
      WithWitnesses(Make("skew_segments", segment_x, Box(At({0.2, 0.3, 0.5}), Vector3d(0, 1, 0)), 0.5), kZ, {0.2, 0, 0},
                    {0.2, 0, 0.5}),
      // Crossing in a plane: touching at (0.2, 0, 0); the normal is ±z.
      [&] {
        Config c = Make("crossing_segments", segment_x, Box(At({0.2, 0.3, 0}), Vector3d(0, 1, 0)), 0.0);
        c.check_witnesses = true;
        c.p_A = c.p_B = Vector3d(0.2, 0, 0);
        return c;
      }(),
      // Coplanar overlapping rectangles: touching; the witness is the centre
      // of the overlap [−0.5, 1]².
      [&] {
        Config c = Make("coplanar_rectangles", rectangle, Box(At({0.5, 0.5, 0}), Vector3d(1, 1, 0)), 0.0);
        c.check_witnesses = true;
        c.p_A = c.p_B = Vector3d(0.25, 0.25, 0);
        return c;
      }(),
  });
}

// Aligned boxes under a common random rotation: R_A^T R_B is the identity
// only to rounding, so every edge pair is parallel by ~1e-16 rad.
TEST(BoxBox, NearlyParallelByRounding) {
  const Box a(At(Vector3d::Zero()), Vector3d(1, 2, 3));
  const Vector3d h(0.5, 1, 1.5);
  // A 1e-15 rad twist of B on top of the rounding.
  const Matrix3d twist = AngleAxisd(1e-15, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  RunConfigs({
      WithNormal(Make("separated", a, Box(At({2, 0.5, 0.3}), h), 0.5), kX),
      // Overlap along x 1 + 0.5 − 1.2 = 0.3; B's −x face is inside A's +x face.
      WithWitnesses(Make("overlapping", a, Box(At({1.2, 0.5, 0.3}), h), -0.3), kX, {1, 0.5, 0.3}, {0.7, 0.5, 0.3}),
      WithWitnesses(Make("overlapping_twisted", a, Box(Pose(twist, {1.2, 0.5, 0.3}), h), -0.3), kX, {1, 0.5, 0.3},
                    {0.7, 0.5, 0.3}),
  });
}

// Cube B (h = 0.5) turned 45° about z: an edge of B parallel to A's +x face.
TEST(BoxBox, FaceEdgeTie) {
  const Box a(At(Vector3d::Zero()), Vector3d(1, 1, 1));
  const Matrix3d R = AngleAxisd(M_PI / 4, kZ).toRotationMatrix();
  const double reach = 0.5 * std::sqrt(2.0);  // B's extent along x
  auto b = [&](double gap) { return Box(Pose(R, Vector3d(1 + reach + gap, 0, 0)), Vector3d::Constant(0.5)); };
  RunConfigs({
      // The edge x = 1 + gap, y = 0, z in [−0.5, 0.5]: its midpoint is the
      // witness when it is pushed into the face.
      WithWitnesses(Make("edge_into_face", a, b(-0.1), -0.1), kX, {1, 0, 0}, {0.9, 0, 0}),
      WithNormal(Make("edge_above_face", a, b(0.1), 0.1), kX),
  });
}

// --- Random pairs ------------------------------------------------------------

Box RandomBox(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> extent(0.0, 1.5);
  std::uniform_real_distribution<double> coordinate(-spread, spread);
  std::bernoulli_distribution flat(0.08);
  Vector3d h;
  for (int k = 0; k < 3; ++k) h[k] = flat(rng) ? 0.0 : extent(rng);
  return Box(Pose(RandomRotation(rng), Vector3d(coordinate(rng), coordinate(rng), coordinate(rng))), h);
}

double LargestSampledSeparation(const Box& a, const Box& b, const std::vector<Vector3d>& dirs) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Vector3d& u : dirs) best = std::max({best, Separation(a, b, u), Separation(a, b, -u)});
  for (const Vector3d& u : SatAxes(a, b)) best = std::max({best, Separation(a, b, u), Separation(a, b, -u)});
  return best;
}

void CheckSeparated(const Box& a, const Box& b, const std::vector<Vector3d>& dirs) {
  const SignedDistanceResult r = signed_distance(a, b);
  ASSERT_GT(r.distance, -kTol);
  EXPECT_NEAR(r.distance, BruteForceDistance(a, b), kTol);
  EXPECT_GE(r.distance, LargestSampledSeparation(a, b, dirs) - kTol);
  ExpectInvariants(a, b, r);
}

void CheckPenetrating(const Box& a, const Box& b, const std::vector<Vector3d>& dirs) {
  const SignedDistanceResult r = signed_distance(a, b);
  ASSERT_LE(r.distance, kTol);
  const double depth = -r.distance;
  for (const Vector3d& u : dirs) ASSERT_LE(depth, TranslationToSeparate(a, b, u) + kTol);
  for (const Vector3d& u : SatAxes(a, b)) ASSERT_LE(depth, TranslationToSeparate(a, b, u) + kTol);
  if (depth > 1e-4) {
    EXPECT_TRUE(SatSeparated(a, Translated(depth * (1 + 1e-9) * r.n_AB_W, b)));
    EXPECT_FALSE(SatSeparated(a, Translated(depth * (1 - 1e-9) * r.n_AB_W, b)));
  }
  ExpectInvariants(a, b, r);
}

std::vector<Vector3d> SampledDirections(std::mt19937_64& rng, int count) {
  std::vector<Vector3d> dirs;
  for (int k = 0; k < count; ++k) dirs.push_back(RandomUnit(rng));
  return dirs;
}

TEST(BoxBox, RandomSeparatedMatchesBruteForce) {
  std::mt19937_64 rng(7);
  const std::vector<Vector3d> dirs = SampledDirections(rng, 200);
  int count = 0;
  while (count < 2000) {
    const Box a = RandomBox(rng, 1.0);
    const Box b = RandomBox(rng, 3.0);
    if (!SatSeparated(a, b)) continue;
    SCOPED_TRACE("pair " + std::to_string(count));
    CheckSeparated(a, b, dirs);
    ++count;
    if (HasFailure()) return;
  }
}

// Separated pairs pushed together to small gaps: the certified guesses have
// least room there, and the enumeration fallback runs more often; both must
// match the brute force. At 1e-3 of the scene all contract checks hold;
// below, the normal is only known to ~1e-16 · scene / gap (the witnesses'
// rounding), so only the distance and the witnesses are checked.
TEST(BoxBox, RandomSmallGapsMatchBruteForce) {
  std::mt19937_64 rng(17);
  const std::vector<Vector3d> dirs = SampledDirections(rng, 200);
  const double gaps[] = {1e-2, 1e-4, 1e-6, 1e-9};
  int count = 0;
  while (count < 2000) {
    const Box a = RandomBox(rng, 1.0);
    const Box b = RandomBox(rng, 3.0);
    if (!SatSeparated(a, b)) continue;
    // Move B towards A along the closest direction (brute-force distance d)
    // until the gap is the wanted one; the new distance is that gap.
    const Vector3d n = signed_distance(a, b).n_AB_W;
    const double d = BruteForceDistance(a, b);
    const double gap = gaps[count % 4];
    const Box moved = Translated(-(d - gap) * n, b);
    SCOPED_TRACE("pair " + std::to_string(count) + ", gap " + std::to_string(gap));
    const double truth = BruteForceDistance(a, moved);
    ASSERT_NEAR(truth, gap, 1e-3 * gap);
    if (gap >= 1e-2) {
      CheckSeparated(a, moved, dirs);
    } else {
      const SignedDistanceResult r = signed_distance(a, moved);
      EXPECT_NEAR(r.distance, truth, kTol);
      EXPECT_NEAR((r.p_WB - r.p_WA).norm(), r.distance, kTol);
      EXPECT_NEAR(SignedDistanceToSurface(r.p_WA, a), 0.0, kTol);
      EXPECT_NEAR(SignedDistanceToSurface(r.p_WB, moved), 0.0, kTol);
    }
    ++count;
    if (HasFailure()) return;
  }
}

TEST(BoxBox, RandomPenetratingIsShortestMove) {
  std::mt19937_64 rng(11);
  const std::vector<Vector3d> dirs = SampledDirections(rng, 2000);
  int count = 0;
  while (count < 1000) {
    const Box a = RandomBox(rng, 1.0);
    const Box b = RandomBox(rng, 1.0);
    if (SatSeparated(a, b)) continue;
    SCOPED_TRACE("pair " + std::to_string(count));
    CheckPenetrating(a, b, dirs);
    ++count;
    if (HasFailure()) return;
  }
}

// Pairs sharing a rotation, or differing by a quarter turn: every edge pair
// is parallel or perpendicular up to rounding, and faces tie.
TEST(BoxBox, RandomAlignedPairs) {
  std::mt19937_64 rng(13);
  const std::vector<Vector3d> dirs = SampledDirections(rng, 500);
  std::uniform_real_distribution<double> coordinate(-2.5, 2.5);
  std::uniform_int_distribution<int> quarter(0, 3);
  std::uniform_int_distribution<int> axis(0, 2);
  for (int k = 0; k < 1000; ++k) {
    SCOPED_TRACE("pair " + std::to_string(k));
    const Matrix3d Q = RandomRotation(rng);
    Box a = RandomBox(rng, 0.0);
    Box b = RandomBox(rng, 0.0);
    const Matrix3d turn = AngleAxisd(quarter(rng) * M_PI / 2, Vector3d::Unit(axis(rng))).toRotationMatrix();
    a.X_WB = Pose(Q, Vector3d(coordinate(rng), coordinate(rng), coordinate(rng)));
    b.X_WB = Pose(Q * turn, Vector3d(coordinate(rng), coordinate(rng), coordinate(rng)));
    if (SatSeparated(a, b)) {
      CheckSeparated(a, b, dirs);
    } else {
      CheckPenetrating(a, b, dirs);
    }
    if (HasFailure()) return;
  }
}

// --- Near-touching aligned boxes (issue 11) ---------------------------------

// Witnesses are judged against the scene's scale: its sizes and coordinates.
double SceneScale(const Box& a, const Box& b) {
  return a.half_extents.sum() + b.half_extents.sum() +
         std::max(a.X_WB.translation().cwiseAbs().maxCoeff(), b.X_WB.translation().cwiseAbs().maxCoeff());
}
// A witness may sit off its surface by rounding of coordinates of that size.
double WitnessTol(double scale) { return 1e-12 * scale; }

// Fuzz finding (the hostile-input round's box_box_witness case): boxes with the
// same rotation in edge-to-edge contact, penetrating by 4.4e-13 m; p_WB was
// 0.22 m outside box B (the contact strip's area centroid, lost to
// cancellation). The exact distance is the long-double reference's.
TEST(BoxBox, AlignedEdgeEdgeFuzzFinding) {
  Matrix3d R;
  R << -0.5991269655093037, -0.059016247787835305, -0.798476024497078, 0.21289240968779544, 0.9496362671268472,
      -0.22992995032120367, 0.771831394215691, -0.3077467183487619, -0.5563885838590061;
  const Box a(Pose(R, Vector3d(-2.201031089041956, -0.03229346467957672, 0.21227286610305818)),
              Vector3d(0.04637776547801798, 6.15079075375004, 2.9201352034552923));
  const Box b(Pose(R, Vector3d(6.425957887534516, 6.29741809059046, 3.479801215029583)),
              Vector3d(1.252755454719524, 0.002173746118687661, 7.24171439217141));
  const double scale = SceneScale(a, b);
  const SignedDistanceResult r = signed_distance(a, b);
  // Distance: the kernel's contact tolerance allows 2e-13 of the scale.
  EXPECT_NEAR(r.distance, -4.4363644702283267e-13, 2e-13 * scale);
  EXPECT_NEAR(SignedDistanceToSurface(r.p_WA, a), 0.0, WitnessTol(scale));
  EXPECT_NEAR(SignedDistanceToSurface(r.p_WB, b), 0.0, WitnessTol(scale));
  const SignedDistanceResult s = signed_distance(b, a);
  EXPECT_NEAR(SignedDistanceToSurface(s.p_WA, b), 0.0, WitnessTol(scale));
  EXPECT_NEAR(SignedDistanceToSurface(s.p_WB, a), 0.0, WitnessTol(scale));
}

// Aligned and nearly aligned boxes (tilts 0 to 1e-8 rad) in edge–edge and
// flush face–face contact at gaps and penetrations of 1e-13 to 1e-6 m, under
// rigid motions: every witness on its surface to rounding of the scale, and
// the distance within the contact tolerance of the separating-axis value
// along the shared axes (hand algebra: the gap itself).
TEST(BoxBox, NearTouchingAlignedWitnessesOnSurfaces) {
  std::mt19937_64 rng(11);
  const Vector3d ha(0.8, 0.3, 0.05);
  const Vector3d hb(0.2, 0.004, 1.5);
  const double gaps[] = {-1e-6, -1e-10, -1e-13, 1e-13, 1e-10, 1e-6};
  const double tilts[] = {0.0, 1e-14, 1e-11, 1e-8};
  struct Contact {
    const char* name;
    Vector3d centre_without_gap;  // B's centre in A's frame
    Vector3d gap_direction;       // where the gap is added
  };
  const Contact contacts[] = {
      {"edge-edge x,z", Vector3d(ha.x() + hb.x(), 0.1, -(ha.z() + hb.z())), Vector3d(1, 0, -1)},
      {"face-flush x, y flush", Vector3d(ha.x() + hb.x(), ha.y() - hb.y(), 0.0), Vector3d(1, 0, 0)},
      {"edge-edge y,z", Vector3d(0.3, ha.y() + hb.y(), ha.z() + hb.z()), Vector3d(0, 1, 1)},
  };
  for (const Contact& contact : contacts) {
    for (double gap : gaps) {
      for (double tilt : tilts) {
        for (int motion = 0; motion < 8; ++motion) {
          SCOPED_TRACE(std::string(contact.name) + " gap " + std::to_string(gap) + " tilt " + std::to_string(tilt));
          const Isometry3d X = RandomMotion(rng);
          const Matrix3d tilted = AngleAxisd(tilt, RandomUnit(rng)).toRotationMatrix();
          const Box a(X, ha);
          const Box b(X * Pose(tilted, contact.centre_without_gap + gap * contact.gap_direction), hb);
          const double scale = SceneScale(a, b);
          for (const auto& r : {signed_distance(a, b), signed_distance(b, a).swapped()}) {
            EXPECT_NEAR(SignedDistanceToSurface(r.p_WA, a), 0.0, WitnessTol(scale));
            EXPECT_NEAR(SignedDistanceToSurface(r.p_WB, b), 0.0, WitnessTol(scale));
            // The gap along each contact axis is `gap` up to the tilt's
            // effect (<= tilt · extent); distance is that or, for an edge
            // pair, at least it.
            const double tilt_slack = 4.0 * tilt * (ha.sum() + hb.sum());
            if (gap < 0.0) {
              EXPECT_NEAR(r.distance, gap, 2e-13 * scale + tilt_slack);
            } else {
              EXPECT_GE(r.distance, gap - 2e-13 * scale - tilt_slack);
            }
          }
          if (HasFailure()) return;
        }
      }
    }
  }
}

// Separated parallel faces whose projections overlap: the closest points are
// not unique; the witnesses are the centre of the overlap rectangle (hand
// algebra) and a rotation by 1e-16 rad, below rounding, does not move them.
TEST(BoxBox, ParallelSeparatedFacesWitnessIsOverlapCentre) {
  std::mt19937_64 rng(17);
  const Vector3d ha(1.0, 0.6, 0.3);
  const Vector3d hb(0.5, 0.5, 0.2);
  // B above A's +z face by 1e-3 m, shifted so its x range [0.7, 1.7] overlaps
  // A's [-1, 1] in [0.7, 1.0] and its y range [-0.4, 0.6] lies in A's.
  const Vector3d t(1.2, 0.1, ha.z() + hb.z() + 1e-3);
  const Vector3d centre_on_a(0.85, 0.1, ha.z());
  for (int motion = 0; motion < 20; ++motion) {
    const Isometry3d X = RandomMotion(rng);
    const Box a(X, ha);
    for (double tilt : {0.0, 1e-16, -1e-16}) {
      SCOPED_TRACE("motion " + std::to_string(motion) + " tilt " + std::to_string(tilt));
      const Box b(X * Pose(AngleAxisd(tilt, Vector3d::UnitX()).toRotationMatrix(), t), hb);
      const double scale = SceneScale(a, b);
      const SignedDistanceResult r = signed_distance(a, b);
      EXPECT_NEAR(r.distance, 1e-3, WitnessTol(scale));
      EXPECT_LT((r.p_WA - X * centre_on_a).norm(), WitnessTol(scale));
      EXPECT_LT((r.p_WB - X * (centre_on_a + Vector3d(0, 0, 1e-3))).norm(), WitnessTol(scale));
    }
  }
}

// A cube's corner at the origin touching a degenerate box (a 2e4 m segment
// through the origin along (0, 0.6, -0.8)): the segment meets the cube at
// the corner only, so both argument orders must put both witnesses there.
// The segment as the reference face clipped the cube's face to nothing by
// rounding and took the clamped centre, 2.61 m off the cube
// (kernels_fuzzer).
TEST(BoxBox, CubeCornerTouchingASegment) {
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  X_WA.translation() = Eigen::Vector3d::Constant(-21.75);
  const Box cube(X_WA, Eigen::Vector3d::Constant(21.75));
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() << 1, 0, 0, 0, 0.6, 0.8, 0, -0.8, 0.6;
  const Box segment(X_WB, Eigen::Vector3d(0, 1e4, 0));
  for (const bool swap : {false, true}) {
    const SignedDistanceResult r = swap ? signed_distance(segment, cube) : signed_distance(cube, segment);
    EXPECT_NEAR(r.distance, 0.0, 1e-12) << swap;
    EXPECT_LE(r.p_WA.norm(), 1e-9) << swap;
    EXPECT_LE(r.p_WB.norm(), 1e-9) << swap;
  }
}

// kernels_fuzzer: a cube turned by 8.6e-9 rad with a corner at the origin,
// against a segment box through the origin along (0, 0.8, 0.6). The best
// axis is the segment's face along x; the cube's support along it, the
// corner, projects 2.2e-7 m beside the segment, and the old witness
// (that point's clamp onto the segment plus the depth along x) was 1.35e-7 m
// outside the cube. By hand: the depth is the corner's height along x (the
// cube's top slopes by 8.6e-9, so over the segment, 2.2e-7 m away, it is
// lower only by ~2e-15 m), and the witnesses must sit on their boxes with
// p_WB - p_WA = distance * n.
TEST(BoxBox, TiltedCubeCornerBesideASegment) {
  Matrix3d R;
  R.col(0) << -8.6031894635133843e-09, -0.99999999999999989, -8.6031893894985171e-09;
  R.col(1) << 8.6031893894985171e-09, -8.6031894635133843e-09, 0.99999999999999989;
  R.col(2) << -0.99999999999999989, 8.6031893894985171e-09, 8.6031894635133843e-09;
  const double h = 21.75;
  const Box cube(Pose(R, Vector3d::Constant(-h)), Vector3d::Constant(h));
  Matrix3d R_segment;
  R_segment << 1, 0, 0, 0, 0.6, 0.8, 0, -0.8, 0.6;
  const Box segment(Pose(R_segment, Vector3d::Zero()), Vector3d(0, 0, 1e4));
  const long double corner_x =
      -static_cast<long double>(h) + static_cast<long double>(h) * (std::abs(static_cast<long double>(R(0, 0))) +
                                                                    std::abs(static_cast<long double>(R(0, 1))) +
                                                                    std::abs(static_cast<long double>(R(0, 2))));
  const double scale = SceneScale(cube, segment);
  for (const bool swap : {false, true}) {
    const SignedDistanceResult r = swap ? signed_distance(segment, cube) : signed_distance(cube, segment);
    EXPECT_NEAR(r.distance, -static_cast<double>(corner_x), 1e-13 * scale) << swap;
    EXPECT_NEAR(SignedDistanceToSurface(r.p_WA, swap ? segment : cube), 0.0, WitnessTol(scale)) << swap;
    EXPECT_NEAR(SignedDistanceToSurface(r.p_WB, swap ? cube : segment), 0.0, WitnessTol(scale)) << swap;
    EXPECT_LE((r.p_WB - r.p_WA - r.distance * r.n_AB_W).norm(), 1e-12 * scale)
        << swap << " " << r.p_WA.transpose() << " / " << r.p_WB.transpose() << " / " << r.n_AB_W.transpose();
  }
}

// kernels_fuzzer: the same segment box touching a cube turned by 1.05e-8
// rad near its corner, and the cube stretched along x so that the segment
// is 3.75 m deep. Several edge axes tie; the winner's support edges (the
// segment and the cube's edge along y) missed each other sideways by 3.2e-7
// m, and the swapped call's witness was 1.9e-7 m off the cube. The contact
// is where the segment crosses the cube's edge along z.
TEST(BoxBox, SegmentTouchingATiltedCubesEdgeNearItsCorner) {
  for (const double stretch : {0.0, 3.75}) {
    SCOPED_TRACE("stretch " + std::to_string(stretch));
    const double c = 0.99999999999999989;
    const double s = 1.0536712127723507e-08;
    const double e = 5.5511151231257815e-17;
    Matrix3d R;
    R.col(0) << c, -s, s;
    R.col(1) << s, c, e;
    R.col(2) << -s, e, c;
    const double h = 21.75;
    const Box cube(Pose(R, Vector3d::Constant(-h)), Vector3d(h + stretch, h, h));
    Matrix3d R_segment;
    R_segment.col(0) << 1, 0, 0;
    R_segment.col(1) << 0, 0.60000000000000009, -0.79999999999999993;
    R_segment.col(2) << 0, 0.79999999999999993, 0.60000000000000009;
    const Box segment(Pose(R_segment, Vector3d::Zero()), Vector3d(0, 0, 1e4));
    const double scale = SceneScale(cube, segment);
    const SignedDistanceResult r = signed_distance(cube, segment);
    const SignedDistanceResult swapped = signed_distance(segment, cube);
    EXPECT_NEAR(r.distance, swapped.distance, 1e-13 * scale);
    for (const SignedDistanceResult* x : {&r, &swapped}) {
      const bool is_swapped = x == &swapped;
      EXPECT_NEAR(SignedDistanceToSurface(x->p_WA, is_swapped ? segment : cube), 0.0, WitnessTol(scale)) << is_swapped;
      EXPECT_NEAR(SignedDistanceToSurface(x->p_WB, is_swapped ? cube : segment), 0.0, WitnessTol(scale)) << is_swapped;
      EXPECT_LE((x->p_WB - x->p_WA - x->distance * x->n_AB_W).norm(), 1e-12 * scale) << is_swapped;
    }
    EXPECT_LE((r.n_AB_W + swapped.n_AB_W).norm(), 1e-6);
    // By hand: the segment lies in the plane x = 0, the cube's face at x =
    // stretch (to the tilt), so the depth is the stretch.
    EXPECT_NEAR(r.distance, -stretch, 1e-12 * scale);
  }
}

}  // namespace
}  // namespace clearance
