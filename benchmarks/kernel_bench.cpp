// Timing of clearance's signed-distance kernels against FCL 0.7, libccd and
// Bullet 3.24 (double precision).
//
// Cases are named Kernel/<pair>/<state>/<engine>:
//   pair   = pair_type_name (sphere-sphere, ..., box-halfspace);
//   state  = separated | penetrating;
//   engine = clearance          our typed kernel, signed_distance(A, B);
//            clearance_variant  the same through the std::variant dispatch;
//            fcl_libccd         FclPair::distance(kLibccd, signed = true);
//            fcl_indep          FclPair::distance(kIndep, signed = false);
//            ccd                libccd: gjk_penetration when penetrating,
//                               gjk_intersect when separated (no distance);
//            ccd_mpr            libccd mpr_penetration (penetrating only);
//            fcl_collide        FclPair::collide (half-space pairs only: FCL's
//                               distance is unusable there, libccd has none);
//            bullet             BulletPair::signed_distance
//                               (btGjkEpaSolver2::SignedDistance on the cores);
//            bullet_gjk         BulletPair::pair_detector (btGjkPairDetector
//                               with its EPA penetration solver).
// Bullet has no convex half-space: no bullet rows for half-space pairs.
//
// Every engine of one (pair, state) is timed on the same pose pool: up to
// kPoolSize non-degenerate pairs from generate_pair(type, kSeed, i),
// classified by the exact reference's sign and then screened through FCL in
// child processes (evaluate_with_fcl), so a pair on which FCL crashes or
// stalls is dropped for every engine, not just for FCL; Bullet's two queries
// are screened the same way (a pair where Bullet gives no answer is dropped). Each iteration runs
// one query on every pair of the pool, so the reported Time is per pass; all
// inputs (FclPair, CcdPair, BulletPair) are built before the loop.
//
// The batched kernels' rows, Batch/<pair>/<count>/<engine>, are registered
// by kernel_batch_bench.cpp (its header comment describes them).
//
// Counters: ns_per_query (wall time of the timed loop / queries), pool
// (pairs timed, = queries per iteration), screened (candidates put through FCL and Bullet), fcl_dropped (of
// those, dropped for a crash, stall or exception, or no Bullet answer), nan_results (pool pairs
// whose answer is NaN, checked once before timing).

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "clearance/adapters/bullet_adapter.h"
#include "clearance/adapters/ccd_adapter.h"
#include "clearance/adapters/fcl_adapter.h"
#include "clearance/geometry/shapes.h"
#include "clearance/kernels/signed_distance.h"
#include "clearance/validation/fcl_pool.h"
#include "clearance/validation/generators.h"
#include "clearance/validation/reference.h"
#include "kernel_batch_bench.h"

namespace {

using clearance::Box;
using clearance::Capsule;
using clearance::Halfspace;
using clearance::Shape;
using clearance::Sphere;
using clearance::bullet_adapter::BulletPair;
using clearance::ccd_adapter::CcdPair;
using clearance::fcl_adapter::FclPair;
using clearance::fcl_adapter::Solver;
using clearance::validation::FclOutcome;
using clearance::validation::PairType;

constexpr std::uint64_t kSeed = 20240611;
/// Pairs timed per (pair, state).
constexpr std::size_t kPoolSize = 256;
/// Penetrating candidates screened through FCL: FCL's signed path fails on a
/// share of them, so more than kPoolSize are offered.
constexpr std::size_t kPenetratingCandidates = 2 * kPoolSize;
/// Generator indices tried before giving up on filling a pool.
constexpr std::uint64_t kMaxIndex = 20000;
/// |reference distance| at or below this fraction of the pair's scale counts
/// as touching and is left out: its state would depend on rounding.
constexpr double kTouchingFraction = 1e-9;
/// Per-pair limit for FCL in the screen (s): a pair slower than this would
/// dominate a pool of fast queries and is treated as a stall.
constexpr double kScreenTimeout = 0.05;

enum class State { kSeparated, kPenetrating };
const char* state_name(State s) { return s == State::kSeparated ? "separated" : "penetrating"; }

bool is_halfspace_pair(PairType t) {
  return t == PairType::kSphereHalfspace || t == PairType::kCapsuleHalfspace || t == PairType::kBoxHalfspace;
}

/// Pairs that survived classification and FCL screening, with the engines'
/// prebuilt inputs.
template <class A, class B>
struct Pool {
  std::vector<std::pair<A, B>> typed;
  std::vector<std::pair<Shape, Shape>> shapes;
  std::vector<FclPair> fcl;
  std::vector<CcdPair> ccd;        // empty for half-space pairs
  std::vector<BulletPair> bullet;  // empty for half-space pairs
  std::size_t screened = 0;
  std::size_t dropped = 0;
};

/// Per candidate: whether FCL answered under these options (outcome kept for
/// the log).
std::vector<FclOutcome> fcl_outcomes(const std::vector<std::pair<Shape, Shape>>& candidates, Solver solver,
                                     bool signed_distance, bool halfspace) {
  clearance::validation::FclPoolOptions options;
  options.solver = solver;
  options.signed_distance = signed_distance;
  options.also_collide = halfspace;
  options.timeout_s = kScreenTimeout;
  std::vector<FclOutcome> outcomes;
  for (const auto& e : clearance::validation::evaluate_with_fcl(candidates, options)) {
    // Half-space pairs skip distance (unsupported) but must have collided.
    const bool answered = e.outcome == FclOutcome::kOk || (halfspace && e.outcome == FclOutcome::kSkipped);
    outcomes.push_back(answered && (!halfspace || e.collide_evaluated) ? FclOutcome::kOk : e.outcome);
  }
  return outcomes;
}

/// Per candidate: whether Bullet's query `engine` gave a finite answer.
std::vector<FclOutcome> bullet_outcomes(const std::vector<std::pair<Shape, Shape>>& candidates,
                                        clearance::validation::PoolEngine engine) {
  clearance::validation::FclPoolOptions options;
  options.engine = engine;
  options.timeout_s = kScreenTimeout;
  std::vector<FclOutcome> outcomes;
  for (const auto& e : clearance::validation::evaluate_with_fcl(candidates, options)) {
    const bool answered = e.outcome == FclOutcome::kOk && std::isfinite(e.result.distance);
    outcomes.push_back(answered ? FclOutcome::kOk : (e.outcome == FclOutcome::kOk ? FclOutcome::kCrash : e.outcome));
  }
  return outcomes;
}

template <class A, class B>
std::unique_ptr<Pool<A, B>> build_pool(PairType type, State state) {
  const bool halfspace = is_halfspace_pair(type);
  const std::size_t wanted = state == State::kPenetrating ? kPenetratingCandidates : kPoolSize;

  std::vector<std::pair<Shape, Shape>> candidates;
  for (std::uint64_t i = 0; i < kMaxIndex && candidates.size() < wanted; ++i) {
    if (clearance::validation::is_degenerate_index(i)) continue;
    auto g = clearance::validation::generate_pair(type, kSeed, i);
    const double d = static_cast<double>(clearance::validation::reference_signed_distance(g.a, g.b).distance);
    if (!std::isfinite(d) || std::abs(d) <= kTouchingFraction * g.scale) continue;
    if ((d > 0) != (state == State::kSeparated)) continue;
    candidates.emplace_back(std::move(g.a), std::move(g.b));
  }

  // Every FCL engine that this (pair, state) times must answer on every pool
  // pair; screening both solvers keeps all engines on the same inputs.
  std::vector<std::vector<FclOutcome>> screens;
  screens.push_back(fcl_outcomes(candidates, Solver::kLibccd, true, halfspace));
  if (!halfspace) {
    screens.push_back(fcl_outcomes(candidates, Solver::kIndep, false, false));
    screens.push_back(bullet_outcomes(candidates, clearance::validation::PoolEngine::kBullet));
    screens.push_back(bullet_outcomes(candidates, clearance::validation::PoolEngine::kBulletGjk));
  }

  auto pool = std::make_unique<Pool<A, B>>();
  // screens[0], [1]: FCL; [2], [3]: Bullet.
  std::size_t crashes = 0;
  std::size_t stalls = 0;
  std::size_t bullet_failures = 0;
  for (std::size_t i = 0; i < candidates.size() && pool->shapes.size() < kPoolSize; ++i) {
    ++pool->screened;
    bool keep = true;
    for (std::size_t k = 0; k < screens.size(); ++k) {
      const FclOutcome outcome = screens[k][i];
      keep = keep && outcome == FclOutcome::kOk;
      if (k >= 2) {
        bullet_failures += outcome == FclOutcome::kOk ? 0 : 1;
      } else {
        crashes += outcome == FclOutcome::kCrash ? 1 : 0;
        stalls += outcome == FclOutcome::kStall ? 1 : 0;
      }
    }
    if (keep) {
      pool->shapes.push_back(candidates[i]);
    } else {
      ++pool->dropped;
    }
  }
  for (const auto& [a, b] : pool->shapes) {
    pool->typed.emplace_back(std::get<A>(a), std::get<B>(b));
    pool->fcl.emplace_back(a, b);
    if (!halfspace) {
      pool->ccd.emplace_back(a, b);
      pool->bullet.emplace_back(a, b);
    }
  }
  std::fprintf(stderr,
               "kernel_bench: %s %s: pool %zu pairs; FCL and Bullet screening dropped %zu of %zu candidates "
               "(FCL queries: %zu crashed, %zu stalled; Bullet queries without an answer: %zu)\n",
               clearance::validation::pair_type_name(type), state_name(state), pool->shapes.size(), pool->dropped,
               pool->screened, crashes, stalls, bullet_failures);
  return pool;
}

/// The pool of (type, state), built on first use so that a filtered run
/// builds only what it times.
template <class A, class B>
Pool<A, B>& pool_for(PairType type, State state) {
  static std::map<std::pair<PairType, State>, std::unique_ptr<Pool<A, B>>> pools;
  auto& slot = pools[{type, state}];
  if (!slot) slot = build_pool<A, B>(type, state);
  return *slot;
}

/// Times `query(i)` over the whole pool [0, n) in every iteration, so every
/// engine is weighted on exactly the same pairs whatever its speed;
/// `is_nan(i)` tells whether pair i's answer is NaN (checked once, untimed,
/// which also warms the caches).
template <class Query, class IsNan>
void time_queries(benchmark::State& st, std::size_t n, std::size_t screened, std::size_t dropped, Query&& query,
                  IsNan&& is_nan) {
  if (n == 0) {
    st.SkipWithError("empty pool: no pair survived classification and FCL screening");
    return;
  }
  std::size_t nans = 0;
  for (std::size_t i = 0; i < n; ++i) nans += is_nan(i) ? 1 : 0;

  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    for (std::size_t i = 0; i < n; ++i) query(i);
  }
  const auto t1 = std::chrono::steady_clock::now();
  const auto queries = static_cast<std::int64_t>(st.iterations() * n);
  st.SetItemsProcessed(queries);
  st.counters["ns_per_query"] =
      std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(queries);
  st.counters["pool"] = static_cast<double>(n);
  st.counters["screened"] = static_cast<double>(screened);
  st.counters["fcl_dropped"] = static_cast<double>(dropped);
  st.counters["nan_results"] = static_cast<double>(nans);
}

template <class A, class B>
void register_pair(PairType type) {
  const std::string pair = clearance::validation::pair_type_name(type);
  const bool halfspace = is_halfspace_pair(type);
  for (const State state : {State::kSeparated, State::kPenetrating}) {
    const std::string prefix = "Kernel/" + pair + "/" + state_name(state) + "/";
    // Wraps a case body so that a failure to build the pool is reported as
    // this case's error instead of ending the run.
    auto add = [&](const std::string& engine, auto body) {
      benchmark::RegisterBenchmark((prefix + engine).c_str(), [type, state, body](benchmark::State& st) {
        Pool<A, B>* pool = nullptr;
        try {
          pool = &pool_for<A, B>(type, state);
        } catch (const std::exception& e) {
          st.SkipWithError(e.what());
          return;
        }
        body(st, *pool);
      });
    };

    add("clearance", [](benchmark::State& st, Pool<A, B>& p) {
      time_queries(
          st, p.typed.size(), p.screened, p.dropped,
          [&](std::size_t i) {
            const auto r = clearance::signed_distance(p.typed[i].first, p.typed[i].second);
            benchmark::DoNotOptimize(std::as_const(r));
          },
          [&](std::size_t i) {
            return std::isnan(clearance::signed_distance(p.typed[i].first, p.typed[i].second).distance);
          });
    });
    add("clearance_variant", [](benchmark::State& st, Pool<A, B>& p) {
      time_queries(
          st, p.shapes.size(), p.screened, p.dropped,
          [&](std::size_t i) {
            const auto r = clearance::signed_distance(p.shapes[i].first, p.shapes[i].second);
            benchmark::DoNotOptimize(std::as_const(r));
          },
          [&](std::size_t i) {
            return std::isnan(clearance::signed_distance(p.shapes[i].first, p.shapes[i].second).distance);
          });
    });

    if (halfspace) {
      add("fcl_collide", [](benchmark::State& st, Pool<A, B>& p) {
        time_queries(
            st, p.fcl.size(), p.screened, p.dropped,
            [&](std::size_t i) {
              const bool hit = p.fcl[i].collide();
              benchmark::DoNotOptimize(std::as_const(hit));
            },
            [](std::size_t) { return false; });
      });
      continue;
    }

    add("fcl_libccd", [](benchmark::State& st, Pool<A, B>& p) {
      time_queries(
          st, p.fcl.size(), p.screened, p.dropped,
          [&](std::size_t i) {
            const auto r = p.fcl[i].distance(Solver::kLibccd, true);
            benchmark::DoNotOptimize(std::as_const(r));
          },
          [&](std::size_t i) { return std::isnan(p.fcl[i].distance(Solver::kLibccd, true).distance); });
    });
    add("fcl_indep", [](benchmark::State& st, Pool<A, B>& p) {
      time_queries(
          st, p.fcl.size(), p.screened, p.dropped,
          [&](std::size_t i) {
            const auto r = p.fcl[i].distance(Solver::kIndep, false);
            benchmark::DoNotOptimize(std::as_const(r));
          },
          [&](std::size_t i) { return std::isnan(p.fcl[i].distance(Solver::kIndep, false).distance); });
    });
    add("bullet", [](benchmark::State& st, Pool<A, B>& p) {
      time_queries(
          st, p.bullet.size(), p.screened, p.dropped,
          [&](std::size_t i) {
            const auto r = p.bullet[i].signed_distance();
            benchmark::DoNotOptimize(std::as_const(r));
          },
          [&](std::size_t i) { return std::isnan(p.bullet[i].signed_distance().distance); });
    });
    add("bullet_gjk", [](benchmark::State& st, Pool<A, B>& p) {
      time_queries(
          st, p.bullet.size(), p.screened, p.dropped,
          [&](std::size_t i) {
            const auto r = p.bullet[i].pair_detector();
            benchmark::DoNotOptimize(std::as_const(r));
          },
          [&](std::size_t i) { return std::isnan(p.bullet[i].pair_detector().distance); });
    });
    if (state == State::kSeparated) {
      add("ccd", [](benchmark::State& st, Pool<A, B>& p) {
        time_queries(
            st, p.ccd.size(), p.screened, p.dropped,
            [&](std::size_t i) {
              const bool hit = p.ccd[i].gjk_intersect();
              benchmark::DoNotOptimize(std::as_const(hit));
            },
            [](std::size_t) { return false; });
      });
    } else {
      add("ccd", [](benchmark::State& st, Pool<A, B>& p) {
        time_queries(
            st, p.ccd.size(), p.screened, p.dropped,
            [&](std::size_t i) {
              const auto r = p.ccd[i].gjk_penetration();
              benchmark::DoNotOptimize(std::as_const(r));
            },
            [&](std::size_t i) { return std::isnan(p.ccd[i].gjk_penetration().depth); });
      });
      add("ccd_mpr", [](benchmark::State& st, Pool<A, B>& p) {
        time_queries(
            st, p.ccd.size(), p.screened, p.dropped,
            [&](std::size_t i) {
              const auto r = p.ccd[i].mpr_penetration();
              benchmark::DoNotOptimize(std::as_const(r));
            },
            [&](std::size_t i) { return std::isnan(p.ccd[i].mpr_penetration().depth); });
      });
    }
  }
}

void register_all() {
  for (const PairType type : clearance::validation::kAllPairTypes) {
    switch (type) {
      case PairType::kSphereSphere:
        register_pair<Sphere, Sphere>(type);
        break;
      case PairType::kSphereCapsule:
        register_pair<Sphere, Capsule>(type);
        break;
      case PairType::kSphereBox:
        register_pair<Sphere, Box>(type);
        break;
      case PairType::kSphereHalfspace:
        register_pair<Sphere, Halfspace>(type);
        break;
      case PairType::kCapsuleCapsule:
        register_pair<Capsule, Capsule>(type);
        break;
      case PairType::kCapsuleBox:
        register_pair<Capsule, Box>(type);
        break;
      case PairType::kCapsuleHalfspace:
        register_pair<Capsule, Halfspace>(type);
        break;
      case PairType::kBoxBox:
        register_pair<Box, Box>(type);
        break;
      case PairType::kBoxHalfspace:
        register_pair<Box, Halfspace>(type);
        break;
    }
  }
}

}  // namespace

#ifndef CLEARANCE_BUILD_TYPE
#define CLEARANCE_BUILD_TYPE "unknown"
#endif

int main(int argc, char** argv) {
  register_all();
  clearance::bench::register_batch_benchmarks();
  // Google Benchmark's own "library_build_type" describes Debian's
  // libbenchmark, not this code; these describe what is timed.
  benchmark::AddCustomContext("clearance_build_type", CLEARANCE_BUILD_TYPE);
#ifdef NDEBUG
  benchmark::AddCustomContext("clearance_asserts", "off");
#else
  benchmark::AddCustomContext("clearance_asserts", "on");
#endif
  benchmark::AddCustomContext("pool_seed", std::to_string(kSeed));
  benchmark::AddCustomContext("pool_size", std::to_string(kPoolSize));
  benchmark::AddCustomContext("fcl_screen_timeout_s", std::to_string(kScreenTimeout));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return ran > 0 ? 0 : 1;  // a filter that matches nothing is an error
}
