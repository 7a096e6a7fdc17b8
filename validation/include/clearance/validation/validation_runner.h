#pragma once
// The validation run behind `clearance validate`: our kernels, the exact
// reference, FCL (both solvers), libccd and Bullet (btGjkEpaSolver2 and
// btGjkPairDetector), the peers in child processes, on the same generated
// pairs, summarised per pair type and state.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clearance/validation/generators.h"

namespace clearance::validation {

struct ValidationOptions {
  std::uint64_t pairs_per_type = 100000;
  std::uint64_t seed = 1;
  /// FCL, libccd and Bullet are evaluated on the first this many pairs of
  /// each type (FCL's signed path stalls for up to the timeout on many pairs).
  std::uint64_t engine_pairs_per_type = 10000;
  double fcl_timeout_s = 0.05;
  int workers = 2;
  bool run_fcl = true;
  bool run_ccd = true;
  bool run_bullet = true;
  std::vector<PairType> types{kAllPairTypes.begin(), kAllPairTypes.end()};
  /// Our kernels fail the run when off the reference by more than this (m).
  double tolerance_m = 1e-9;
};

/// One engine's agreement with the reference on one pair type and state.
struct EngineStats {
  std::uint64_t samples = 0;               ///< pairs with a distance to compare
  double max_abs_error = 0.0;              ///< m, |distance − reference|
  double max_rel_error = 0.0;              ///< the largest error over the pair's scene scale
  std::int64_t relative_worst_index = -1;  ///< the pair giving max_rel_error
  std::string relative_worst_family;
  std::uint64_t over_1e4 = 0;      ///< pairs off by more than 1e-4 m
  double max_witness_error = 0.0;  ///< m, see witness_error()
  /// max_witness_error's relative twin: the largest witness error over the
  /// pair's scene scale (a witness's distance from its shape's surface, and
  /// the invariant's residual), judged as strictly as distances.
  double witness_max_error = 0.0;
  std::int64_t witness_worst_index = -1;  ///< replayable with the run's seed
  std::string witness_worst_family;
  std::uint64_t overlap_samples = 0;  ///< pairs with an overlap answer
  std::uint64_t overlap_disagreements = 0;
  std::uint64_t crashes = 0;
  std::uint64_t stalls = 0;
  std::uint64_t no_answer = 0;    ///< pairs the engine returned no distance for (Bullet: GJK and EPA failed)
  std::int64_t worst_index = -1;  ///< replayable with the run's seed
  std::string worst_family;
  double worst_engine_distance = 0.0;
  double worst_reference_distance = 0.0;

  void record(double error, double scale, std::uint64_t index, const char* family, double engine_distance,
              double reference_distance);
  /// Records one pair's witness error (m; see witness_error()).
  void record_witness(double error, double scale, std::uint64_t index, const char* family);
  void merge(const EngineStats& other);
};

struct StateSummary {
  PairType type;
  bool penetrating;
  std::uint64_t samples = 0;
  // Engines in report order: clearance, fcl_libccd, fcl_indep, ccd, ccd_mpr,
  // bullet (btGjkEpaSolver2::SignedDistance), bullet_gjk (btGjkPairDetector).
  std::vector<std::pair<std::string, EngineStats>> engines;
  EngineStats& engine(const std::string& name);
};

struct ValidationReport {
  ValidationOptions options;
  std::vector<StateSummary> entries;
  double seconds = 0.0;
  /// Our kernels within options.tolerance_m of the reference everywhere.
  bool clearance_within_tolerance() const;
};

/// Progress callback: (pair type, what is being done, fraction done).
using ValidationProgress = std::function<void(PairType, const char*, double)>;

ValidationReport run_validation(const ValidationOptions& options, const ValidationProgress& progress = {});

nlohmann::json to_json(const ValidationReport& report);
std::string to_markdown(const ValidationReport& report);

/// Human-readable account of one pair: the shapes and every engine's answer.
std::string replay_pair(PairType type, std::uint64_t seed, std::uint64_t index);

}  // namespace clearance::validation
