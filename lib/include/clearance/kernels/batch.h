#pragma once
// Batched signed distances: one shape against many primitives of one type,
// or many pairs at once, vectorised with Google Highway's headers. The loops
// are compiled for every x86 instruction set from SSSE3 to AVX-512 (and a
// portable fallback) and the widest this CPU runs is picked (cpuid) at the
// first call, so the library's ABI stays at the default target: no -mavx2
// reaches users or FCL, and no Highway library is needed at run time.
//
// The primitives live in columns (structure of arrays) padded to
// kBatchPadding, so the vector loops read whole vectors. Lengths in metres, world frame W.
//
// Distances are the scalar kernels' formulas evaluated lane by lane (the same
// branches as masks), so they agree with signed_distance() to rounding: a
// few ε of the query's scale (tests hold them to 1e-12 of it). The closest
// queries return the scalar kernel's full answer (witnesses, normal) for
// the winner. Every function is noexcept, allocation-free and safe to call
// concurrently on shared columns.
//
// Capsule–box is the exception: the scalar kernel's sorted kinks branch too
// much for lanes, so the batch minimises the same convex function another
// way (see batch_distances(Capsule, BoxColumns)); the penetration depth is
// the scalar kernel's separating-axis formula, as masks.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "clearance/geometry/aabb.h"
#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance {

/// Column storage is padded to a multiple of this many entries (the widest
/// vector, AVX-512, holds 8 doubles).
inline constexpr std::size_t kBatchPadding = 8;

/// N columns of doubles, one entry per primitive, each padded to a multiple
/// of kBatchPadding plus one more block, so a vector read from any index
/// below size() stays inside. Padding and stale entries past size() are
/// finite and never reach an answer (the loops mask or drop those lanes).
template <int N>
class ColumnStore {
 public:
  /// Room for n entries: appending allocates nothing until size() exceeds n.
  void reserve(std::size_t n) {
    for (auto& column : columns_) column.reserve((n / kBatchPadding + 2) * kBatchPadding);
  }
  /// Drops every entry; keeps the storage.
  void clear() noexcept { size_ = 0; }
  std::size_t size() const noexcept { return size_; }
  /// Column k of N (see each container for their order).
  const double* column(int k) const noexcept { return columns_[k].data(); }
  void swap(ColumnStore& other) noexcept {
    for (int k = 0; k < N; ++k) columns_[k].swap(other.columns_[k]);
    std::swap(size_, other.size_);
  }

 protected:
  /// A new entry at the end (its values unset); returns its index. Every
  /// entry keeps at least kBatchPadding - 1 slots after it.
  std::size_t append() {
    if (size_ + kBatchPadding > columns_[0].size()) {
      for (auto& column : columns_) column.resize((size_ / kBatchPadding + 2) * kBatchPadding, 0.0);
    }
    return size_++;
  }
  double& at(int k, std::size_t i) noexcept { return columns_[k][i]; }
  double at(int k, std::size_t i) const noexcept { return columns_[k][i]; }

 private:
  std::vector<double> columns_[N];
  std::size_t size_ = 0;
};

/// Spheres as columns: centres x, y, z and radius.
class SphereColumns : public ColumnStore<4> {
 public:
  /// Appends s (assumed valid, see Sphere's constructor).
  void push_back(const Sphere& s) { set(append(), s); }
  /// Overwrites sphere i < size().
  void set(std::size_t i, const Sphere& s) noexcept;
  Sphere operator[](std::size_t i) const noexcept;

  const double* x() const noexcept { return column(0); }
  const double* y() const noexcept { return column(1); }
  const double* z() const noexcept { return column(2); }
  const double* radius() const noexcept { return column(3); }
};

/// Capsules as columns: core endpoints P and Q and radius; column k of 7:
/// P x, y, z, Q x, y, z, radius.
class CapsuleColumns : public ColumnStore<7> {
 public:
  void push_back(const Capsule& c) { set(append(), c); }
  void set(std::size_t i, const Capsule& c) noexcept;
  Capsule operator[](std::size_t i) const noexcept;
};

/// Oriented boxes as columns; column k of 15: R_WB row-major (R_WB(r, c)
/// in column 3 r + c), p_WB x, y, z (9 to 11), half extents x, y, z (12
/// to 14).
class BoxColumns : public ColumnStore<15> {
 public:
  /// Appends box (assumed valid, see Box's constructor).
  void push_back(const Box& box) { set(append(), box); }
  /// Overwrites box i < size().
  void set(std::size_t i, const Box& box) noexcept;
  /// Box i as stored (bit for bit what set() was given).
  Box operator[](std::size_t i) const noexcept;
};

/// Axis-aligned boxes as columns (m); column k of 6: lower x, y, z, upper
/// x, y, z.
class AabbColumns : public ColumnStore<6> {
 public:
  void push_back(const Aabb& box) { set(append(), box); }
  /// Overwrites box i < size() (inline: the monitor writes every element's
  /// box on each update).
  void set(std::size_t i, const Aabb& box) noexcept {
    for (int k = 0; k < 3; ++k) {
      at(k, i) = box.lower[k];
      at(3 + k, i) = box.upper[k];
    }
  }
};

/// out[i - begin] = gap_squared(box, b[i]) (geometry/aabb.h) for i in
/// [begin, end) (end <= b.size()).
void batch_gap_squared(const Aabb& box, const AabbColumns& b, std::size_t begin, std::size_t end, double* out) noexcept;

/// batch_gap_squared into gaps (which must hold end - begin rounded up to
/// kBatchPadding: whole vectors are stored), and the offsets i - begin of
/// the boxes whose squared gap is below `limit2` listed in order into
/// candidates (at most end - begin entries; end - begin <= 65536); returns
/// how many. For pruning against a bound b > 0 pass b * b (the caller re-checks
/// its exact rule on each candidate), +inf to list every box.
std::size_t batch_gaps_below(const Aabb& box, const AabbColumns& b, std::size_t begin, std::size_t end, double limit2,
                             double* gaps, std::uint16_t* candidates) noexcept;

/// Boxes per side of a block pair (batch_block_gaps_below).
inline constexpr std::size_t kPairBlock = 8;

/// The pairs of two blocks of boxes whose squared gap is below `limit2`:
/// bit kPairBlock r + c of `pairs` (r, c < kPairBlock) pairs b[row_first + r]
/// with b[col_first + c], and only boxes below b.size() may be named. Lists
/// the codes kPairBlock r + c of those below the limit, in increasing order,
/// into codes and their gap_squared into gaps (at most 64 each; the same
/// values as batch_gap_squared); returns how many.
std::size_t batch_block_gaps_below(const AabbColumns& b, std::size_t row_first, std::size_t col_first,
                                   std::uint64_t pairs, double limit2, double* gaps, std::uint8_t* codes) noexcept;

/// sine[i] = sin(x[i]), cosine[i] = cos(x[i]) for i < n (radians), within
/// 3 ULP of the exact values: glibc's std::sin and std::cos beyond
/// |x| = 39000, and exactly x and 1 below |x| = 1e-8 (so sin 0 = 0 and
/// cos 0 = 1). Finite x only.
void batch_sin_cos(const double* x, std::size_t n, double* sine, double* cosine) noexcept;

/// The closest primitive of a batch: its index and the scalar kernel's
/// answer for it (A the single shape, B the batch's primitive). An empty
/// range gives index = size_t(-1) and distance +inf (other fields NaN).
struct BatchClosest {
  std::size_t index = static_cast<std::size_t>(-1);
  SignedDistanceResult result;
};

/// out[i - begin] = signed_distance(a, b[i]).distance for i in [begin, end)
/// (end <= b.size()); out holds end - begin doubles.
void batch_distances(const Sphere& a, const SphereColumns& b, std::size_t begin, std::size_t end, double* out) noexcept;
void batch_distances(const Capsule& a, const SphereColumns& b, std::size_t begin, std::size_t end,
                     double* out) noexcept;
void batch_distances(const Box& a, const SphereColumns& b, std::size_t begin, std::size_t end, double* out) noexcept;
void batch_distances(const Capsule& a, const CapsuleColumns& b, std::size_t begin, std::size_t end,
                     double* out) noexcept;
/// Capsule against oriented boxes. In box i's frame the core is
/// x(t) = p + t d and f(t) = Σ_k max(|x_k(t)| − h_k, 0)² its squared
/// distance to the box: convex, C¹, with f'/2 = Σ_k d_k (x_k − clamp_k)
/// non-decreasing and linear between the kinks where some x_k = ±h_k.
/// Without sorting: on the whole line each coordinate's share of f' is < 0
/// before its entering kink, 0 to its leaving kink, > 0 after, so the
/// line's minimiser lies between the first leaving and the last entering
/// kink, with only the third coordinate's kinks (the medians of the
/// entering and of the leaving kinks) in between; f' at those two picks the
/// piece, on which f'/2 is linear with slope |d_c|²: its root is t_m −
/// f'(t_m) / (2 |d_c|²), t_m the piece's middle (where the free coordinates'
/// terms are exactly 0). The root, clamped to the piece and to [0, 1], is the
/// segment's minimiser t*; distance =
/// sqrt(f(t*)) − r. Error: f' is rounded by a few ε · scale · |d_c| (d_c: d
/// in the clamped coordinates, which also give the piece's slope |d_c|²),
/// and a kink misplaced by rounding moves only its own coordinate, by
/// ε · scale, so the core distance is off by a few ε · scale (scale =
/// max(|p|, |q|, h, |p_WB|), capsule_box.h's); measured at most 1e-15 ·
/// scale against the exact reference (batch_test). A core within 1e-12 · S
/// of the box (S = max(|P|, |Q|) + |p_WB|₁ + Σ h >= scale) takes capsule_box.cpp's
/// separating-axis step instead (depth r + least overlap over the 3 face and
/// 3 edge axes, the cross axes under the same tolerances; run on those lanes
/// gathered, after the vector loop), so penetrating, touching and degenerate
/// pairs (zero extents, zero-length cores) get the scalar kernel's answer to
/// rounding. The portable target ("SCALAR"/"EMU128") instead loops over
/// signed_distance(Capsule, Box) itself: the scalar kernel's answers exactly.
void batch_distances(const Capsule& a, const BoxColumns& b, std::size_t begin, std::size_t end, double* out) noexcept;

/// Many pairs at once: out[i] = signed_distance(a[i], b[i]).distance for
/// i < n (n <= a.size(), b.size()).
void batch_pair_distances(const CapsuleColumns& a, const CapsuleColumns& b, std::size_t n, double* out) noexcept;
void batch_pair_distances(const CapsuleColumns& a, const SphereColumns& b, std::size_t n, double* out) noexcept;

/// The b[i], i in [begin, end), closest to a (the lowest index among equal
/// distances), with the scalar kernel's answer.
BatchClosest batch_closest(const Sphere& a, const SphereColumns& b, std::size_t begin, std::size_t end) noexcept;
BatchClosest batch_closest(const Capsule& a, const SphereColumns& b, std::size_t begin, std::size_t end) noexcept;
BatchClosest batch_closest(const Box& a, const SphereColumns& b, std::size_t begin, std::size_t end) noexcept;
BatchClosest batch_closest(const Capsule& a, const CapsuleColumns& b, std::size_t begin, std::size_t end) noexcept;
BatchClosest batch_closest(const Capsule& a, const BoxColumns& b, std::size_t begin, std::size_t end) noexcept;

/// The instruction set the batch functions dispatch to ("AVX3", "AVX2",
/// "SSE4", "SSSE3" or the portable "SCALAR"/"EMU128", Highway's names): the
/// widest this CPU and OS run, unless the environment variable
/// CLEARANCE_BATCH_TARGET names another this CPU runs (read at the first
/// batch call) or force_batch_target chose one.
const char* batch_target_name() noexcept;

/// Every instruction set compiled into the batch functions that this CPU
/// runs, widest first.
std::vector<const char*> batch_targets();

/// Makes the batch functions use target `name` (one of batch_targets()), or
/// the widest again for nullptr; false (nothing changed) for a name not in
/// batch_targets(). For tests and timing: every target gives the same
/// answers to rounding. Safe to call while other threads run batch
/// functions (they see the old or the new target).
bool force_batch_target(const char* name) noexcept;

}  // namespace clearance
