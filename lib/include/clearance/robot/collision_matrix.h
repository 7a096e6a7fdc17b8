#pragma once
// Collision-matrix generation, as MoveIt's Setup Assistant does it: sample
// random configurations within the joint limits and find the link pairs that
// need no checking, each with its reason:
//   Adjacent  the links are adjacent (RobotModel::adjacent_pairs: one rigid
//             body, joined by a joint, or joined through links without
//             collision geometry);
//   Default   colliding at the home configuration
//             (RobotModel::home_configuration);
//   Always    colliding in at least always_fraction of the samples;
//   Never     never closer than never_margin in any sample (colliding in
//             none, with the default margin 0).
// A reason is taken in that order. "Colliding" is a signed distance below
// zero between any two collision elements of the two links. Pairs the model
// already disables beyond adjacency (an input SRDF) are left as they are.
//
// Sampling: revolute and prismatic joints uniform within their limits,
// continuous joints uniform in [-pi, pi); one 64-bit Mersenne Twister seeded
// with `seed`, so a seed gives the same matrix on every run.
//
// "Never" is a statistical verdict: a pair that collides only in a rare
// corner of the joint space may be disabled. More samples, or a positive
// never_margin (m), keep such pairs checked.

#include <cstdint>
#include <string>
#include <vector>

#include "clearance/robot/robot_model.h"

namespace clearance {

enum class DisableReason { kAdjacent, kDefault, kAlways, kNever };

/// "Adjacent", "Default", "Always", "Never" (the SRDF's reason attribute).
const char* disable_reason_name(DisableReason reason) noexcept;

struct CollisionMatrixOptions {
  int samples = 10000;
  std::uint64_t seed = 1;
  /// Share of the samples (0, 1] a pair must collide in to be "Always" (MoveIt's default, 0.95).
  double always_fraction = 0.95;
  /// A pair whose distance stays at or above this (m, >= 0) in every sample is "Never".
  double never_margin = 0.0;
  /// Called after every 1% of the samples (done, total), when set.
  void (*progress)(int done, int total, void* context) = nullptr;
  void* progress_context = nullptr;
};

/// One link pair (link_a < link_b, both with collision geometry) and what
/// the sampling saw of it.
struct LinkPairStatistics {
  int link_a = -1;
  int link_b = -1;
  int colliding_samples = 0;  ///< samples in which the pair collided
  double min_distance = 0.0;  ///< least signed distance over the samples (m); +inf if not sampled
  bool disabled = false;
  DisableReason reason = DisableReason::kNever;  ///< when disabled
};

struct CollisionMatrix {
  int samples = 0;
  /// Every pair of links with geometry not already disabled by the model
  /// beyond adjacency, sorted by (link_a, link_b).
  std::vector<LinkPairStatistics> pairs;
  int count(DisableReason reason) const noexcept;
  /// Pairs left to check.
  int enabled() const noexcept;
};

/// @throws std::invalid_argument naming the field: samples < 1,
///         always_fraction outside (0, 1], never_margin negative or not finite.
CollisionMatrix compute_collision_matrix(const RobotModel& model, const CollisionMatrixOptions& options = {});

/// Writes an SRDF holding a `<disable_collisions link1 link2 reason>` for
/// every disabled pair of `matrix`. With `merge_with` (an SRDF path), the
/// output is that file with the new elements appended (its own elements,
/// `<disable_collisions>` included, kept as written); otherwise a new
/// `<robot name="...">` document.
/// @throws SrdfError naming the file: the input cannot be read or parsed,
///         or the output cannot be written.
void write_collision_matrix_srdf(const std::string& out_path, const RobotModel& model, const CollisionMatrix& matrix,
                                 const std::string& merge_with = "");

}  // namespace clearance
