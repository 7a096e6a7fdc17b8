#pragma once
// Seeded, reproducible shape-pair generators for validation and benchmarks.
//
// Pair `index` of type T under seed S is a pure function of (S, T, index), so
// any case in a report can be replayed alone. Sizes are log-uniform from
// 1 mm to 10 m; poses are uniform rotations and offsets scaled to the shapes
// so that about half the random pairs overlap. Every tenth index is a
// degenerate configuration instead: every twentieth a classic degenerate
// family, the others near-touching (see is_near_touching_index()).

#include <array>
#include <cstdint>
#include <string>

#include "clearance/geometry/shapes.h"

namespace clearance::validation {

enum class PairType {
  kSphereSphere,
  kSphereCapsule,
  kSphereBox,
  kSphereHalfspace,
  kCapsuleCapsule,
  kCapsuleBox,
  kCapsuleHalfspace,
  kBoxBox,
  kBoxHalfspace,
};

inline constexpr std::array<PairType, 9> kAllPairTypes = {
    PairType::kSphereSphere,     PairType::kSphereCapsule,  PairType::kSphereBox,
    PairType::kSphereHalfspace,  PairType::kCapsuleCapsule, PairType::kCapsuleBox,
    PairType::kCapsuleHalfspace, PairType::kBoxBox,         PairType::kBoxHalfspace,
};

/// "sphere-sphere", "capsule-box", ...
const char* pair_type_name(PairType type) noexcept;
/// Inverse of pair_type_name. @throws std::invalid_argument for an unknown name.
PairType parse_pair_type(const std::string& name);

struct GeneratedPair {
  Shape a;
  Shape b;
  /// Empty for a random pair, else the degenerate family's name.
  const char* family = "";
  /// Largest length in the scene (m): sizes and the distance between shapes.
  /// Errors are judged relative to it.
  double scale = 1.0;
};

/// Pair `index` of `type` for `seed`.
GeneratedPair generate_pair(PairType type, std::uint64_t seed, std::uint64_t index);

/// Number of degenerate families generated for `type`.
int degenerate_family_count(PairType type) noexcept;

/// Number of near-touching families generated for `type`.
int near_touching_family_count(PairType type) noexcept;

/// Whether `index` is a degenerate configuration (a classic degenerate
/// family or a near-touching one).
inline bool is_degenerate_index(std::uint64_t index) noexcept { return index % 10 == 9; }

/// Whether degenerate `index` is near-touching: gaps and penetrations of
/// ±1e-13 to ±1e-6 m, aligned rotations (exactly, or to a tilt of 1e-14 to
/// 1e-8 rad), edge–edge, vertex and face–face contacts with one side flush,
/// cores and faces parallel to half-space planes. Half the degenerate indices.
inline bool is_near_touching_index(std::uint64_t index) noexcept { return index % 20 == 19; }

}  // namespace clearance::validation
