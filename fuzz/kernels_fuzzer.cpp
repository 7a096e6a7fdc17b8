// The signed-distance kernels against their contract and the exact reference.
//
// Input: up to kMaxPairs records, each one byte choosing the pair (the nine
// supported unordered pairs, in either order) and then each shape's fields,
// decoded by ByteReader::bounded into the documented valid range
// (geometry/shapes.h: sizes [0, 1e4] m, |coordinates| <= 1e5 m). Box
// rotations are exact signed axis permutations, unit quaternions, or a
// permutation tilted by a tiny angle (the aligned and nearly aligned contacts
// that hid witness errors before); half-space normals are signed axes or any
// direction. A record whose shape a constructor refuses is skipped; values
// below kMinMagnitude are rounded to zero by the constructors (shapes.h),
// and the contract below holds for every shape they accept.
//
// Checked for every pair, with scale = both shapes' sizes plus the 1-norms of
// their positions (>= the box-box header's Σa + Σb + |t|₁), each violation an
// abort():
// - distance, witnesses and normal finite; |n_AB_W| = 1 to 1e-12;
// - p_WB − p_WA = distance · n_AB_W to 1e-12 · scale;
// - each witness on its shape's surface, judged by the exact reference's
//   point distance, to kWitnessRelative · scale;
// - the distance within 1e-12 · scale of validation's exact long-double
//   reference (reference_signed_distance, what `clearance validate` uses:
//   a few µs for a box pair, cheap next to libFuzzer's own cost);
// - swapping the arguments: for two shape types the reverse is computed by
//   swapping (signed_distance.h), so distance, witnesses and normal must
//   match exactly; for one type twice (a second, independent computation)
//   the distance must agree to 1e-12 · scale and, when separated by more than
//   1e-6 · scale (where the normal is unique), the normal must be negated, to
//   the witnesses' bound plus what rounding leaves undetermined along nearly
//   parallel features (see the check);
// - overlaps(a, b, margin) is distance < margin, away from the boundary;
// - the batched kernels (batch.h) that cover the pair give the scalar
//   distance to 1e-12 · scale on every instruction set this CPU runs.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "clearance/geometry/shapes.h"
#include "clearance/kernels/batch.h"
#include "clearance/kernels/signed_distance.h"
#include "clearance/validation/reference.h"
#include "fuzz_support.h"

namespace {

using clearance::fuzz::ByteReader;
using clearance::fuzz::finding;

constexpr int kMaxPairs = 8;
// The kernels' stated bound (each kernel header: 1e-12 · scale).
constexpr double kRelativeTolerance = 1e-12;
// Witnesses: box_box.h measures up to 2.4e-12 · scale in near-touching
// aligned contacts; a factor of four above that.
constexpr double kWitnessRelative = 1e-11;
// A scene of zeros only gets this scale (shapes.h: every non-zero value is
// at least kMinMagnitude).
constexpr double kMinScale = clearance::kMinMagnitude;

Eigen::Matrix3d signed_permutation(std::uint8_t code) {
  static const int kPerms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  const int* perm = kPerms[code % 6];
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  for (int c = 0; c < 3; ++c) R(perm[c], c) = ((code >> (3 + c)) & 1) != 0 ? -1.0 : 1.0;
  if (R.determinant() < 0.0) R.col(2) = -R.col(2);
  return R;
}

Eigen::Matrix3d rotation(ByteReader& in) {
  const std::uint8_t mode = in.u8();
  const Eigen::Matrix3d P = signed_permutation(in.u8());
  if (mode % 3 == 0) return P;
  if (mode % 3 == 1) {
    Eigen::Quaterniond q(in.bounded(1.0, false), in.bounded(1.0, false), in.bounded(1.0, false),
                         in.bounded(1.0, false));
    if (!(q.norm() > 1e-3)) return P;
    return q.normalized().toRotationMatrix();
  }
  // A tilt of 2^-k rad, k in 10..60, about an arbitrary axis.
  Eigen::Vector3d axis(in.bounded(1.0, false), in.bounded(1.0, false), in.bounded(1.0, false));
  if (!(axis.norm() > 1e-3)) axis = Eigen::Vector3d::UnitZ();
  const double angle = std::ldexp(1.0, -(10 + in.u8() % 51));
  return P * Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Eigen::Vector3d point(ByteReader& in) {
  const double x = in.bounded(clearance::kMaxCoordinate, false);
  const double y = in.bounded(clearance::kMaxCoordinate, false);
  const double z = in.bounded(clearance::kMaxCoordinate, false);
  return {x, y, z};
}

double size(ByteReader& in) { return in.bounded(clearance::kMaxShapeSize, true); }

clearance::Shape decode(int kind, ByteReader& in) {
  switch (kind) {
    case 0: {
      const Eigen::Vector3d c = point(in);
      return clearance::Sphere(c, size(in));
    }
    case 1: {
      const Eigen::Vector3d p = point(in);
      const Eigen::Vector3d q = point(in);
      return clearance::Capsule(p, q, size(in));
    }
    case 2: {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = rotation(in);
      X.translation() = point(in);
      const double hx = size(in);
      const double hy = size(in);
      const double hz = size(in);
      return clearance::Box(X, Eigen::Vector3d(hx, hy, hz));
    }
    default: {
      const std::uint8_t mode = in.u8();
      Eigen::Vector3d n;
      if (mode % 2 == 0) {
        n = Eigen::Vector3d::Zero();
        n[(mode >> 1) % 3] = (mode & 0x80) != 0 ? -1.0 : 1.0;
      } else {
        n = Eigen::Vector3d(in.bounded(1.0, false), in.bounded(1.0, false), in.bounded(1.0, false));
        if (n.isZero()) n = Eigen::Vector3d::UnitZ();
      }
      return clearance::Halfspace(n, in.bounded(clearance::kMaxCoordinate, false));
    }
  }
}

// Sizes (m) and the 1-norm of positions (m) of a shape.
double scale_of(const clearance::Shape& shape) {
  return std::visit(
      [](const auto& s) -> double {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, clearance::Sphere>) {
          return s.radius + s.p_WC.cwiseAbs().sum();
        } else if constexpr (std::is_same_v<T, clearance::Capsule>) {
          return s.radius + s.p_WP.cwiseAbs().sum() + s.p_WQ.cwiseAbs().sum();
        } else if constexpr (std::is_same_v<T, clearance::Box>) {
          return s.half_extents.sum() + s.X_WB.translation().cwiseAbs().sum();
        } else {
          return std::abs(s.offset);
        }
      },
      shape);
}

std::string describe(const clearance::Shape& shape) {
  std::ostringstream out;
  out.precision(17);
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, clearance::Sphere>) {
          out << "Sphere(c=" << s.p_WC.transpose() << ", r=" << s.radius << ")";
        } else if constexpr (std::is_same_v<T, clearance::Capsule>) {
          out << "Capsule(P=" << s.p_WP.transpose() << ", Q=" << s.p_WQ.transpose() << ", r=" << s.radius << ")";
        } else if constexpr (std::is_same_v<T, clearance::Box>) {
          out << "Box(R=" << s.X_WB.linear().reshaped().transpose() << ", t=" << s.X_WB.translation().transpose()
              << ", h=" << s.half_extents.transpose() << ")";
        } else {
          out << "Halfspace(n=" << s.n_W.transpose() << ", offset=" << s.offset << ")";
        }
      },
      shape);
  return out.str();
}

// The batched kernels (batch.h) against the scalar distance d, on every
// instruction set this CPU runs: `single` against kBatchCopies copies of
// `other` (so full vectors and a tail), each lane within tol of d, and
// batch_closest picking the first copy with that distance.
constexpr std::size_t kBatchCopies = 11;

template <class Columns, class Single, class Other, class Fail>
void check_batch(const Single& single, const Other& other, double d, double tol, const Fail& fail) {
  Columns columns;
  for (std::size_t i = 0; i < kBatchCopies; ++i) columns.push_back(other);
  static const std::vector<const char*> targets = clearance::batch_targets();
  std::array<double, kBatchCopies> out;
  for (const char* target : targets) {
    clearance::force_batch_target(target);
    clearance::batch_distances(single, columns, 0, kBatchCopies, out.data());
    for (std::size_t i = 0; i < kBatchCopies; ++i) {
      if (!(std::abs(out[i] - d) <= tol)) {
        fail(std::string("batch_distances (") + target + ") lane " + std::to_string(i) + " gives " +
             std::to_string(out[i]));
      }
    }
    const clearance::BatchClosest closest = clearance::batch_closest(single, columns, 0, kBatchCopies);
    if (closest.index >= kBatchCopies || !(std::abs(closest.result.distance - d) <= tol)) {
      fail(std::string("batch_closest (") + target + ") gives index " + std::to_string(closest.index) +
           ", distance " + std::to_string(closest.result.distance));
    }
  }
  clearance::force_batch_target(nullptr);
}

// The distance is symmetric: the batch's single shape may be either.
template <class Single, class Other, class Columns, class Fail>
void check_batch_either(const clearance::Shape& a, const clearance::Shape& b, double d, double tol, const Fail& fail) {
  if (std::holds_alternative<Single>(a) && std::holds_alternative<Other>(b)) {
    check_batch<Columns>(std::get<Single>(a), std::get<Other>(b), d, tol, fail);
  } else if (std::holds_alternative<Single>(b) && std::holds_alternative<Other>(a)) {
    check_batch<Columns>(std::get<Single>(b), std::get<Other>(a), d, tol, fail);
  }
}

template <class Fail>
void check_batches(const clearance::Shape& a, const clearance::Shape& b, double d, double tol, const Fail& fail) {
  using namespace clearance;
  check_batch_either<Sphere, Sphere, SphereColumns>(a, b, d, tol, fail);
  check_batch_either<Capsule, Sphere, SphereColumns>(a, b, d, tol, fail);
  check_batch_either<Box, Sphere, SphereColumns>(a, b, d, tol, fail);
  check_batch_either<Capsule, Capsule, CapsuleColumns>(a, b, d, tol, fail);
  check_batch_either<Capsule, Box, BoxColumns>(a, b, d, tol, fail);
}

void check(const clearance::Shape& a, const clearance::Shape& b) {
  const double scale = std::max(scale_of(a) + scale_of(b), kMinScale);
  const double tol = kRelativeTolerance * scale;
  const double witness_tol = kWitnessRelative * scale;
  const clearance::SignedDistanceResult r = clearance::signed_distance(a, b);
  std::ostringstream where;
  where.precision(17);
  where << describe(a) << " vs " << describe(b) << ": scale " << scale << ", distance " << r.distance << ", p_WA "
        << r.p_WA.transpose() << ", p_WB " << r.p_WB.transpose() << ", n_AB_W " << r.n_AB_W.transpose() << ": ";
  const auto fail = [&](const std::string& what) { finding(where.str() + what); };

  if (!std::isfinite(r.distance) || !r.p_WA.allFinite() || !r.p_WB.allFinite() || !r.n_AB_W.allFinite()) {
    fail("non-finite result");
  }
  if (!(std::abs(r.n_AB_W.norm() - 1.0) <= 1e-12)) {
    fail("normal not unit");
  }
  const double invariant = (r.p_WB - r.p_WA - r.distance * r.n_AB_W).norm();
  if (!(invariant <= tol)) {
    fail("p_WB - p_WA - distance * n_AB_W is " + std::to_string(invariant) + " m");
  }

  long double witness_a = 0.0L;
  long double witness_b = 0.0L;
  long double reference = 0.0L;
  try {
    witness_a = clearance::validation::reference_point_signed_distance(a, r.p_WA.cast<long double>());
    witness_b = clearance::validation::reference_point_signed_distance(b, r.p_WB.cast<long double>());
    reference = clearance::validation::reference_signed_distance(a, b).distance;
  } catch (const std::invalid_argument& e) {
    fail(std::string("a shape its constructor accepted fails validate(): ") + e.what());
  }
  if (!(std::abs(witness_a) <= witness_tol)) {
    fail("p_WA is " + std::to_string(static_cast<double>(witness_a)) + " m off A");
  }
  if (!(std::abs(witness_b) <= witness_tol)) {
    fail("p_WB is " + std::to_string(static_cast<double>(witness_b)) + " m off B");
  }
  const double error = std::abs(r.distance - static_cast<double>(reference));
  if (!(error <= tol)) {
    std::ostringstream text;
    text.precision(17);
    text << "off the exact reference (" << static_cast<double>(reference) << ") by " << error << " m";
    fail(text.str());
  }

  const clearance::SignedDistanceResult s = clearance::signed_distance(b, a);
  if (a.index() != b.index()) {
    if (!(s.distance == r.distance && s.p_WA == r.p_WB && s.p_WB == r.p_WA && s.n_AB_W == -r.n_AB_W)) {
      fail("the swapped call is not the swapped result");
    }
  } else {
    if (!(std::abs(s.distance - r.distance) <= tol)) {
      fail("the swapped call's distance is " + std::to_string(s.distance));
    }
    // The swapped call's answer is held to the same contract as the first
    // (unit normal, the invariant, witnesses on their surfaces); then its
    // normal may differ from -n by as much as two valid closest pairs can:
    // a pair with ends within witness_tol of the surfaces and length within
    // tol of the distance d leans from the true normal by at most
    // sqrt(2 (tol + 2 witness_tol) / d) (its projection on the normal is at
    // least d - 2 witness_tol). Near-parallel features spread normals so:
    // boxes tilted by 6e-7 rad gave normals 6e-7 apart with both calls'
    // answers valid (kernels_fuzzer); a cube tilted by 1.9e-9 rad against a
    // square's edge, 1.9e-9.
    if (!(std::abs(s.n_AB_W.norm() - 1.0) <= 1e-12)) fail("the swapped call's normal is not unit");
    if (!((s.p_WB - s.p_WA - s.distance * s.n_AB_W).norm() <= tol)) fail("the swapped call breaks the invariant");
    using clearance::validation::reference_point_signed_distance;
    const long double swapped_a = reference_point_signed_distance(b, s.p_WA.cast<long double>());
    const long double swapped_b = reference_point_signed_distance(a, s.p_WB.cast<long double>());
    if (!(std::abs(swapped_a) <= witness_tol) || !(std::abs(swapped_b) <= witness_tol)) {
      fail("the swapped call's witnesses are " + std::to_string(static_cast<double>(swapped_a)) + " and " +
           std::to_string(static_cast<double>(swapped_b)) + " m off their surfaces");
    }
    const double conditioning = 2.0 * std::sqrt(2.0 * (tol + 2.0 * witness_tol) / r.distance);
    if (r.distance > 1e-6 * scale &&
        !((s.n_AB_W + r.n_AB_W).norm() <= 4.0 * witness_tol / r.distance + conditioning + 1e-12)) {
      fail("the swapped call's normal is not negated");
    }
  }

  for (const double margin : {0.0, 0.01 * scale}) {
    if (std::abs(r.distance - margin) <= tol) continue;
    if (clearance::overlaps(a, b, margin) != (r.distance < margin)) fail("overlaps() disagrees with the distance");
  }
  check_batches(a, b, r.distance, tol, fail);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The nine supported unordered pairs (sphere 0, capsule 1, box 2, half-space 3).
  static const int kPairs[9][2] = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 1}, {1, 2}, {1, 3}, {2, 2}, {2, 3}};
  ByteReader in(data, size);
  for (int i = 0; i < kMaxPairs && !in.empty(); ++i) {
    const std::uint8_t code = in.u8();
    const int* pair = kPairs[code % 9];
    const bool reversed = ((code / 9) & 1) != 0;
    clearance::Shape a;
    clearance::Shape b;
    try {
      a = decode(pair[reversed ? 1 : 0], in);
      b = decode(pair[reversed ? 0 : 1], in);
    } catch (const std::invalid_argument&) {
      continue;  // outside the valid range after all (a degenerate rotation, say)
    }
    check(a, b);
  }
  return 0;
}
