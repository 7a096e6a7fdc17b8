#pragma once
// Crash-safe evaluation of FCL (and of the other peers: libccd, Bullet) on
// many shape pairs.
//
// FCL 0.7's signed distance crashes (segfault, abort) or never returns on a
// sizeable share of penetrating pairs. evaluate_with_fcl runs every query in
// forked worker processes (POSIX only) with a per-pair time limit, so a
// crash or a stall is counted against that pair instead of ending the
// validation:
//   - each worker is fork()ed from the caller, so it already holds `pairs`;
//     the parent hands it index ranges over a pipe and reads back one
//     fixed-size record per pair as the worker finishes it;
//   - a worker that dies (any exit before answering) marks its current pair
//     kCrash; one that spends more than `timeout_s` of its own CPU time on a
//     pair (a POSIX CPU-time timer in the worker, so the verdict does not
//     depend on machine load) reports kStall and ends; one silent for longer
//     than the wall-clock backstop `wall_timeout_s` is SIGKILLed and the pair
//     marked kStall; in every case a fresh worker resumes at the next pair;
//   - workers' stderr goes to /dev/null (FCL's assert messages), their core
//     dumps are off and crash signals have their default action (so a
//     sanitizer's handler does not spend time reporting FCL's crash).
// While it runs, SIGPIPE is ignored in the calling process (restored on
// return). Call it from a single-threaded context: fork() copies only the
// calling thread.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "clearance/adapters/fcl_adapter.h"
#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance_result.h"

namespace clearance::validation {

/// What happened to one pair.
enum class FclOutcome {
  kOk,       ///< every requested query returned
  kCrash,    ///< the worker died (signal, abort or exit) or FCL threw during this pair
  kStall,    ///< over the CPU-time limit (or the wall-clock backstop); the worker was ended
  kSkipped,  ///< FCL distance not offered for this pair/mode (half-space, or
             ///< kIndep signed; see fcl_adapter::is_distance_supported);
             ///< collide is still evaluated when also_collide is set.
             ///< Bullet: a half-space pair (no convex half-space there)
};

/// Result for one pair. `result` is set (FclPair::distance's answer, or
/// Bullet's) only for kOk; all NaN otherwise. Bullet's result stays NaN on
/// kOk when it answered nothing (GJK and EPA failed). `collide` is meaningful only when
/// `collide_evaluated`.
struct FclEvaluation {
  FclOutcome outcome = FclOutcome::kSkipped;
  SignedDistanceResult result;
  bool collide = false;
  bool collide_evaluated = false;
};

/// Which engine the workers run. libccd's EPA also stalls on some pairs
/// (coincident centres among them), so it runs in the pool too, and so does
/// Bullet (bounded iterations, but a peer is not trusted in-process).
enum class PoolEngine {
  kFcl,        ///< FclPair::distance with `solver`, `signed_distance`
  kCcdGjk,     ///< CcdPair::gjk_penetration; collide = gjk_intersect
  kCcdMpr,     ///< CcdPair::mpr_penetration; collide = its intersect flag
  kBullet,     ///< BulletPair::signed_distance (btGjkEpaSolver2); collide = distance < 0
  kBulletGjk,  ///< BulletPair::pair_detector (btGjkPairDetector); collide = distance < 0
};

struct FclPoolOptions {
  PoolEngine engine = PoolEngine::kFcl;
  fcl_adapter::Solver solver = fcl_adapter::Solver::kLibccd;
  bool signed_distance = true;
  /// Also run FclPair::collide on every pair (half-space pairs included).
  bool also_collide = false;
  /// Per-pair limit on the worker's CPU time (s), > 0.
  double timeout_s = 0.05;
  /// Per-pair wall-clock backstop (s), for a worker that blocks instead of
  /// computing; measured from the worker's previous answer. 0 selects
  /// max(1 s, 20 · timeout_s).
  double wall_timeout_s = 0.0;
  /// Parallel worker processes (>= 1).
  int workers = 2;
  /// Pairs handed to a worker at a time (>= 1); larger amortises the pipe
  /// round trip, smaller balances the tail.
  int chunk = 32;
  /// Test hooks only: on reaching this pair index the worker raises SIGSEGV
  /// (crash), spins forever (stall caught by the CPU-time limit) or sleeps
  /// forever (stall caught by the wall-clock backstop); -1 disables.
  std::int64_t test_crash_index = -1;
  std::int64_t test_stall_index = -1;
  std::int64_t test_block_index = -1;
};

/// Evaluate options.engine (FCL, libccd or Bullet) on every pair; the answer
/// has one entry per pair, in order.
/// @throws std::invalid_argument for bad options (timeout_s <= 0,
///         wall_timeout_s < 0, workers < 1, chunk < 1), an invalid shape,
///         or 2^32 − 1 pairs or more; std::system_error if pipe(), fork()
///         or poll() fail for a reason other than EINTR.
std::vector<FclEvaluation> evaluate_with_fcl(const std::vector<std::pair<Shape, Shape>>& pairs,
                                             const FclPoolOptions& options);

/// Counts of each outcome.
struct FclOutcomeCounts {
  std::size_t ok = 0;
  std::size_t crash = 0;
  std::size_t stall = 0;
  std::size_t skipped = 0;
};
FclOutcomeCounts count_outcomes(const std::vector<FclEvaluation>& evaluations) noexcept;

}  // namespace clearance::validation
