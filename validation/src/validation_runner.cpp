#include "clearance/validation/validation_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "clearance/kernels/signed_distance.h"
#include "clearance/validation/fcl_pool.h"
#include "clearance/validation/reference.h"

namespace clearance::validation {
namespace {

constexpr const char* kEngineNames[] = {"clearance", "fcl_libccd", "fcl_indep", "ccd",
                                        "ccd_mpr",   "bullet",     "bullet_gjk"};
constexpr double kReportedThreshold = 1e-4;  // m, the "over_1e-4" column
// A reference distance within this fraction of the scene scale of zero is a
// touching contact: the overlap answer may go either way there.
constexpr double kTouchingRelative = 1e-12;

Vec3L to_long(const Eigen::Vector3d& v) { return v.cast<long double>(); }

// Largest violation of the result's contract, in metres: a witness off its
// surface, |p_WB − p_WA| ≠ |distance|, or p_WB − p_WA ≠ distance · n.
double witness_error(const Shape& a, const Shape& b, const SignedDistanceResult& r) {
  if (!r.p_WA.allFinite() || !r.p_WB.allFinite() || !std::isfinite(r.distance)) {
    return std::numeric_limits<double>::infinity();
  }
  const Vec3L p_WA = to_long(r.p_WA);
  const Vec3L p_WB = to_long(r.p_WB);
  const long double d = r.distance;
  long double error =
      std::max(std::abs(reference_point_signed_distance(a, p_WA)), std::abs(reference_point_signed_distance(b, p_WB)));
  error = std::max(error, std::abs((p_WB - p_WA).norm() - std::abs(d)));
  if (r.n_AB_W.allFinite()) {
    error = std::max(error, (p_WB - p_WA - d * to_long(r.n_AB_W)).norm());
  }
  return static_cast<double>(error);
}

bool has_halfspace(PairType type) {
  return type == PairType::kSphereHalfspace || type == PairType::kCapsuleHalfspace || type == PairType::kBoxHalfspace;
}

struct TypeAccumulator {
  StateSummary states[2];  // separated, penetrating
  explicit TypeAccumulator(PairType type) {
    for (int s = 0; s < 2; ++s) {
      states[s].type = type;
      states[s].penetrating = s == 1;
      for (const char* name : kEngineNames) states[s].engines.emplace_back(name, EngineStats{});
    }
  }
};

void record_overlap(EngineStats& stats, bool engine_overlap, double reference_distance, double scale) {
  if (std::abs(reference_distance) <= kTouchingRelative * scale) return;
  ++stats.overlap_samples;
  if (engine_overlap != (reference_distance < 0.0)) ++stats.overlap_disagreements;
}

}  // namespace

void EngineStats::record(double error, double scale, std::uint64_t index, const char* family, double engine_distance,
                         double reference_distance) {
  ++samples;
  if (!(error <= kReportedThreshold)) ++over_1e4;  // NaN counts as over
  if (!(error <= max_abs_error)) {
    max_abs_error = std::isnan(error) ? std::numeric_limits<double>::infinity() : error;
    worst_index = static_cast<std::int64_t>(index);
    worst_family = family;
    worst_engine_distance = engine_distance;
    worst_reference_distance = reference_distance;
  }
  const double relative = std::isnan(error) ? std::numeric_limits<double>::infinity() : error / scale;
  if (relative > max_rel_error || relative_worst_index < 0) {
    max_rel_error = std::max(max_rel_error, relative);
    relative_worst_index = static_cast<std::int64_t>(index);
    relative_worst_family = family;
  }
}

void EngineStats::record_witness(double error, double scale, std::uint64_t index, const char* family) {
  max_witness_error = std::max(max_witness_error, std::isnan(error) ? std::numeric_limits<double>::infinity() : error);
  const double relative = std::isnan(error) ? std::numeric_limits<double>::infinity() : error / scale;
  if (relative > witness_max_error || witness_worst_index < 0) {
    witness_max_error = std::max(witness_max_error, relative);
    witness_worst_index = static_cast<std::int64_t>(index);
    witness_worst_family = family;
  }
}

void EngineStats::merge(const EngineStats& o) {
  samples += o.samples;
  if (o.max_abs_error > max_abs_error || worst_index < 0) {
    if (o.worst_index >= 0) {
      max_abs_error = o.max_abs_error;
      worst_index = o.worst_index;
      worst_family = o.worst_family;
      worst_engine_distance = o.worst_engine_distance;
      worst_reference_distance = o.worst_reference_distance;
    }
  }
  if (o.relative_worst_index >= 0 && (o.max_rel_error > max_rel_error || relative_worst_index < 0)) {
    max_rel_error = o.max_rel_error;
    relative_worst_index = o.relative_worst_index;
    relative_worst_family = o.relative_worst_family;
  }
  over_1e4 += o.over_1e4;
  max_witness_error = std::max(max_witness_error, o.max_witness_error);
  if (o.witness_worst_index >= 0 && (o.witness_max_error > witness_max_error || witness_worst_index < 0)) {
    witness_max_error = o.witness_max_error;
    witness_worst_index = o.witness_worst_index;
    witness_worst_family = o.witness_worst_family;
  }
  overlap_samples += o.overlap_samples;
  overlap_disagreements += o.overlap_disagreements;
  crashes += o.crashes;
  stalls += o.stalls;
  no_answer += o.no_answer;
}

EngineStats& StateSummary::engine(const std::string& name) {
  for (auto& [engine_name, stats] : engines) {
    if (engine_name == name) return stats;
  }
  engines.emplace_back(name, EngineStats{});
  return engines.back().second;
}

bool ValidationReport::clearance_within_tolerance() const {
  for (const auto& entry : entries) {
    for (const auto& [name, stats] : entry.engines) {
      if (name == "clearance" &&
          (stats.max_abs_error > options.tolerance_m || stats.max_witness_error > options.tolerance_m)) {
        return false;
      }
    }
  }
  return true;
}

ValidationReport run_validation(const ValidationOptions& options, const ValidationProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  ValidationReport report;
  report.options = options;
  const int workers = std::max(1, options.workers);
  for (PairType type : options.types) {
    if (progress) progress(type, "kernels and reference", 0.0);
    const std::uint64_t n = options.pairs_per_type;
    const std::uint64_t engine_n = std::min(n, options.engine_pairs_per_type);
    std::vector<double> reference_distance(engine_n);
    std::vector<TypeAccumulator> partial(workers, TypeAccumulator(type));
    std::vector<std::thread> threads;
    for (int w = 0; w < workers; ++w) {
      threads.emplace_back([&, w] {
        for (std::uint64_t i = static_cast<std::uint64_t>(w); i < n; i += static_cast<std::uint64_t>(workers)) {
          const GeneratedPair pair = generate_pair(type, options.seed, i);
          const double ref = static_cast<double>(reference_signed_distance(pair.a, pair.b).distance);
          if (i < engine_n) reference_distance[i] = ref;
          StateSummary& state = partial[w].states[ref < 0.0 ? 1 : 0];
          ++state.samples;
          const SignedDistanceResult ours = signed_distance(pair.a, pair.b);
          EngineStats& stats = state.engines[0].second;
          stats.record(std::abs(ours.distance - ref), pair.scale, i, pair.family, ours.distance, ref);
          stats.record_witness(witness_error(pair.a, pair.b, ours), pair.scale, i, pair.family);
          record_overlap(stats, overlaps(pair.a, pair.b), ref, pair.scale);
          if (w == 0 && progress && (i % 65536) == 0) progress(type, "kernels and reference", double(i) / double(n));
        }
      });
    }
    for (auto& t : threads) t.join();
    TypeAccumulator total(type);
    for (const auto& p : partial) {
      for (int s = 0; s < 2; ++s) {
        total.states[s].samples += p.states[s].samples;
        for (std::size_t e = 0; e < p.states[s].engines.size(); ++e) {
          total.states[s].engines[e].second.merge(p.states[s].engines[e].second);
        }
      }
    }

    std::vector<GeneratedPair> generated;
    std::vector<std::pair<Shape, Shape>> pairs;
    if ((options.run_fcl || options.run_ccd || options.run_bullet) && engine_n > 0) {
      generated.reserve(engine_n);
      pairs.reserve(engine_n);
      for (std::uint64_t i = 0; i < engine_n; ++i) {
        generated.push_back(generate_pair(type, options.seed, i));
        pairs.emplace_back(generated.back().a, generated.back().b);
      }
    }
    auto state_of = [&](std::uint64_t i) -> StateSummary& { return total.states[reference_distance[i] < 0.0 ? 1 : 0]; };

    if (options.run_fcl && !pairs.empty()) {
      if (progress) progress(type, "FCL (GST_LIBCCD, signed)", 0.0);
      FclPoolOptions signed_options;
      signed_options.solver = fcl_adapter::Solver::kLibccd;
      signed_options.signed_distance = true;
      signed_options.also_collide = true;
      signed_options.timeout_s = options.fcl_timeout_s;
      signed_options.workers = workers;
      const auto libccd = evaluate_with_fcl(pairs, signed_options);
      if (progress) progress(type, "FCL (GST_INDEP, unsigned)", 0.0);
      FclPoolOptions unsigned_options = signed_options;
      unsigned_options.solver = fcl_adapter::Solver::kIndep;
      unsigned_options.signed_distance = false;
      unsigned_options.also_collide = false;
      const auto indep = evaluate_with_fcl(pairs, unsigned_options);
      for (std::uint64_t i = 0; i < engine_n; ++i) {
        const GeneratedPair& pair = generated[i];
        const double ref = reference_distance[i];
        StateSummary& state = state_of(i);
        EngineStats& s_libccd = state.engine("fcl_libccd");
        const FclEvaluation& e = libccd[i];
        if (e.outcome == FclOutcome::kCrash) ++s_libccd.crashes;
        if (e.outcome == FclOutcome::kStall) ++s_libccd.stalls;
        if (e.outcome == FclOutcome::kOk && !has_halfspace(type)) {
          s_libccd.record(std::abs(e.result.distance - ref), pair.scale, i, pair.family, e.result.distance, ref);
          s_libccd.record_witness(witness_error(pair.a, pair.b, e.result), pair.scale, i, pair.family);
        }
        if (e.collide_evaluated) record_overlap(s_libccd, e.collide, ref, pair.scale);
        EngineStats& s_indep = state.engine("fcl_indep");
        const FclEvaluation& u = indep[i];
        if (u.outcome == FclOutcome::kCrash) ++s_indep.crashes;
        if (u.outcome == FclOutcome::kStall) ++s_indep.stalls;
        // Unsigned FCL answers -1 for shapes it finds in contact: that is an
        // overlap verdict, not a distance; it has no depth on penetrating pairs.
        if (u.outcome == FclOutcome::kOk) record_overlap(s_indep, u.result.distance < 0.0, ref, pair.scale);
        if (u.outcome == FclOutcome::kOk && u.result.distance >= 0.0 && ref >= 0.0 && !has_halfspace(type)) {
          s_indep.record(std::abs(u.result.distance - ref), pair.scale, i, pair.family, u.result.distance, ref);
          s_indep.record_witness(witness_error(pair.a, pair.b, u.result), pair.scale, i, pair.family);
        }
      }
    }

    if (options.run_ccd && !pairs.empty() && !has_halfspace(type)) {
      for (const auto& [engine, name] :
           {std::pair{PoolEngine::kCcdGjk, "ccd"}, std::pair{PoolEngine::kCcdMpr, "ccd_mpr"}}) {
        if (progress) progress(type, engine == PoolEngine::kCcdGjk ? "libccd GJK/EPA" : "libccd MPR", 0.0);
        FclPoolOptions ccd_options;
        ccd_options.engine = engine;
        ccd_options.timeout_s = options.fcl_timeout_s;
        ccd_options.workers = workers;
        const auto ccd = evaluate_with_fcl(pairs, ccd_options);
        for (std::uint64_t i = 0; i < engine_n; ++i) {
          const GeneratedPair& pair = generated[i];
          const double ref = reference_distance[i];
          EngineStats& stats = state_of(i).engine(name);
          const FclEvaluation& e = ccd[i];
          if (e.outcome == FclOutcome::kCrash) ++stats.crashes;
          if (e.outcome == FclOutcome::kStall) ++stats.stalls;
          if (e.collide_evaluated) record_overlap(stats, e.collide, ref, pair.scale);
          // libccd reports a depth only for pairs it finds intersecting; a
          // penetrating pair it misses counts as an overlap disagreement.
          if (e.outcome == FclOutcome::kOk && ref < 0.0) {
            stats.record(std::abs(e.result.distance - ref), pair.scale, i, pair.family, e.result.distance, ref);
          }
        }
      }
    }
    if (options.run_bullet && !pairs.empty() && !has_halfspace(type)) {
      for (const auto& [engine, name] :
           {std::pair{PoolEngine::kBullet, "bullet"}, std::pair{PoolEngine::kBulletGjk, "bullet_gjk"}}) {
        if (progress) {
          progress(type, engine == PoolEngine::kBullet ? "Bullet btGjkEpaSolver2" : "Bullet btGjkPairDetector", 0.0);
        }
        FclPoolOptions bullet_options;
        bullet_options.engine = engine;
        bullet_options.timeout_s = options.fcl_timeout_s;
        bullet_options.workers = workers;
        const auto bullet = evaluate_with_fcl(pairs, bullet_options);
        for (std::uint64_t i = 0; i < engine_n; ++i) {
          const GeneratedPair& pair = generated[i];
          const double ref = reference_distance[i];
          EngineStats& stats = state_of(i).engine(name);
          const FclEvaluation& e = bullet[i];
          if (e.outcome == FclOutcome::kCrash) ++stats.crashes;
          if (e.outcome == FclOutcome::kStall) ++stats.stalls;
          if (e.outcome != FclOutcome::kOk) continue;
          if (!std::isfinite(e.result.distance)) {
            ++stats.no_answer;
            continue;
          }
          stats.record(std::abs(e.result.distance - ref), pair.scale, i, pair.family, e.result.distance, ref);
          stats.record_witness(witness_error(pair.a, pair.b, e.result), pair.scale, i, pair.family);
          if (e.collide_evaluated) record_overlap(stats, e.collide, ref, pair.scale);
        }
      }
    }
    for (auto& s : total.states) report.entries.push_back(std::move(s));
    if (progress) progress(type, "done", 1.0);
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

nlohmann::json to_json(const ValidationReport& report) {
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& entry : report.entries) {
    nlohmann::json item;
    item["type"] = pair_type_name(entry.type);
    item["state"] = entry.penetrating ? "penetrating" : "separated";
    item["samples"] = entry.samples;
    for (const auto& [name, s] : entry.engines) {
      nlohmann::json e;
      e["samples"] = s.samples;
      e["max_abs_error"] = s.samples > 0 ? nlohmann::json(s.max_abs_error) : nlohmann::json(nullptr);
      e["max_rel_error"] = s.samples > 0 ? nlohmann::json(s.max_rel_error) : nlohmann::json(nullptr);
      e["over_1e-4"] = s.over_1e4;
      e["max_witness_error"] = s.max_witness_error;
      if (s.relative_worst_index >= 0) {
        e["relative_worst"] = {
            {"seed", report.options.seed}, {"index", s.relative_worst_index}, {"family", s.relative_worst_family}};
      }
      e["witness_max_error"] = s.witness_max_error;
      if (s.witness_worst_index >= 0) {
        e["witness_worst"] = {
            {"seed", report.options.seed}, {"index", s.witness_worst_index}, {"family", s.witness_worst_family}};
      }
      e["overlap_samples"] = s.overlap_samples;
      e["overlap_disagreements"] = s.overlap_disagreements;
      e["crashes"] = s.crashes;
      e["stalls"] = s.stalls;
      e["no_answer"] = s.no_answer;
      if (s.worst_index >= 0) {
        e["worst"] = {{"seed", report.options.seed},
                      {"index", s.worst_index},
                      {"family", s.worst_family},
                      {"distance", s.worst_engine_distance},
                      {"reference", s.worst_reference_distance}};
      }
      item[name] = e;
    }
    pairs.push_back(item);
  }
  nlohmann::json out;
  out["seed"] = report.options.seed;
  out["pairs_per_type"] = report.options.pairs_per_type;
  out["engine_pairs_per_type"] = report.options.engine_pairs_per_type;
  out["fcl_timeout_s"] = report.options.fcl_timeout_s;
  out["tolerance_m"] = report.options.tolerance_m;
  out["clearance_within_tolerance"] = report.clearance_within_tolerance();
  out["seconds"] = report.seconds;
  out["pairs"] = pairs;
  return out;
}

namespace {

std::string sci(double v) {
  std::ostringstream s;
  s << std::setprecision(2) << std::scientific << v;
  return s.str();
}

}  // namespace

std::string to_markdown(const ValidationReport& report) {
  const auto& o = report.options;
  std::ostringstream md;
  md << "# Validation report\n\n"
     << "Seed " << o.seed << ", " << o.pairs_per_type << " pairs per type (every tenth a degenerate configuration); "
     << "FCL, libccd and Bullet on the first " << std::min(o.pairs_per_type, o.engine_pairs_per_type)
     << " of each type, in child processes with a " << o.fcl_timeout_s * 1e3 << " ms limit per pair. "
     << "Errors are absolute, in metres, against the long-double reference (`validation/reference`). "
     << "Witness error: the largest of a witness's distance from its surface, "
     << "| |p_WB − p_WA| − |distance| | and |p_WB − p_WA − distance·n| (in brackets relative to the scene scale, "
     << "JSON `witness_max_error`); half the degenerate configurations are near-touching (gaps to ±1e-13 m, "
     << "aligned and nearly aligned rotations, edge–edge and flush face–face contacts). "
     << "Run time " << std::fixed << std::setprecision(1) << report.seconds << " s.\n\n"
     << "**clearance within " << sci(o.tolerance_m)
     << " m of the reference everywhere: " << (report.clearance_within_tolerance() ? "yes" : "NO") << "**\n\n";
  md << "| pair | state | samples | clearance max err (relative to scene scale) | clearance witness err | FCL libccd "
        "max err | >1e-4 | crashes | stalls "
        "| FCL indep max err | >1e-4 | libccd GJK/EPA max err | libccd MPR max err | Bullet max err | >1e-4 | Bullet "
        "witness err | Bullet pair detector max err | >1e-4 | overlap disagreements (ours / FCL / ccd / Bullet) |\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  auto err = [](const EngineStats& s) { return s.samples > 0 ? sci(s.max_abs_error) : std::string("—"); };
  for (auto entry : report.entries) {
    const EngineStats& ours = entry.engine("clearance");
    const EngineStats& lib = entry.engine("fcl_libccd");
    const EngineStats& ind = entry.engine("fcl_indep");
    const EngineStats& gjk = entry.engine("ccd");
    const EngineStats& mpr = entry.engine("ccd_mpr");
    const EngineStats& bt = entry.engine("bullet");
    const EngineStats& btg = entry.engine("bullet_gjk");
    const std::string bt_witness = bt.samples > 0 ? sci(bt.max_witness_error) : std::string("—");
    md << "| " << pair_type_name(entry.type) << " | " << (entry.penetrating ? "penetrating" : "separated") << " | "
       << entry.samples << " | " << err(ours) << " (" << sci(ours.max_rel_error) << ") | "
       << sci(ours.max_witness_error) << " (" << sci(ours.witness_max_error) << ") | " << err(lib) << " | "
       << lib.over_1e4 << " | " << lib.crashes << " | " << lib.stalls << " | " << err(ind) << " | " << ind.over_1e4
       << " | " << err(gjk) << " | " << err(mpr) << " | " << err(bt) << " | " << bt.over_1e4 << " | " << bt_witness
       << " | " << err(btg) << " | " << btg.over_1e4 << " | " << ours.overlap_disagreements << " / "
       << lib.overlap_disagreements << " of " << lib.overlap_samples << " / " << gjk.overlap_disagreements << " of "
       << gjk.overlap_samples << " / " << bt.overlap_disagreements << " of " << bt.overlap_samples << " |\n";
  }
  md << "\n— : no distance to compare (FCL distance is not used with half-spaces; unsigned FCL has no depth; "
        "libccd has no separation distance and no half-space; Bullet has no convex half-space). Bullet columns: "
        "btGjkEpaSolver2::SignedDistance on the cores with the radii taken off, and btGjkPairDetector with its EPA "
        "penetration solver (adapters/bullet).\n\n";
  bool bullet_failed = false;
  for (auto entry : report.entries) {
    for (const char* name : {"bullet", "bullet_gjk"}) {
      const EngineStats& s = entry.engine(name);
      if (s.crashes + s.stalls + s.no_answer == 0) continue;
      if (!bullet_failed) md << "Bullet without an answer (crashes / stalls / no distance):\n\n";
      bullet_failed = true;
      md << "- " << pair_type_name(entry.type) << " " << (entry.penetrating ? "penetrating" : "separated") << " "
         << name << ": " << s.crashes << " / " << s.stalls << " / " << s.no_answer << "\n";
    }
  }
  if (bullet_failed) md << "\n";
  md << "## Worst cases of the other engines\n\n"
     << "Replay one with `clearance validate --seed " << o.seed << " --replay TYPE:INDEX`.\n\n"
     << "| pair | state | engine | index | family | engine distance | reference | error "
        "|\n|---|---|---|---:|---|---:|---:|---:|\n";
  for (auto entry : report.entries) {
    for (const auto& [name, s] : entry.engines) {
      if (s.worst_index < 0 || s.max_abs_error <= kReportedThreshold) continue;
      md << "| " << pair_type_name(entry.type) << " | " << (entry.penetrating ? "penetrating" : "separated") << " | "
         << name << " | " << s.worst_index << " | " << (s.worst_family.empty() ? "random" : s.worst_family) << " | "
         << std::setprecision(9) << std::defaultfloat << s.worst_engine_distance << " | " << s.worst_reference_distance
         << " | " << sci(s.max_abs_error) << " |\n";
    }
  }
  return md.str();
}

namespace {

void describe(std::ostringstream& out, const Shape& s) {
  out << std::setprecision(17);
  if (const auto* sp = std::get_if<Sphere>(&s)) {
    out << "sphere centre (" << sp->p_WC.transpose() << ") radius " << sp->radius;
  } else if (const auto* c = std::get_if<Capsule>(&s)) {
    out << "capsule p (" << c->p_WP.transpose() << ") q (" << c->p_WQ.transpose() << ") radius " << c->radius;
  } else if (const auto* b = std::get_if<Box>(&s)) {
    const Eigen::Quaterniond q(b->X_WB.linear());
    out << "box centre (" << b->X_WB.translation().transpose() << ") quaternion wxyz (" << q.w() << " " << q.x() << " "
        << q.y() << " " << q.z() << ") half extents (" << b->half_extents.transpose() << ")";
  } else {
    const auto& h = std::get<Halfspace>(s);
    out << "halfspace normal (" << h.n_W.transpose() << ") offset " << h.offset;
  }
  out << "\n";
}

}  // namespace

std::string replay_pair(PairType type, std::uint64_t seed, std::uint64_t index) {
  const GeneratedPair pair = generate_pair(type, seed, index);
  std::ostringstream out;
  out << pair_type_name(type) << " seed " << seed << " index " << index << " ("
      << (pair.family[0] ? pair.family : "random") << ")\nA: ";
  describe(out, pair.a);
  out << "B: ";
  describe(out, pair.b);
  const ReferenceResult ref = reference_signed_distance(pair.a, pair.b);
  out << "reference  distance " << static_cast<double>(ref.distance) << "\n";
  const SignedDistanceResult ours = signed_distance(pair.a, pair.b);
  out << "clearance  distance " << ours.distance << " p_WA (" << ours.p_WA.transpose() << ") p_WB ("
      << ours.p_WB.transpose() << ") n (" << ours.n_AB_W.transpose() << ")\n";
  const std::vector<std::pair<Shape, Shape>> one{{pair.a, pair.b}};
  for (auto solver : {fcl_adapter::Solver::kLibccd, fcl_adapter::Solver::kIndep}) {
    FclPoolOptions o;
    o.solver = solver;
    o.signed_distance = solver == fcl_adapter::Solver::kLibccd;
    o.also_collide = true;
    o.workers = 1;
    const FclEvaluation e = evaluate_with_fcl(one, o).front();
    out << (solver == fcl_adapter::Solver::kLibccd ? "fcl_libccd " : "fcl_indep  ");
    switch (e.outcome) {
      case FclOutcome::kOk:
        out << "distance " << e.result.distance;
        break;
      case FclOutcome::kCrash:
        out << "crashed";
        break;
      case FclOutcome::kStall:
        out << "stalled";
        break;
      case FclOutcome::kSkipped:
        out << "distance not offered";
        break;
    }
    if (e.collide_evaluated) out << ", collide " << (e.collide ? "true" : "false");
    out << "\n";
  }
  if (!has_halfspace(type)) {
    for (const auto& [engine, name] :
         {std::pair{PoolEngine::kCcdGjk, "ccd GJK/EPA"}, std::pair{PoolEngine::kCcdMpr, "ccd MPR    "}}) {
      FclPoolOptions o;
      o.engine = engine;
      o.workers = 1;
      const FclEvaluation e = evaluate_with_fcl(one, o).front();
      out << name << " ";
      if (e.outcome == FclOutcome::kCrash) out << "crashed";
      if (e.outcome == FclOutcome::kStall) out << "stalled";
      if (e.collide_evaluated) out << "intersect " << (e.collide ? "true" : "false");
      if (e.outcome == FclOutcome::kOk) out << ", distance " << e.result.distance;
      out << "\n";
    }
    for (const auto& [engine, name] :
         {std::pair{PoolEngine::kBullet, "bullet     "}, std::pair{PoolEngine::kBulletGjk, "bullet_gjk "}}) {
      FclPoolOptions o;
      o.engine = engine;
      o.workers = 1;
      const FclEvaluation e = evaluate_with_fcl(one, o).front();
      out << name;
      if (e.outcome == FclOutcome::kCrash) out << "crashed";
      if (e.outcome == FclOutcome::kStall) out << "stalled";
      if (e.outcome == FclOutcome::kOk) {
        out << "distance " << e.result.distance << " p_WA (" << e.result.p_WA.transpose() << ") p_WB ("
            << e.result.p_WB.transpose() << ") n (" << e.result.n_AB_W.transpose() << ")";
      }
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace clearance::validation
