// Capsule–box signed distance against hand-derived configurations (replayed
// under random rigid motions) and brute force: a golden-section minimisation
// of the point–box distance along the segment, and directional overlaps.
#include "clearance/kernels/capsule_box.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/random_motion.h"

namespace clearance {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Accuracy asked of the kernel, relative to the scene size: a few hundred
// ulps of the largest coordinate (frame changes cost a few ulps each).
constexpr double kRelativeTolerance = 1e-12;
// Relative over- and under-shoot of the separating translation.
constexpr double kTranslationSlack = 1e-9;

const double kSqrt2 = std::sqrt(2.0);
const double kSqrt3 = std::sqrt(3.0);

// ---------------------------------------------------------------------------
// Independent oracles (world frame, written without the kernel's code).

Vector3d to_box_frame(const Box& box, const Vector3d& p_W) { return box.X_WB.inverse() * p_W; }

// Signed distance of a point to the box: outside, the distance to the clamp;
// inside, minus the distance to the nearest face.
double point_box_signed_distance(const Box& box, const Vector3d& p_W) {
  const Vector3d x = to_box_frame(box, p_W);
  const Vector3d& h = box.half_extents;
  const Vector3d c = x.cwiseMax(-h).cwiseMin(h);
  if (c != x) return (x - c).norm();
  return -(h - x.cwiseAbs()).minCoeff();
}

double point_box_outside_distance(const Box& box, const Vector3d& p_W) {
  const Vector3d x = to_box_frame(box, p_W);
  const Vector3d& h = box.half_extents;
  return (x - x.cwiseMax(-h).cwiseMin(h)).norm();
}

double point_segment_distance(const Vector3d& x, const Vector3d& p, const Vector3d& q) {
  const Vector3d d = q - p;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((x - p).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p + t * d - x).norm();
}

// min over t of dist(seg(t), box) by golden-section search: the function is
// convex in t (distance to a convex set along a line).
double brute_core_distance(const Capsule& c, const Box& box) {
  auto f = [&](double t) { return point_box_outside_distance(box, c.p_WP + t * (c.p_WQ - c.p_WP)); };
  const double inv_phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = 0.0;
  double b = 1.0;
  double x1 = b - inv_phi * (b - a);
  double x2 = a + inv_phi * (b - a);
  double f1 = f(x1);
  double f2 = f(x2);
  while (b - a > 1e-13) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - inv_phi * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + inv_phi * (b - a);
      f2 = f(x2);
    }
  }
  return std::min({f1, f2, f(0.0), f(1.0)});
}

// How far B must move along the unit u for its projection on u to clear the
// capsule's: capsule max along u minus box min along u.
double move_to_clear(const Capsule& c, const Box& box, const Vector3d& u) {
  const Eigen::Matrix3d& R = box.X_WB.linear();
  double box_half_width = 0.0;
  for (int k = 0; k < 3; ++k) box_half_width += box.half_extents[k] * std::abs(u.dot(R.col(k)));
  const double box_min = u.dot(box.X_WB.translation()) - box_half_width;
  const double capsule_max = std::max(u.dot(c.p_WP), u.dot(c.p_WQ)) + c.radius;
  return capsule_max - box_min;
}

Box translated(const Box& box, const Vector3d& v) {
  Box out = box;
  out.X_WB.translation() += v;
  return out;
}

double scene_size(const Capsule& c, const Box& box) {
  return std::max({c.p_WP.cwiseAbs().maxCoeff(), c.p_WQ.cwiseAbs().maxCoeff(), c.radius,
                   box.X_WB.translation().cwiseAbs().maxCoeff(), box.half_extents.maxCoeff(), 1e-3});
}

Isometry3d random_motion(std::mt19937_64& rng, double max_translation) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-max_translation, max_translation);
  Eigen::Quaterniond quat(normal(rng), normal(rng), normal(rng), normal(rng));
  quat.normalize();
  Isometry3d X = Isometry3d::Identity();
  X.linear() = quat.toRotationMatrix();
  X.translation() = Vector3d(uniform(rng), uniform(rng), uniform(rng));
  return X;
}

Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Vector3d u(normal(rng), normal(rng), normal(rng));
  return u.normalized();
}

// ---------------------------------------------------------------------------
// Checks shared by every test.

// The result's contract: finite, unit normal, p_WB − p_WA = distance · n,
// p_WB on the box surface, p_WA on the capsule surface.
void expect_contract(const std::string& name, const Capsule& c, const Box& box, const SignedDistanceResult& r) {
  SCOPED_TRACE(name);
  const double tol = kRelativeTolerance * scene_size(c, box);
  ASSERT_TRUE(std::isfinite(r.distance));
  ASSERT_TRUE(r.p_WA.allFinite());
  ASSERT_TRUE(r.p_WB.allFinite());
  ASSERT_TRUE(r.n_AB_W.allFinite());
  EXPECT_NEAR(r.n_AB_W.norm(), 1.0, 1e-14);
  EXPECT_LE((r.p_WB - r.p_WA - r.distance * r.n_AB_W).norm(), tol);
  EXPECT_LE(std::abs(point_box_signed_distance(box, r.p_WB)), tol);
  EXPECT_NEAR(point_segment_distance(r.p_WA, c.p_WP, c.p_WQ), c.radius, tol);
}

// Moving B by −distance · n · (1 ± slack) flips the overlap state: the
// distance is the length of the shortest such translation along n. Judged by
// brute force; a zero-radius core that still crosses the box can only be
// told to be not separated (brute distance 0).
void expect_translation_flips(const std::string& name, const Capsule& c, const Box& box,
                              const SignedDistanceResult& r) {
  SCOPED_TRACE(name);
  if (std::abs(r.distance) < 1e-6 * scene_size(c, box)) return;  // touching: nothing to flip
  // A zero-radius core and a flat box have no interior overlap: moving one
  // through the other may just pass it.
  if (c.radius == 0.0 && box.half_extents.minCoeff() == 0.0) return;
  const Vector3d move = -r.distance * r.n_AB_W;
  const double after_more = brute_core_distance(c, translated(box, (1.0 + kTranslationSlack) * move)) - c.radius;
  const double after_less = brute_core_distance(c, translated(box, (1.0 - kTranslationSlack) * move)) - c.radius;
  SCOPED_TRACE(::testing::Message() << "distance " << r.distance << ", n_AB_W " << r.n_AB_W.transpose()
                                     << ", n_AB_B " << (box.X_WB.linear().transpose() * r.n_AB_W).transpose());
  if (r.distance < 0.0) {
    EXPECT_GT(after_more, 0.0);
    if (c.radius > 0.0) {
      EXPECT_LT(after_less, 0.0);
    } else {
      EXPECT_LE(after_less, 0.0);
    }
  } else {
    // A zero-radius core pushed in by slack · distance reads as distance ~0.
    EXPECT_LT(after_more, c.radius > 0.0 ? 0.0 : 0.5 * kTranslationSlack * r.distance);
    EXPECT_GT(after_less, 0.0);
  }
}

// For an overlapping pair: the depth is no more than the overlap along any
// of `samples` random directions, and the reported normal achieves it.
void expect_depth_minimal(const std::string& name, const Capsule& c, const Box& box, const SignedDistanceResult& r,
                          std::mt19937_64& rng, int samples) {
  SCOPED_TRACE(name);
  const double scene = scene_size(c, box);
  const double tol = kRelativeTolerance * scene;
  const double depth = -r.distance;
  // With the core separated by g, the normal joins closest points g apart:
  // input rounding turns it by ~ulp·scene/g (conditioning, not the kernel),
  // which moves the overlap along it by scene times that.
  const double core_gap = r.distance + c.radius;
  const double normal_tol = core_gap > 0.0 ? tol * std::max(1.0, scene / core_gap) : tol;
  EXPECT_NEAR(move_to_clear(c, box, r.n_AB_W), depth, normal_tol);
  double least = std::numeric_limits<double>::infinity();
  for (int i = 0; i < samples; ++i) {
    const Vector3d u = random_unit(rng);
    least = std::min({least, move_to_clear(c, box, u), move_to_clear(c, box, -u)});
  }
  for (int k = 0; k < 3; ++k) {
    const Vector3d e = box.X_WB.linear().col(k);
    least = std::min({least, move_to_clear(c, box, e), move_to_clear(c, box, -e)});
  }
  EXPECT_LE(depth, least + tol);
}

// ---------------------------------------------------------------------------
// Named configurations, in the box frame (box at the origin, axis-aligned).

struct Config {
  std::string name;
  Vector3d h;
  Vector3d p;
  Vector3d q;
  double radius;
  double distance;
  std::vector<Vector3d> normals;  // accepted normals n_AB (any of), empty: unchecked
  bool unique_witnesses = false;  // then p_A, p_B are checked
  Vector3d p_A = Vector3d::Zero();
  Vector3d p_B = Vector3d::Zero();
};

std::vector<Config> named_configurations() {
  const Vector3d h123(1, 2, 3);
  const Vector3d cube(1, 1, 1);
  const Vector3d ex = Vector3d::UnitX();
  const Vector3d ey = Vector3d::UnitY();
  const Vector3d ez = Vector3d::UnitZ();
  std::vector<Config> v;

  // Closest endpoint P straight above the top face z = 3.
  v.push_back({"AboveFace", h123, {-0.5, 0.5, 4}, {0.5, -0.5, 4.5}, 0.25, 0.75, {-ez}, true, {-0.5, 0.5, 3.75},
               {-0.5, 0.5, 3}});
  // Parallel to the top face, 1 above it: every core point is 1 from the box.
  v.push_back({"ParallelAboveFace", h123, {-0.5, 0, 4}, {0.5, 0, 4}, 0.25, 0.75, {-ez}});
  // Longer than the face: the closest points are the part over the face.
  v.push_back({"ParallelLongerThanFace", h123, {-3, 0, 4}, {3, 0, 4}, 0.25, 0.75, {-ez}});
  // Parallel to the z edge x = y = 1, at (2, 2): distance √2 to the edge.
  v.push_back({"BesideEdgeDiagonal", cube, {2, 2, -0.5}, {2, 2, 0.5}, 0.3, kSqrt2 - 0.3,
               {-Vector3d(1, 1, 0) / kSqrt2}});
  // Core (1.5 + s, s, 1.5 − s), s ∈ [−½, ½], across the edge x = z = 1:
  // squared distance (½ + s)² + (½ − s)² = ½ + 2s², least at s = 0.
  {
    const Vector3d c(1.5, 0, 1.5);
    const Vector3d d(1, 1, -1);
    const Vector3d n = -Vector3d(1, 0, 1) / kSqrt2;
    v.push_back({"CrossingEdgeSkew", cube, c - 0.5 * d, c + 0.5 * d, 0.2, std::sqrt(0.5) - 0.2, {n}, true,
                 c + 0.2 * n, {1, 0, 1}});
    // Same core, radius beyond the core distance: depth 1 − √½ along n.
    v.push_back({"CrossingEdgeSkewPenetrating", cube, c - 0.5 * d, c + 0.5 * d, 1.0, std::sqrt(0.5) - 1.0, {n},
                 true, c + 1.0 * n, {1, 0, 1}});
    // Core shifted to x + z = 1.5 cuts the corner region. Overlaps: faces x
    // and z 0.75, y 1.5; axes e_x × d ∝ (0,1,1) and e_z × d ∝ (−1,1,0) give
    // (2 − 0.75)/√2; e_y × d ∝ (−1,0,−1) gives (2 − 1.5)/√2 = 0.5/√2, the
    // least: moving B by 0.5/√2 along (−1,0,−1)/√2 puts the edge on the core.
    const Vector3d c2(0.75, 0, 0.75);
    v.push_back({"CrossingEdgeSkewCoreInside", cube, c2 - 0.5 * d, c2 + 0.5 * d, 0.2, -(0.2 + 0.5 / kSqrt2), {n},
                 true, c2 + 0.2 * n, {1, 0, 1}});
  }
  // Axis through the centre along x, sticking out both sides: the core must
  // move sideways by min(h_y, h_z) = 2.
  v.push_back({"ThroughCentreAlongX", h123, {-5, 0, 0}, {5, 0, 0}, 0.5, -2.5, {ey, -ey}});
  // Inside along z: sideways by h_x = 1 (2 along y, 3 + 1 along z).
  v.push_back({"InsideAlongZ", h123, {0, 0, -1}, {0, 0, 1}, 0.5, -1.5, {ex, -ex}});
  // Inside along x, short: out along x by 1 + 0.5 (sideways 2 along y).
  v.push_back({"InsideShortAlongX", h123, {-0.5, 0, 0}, {0.5, 0, 0}, 0.25, -1.75, {ex, -ex}});
  // Zero-length segments: the sphere–box closed form (clamp outside; inside
  // r + min_k (h_k − |c_k|) towards that face).
  v.push_back({"SphereOutsideCorner", h123, {2, 3, 4}, {2, 3, 4}, 0.5, kSqrt3 - 0.5, {-Vector3d(1, 1, 1) / kSqrt3},
               true, Vector3d(2, 3, 4) - 0.5 * Vector3d(1, 1, 1) / kSqrt3, {1, 2, 3}});
  v.push_back({"SphereOutsideFace", h123, {0.5, 0.5, 5}, {0.5, 0.5, 5}, 1.0, 1.0, {-ez}, true, {0.5, 0.5, 4},
               {0.5, 0.5, 3}});
  // h − |c| = (0.5, 1, 2): nearest face +x, depth 0.3 + 0.5.
  v.push_back({"SphereInside", h123, {0.5, 1, -1}, {0.5, 1, -1}, 0.3, -0.8, {-ex}, true, {0.2, 1, -1}, {1, 1, -1}});
  // h − |c| = (1, 2, 0.5): nearest face −z, depth 0.3 + 0.5, B moves +z.
  v.push_back({"SphereInsideNearBottom", h123, {0, 0, -2.5}, {0, 0, -2.5}, 0.3, -0.8, {ez}, true, {0, 0, -2.2},
               {0, 0, -3}});
  // Resting on the top face (core 0.25 above it, radius 0.25).
  v.push_back({"TouchingFace", h123, {-0.5, 0, 3.25}, {0.5, 0.5, 3.25}, 0.25, 0.0, {-ez}});
  // Core lying on the top face: depth r (0 for a zero radius).
  v.push_back({"CoreOnFaceZeroRadius", h123, {-0.5, 0, 3}, {0.5, 0.5, 3}, 0.0, 0.0, {-ez}});
  v.push_back({"CoreOnFace", h123, {-0.5, 0, 3}, {0.5, 0.5, 3}, 0.4, -0.4, {-ez}});
  // Endpoint on the edge x = 1, y = 2 (resp. the corner), core going out:
  // the core touches, depth r along either face normal.
  v.push_back({"EndpointOnEdge", h123, {1, 2, 0}, {2, 3, 0}, 0.3, -0.3, {-ex, -ey}});
  v.push_back({"EndpointOnEdgeZeroRadius", h123, {1, 2, 0}, {2, 3, 0}, 0.0, 0.0, {}});
  v.push_back({"EndpointOnCorner", h123, {1, 2, 3}, {2, 3, 4}, 0.3, -0.3, {-ex, -ey, -ez}});
  // Rectangle h = (1, 1, 0).
  const Vector3d rect(1, 1, 0);
  v.push_back({"RectangleAbove", rect, {0, 0, 1}, {0, 0, 2}, 0.25, 0.75, {-ez}, true, {0, 0, 0.75}, {0, 0, 0}});
  // Pierced at (0.2, 0.3): overlaps x 0.8 | 1.2, y 0.7 | 1.3, z 1 | 1; least
  // 0.7, B moves −y; the only contact is the rectangle's edge point y = 1.
  v.push_back({"RectanglePierced", rect, {0.2, 0.3, -1}, {0.2, 0.3, 1}, 0.25, -0.95, {-ey}, true, {0.2, 0.05, 0},
               {0.2, 1, 0}});
  // Core in the rectangle's plane, crossing it: depth r along ±z.
  v.push_back({"RectangleCoreInPlane", rect, {-2, 0.5, 0}, {2, 0.5, 0}, 0.25, -0.25, {ez, -ez}});
  // Zero radius: the core's own depth, x face at 0.5.
  v.push_back({"ZeroRadiusPierce", h123, {0.5, -5, 0}, {0.5, 5, 0}, 0.0, -0.5, {-ex}});
  v.push_back({"ZeroRadiusSeparated", h123, {2, -1, 0}, {3, 1, 0}, 0.0, 1.0, {-ex}, true, {2, -1, 0}, {1, -1, 0}});
  // Point box: distance from the origin to the core, minus r.
  v.push_back({"PointBox", Vector3d::Zero(), {-1, 1, 0}, {1, 1, 0}, 0.5, 0.5, {-ey}, true, {0, 0.5, 0}, {0, 0, 0}});
  // Segment box along x, capsule core crossing above it along y.
  v.push_back({"SegmentBox", Vector3d(1, 0, 0), {0.3, -1, 1}, {0.3, 1, 1}, 0.25, 0.75, {-ez}, true, {0.3, 0, 0.75},
               {0.3, 0, 0}});
  // Axis 1e-15 rad off z inside the box: its cross axis is skipped; the
  // depth is that of the exactly parallel core, r + 0.5, within 1e-15.
  v.push_back({"NearlyParallelToAxis", h123, {0.5, 0, -1}, {0.5 + 1e-15, 1e-15, 1}, 0.25, -0.75, {-ex}});
  return v;
}

Capsule capsule_from(const Config& cfg, const Isometry3d& X) {
  Capsule c;
  c.p_WP = X * cfg.p;
  c.p_WQ = X * cfg.q;
  c.radius = cfg.radius;
  return c;
}

Box box_from(const Config& cfg, const Isometry3d& X) {
  Box b;
  b.X_WB = X;
  b.half_extents = cfg.h;
  return b;
}

void check_configuration(const Config& cfg, const Isometry3d& X, std::mt19937_64& rng) {
  const Capsule c = capsule_from(cfg, X);
  const Box box = box_from(cfg, X);
  const SignedDistanceResult r = signed_distance(c, box);
  const double tol = kRelativeTolerance * scene_size(c, box);
  SCOPED_TRACE(cfg.name);
  EXPECT_NEAR(r.distance, cfg.distance, tol);
  if (!cfg.normals.empty()) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vector3d& n : cfg.normals) best = std::min(best, (r.n_AB_W - X.linear() * n).norm());
    EXPECT_LE(best, 1e-12) << "n_AB_W = " << r.n_AB_W.transpose();
  }
  if (cfg.unique_witnesses) {
    EXPECT_LE((r.p_WA - X * cfg.p_A).norm(), tol) << "p_WA = " << r.p_WA.transpose();
    EXPECT_LE((r.p_WB - X * cfg.p_B).norm(), tol) << "p_WB = " << r.p_WB.transpose();
  }
  expect_contract(cfg.name, c, box, r);
  expect_translation_flips(cfg.name, c, box, r);
  if (r.distance < 0.0) expect_depth_minimal(cfg.name, c, box, r, rng, 500);
}

TEST(CapsuleBox, NamedConfigurationsUnderRigidMotions) {
  std::mt19937_64 rng(20240611);
  for (const Config& cfg : named_configurations()) {
    check_configuration(cfg, Isometry3d::Identity(), rng);
    for (int i = 0; i < 50; ++i) check_configuration(cfg, random_motion(rng, 10.0), rng);
  }
}

// The documented tie-breaks, in the axis-aligned pose where they are exact.
// A core parallel to a face only to rounding (a forearm above a table at any
// yaw) keeps the witness of the exactly parallel one: tilts of 1e-16 rad
// either way, separated, touching and penetrating, under random rotations.
TEST(CapsuleBox, RoundingTiltKeepsTheWitness) {
  std::mt19937_64 rng(11);
  const Vector3d h(0.5, 0.3, 0.2);
  for (int trial = 0; trial < 300; ++trial) {
    Isometry3d X = testing::random_isometry(rng, 0.0);
    const Eigen::Matrix3d R = X.linear();
    const Box box(X, h);
    const double gap = std::array<double, 3>{0.01, 0.0, -0.01}[static_cast<std::size_t>(trial % 3)];
    // Along the box's x, above its z face, the core x in [-0.4, 0.8].
    const Vector3d centre = R.col(2) * (h.z() + 0.05 + gap) + 0.2 * R.col(0);
    Vector3d exact_witness = Vector3d::Zero();
    for (const double tilt : {0.0, 1e-16, -1e-16, 3e-16}) {
      const Vector3d d = (R.col(0) + tilt * R.col(2)).normalized();
      const SignedDistanceResult r = signed_distance(Capsule(centre - 0.6 * d, centre + 0.6 * d, 0.05), box);
      if (tilt == 0.0) {
        exact_witness = r.p_WB;
      } else {
        EXPECT_LT((r.p_WB - exact_witness).norm(), 1e-12) << "trial " << trial << " tilt " << tilt;
      }
    }
  }
}

TEST(CapsuleBox, TieBreaks) {
  const Vector3d h123(1, 2, 3);
  Box box;
  box.half_extents = h123;
  {
    // Through the centre along x: ±y tie, B moving −y wins; the contact set
    // is x ∈ [−1, 1] on the face y = 2, its midpoint taken.
    const SignedDistanceResult r = signed_distance(Capsule({-5, 0, 0}, {5, 0, 0}, 0.5), box);
    EXPECT_EQ(r.n_AB_W, Vector3d(0, -1, 0));
    EXPECT_EQ(r.p_WB, Vector3d(0, 2, 0));
    EXPECT_EQ(r.p_WA, Vector3d(0, -0.5, 0));
  }
  {
    // Zero radius through x = 0.5 along y: the contact set is y ∈ [−2, 2].
    const SignedDistanceResult r = signed_distance(Capsule({0.5, -5, 0}, {0.5, 5, 0}, 0.0), box);
    EXPECT_EQ(r.n_AB_W, Vector3d(-1, 0, 0));
    EXPECT_EQ(r.p_WB, Vector3d(1, 0, 0));
    EXPECT_EQ(r.p_WA, Vector3d(0.5, 0, 0));
  }
  {
    // Sphere at the centre of a cube: face x, +side (B moves −x).
    Box cube;
    cube.half_extents = Vector3d(1, 1, 1);
    const SignedDistanceResult r = signed_distance(Capsule({0, 0, 0}, {0, 0, 0}, 0.5), cube);
    EXPECT_EQ(r.distance, -1.5);
    EXPECT_EQ(r.n_AB_W, Vector3d(-1, 0, 0));
    EXPECT_EQ(r.p_WB, Vector3d(1, 0, 0));
    EXPECT_EQ(r.p_WA, Vector3d(-0.5, 0, 0));
  }
  {
    // Endpoint on the edge x = 1, y = 2: face x wins over face y.
    const SignedDistanceResult r = signed_distance(Capsule({1, 2, 0}, {2, 3, 0}, 0.3), box);
    EXPECT_EQ(r.n_AB_W, Vector3d(-1, 0, 0));
    EXPECT_EQ(r.p_WB, Vector3d(1, 2, 0));
  }
  {
    // Separated, parallel above the top face: every core point is closest;
    // the middle of the run is taken.
    const SignedDistanceResult r = signed_distance(Capsule({-0.5, 0, 4}, {0.5, 0, 4}, 0.25), box);
    EXPECT_EQ(r.p_WB, Vector3d(0, 0, 3));
    EXPECT_EQ(r.p_WA, Vector3d(0, 0, 3.75));
  }
  {
    // Parallel above the top face, partly beyond it (x in [0.5, 3] against
    // h_x = 1): the closest run is x in [0.5, 1], its middle 0.75.
    const SignedDistanceResult r = signed_distance(Capsule({0.5, 0, 4}, {3, 0, 4}, 0.25), box);
    EXPECT_DOUBLE_EQ(r.distance, 0.75);
    EXPECT_NEAR(r.p_WB.x(), 0.75, 1e-15);
    EXPECT_EQ(r.p_WB.z(), 3.0);
  }
}

// Zero-length segments against the sphere–box closed form derived by hand:
// outside, distance |c − clamp(c)| − r along clamp(c) − c; inside, depth
// r + min_k (h_k − |c_k|), B moving towards −sgn(c_k) e_k.
TEST(CapsuleBox, ZeroLengthMatchesSphereClosedForm) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-4.0, 4.0);
  std::uniform_real_distribution<double> size(0.0, 2.0);
  for (int i = 0; i < 2000; ++i) {
    const Vector3d h(size(rng), size(rng), size(rng));
    const Vector3d c_B(coord(rng), coord(rng), coord(rng));
    const double radius = size(rng);
    const Vector3d clamped = c_B.cwiseMax(-h).cwiseMin(h);
    double expected;
    Vector3d n_B;
    if (clamped != c_B) {
      expected = (c_B - clamped).norm() - radius;
      n_B = (clamped - c_B).normalized();
    } else {
      int k;
      const double gap = (h - c_B.cwiseAbs()).minCoeff(&k);
      expected = -(radius + gap);
      n_B = Vector3d::Zero();
      n_B[k] = c_B[k] >= 0.0 ? -1.0 : 1.0;
    }
    const Isometry3d X = random_motion(rng, 10.0);
    Box box;
    box.X_WB = X;
    box.half_extents = h;
    const Capsule cap(X * c_B, X * c_B, radius);
    const SignedDistanceResult r = signed_distance(cap, box);
    const double tol = kRelativeTolerance * scene_size(cap, box);
    ASSERT_NEAR(r.distance, expected, tol) << "case " << i;
    ASSERT_LE((r.n_AB_W - X.linear() * n_B).norm(), 1e-9) << "case " << i;
    expect_contract("sphere case " + std::to_string(i), cap, box, r);
  }
}

struct RandomPair {
  Capsule capsule;
  Box box;
};

RandomPair random_pair(std::mt19937_64& rng, bool core_through_box) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> sym(-1.0, 1.0);
  RandomPair out;
  Vector3d h;
  for (int k = 0; k < 3; ++k) h[k] = unit(rng) < 0.1 ? 0.0 : 2.0 * unit(rng);
  out.box.X_WB = random_motion(rng, 3.0);
  out.box.half_extents = h;
  Vector3d p;
  Vector3d q;
  if (core_through_box) {
    // A segment through a random point of the box.
    const Vector3d m = out.box.X_WB * Vector3d(sym(rng) * h[0], sym(rng) * h[1], sym(rng) * h[2]);
    const Vector3d d = 6.0 * unit(rng) * random_unit(rng);
    const double a = unit(rng);
    p = m - a * d;
    q = m + (1.0 - a) * d;
    out.capsule.radius = 0.05 + unit(rng);
  } else {
    p = 6.0 * Vector3d(sym(rng), sym(rng), sym(rng));
    q = unit(rng) < 0.1 ? p : Vector3d(6.0 * Vector3d(sym(rng), sym(rng), sym(rng)));
    out.capsule.radius = unit(rng) < 0.1 ? 0.0 : unit(rng);
  }
  out.capsule.p_WP = p;
  out.capsule.p_WQ = q;
  return out;
}

// Separated cores: the distance against the golden-section minimum.
TEST(CapsuleBox, SeparatedMatchesBruteForce) {
  std::mt19937_64 rng(11);
  int checked = 0;
  int penetrating = 0;
  while (checked < 2000) {
    const RandomPair pair = random_pair(rng, false);
    const double brute = brute_core_distance(pair.capsule, pair.box);
    if (!(brute > 1e-6)) continue;
    ++checked;
    const std::string name = "separated pair " + std::to_string(checked);
    const SignedDistanceResult r = signed_distance(pair.capsule, pair.box);
    const double tol = kRelativeTolerance * scene_size(pair.capsule, pair.box);
    ASSERT_NEAR(r.distance + pair.capsule.radius, brute, tol) << name;
    expect_contract(name, pair.capsule, pair.box, r);
    expect_translation_flips(name, pair.capsule, pair.box, r);
    if (r.distance < 0.0) {
      ++penetrating;
      expect_depth_minimal(name, pair.capsule, pair.box, r, rng, 200);
    }
  }
  EXPECT_GT(penetrating, 50);  // the core-separated penetrating case is exercised
}

// Cores through the box: depth no larger than any sampled direction's
// overlap and achieved by the normal; translating by it flips the state.
TEST(CapsuleBox, PenetratingMatchesBruteForce) {
  std::mt19937_64 rng(13);
  for (int i = 0; i < 1000; ++i) {
    const RandomPair pair = random_pair(rng, true);
    const std::string name = "penetrating pair " + std::to_string(i);
    const SignedDistanceResult r = signed_distance(pair.capsule, pair.box);
    ASSERT_LT(r.distance, 0.0) << name;
    expect_contract(name, pair.capsule, pair.box, r);
    expect_depth_minimal(name, pair.capsule, pair.box, r, rng, 2000);
    expect_translation_flips(name, pair.capsule, pair.box, r);
  }
}

// Lattice configurations: endpoints at coordinates −h−½, −h, −h/2, 0, h/2,
// h, h+½ of a box with half extents among 0, ½, 1, 2, so that segments lie
// parallel to faces and edges, in face planes, through edges and corners,
// with zero length, zero radius or a flat box; then a random rigid motion.
TEST(CapsuleBox, LatticeDegenerateConfigurations) {
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> pick7(0, 6);
  std::uniform_int_distribution<int> pick4(0, 3);
  std::uniform_int_distribution<int> pick3(0, 2);
  const double sizes[4] = {0.0, 0.5, 1.0, 2.0};
  const double radii[3] = {0.0, 0.25, 1.0};
  for (int i = 0; i < 3000; ++i) {
    Vector3d h;
    for (int k = 0; k < 3; ++k) h[k] = sizes[pick4(rng)];
    auto lattice_point = [&]() {
      Vector3d x;
      for (int k = 0; k < 3; ++k) {
        const double values[7] = {-h[k] - 0.5, -h[k], -0.5 * h[k], 0.0, 0.5 * h[k], h[k], h[k] + 0.5};
        x[k] = values[pick7(rng)];
      }
      return x;
    };
    const Vector3d p = lattice_point();
    const Vector3d q = pick4(rng) == 0 ? p : lattice_point();
    const Isometry3d X = i % 4 == 0 ? Isometry3d::Identity() : random_motion(rng, 10.0);
    Box box;
    box.X_WB = X;
    box.half_extents = h;
    const Capsule c(X * p, X * q, radii[pick3(rng)]);
    std::ostringstream describe;
    describe << "lattice case " << i << ": h = " << h.transpose() << ", P_B = " << p.transpose()
             << ", Q_B = " << q.transpose() << ", r = " << c.radius << (i % 4 == 0 ? ", identity" : ", moved");
    const std::string name = describe.str();
    const SignedDistanceResult r = signed_distance(c, box);
    const double tol = kRelativeTolerance * scene_size(c, box);
    const double brute = brute_core_distance(c, box);
    // Core distance r.distance + r: the brute distance when positive, else
    // minus the core's depth (<= 0).
    if (brute > tol) {
      EXPECT_NEAR(r.distance + c.radius, brute, tol) << name;
    } else {
      EXPECT_LE(r.distance + c.radius, tol) << name;
    }
    expect_contract(name, c, box, r);
    expect_translation_flips(name, c, box, r);
    if (r.distance < 0.0) expect_depth_minimal(name, c, box, r, rng, 300);
  }
}

// Continuity through touching: a capsule lowered onto, then into, the top
// face; the distance is the core's height above the face minus r throughout.
// kernels_fuzzer: a core 5.4e-160 m long at the origin, deep inside a box of
// half extent 1e4 m centred at z = 39: the depth is the way out through the
// face z = -9961 (hand algebra). Its cross axes have subnormal squared lengths
// and must not decide the depth (they gave -9952.34, |n| = 0.99913). The
// query is below the promised range (shapes.h), so only the distance is held.
TEST(CapsuleBox, SubnormalCoreInsideBox) {
  const Capsule capsule(Vector3d(-3.4028118247724601e-161, -5.5799421815974053e-272, 0.0),
                        Vector3d(-2.7447411590318349e-163, -5.4448000077721154e-160, 0.0), 0.0);
  Isometry3d X_WB = Isometry3d::Identity();
  X_WB.translation() = Vector3d(0.0, 0.0, 39.0);
  const Box box(X_WB, Vector3d(1e4, 1e4, 1e4));
  const SignedDistanceResult r = signed_distance(capsule, box);
  EXPECT_NEAR(r.distance, -9961.0, 1e-12 * 3e4);
}

TEST(CapsuleBox, ContinuousAcrossTouching) {
  Box box;
  box.half_extents = Vector3d(1, 2, 3);
  for (double gap = -0.5; gap <= 0.5; gap += 0.0625) {
    const Capsule c({-0.5, 0.2, 3 + 0.25 + gap}, {0.7, -0.1, 3 + 0.25 + gap}, 0.25);
    const SignedDistanceResult r = signed_distance(c, box);
    EXPECT_NEAR(r.distance, gap, 1e-15) << "gap " << gap;
    EXPECT_EQ(r.n_AB_W, Vector3d(0, 0, -1)) << "gap " << gap;
  }
}

}  // namespace
}  // namespace clearance
