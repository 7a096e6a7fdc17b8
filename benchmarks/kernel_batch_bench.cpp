// Batched kernels (clearance/kernels/batch.h) against a loop of our scalar
// kernel and a loop of FCL on the same pairs, in kernel_bench.
//
// Rows Batch/<pair>/<count>/<engine>:
//   pair   = sphere-sphere, sphere-capsule (one capsule, many spheres),
//            sphere-box (one box, many spheres), capsule-capsule,
//            capsule-box (one capsule, many oriented boxes): one shape
//            against `count` primitives (batch_distances), or
//            capsule-capsule-pairs: `count` independent pairs
//            (batch_pair_distances);
//   engine = clearance         the batch call, dispatched to the widest
//                              instruction set this CPU has (context
//                              "batch_target");
//            clearance_scalar  signed_distance() per pair, distance kept;
//            fcl               FclPair::distance(kIndep, unsigned) per pair.
// items_per_second counts pairs, so ns per pair = 1e9 / items_per_second.
// The pairs are the validation generator's (seed kBatchSeed): the single
// shape is pair 0's, the batch is the other side of pairs 0 .. count-1.
// Pairs on which FCL crashes or stalls in a child process (evaluate_with_fcl)
// are dropped for every engine; `dropped` counts them.

#include "kernel_batch_bench.h"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "clearance/adapters/fcl_adapter.h"
#include "clearance/kernels/batch.h"
#include "clearance/kernels/signed_distance.h"
#include "clearance/validation/fcl_pool.h"
#include "clearance/validation/generators.h"

namespace clearance::bench {
namespace {

using fcl_adapter::FclPair;
using fcl_adapter::Solver;
using validation::PairType;

constexpr std::uint64_t kBatchSeed = 20261218;
constexpr std::size_t kCounts[] = {16, 256, 4096};

// The generated pairs' two sides, in the batch functions' roles.
template <class A, class B>
struct Side {
  std::vector<A> singles;
  std::vector<B> elements;
};

template <class A, class B>
Side<A, B> sides(PairType type, bool swap, std::size_t count) {
  Side<A, B> out;
  for (std::size_t i = 0; i < count; ++i) {
    const validation::GeneratedPair pair = validation::generate_pair(type, kBatchSeed, i);
    out.singles.push_back(std::get<A>(swap ? pair.b : pair.a));
    out.elements.push_back(std::get<B>(swap ? pair.a : pair.b));
  }
  return out;
}

// Keeps the pairs FCL answers (unsigned, independent solver) in a child
// process; returns how many were dropped.
std::size_t screen(std::vector<std::pair<Shape, Shape>>& pairs) {
  validation::FclPoolOptions options;
  options.solver = Solver::kIndep;
  options.signed_distance = false;
  const std::vector<validation::FclEvaluation> evaluations = validation::evaluate_with_fcl(pairs, options);
  std::vector<std::pair<Shape, Shape>> kept;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (evaluations[i].outcome == validation::FclOutcome::kOk) kept.push_back(pairs[i]);
  }
  const std::size_t dropped = pairs.size() - kept.size();
  pairs = std::move(kept);
  return dropped;
}

void finish(benchmark::State& st, std::size_t pairs, std::size_t dropped) {
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * pairs));
  st.counters["pairs"] = static_cast<double>(pairs);
  st.counters["dropped"] = static_cast<double>(dropped);
}

// Times fill(out) filling n distances per iteration.
template <class Fill>
void time_fill(benchmark::State& st, std::size_t n, std::size_t dropped, Fill&& fill) {
  std::vector<double> out(n);
  for (auto _ : st) {
    fill(out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  finish(st, n, dropped);
}

// The three engines of one row on the pool build() returns (its pairs in
// p->fcl, p->dropped; built on first use, shared by the three): batch(p,
// out) for ours, scalar(p, i) per pair for the scalar loop, FCL's unsigned
// distance per pair.
template <class Build, class Batch, class Scalar>
void register_engines(const std::string& prefix, Build build, Batch batch, Scalar scalar) {
  auto pool = std::make_shared<decltype(build())>();
  const auto get = [pool, build] {
    if (!*pool) *pool = build();
    return *pool;
  };
  benchmark::RegisterBenchmark((prefix + "clearance").c_str(), [get, batch](benchmark::State& st) {
    const auto p = get();
    time_fill(st, p->fcl.size(), p->dropped, [&](double* out) { batch(*p, out); });
  });
  benchmark::RegisterBenchmark((prefix + "clearance_scalar").c_str(), [get, scalar](benchmark::State& st) {
    const auto p = get();
    time_fill(st, p->fcl.size(), p->dropped, [&](double* out) {
      for (std::size_t i = 0; i < p->fcl.size(); ++i) out[i] = scalar(*p, i);
    });
  });
  benchmark::RegisterBenchmark((prefix + "fcl").c_str(), [get](benchmark::State& st) {
    const auto p = get();
    time_fill(st, p->fcl.size(), p->dropped, [&](double* out) {
      for (std::size_t i = 0; i < p->fcl.size(); ++i) out[i] = p->fcl[i].distance(Solver::kIndep, false).distance;
    });
  });
}

// One shape against many: the pool of (single, element_i) pairs FCL answers.
template <class A, class B, class Columns>
struct OneToMany {
  A single;
  std::vector<B> elements;
  Columns columns;
  std::vector<FclPair> fcl;
  std::size_t dropped = 0;
};

template <class A, class B, class Columns>
std::shared_ptr<OneToMany<A, B, Columns>> one_to_many(PairType type, bool swap, std::size_t count) {
  const Side<A, B> s = sides<A, B>(type, swap, count);
  std::vector<std::pair<Shape, Shape>> pairs;
  for (const B& b : s.elements) pairs.emplace_back(s.singles[0], b);
  auto out = std::make_shared<OneToMany<A, B, Columns>>();
  out->dropped = screen(pairs);
  out->single = s.singles[0];
  out->columns.reserve(pairs.size());
  for (const auto& [a, b] : pairs) {
    out->elements.push_back(std::get<B>(b));
    out->columns.push_back(std::get<B>(b));
    out->fcl.emplace_back(a, b);
  }
  return out;
}

template <class A, class B, class Columns>
void register_one_to_many(PairType type, bool swap, const std::string& name) {
  using Pool = OneToMany<A, B, Columns>;
  for (const std::size_t count : kCounts) {
    register_engines(
        "Batch/" + name + "/" + std::to_string(count) + "/",
        [type, swap, count] { return one_to_many<A, B, Columns>(type, swap, count); },
        [](const Pool& p, double* out) { batch_distances(p.single, p.columns, 0, p.columns.size(), out); },
        [](const Pool& p, std::size_t i) { return signed_distance(p.single, p.elements[i]).distance; });
  }
}

struct CapsulePairs {
  std::vector<std::pair<Capsule, Capsule>> typed;
  CapsuleColumns a, b;
  std::vector<FclPair> fcl;
  std::size_t dropped = 0;
};

std::shared_ptr<CapsulePairs> capsule_pairs(std::size_t count) {
  const Side<Capsule, Capsule> s = sides<Capsule, Capsule>(PairType::kCapsuleCapsule, false, count);
  std::vector<std::pair<Shape, Shape>> pairs;
  for (std::size_t i = 0; i < count; ++i) pairs.emplace_back(s.singles[i], s.elements[i]);
  auto out = std::make_shared<CapsulePairs>();
  out->dropped = screen(pairs);
  for (const auto& [a, b] : pairs) {
    out->typed.emplace_back(std::get<Capsule>(a), std::get<Capsule>(b));
    out->a.push_back(std::get<Capsule>(a));
    out->b.push_back(std::get<Capsule>(b));
    out->fcl.emplace_back(a, b);
  }
  return out;
}

void register_capsule_pairs() {
  for (const std::size_t count : kCounts) {
    register_engines(
        "Batch/capsule-capsule-pairs/" + std::to_string(count) + "/", [count] { return capsule_pairs(count); },
        [](const CapsulePairs& p, double* out) { batch_pair_distances(p.a, p.b, p.typed.size(), out); },
        [](const CapsulePairs& p, std::size_t i) {
          return signed_distance(p.typed[i].first, p.typed[i].second).distance;
        });
  }
}

}  // namespace

void register_batch_benchmarks() {
  register_one_to_many<Sphere, Sphere, SphereColumns>(PairType::kSphereSphere, false, "sphere-sphere");
  register_one_to_many<Capsule, Sphere, SphereColumns>(PairType::kSphereCapsule, true, "sphere-capsule");
  register_one_to_many<Box, Sphere, SphereColumns>(PairType::kSphereBox, true, "sphere-box");
  register_one_to_many<Capsule, Capsule, CapsuleColumns>(PairType::kCapsuleCapsule, false, "capsule-capsule");
  register_one_to_many<Capsule, Box, BoxColumns>(PairType::kCapsuleBox, false, "capsule-box");
  register_capsule_pairs();
  benchmark::AddCustomContext("batch_target", batch_target_name());
}

}  // namespace clearance::bench
