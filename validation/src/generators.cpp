#include "clearance/validation/generators.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace clearance::validation {
namespace {

constexpr double kMinSize = 1e-3;  // m
constexpr double kMaxSize = 10.0;  // m

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }
  int integer(int n) { return std::uniform_int_distribution<int>(0, n - 1)(engine_); }
  double size() { return std::exp(uniform(std::log(kMinSize), std::log(kMaxSize))); }
  Eigen::Vector3d direction() {
    std::normal_distribution<double> normal;
    Eigen::Vector3d v;
    do {
      v = Eigen::Vector3d(normal(engine_), normal(engine_), normal(engine_));
    } while (v.squaredNorm() < 1e-12);
    return v.normalized();
  }
  Eigen::Matrix3d rotation() {
    std::normal_distribution<double> normal;
    Eigen::Quaterniond q(normal(engine_), normal(engine_), normal(engine_), normal(engine_));
    return q.normalized().toRotationMatrix();
  }
  Eigen::Vector3d point(double spread) {
    return spread * Eigen::Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
  }

 private:
  std::mt19937_64 engine_;
};

Eigen::Isometry3d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = t;
  return X;
}

// Radius of the smallest ball about the shape's centre holding it.
double extent(const Shape& s) {
  if (const auto* sp = std::get_if<Sphere>(&s)) return sp->radius;
  if (const auto* c = std::get_if<Capsule>(&s)) return 0.5 * (c->p_WQ - c->p_WP).norm() + c->radius;
  if (const auto* b = std::get_if<Box>(&s)) return b->half_extents.norm();
  return 0.0;
}

Eigen::Vector3d centre(const Shape& s) {
  if (const auto* sp = std::get_if<Sphere>(&s)) return sp->p_WC;
  if (const auto* c = std::get_if<Capsule>(&s)) return 0.5 * (c->p_WP + c->p_WQ);
  if (const auto* b = std::get_if<Box>(&s)) return b->X_WB.translation();
  return Eigen::Vector3d::Zero();
}

Sphere random_sphere(Rng& rng, const Eigen::Vector3d& c) { return Sphere(c, rng.size()); }

Capsule random_capsule(Rng& rng, const Eigen::Vector3d& c) {
  const Eigen::Vector3d half = 0.5 * rng.size() * rng.direction();
  return Capsule(c - half, c + half, rng.size());
}

Box random_box(Rng& rng, const Eigen::Vector3d& c) {
  return Box(pose(rng.rotation(), c), Eigen::Vector3d(rng.size(), rng.size(), rng.size()));
}

Shape random_shape(int kind, Rng& rng, const Eigen::Vector3d& c) {
  switch (kind) {
    case 0:
      return random_sphere(rng, c);
    case 1:
      return random_capsule(rng, c);
    default:
      return random_box(rng, c);
  }
}

// Shape kinds of each pair type: 0 sphere, 1 capsule, 2 box, 3 half-space.
std::array<int, 2> kinds(PairType type) {
  switch (type) {
    case PairType::kSphereSphere:
      return {0, 0};
    case PairType::kSphereCapsule:
      return {0, 1};
    case PairType::kSphereBox:
      return {0, 2};
    case PairType::kSphereHalfspace:
      return {0, 3};
    case PairType::kCapsuleCapsule:
      return {1, 1};
    case PairType::kCapsuleBox:
      return {1, 2};
    case PairType::kCapsuleHalfspace:
      return {1, 3};
    case PairType::kBoxBox:
      return {2, 2};
    case PairType::kBoxHalfspace:
      return {2, 3};
  }
  return {0, 0};
}

GeneratedPair finish(Shape a, Shape b, const char* family) {
  GeneratedPair pair{std::move(a), std::move(b), family, 0.0};
  const double gap =
      std::holds_alternative<Halfspace>(pair.b)
          ? std::abs(std::get<Halfspace>(pair.b).n_W.dot(centre(pair.a)) - std::get<Halfspace>(pair.b).offset)
          : (centre(pair.a) - centre(pair.b)).norm();
  // Rounding grows with the coordinates too, so they count towards the scale.
  const double coordinates = std::max(centre(pair.a).cwiseAbs().maxCoeff(), centre(pair.b).cwiseAbs().maxCoeff());
  pair.scale = std::max({extent(pair.a), extent(pair.b), gap, coordinates, kMinSize});
  return pair;
}

GeneratedPair random_pair(PairType type, Rng& rng) {
  const auto k = kinds(type);
  const Eigen::Vector3d c_a = rng.point(rng.size());
  Shape a = random_shape(k[0], rng, c_a);
  if (k[1] == 3) {
    // Boundary plane at a random height from the shape's centre, within reach.
    const Eigen::Vector3d n = rng.direction();
    const double height = extent(a) * rng.uniform(-1.0, 1.5);
    return finish(std::move(a), Halfspace(n, n.dot(c_a) - height), "");
  }
  // B's shape first, then its centre at a random direction and a distance
  // that makes about half of the pairs overlap.
  Shape b = random_shape(k[1], rng, Eigen::Vector3d::Zero());
  const double reach = extent(a) + extent(b);
  const Eigen::Vector3d c_b = c_a + reach * rng.uniform(0.0, 1.1) * rng.direction();
  b = random_shape(k[1], rng, c_b);
  return finish(std::move(a), std::move(b), "");
}

// Degenerate families, one function each, applied at a random scale and pose.
struct Degenerate {
  Rng& rng;
  double s;           // scale, m
  Eigen::Matrix3d R;  // random frame
  Eigen::Vector3d t;  // random origin
  Eigen::Vector3d W(const Eigen::Vector3d& p) const { return R * (s * p) + t; }
  Box box(const Eigen::Vector3d& centre_local, const Eigen::Matrix3d& R_local, const Eigen::Vector3d& h) const {
    return Box(pose(R * R_local, W(centre_local)), s * h);
  }
  Capsule capsule(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double r) const {
    return Capsule(W(p), W(q), s * r);
  }
  Sphere sphere(const Eigen::Vector3d& c, double r) const { return Sphere(W(c), s * r); }
  Halfspace halfspace(const Eigen::Vector3d& n_local, double height_local) const {
    const Eigen::Vector3d n = R * n_local;
    // Plane through W(height_local * n_local).
    return Halfspace(n, n.dot(W(height_local * n_local)));
  }
};

using V = Eigen::Vector3d;
const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();

GeneratedPair degenerate_pair(PairType type, int family, Degenerate& d) {
  const V h(1.0, 0.6, 0.3);
  const Eigen::Matrix3d Rz90 = Eigen::AngleAxisd(M_PI / 2, V::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Rtilt = Eigen::AngleAxisd(0.7, V(1, 2, 3).normalized()).toRotationMatrix();
  switch (type) {
    case PairType::kSphereSphere:
      switch (family) {
        case 0:
          return finish(d.sphere(V::Zero(), 1.0), d.sphere(V::Zero(), 0.5), "coincident-centres");
        case 1:
          return finish(d.sphere(V::Zero(), 1.0), d.sphere(V(1.5, 0, 0), 0.5), "touching");
        default:
          return finish(d.sphere(V::Zero(), 0.0), d.sphere(V(0.3, 0, 0), 0.5), "point-inside");
      }
    case PairType::kSphereCapsule:
      switch (family) {
        case 0:
          return finish(d.sphere(V(0.3, 0, 0), 0.5), d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2), "centre-on-core");
        case 1:
          return finish(d.sphere(V(0.2, 0.1, 0), 0.5), d.capsule(V(0.2, 0.1, 0), V(0.2, 0.1, 0), 0.2),
                        "zero-length-coincident");
        case 2:
          return finish(d.sphere(V(2.0, 0, 0), 0.5), d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.5), "touching-on-axis");
        default:
          return finish(d.sphere(V(1.0, 0, 0), 0.3), d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2), "centre-on-endpoint");
      }
    case PairType::kSphereBox:
      switch (family) {
        case 0:
          return finish(d.sphere(V::Zero(), 0.4), d.box(V::Zero(), I3, h), "centre-at-box-centre");
        case 1:
          return finish(d.sphere(V(1.0, 0.6, 0.1), 0.2), d.box(V::Zero(), I3, h), "centre-on-edge");
        case 2:
          return finish(d.sphere(V(1.0, -0.6, 0.3), 0.2), d.box(V::Zero(), I3, h), "centre-on-corner");
        case 3:
          return finish(d.sphere(V(0.2, 0.1, 0.0), 0.2), d.box(V::Zero(), I3, V(1.0, 0.6, 0.0)), "zero-extent-box");
        case 4:
          return finish(d.sphere(V(0.5, 0.6, 0.0), 0.0), d.box(V::Zero(), I3, h), "point-on-face");
        default:
          return finish(d.sphere(V(1.2, 0.0, 0.0), 0.2), d.box(V::Zero(), I3, h), "touching-face");
      }
    case PairType::kSphereHalfspace:
      switch (family) {
        case 0:
          return finish(d.sphere(V::Zero(), 0.5), d.halfspace(V::UnitZ(), 0.0), "centre-on-plane");
        default:
          return finish(d.sphere(V::Zero(), 0.5), d.halfspace(V::UnitZ(), -0.5), "touching");
      }
    case PairType::kCapsuleCapsule:
      switch (family) {
        case 0:
          return finish(d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2), d.capsule(V(-0.5, 0.3, 0), V(1.5, 0.3, 0), 0.1),
                        "parallel-overlapping");
        case 1:
          return finish(d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2), d.capsule(V(0.5, 0, 0), V(2.5, 0, 0), 0.1),
                        "collinear-overlapping");
        case 2:
          return finish(d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2), d.capsule(V(0.3, 0, 0), V(0.3, 1, 0), 0.1),
                        "t-junction");
        case 3:
          return finish(d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2), d.capsule(V(0.2, -1, 0), V(0.2, 1, 0), 0.1),
                        "crossing");
        case 4:
          return finish(d.capsule(V(0.1, 0, 0), V(0.1, 0, 0), 0.2), d.capsule(V(0.4, 0, 0), V(0.4, 0, 0), 0.2),
                        "zero-length-both");
        case 5:
          return finish(d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2), d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2), "identical");
        case 6:
          return finish(d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2), d.capsule(V(-1, 0.6, 0), V(1, 0.6, 0), 0.2),
                        "parallel-separated");
        default: {
          // Nearly parallel, crossing above each other: the closest points are
          // interior and ill-located, the distance is not.
          const double angle = std::pow(10.0, -d.rng.uniform(4.0, 10.0));
          const V dir(std::cos(angle), std::sin(angle), 0.0);
          return finish(d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.2),
                        d.capsule(V(0.1, 0, 0.3) - dir, V(0.1, 0, 0.3) + dir, 0.05 + 0.2 * d.rng.uniform(0, 1)),
                        "nearly-parallel");
        }
      }
    case PairType::kCapsuleBox:
      switch (family) {
        case 0:
          return finish(d.capsule(V(-2, 0, 0), V(2, 0, 0), 0.1), d.box(V::Zero(), I3, h), "axis-through-centre");
        case 1:
          return finish(d.capsule(V(-0.5, 0.2, 0.5), V(0.5, 0.2, 0.5), 0.1), d.box(V::Zero(), I3, h),
                        "parallel-to-face");
        case 2:
          return finish(d.capsule(V(1.0, 0.6, 0.0), V(2.0, 1.5, 0.4), 0.1), d.box(V::Zero(), I3, h),
                        "endpoint-on-edge");
        case 3:
          return finish(d.capsule(V(1.0, 0.6, 0.3), V(2.0, 1.5, 0.4), 0.1), d.box(V::Zero(), I3, h),
                        "endpoint-on-corner");
        case 4:
          return finish(d.capsule(V(0.5, 0.2, 0.1), V(0.5, 0.2, 0.1), 0.1), d.box(V::Zero(), I3, h),
                        "zero-length-inside");
        case 5:
          return finish(d.capsule(V(-2, -1, -0.5), V(2, 1, 0.5), 0.05), d.box(V::Zero(), I3, h), "diagonal-through");
        case 6:
          return finish(d.capsule(V(-0.5, 0.1, 0.2), V(0.5, -0.1, 0.2), 0.1), d.box(V::Zero(), I3, V(1.0, 0.6, 0.0)),
                        "zero-extent-box");
        default:
          return finish(d.capsule(V(-0.5, 0.2, 0.4), V(0.5, 0.2, 0.4), 0.1), d.box(V::Zero(), I3, h), "touching-face");
      }
    case PairType::kCapsuleHalfspace:
      switch (family) {
        case 0:
          return finish(d.capsule(V(-1, 0, 0.3), V(1, 0, 0.3), 0.5), d.halfspace(V::UnitZ(), 0.0), "parallel-to-plane");
        case 1:
          return finish(d.capsule(V(-1, 0, 0), V(1, 0, 0), 0.5), d.halfspace(V::UnitZ(), 0.0), "core-in-plane");
        default:
          return finish(d.capsule(V(0, 0, 0.5), V(0, 0, 2), 0.5), d.halfspace(V::UnitZ(), 0.0), "touching");
      }
    case PairType::kBoxBox:
      switch (family) {
        case 0:
          return finish(d.box(V::Zero(), I3, h), d.box(V(2.5, 0.1, 0), I3, h), "aligned-separated");
        case 1:
          return finish(d.box(V::Zero(), I3, h), d.box(V(1.5, 0.1, 0.05), I3, h), "aligned-overlapping");
        case 2:
          return finish(d.box(V::Zero(), I3, h), d.box(V::Zero(), I3, h), "identical");
        case 3:
          return finish(d.box(V::Zero(), I3, h), d.box(V(0.1, 0, 0), Rtilt, 0.2 * h), "inside");
        case 4:
          return finish(d.box(V::Zero(), I3, h),
                        d.box(V(0.0, 0.0, 0.3 + 0.5 * std::sqrt(3.0)), Rtilt, V(0.5, 0.5, 0.5)), "near-vertex-on-face");
        case 5:
          return finish(d.box(V::Zero(), I3, V(1, 0.1, 0.1)), d.box(V(0, 0, 0.2), Rz90, V(1, 0.1, 0.1)),
                        "edge-on-edge-90");
        case 6:
          return finish(d.box(V::Zero(), I3, V(1, 0.6, 0)), d.box(V(0.3, 0.2, 0.0), Rz90, V(0.5, 0.5, 0)),
                        "zero-extent-both");
        default:
          return finish(d.box(V::Zero(), I3, h), d.box(V(2.0, 0.6, 0.3), I3, h), "touching-corners");
      }
    case PairType::kBoxHalfspace:
      switch (family) {
        case 0:
          return finish(d.box(V::Zero(), I3, h), d.halfspace(V::UnitZ(), -0.2), "face-parallel");
        case 1:
          return finish(d.box(V::Zero(), Eigen::AngleAxisd(M_PI / 4, V::UnitX()).toRotationMatrix(), h),
                        d.halfspace(V::UnitZ(), -0.1), "edge-parallel");
        default:
          return finish(d.box(V::Zero(), I3, h), d.halfspace(V::UnitZ(), -0.3), "touching-face");
      }
  }
  return random_pair(type, d.rng);
}

// --- Near-touching families. Gaps and penetrations of ±1e-13 to ±1e-6 m
// (log-uniform, either sign), B's rotation equal to A's composed with a
// signed axis permutation and a tilt that is exactly zero or 1e-14 to 1e-8
// rad about a random axis: the configurations where closest and deepest
// points stop being unique, or nearly so, and rounding decides ties.
struct NearTouching {
  Rng& rng;
  Eigen::Matrix3d R;  // A's rotation
  Eigen::Vector3d c;  // A's centre

  // ±10^−U(6, 13) m.
  double gap() {
    const double g = std::pow(10.0, -rng.uniform(6.0, 13.0));
    return rng.integer(2) == 0 ? g : -g;
  }
  // Zero (exactly aligned) or 1e-14 to 1e-8 rad about a random axis.
  Eigen::Matrix3d tilt() {
    if (rng.integer(3) == 0) return I3;
    return Eigen::AngleAxisd(std::pow(10.0, -rng.uniform(8.0, 14.0)), rng.direction()).toRotationMatrix();
  }
  // A rotation taking A's axes to A's axes (signs and order random, proper).
  Eigen::Matrix3d axis_permutation() {
    static constexpr int kOrders[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    const int* order = kOrders[rng.integer(6)];
    Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k) P(order[k], k) = rng.integer(2) == 0 ? 1.0 : -1.0;
    if (P.determinant() < 0.0) P.col(2) = -P.col(2);
    return P;
  }
  double sign() { return rng.integer(2) == 0 ? 1.0 : -1.0; }
  Eigen::Vector3d W(const Eigen::Vector3d& local) const { return R * local + c; }
  Eigen::Vector3d sizes() { return Eigen::Vector3d(rng.size(), rng.size(), rng.size()); }
  Box box_a(const Eigen::Vector3d& h) const { return Box(pose(R, c), h); }
};

// Centre offset along one axis putting a B of half width hb (along that axis)
// against A's half width ha: kind 0 touches the outside face with `gap`,
// kind 1 makes B's face flush with A's face from inside (or outside when B is
// the wider), off by `gap`, kind 2 anywhere in the overlap.
double offset_for(int kind, double ha, double hb, double gap, double sign, Rng& rng) {
  switch (kind) {
    case 0:
      return sign * (ha + hb + gap);
    case 1:
      return sign * (std::abs(ha - hb) + gap);
    default:
      return rng.uniform(-1.0, 1.0) * std::max(std::abs(ha - hb), 0.0);
  }
}

GeneratedPair near_touching_pair(PairType type, int family, NearTouching& n) {
  Rng& rng = n.rng;
  const Eigen::Vector3d ha = n.sizes();
  switch (type) {
    case PairType::kSphereSphere:
    case PairType::kSphereCapsule:
    case PairType::kSphereBox:
    case PairType::kCapsuleCapsule:
    case PairType::kCapsuleBox:
    case PairType::kBoxBox:
      break;
    case PairType::kSphereHalfspace: {
      const double r = rng.size();
      const Eigen::Vector3d normal = n.R.col(2);
      return finish(Sphere(n.c, r), Halfspace(normal, normal.dot(n.c) - r - n.gap()), "near-touching-plane");
    }
    case PairType::kCapsuleHalfspace: {
      // Core parallel to the plane (to a tilt), at a yaw, a gap from it.
      const double r = rng.size();
      const Eigen::Vector3d half = 0.5 * rng.size() * (n.tilt() * n.R.col(0));
      const Eigen::Vector3d normal = n.R.col(2);
      return finish(Capsule(n.c - half, n.c + half, r), Halfspace(normal, normal.dot(n.c) - r - n.gap()),
                    "near-parallel-to-plane");
    }
    case PairType::kBoxHalfspace: {
      // A face (family 0) or an edge (family 1) parallel to the plane, to a tilt.
      Eigen::Matrix3d R = n.R;
      if (family == 1) R = R * Eigen::AngleAxisd(rng.uniform(0.2, 1.3), Eigen::Vector3d::UnitX()).toRotationMatrix();
      const Eigen::Vector3d normal = n.tilt() * n.R.col(2);
      const Box box(pose(R, n.c), ha);
      const double support = (R.transpose() * normal).cwiseAbs().dot(ha);
      return finish(box, Halfspace(normal, normal.dot(n.c) - support - n.gap()),
                    family == 1 ? "near-edge-parallel-to-plane" : "near-face-parallel-to-plane");
    }
  }
  // Bounded pairs: B's core placed in A's frame axis by axis.
  // Families: 0 face contact with one side flush, 1 edge-edge (two axes in
  // contact), 2 plain face contact, 3 vertex region (three axes).
  const Eigen::Matrix3d R_AB = n.axis_permutation() * n.tilt();
  const Eigen::Matrix3d R_B = n.R * R_AB;
  int kinds3[3] = {2, 2, 2};
  const int first = rng.integer(3);
  kinds3[first] = 0;
  const int second = (first + 1 + rng.integer(2)) % 3;
  if (family == 0) kinds3[second] = 1;
  if (family == 1) kinds3[second] = 0;
  if (family == 3) kinds3[0] = kinds3[1] = kinds3[2] = 0;
  const char* names[4] = {"near-face-flush", "near-edge-edge", "near-face", "near-vertex"};
  auto place = [&](const Eigen::Vector3d& hb_local) {
    Eigen::Vector3d t;
    for (int k = 0; k < 3; ++k) t[k] = offset_for(kinds3[k], ha[k], hb_local[k], n.gap(), n.sign(), rng);
    return n.W(t);
  };
  const int ka = kinds(type)[0];
  const int kb = kinds(type)[1];
  // A: a sphere or capsule is treated as its core's box dilated by the radius.
  if (kb == 2) {
    const Eigen::Vector3d hb = n.sizes();
    const Eigen::Vector3d hb_in_a = (R_AB.cwiseAbs() * hb);
    if (ka == 2) {
      const Eigen::Vector3d c_b = place(hb_in_a);
      return finish(n.box_a(ha), Box(pose(R_B, c_b), hb), names[family]);
    }
    // A sphere or capsule against box B: B is the box placed against the
    // shape's bounding box (radius r around a core along A's x axis).
    const double r = rng.size();
    const double half_core = ka == 1 ? 0.5 * rng.size() : 0.0;
    const Eigen::Vector3d hs(half_core + r, r, r);
    // Only the face axes are exact contacts for a round shape; keep one.
    for (int k = 0; k < 3; ++k) kinds3[k] = k == first ? 0 : (kinds3[k] == 1 ? 1 : 2);
    Eigen::Vector3d t;
    for (int k = 0; k < 3; ++k) t[k] = offset_for(kinds3[k], hs[k], hb_in_a[k], n.gap(), n.sign(), rng);
    // Round shapes touch only on the face axis: pull the others inside B's face.
    for (int k = 0; k < 3; ++k) {
      if (k != first) t[k] = std::max(-hb_in_a[k], std::min(hb_in_a[k], t[k]));
    }
    const Eigen::Vector3d c_b = n.W(t);
    const Eigen::Vector3d axis = n.R.col(0) * half_core;
    const Box b(pose(R_B, c_b), hb);
    if (ka == 0) return finish(Sphere(n.c, r), b, names[family]);
    return finish(Capsule(n.c - axis, n.c + axis, r), b, names[family]);
  }
  // Round against round: B's core along A's (permuted, tilted) x axis.
  const double ra = rng.size();
  const double rb = rng.size();
  const double half_a = ka == 1 ? 0.5 * rng.size() : 0.0;
  const double half_b = 0.5 * rng.size();
  const Eigen::Vector3d axis_b = (kb == 1 ? half_b : 0.0) * (n.R * (n.tilt() * Eigen::Vector3d::UnitX()));
  // Offset perpendicular to the core by ra + rb + gap, along it by a flush or
  // overlapping amount.
  Eigen::Vector3d t(offset_for(family == 0 ? 1 : 2, half_a, half_b, n.gap(), n.sign(), rng), 0.0, 0.0);
  t[1 + rng.integer(2)] = n.sign() * (ra + rb + n.gap());
  const Eigen::Vector3d c_b = n.W(t);
  const Shape a = ka == 0 ? Shape(Sphere(n.c, ra))
                          : Shape(Capsule(n.W(Eigen::Vector3d(-half_a, 0, 0)), n.W(Eigen::Vector3d(half_a, 0, 0)), ra));
  const Shape b = kb == 0 ? Shape(Sphere(c_b, rb)) : Shape(Capsule(c_b - axis_b, c_b + axis_b, rb));
  return finish(a, b, family == 0 ? "near-parallel-flush" : "near-parallel");
}

}  // namespace

int near_touching_family_count(PairType type) noexcept {
  switch (type) {
    case PairType::kSphereHalfspace:
    case PairType::kCapsuleHalfspace:
      return 1;
    case PairType::kBoxHalfspace:
      return 2;
    case PairType::kSphereSphere:
    case PairType::kSphereCapsule:
    case PairType::kCapsuleCapsule:
      return 2;
    default:
      return 4;
  }
}

const char* pair_type_name(PairType type) noexcept {
  switch (type) {
    case PairType::kSphereSphere:
      return "sphere-sphere";
    case PairType::kSphereCapsule:
      return "sphere-capsule";
    case PairType::kSphereBox:
      return "sphere-box";
    case PairType::kSphereHalfspace:
      return "sphere-halfspace";
    case PairType::kCapsuleCapsule:
      return "capsule-capsule";
    case PairType::kCapsuleBox:
      return "capsule-box";
    case PairType::kCapsuleHalfspace:
      return "capsule-halfspace";
    case PairType::kBoxBox:
      return "box-box";
    case PairType::kBoxHalfspace:
      return "box-halfspace";
  }
  return "unknown";
}

PairType parse_pair_type(const std::string& name) {
  for (PairType type : kAllPairTypes) {
    if (name == pair_type_name(type)) return type;
  }
  throw std::invalid_argument("unknown pair type '" + name + "' (expected e.g. capsule-box)");
}

int degenerate_family_count(PairType type) noexcept {
  switch (type) {
    case PairType::kSphereSphere:
      return 3;
    case PairType::kSphereCapsule:
      return 4;
    case PairType::kSphereBox:
      return 6;
    case PairType::kSphereHalfspace:
      return 2;
    case PairType::kCapsuleCapsule:
      return 8;
    case PairType::kCapsuleBox:
      return 8;
    case PairType::kCapsuleHalfspace:
      return 3;
    case PairType::kBoxBox:
      return 8;
    case PairType::kBoxHalfspace:
      return 3;
  }
  return 0;
}

GeneratedPair generate_pair(PairType type, std::uint64_t seed, std::uint64_t index) {
  Rng rng(splitmix64(splitmix64(seed) ^ (static_cast<std::uint64_t>(type) << 56) ^ splitmix64(index)));
  if (!is_degenerate_index(index)) return random_pair(type, rng);
  if (is_near_touching_index(index)) {
    const int family = static_cast<int>((index / 20) % static_cast<std::uint64_t>(near_touching_family_count(type)));
    NearTouching n{rng, rng.rotation(), rng.point(rng.size())};
    return near_touching_pair(type, family, n);
  }
  const int family = static_cast<int>((index / 20) % static_cast<std::uint64_t>(degenerate_family_count(type)));
  const double s = rng.size();
  const Eigen::Matrix3d R = rng.rotation();
  const Eigen::Vector3d t = rng.point(rng.size());
  Degenerate d{rng, s, R, t};
  return degenerate_pair(type, family, d);
}

}  // namespace clearance::validation
