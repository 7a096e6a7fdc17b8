// `clearance bench`: runs kernel_bench and monitor_bench, summarises them
// against the speed goals and writes JSON, Markdown and charts;
// `--latency` runs only the monitor loop's latency rows and their histogram.
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "bench_support.h"
#include "clearance/validation/generators.h"
#include "commands.h"
#include "data_paths.h"
#include "latency_report.h"
#include "monitor_report.h"

extern char** environ;

namespace clearance::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct BenchArgs {
  std::string json_path;
  std::string markdown_path;
  std::string plots_dir;
  double min_time_s = 0.0;  // 0: kernel_bench's default
  std::string filter;
  int repetitions = 3;
  std::string kernel_bench;   // empty: next to this executable
  std::string monitor_bench;  // empty: next to this executable
  std::string monitor_filter;
  bool skip_monitor = false;
  std::string python = "/usr/bin/python3";
  bool check_goals = false;
  bool latency = false;
};

/// Engines in table order; engine names are kernel_bench's.
const std::array<const char*, 9> kEngineOrder = {
    "clearance", "clearance_variant", "fcl_libccd", "fcl_indep", "fcl_collide",
    "ccd",       "ccd_mpr",           "bullet",     "bullet_gjk"};
const char* const kStates[] = {"separated", "penetrating"};

/// A speed goal of the issue: clearance at least `ratio` times faster than
/// `versus` on the same pairs, in one run.
struct Goal {
  std::string versus;
  double ratio;
  std::string why;
};

bool is_halfspace_pair(const std::string& pair) { return pair.find("halfspace") != std::string::npos; }

std::vector<Goal> goals_for(const std::string& pair, const std::string& state) {
  std::vector<Goal> goals;
  const bool hard_pair = pair == "capsule-box" || pair == "box-box";
  if (is_halfspace_pair(pair)) {
    // FCL's distance is unusable on half-spaces (see fcl_adapter.h): its
    // collide() is the stand-in for the "5x FCL unsigned distance" goal.
    goals.push_back(
        {"fcl_collide", 5.0, "every pair >= 5x FCL (collide stands in: FCL distance unusable on half-spaces)"});
  } else {
    goals.push_back({"fcl_indep", hard_pair ? 30.0 : 5.0,
                     hard_pair ? "capsule-box and box-box >= 30x FCL unsigned distance"
                               : "every pair >= 5x FCL unsigned distance"});
    if (state == "penetrating")
      goals.push_back({"fcl_libccd", 100.0, "penetrating signed distance >= 100x FCL signed path"});
  }
  return goals;
}

/// Medians over the repetitions of one case.
struct EngineResult {
  double cpu_ns = NAN;
  double real_ns = NAN;
  double ns_per_query = NAN;  // kernel_bench's own loop timing
  int repetitions = 0;
  double pool = NAN;
  double screened = NAN;
  double fcl_dropped = NAN;
  double nan_results = NAN;
};

struct CaseKey {
  std::string pair, state;
  bool operator<(const CaseKey& o) const { return std::tie(pair, state) < std::tie(o.pair, o.state); }
};

struct Parsed {
  std::map<CaseKey, std::map<std::string, EngineResult>> cases;
  std::vector<std::string> errors;  // "name: message"
};

double counter(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

Parsed parse_benchmarks(const json& raw) {
  struct Samples {
    std::vector<double> cpu, real, per_query;
    json last;
  };
  std::map<std::string, Samples> by_name;
  Parsed parsed;
  for (const auto& b : raw.at("benchmarks")) {
    const std::string name = b.value("run_name", b.value("name", ""));
    if (b.value("error_occurred", false)) {
      parsed.errors.push_back(name + ": " + b.value("error_message", "(no message)"));
      continue;
    }
    if (b.value("run_type", "iteration") != "iteration") continue;  // we take our own medians
    const std::string unit = b.value("time_unit", "ns");
    // kernel_bench runs the whole pool in each iteration.
    const double pool = counter(b, "pool");
    const double per_iteration = std::isfinite(pool) && pool > 0 ? pool : 1.0;
    auto& s = by_name[name];
    s.cpu.push_back(to_ns(b.at("cpu_time").get<double>(), unit) / per_iteration);
    s.real.push_back(to_ns(b.at("real_time").get<double>(), unit) / per_iteration);
    const double q = counter(b, "ns_per_query");
    if (std::isfinite(q)) s.per_query.push_back(q);
    s.last = b;
  }
  for (auto& [name, s] : by_name) {
    // Kernel/<pair>/<state>/<engine>
    const std::vector<std::string> parts = name_parts(name);
    if (parts.size() != 4 || parts[0] != "Kernel") continue;
    EngineResult r;
    r.cpu_ns = median(s.cpu);
    r.real_ns = median(s.real);
    if (!s.per_query.empty()) r.ns_per_query = median(s.per_query);
    r.repetitions = static_cast<int>(s.cpu.size());
    r.pool = counter(s.last, "pool");
    r.screened = counter(s.last, "screened");
    r.fcl_dropped = counter(s.last, "fcl_dropped");
    r.nan_results = counter(s.last, "nan_results");
    parsed.cases[{parts[1], parts[2]}][parts[3]] = r;
  }
  return parsed;
}

/// Cases in the project's pair order, then any unknown pair names.
std::vector<CaseKey> ordered_cases(const Parsed& parsed) {
  std::vector<CaseKey> order;
  for (const auto type : validation::kAllPairTypes)
    for (const char* state : kStates) {
      const CaseKey k{validation::pair_type_name(type), state};
      if (parsed.cases.count(k)) order.push_back(k);
    }
  for (const auto& [k, _] : parsed.cases)
    if (std::find_if(order.begin(), order.end(), [&](const CaseKey& o) { return !(o < k) && !(k < o); }) == order.end())
      order.push_back(k);
  return order;
}

std::vector<std::string> engines_present(const Parsed& parsed) {
  std::vector<std::string> engines;
  for (const char* e : kEngineOrder)
    for (const auto& [_, m] : parsed.cases)
      if (m.count(e)) {
        engines.push_back(e);
        break;
      }
  for (const auto& [_, m] : parsed.cases)
    for (const auto& [e, r] : m)
      if (std::find(engines.begin(), engines.end(), e) == engines.end()) engines.push_back(e);
  return engines;
}

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

struct GoalResult {
  CaseKey key;
  Goal goal;
  std::optional<double> measured;  // nothing: an engine was not timed
  bool met() const { return measured && *measured >= goal.ratio; }
};

json summary_json(const Parsed& parsed, const std::vector<GoalResult>& goals, const json& raw, const BenchArgs& args,
                  const std::string& kernel_bench) {
  json out;
  out["generator"] = "clearance bench";
  out["kernel_bench"] = kernel_bench;
  out["settings"] = {{"repetitions", args.repetitions},
                     {"statistic", "median over repetitions of CPU time per query"},
                     {"min_time_s", args.min_time_s > 0 ? json(args.min_time_s) : json(nullptr)},
                     {"filter", args.filter}};
  out["context"] = raw.value("context", json::object());
  json cases = json::array();
  for (const auto& key : ordered_cases(parsed)) {
    const auto& engines = parsed.cases.at(key);
    json c = {{"pair", key.pair}, {"state", key.state}};
    json e = json::object();
    for (const auto& [name, r] : engines) {
      e[name] = {{"ns_per_query", number_or_null(r.cpu_ns)},
                 {"real_ns_per_query", number_or_null(r.real_ns)},
                 {"loop_ns_per_query", number_or_null(r.ns_per_query)},
                 {"repetitions", r.repetitions},
                 {"pool", number_or_null(r.pool)},
                 {"screened", number_or_null(r.screened)},
                 {"fcl_dropped", number_or_null(r.fcl_dropped)},
                 {"nan_results", number_or_null(r.nan_results)}};
    }
    c["engines"] = e;
    json speedup = json::object();
    if (engines.count("clearance")) {
      const double ours = engines.at("clearance").cpu_ns;
      for (const auto& [name, r] : engines)
        if (name != "clearance") speedup[name] = number_or_null(r.cpu_ns / ours);
    }
    c["speedup_over"] = speedup;
    if (const auto it = engines.find("clearance"); it != engines.end()) {
      c["pool"] = number_or_null(it->second.pool);
      c["screened"] = number_or_null(it->second.screened);
      c["fcl_dropped"] = number_or_null(it->second.fcl_dropped);
    }
    cases.push_back(c);
  }
  out["cases"] = cases;
  json g = json::array();
  std::size_t met = 0, measured = 0;
  for (const auto& r : goals) {
    g.push_back({{"pair", r.key.pair},
                 {"state", r.key.state},
                 {"versus", r.goal.versus},
                 {"goal_ratio", r.goal.ratio},
                 {"goal", r.goal.why},
                 {"measured_ratio", r.measured ? json(*r.measured) : json(nullptr)},
                 {"met", r.measured ? json(r.met()) : json(nullptr)}});
    measured += r.measured ? 1 : 0;
    met += r.met() ? 1 : 0;
  }
  out["goals"] = g;
  out["goals_measured"] = measured;
  out["goals_met"] = met;
  out["all_goals_met"] = measured == goals.size() && met == goals.size();
  out["errors"] = parsed.errors;
  return out;
}

std::string fmt(double x, int precision) {
  if (!std::isfinite(x)) return "—";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << x;
  return s.str();
}
std::string fmt_ns(double ns) { return fmt(ns, ns < 100 ? 1 : 0); }
std::string fmt_count(double x) { return std::isfinite(x) ? std::to_string(static_cast<long long>(x)) : "—"; }

std::string markdown(const Parsed& parsed, const std::vector<GoalResult>& goals, const json& raw,
                     const BenchArgs& args) {
  const auto order = ordered_cases(parsed);
  const auto engines = engines_present(parsed);
  const json ctx = raw.value("context", json::object());
  std::ostringstream md;
  md << "# clearance kernel benchmark\n\n";
  md << "- host: " << ctx.value("host_name", "?") << ", " << ctx.value("num_cpus", 0) << " CPUs at "
     << ctx.value("mhz_per_cpu", 0) << " MHz, CPU scaling "
     << (ctx.value("cpu_scaling_enabled", false) ? "enabled" : "disabled") << ", load average";
  for (const auto& l : ctx.value("load_avg", json::array())) md << " " << fmt(l.get<double>(), 2);
  md << "\n- date: " << ctx.value("date", "?") << "; clearance build: " << ctx.value("clearance_build_type", "?")
     << " (asserts " << ctx.value("clearance_asserts", "?")
     << "); Debian's libbenchmark build: " << ctx.value("library_build_type", "?") << "\n";
  md << "- pose pools: generate_pair seed " << ctx.value("pool_seed", "?") << ", up to " << ctx.value("pool_size", "?")
     << " non-degenerate pairs per row, FCL screen limit " << ctx.value("fcl_screen_timeout_s", "?") << " s per pair\n";
  md << "- statistic: median over " << args.repetitions
     << " repetitions of CPU time per query (ns); every engine of a row is timed on the same pose pool, "
        "pairs on which FCL crashed or stalled dropped for all engines\n";
  if (!args.filter.empty()) md << "- filter: `" << args.filter << "`\n";
  md << "\n## Time per query (ns)\n\n| pair | state | pool | FCL-dropped |";
  for (const auto& e : engines) md << " " << e << " |";
  md << "\n|---|---|--:|--:|";
  for (std::size_t i = 0; i < engines.size(); ++i) md << "--:|";
  md << "\n";
  for (const auto& k : order) {
    const auto& m = parsed.cases.at(k);
    const EngineResult& any = m.count("clearance") ? m.at("clearance") : m.begin()->second;
    md << "| " << k.pair << " | " << k.state << " | " << fmt_count(any.pool) << " | " << fmt_count(any.fcl_dropped)
       << " of " << fmt_count(any.screened) << " |";
    for (const auto& e : engines) md << " " << (m.count(e) ? fmt_ns(m.at(e).cpu_ns) : "—") << " |";
    md << "\n";
  }

  md << "\n## Speed-up of clearance (engine time / clearance time)\n\n| pair | state |";
  std::vector<std::string> others;
  for (const auto& e : engines)
    if (e != "clearance") others.push_back(e);
  for (const auto& e : others) md << " × " << e << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < others.size(); ++i) md << "--:|";
  md << "\n";
  for (const auto& k : order) {
    const auto& m = parsed.cases.at(k);
    md << "| " << k.pair << " | " << k.state << " |";
    for (const auto& e : others) {
      const bool ok = m.count(e) && m.count("clearance");
      md << " " << (ok ? fmt(m.at(e).cpu_ns / m.at("clearance").cpu_ns, 1) : "—") << " |";
    }
    md << "\n";
  }

  std::size_t met = 0, measured = 0;
  md << "\n## Goals (ratios within this run)\n\n| pair | state | versus | goal | measured | met |\n"
        "|---|---|---|--:|--:|:-:|\n";
  for (const auto& g : goals) {
    measured += g.measured ? 1 : 0;
    met += g.met() ? 1 : 0;
    md << "| " << g.key.pair << " | " << g.key.state << " | " << g.goal.versus << " | ≥ " << fmt(g.goal.ratio, 0)
       << "× | " << (g.measured ? fmt(*g.measured, 1) + "×" : "not timed") << " | "
       << (g.measured ? (g.met() ? "yes" : "**no**") : "—") << " |\n";
  }
  md << "\n" << met << " of " << goals.size() << " goals met";
  if (measured < goals.size()) md << " (" << goals.size() - measured << " not timed in this run)";
  md << ". Goals: every pair ≥ 5× FCL unsigned distance (fcl_indep; fcl_collide for half-space pairs, where FCL "
        "distance is unusable); capsule-box and box-box ≥ 30×; penetrating ≥ 100× FCL's signed path "
        "(fcl_libccd).\n";
  bool any_nan = false;
  for (const auto& k : order)
    for (const auto& [e, r] : parsed.cases.at(k))
      if (std::isfinite(r.nan_results) && r.nan_results > 0) {
        if (!any_nan) md << "\n## NaN answers on the pool\n\n";
        any_nan = true;
        md << "- " << k.pair << "/" << k.state << "/" << e << ": " << fmt_count(r.nan_results) << " of "
           << fmt_count(r.pool) << "\n";
      }
  if (!parsed.errors.empty()) {
    md << "\n## Cases that failed\n\n";
    for (const auto& e : parsed.errors) md << "- " << e << "\n";
  }
  return md.str();
}

constexpr const char* kMonitorPlot = "monitor_loop.png";
constexpr const char* kLatencyPlot = "monitor_latency.png";
constexpr const char* kLatencyHistogram = "monitor_latency_histogram.json";

struct LargeRobotReport {
  json summary;
  std::string markdown;
};

/// The LargeRobotLoop/<engine>/<obstacles> rows: median CPU time per loop
/// (µs) of each engine and FCL's time over ours; nothing when none ran.
std::optional<LargeRobotReport> large_robot_report(const json& raw) {
  std::map<int, std::map<std::string, std::vector<double>>> us;  // obstacles -> engine -> samples
  std::map<int, double> pairs;
  for_each_iteration(raw, [&](const json& b, const std::vector<std::string>& parts) {
    if (parts.size() != 3 || parts[0] != "LargeRobotLoop") return;
    const int obstacles = std::stoi(parts[2]);
    us[obstacles][parts[1]].push_back(cpu_ns(b) / 1e3);
    if (b.contains("robot_pairs")) pairs[obstacles] = b["robot_pairs"].get<double>();
  });
  if (us.empty()) return std::nullopt;
  LargeRobotReport r;
  std::ostringstream md;
  md << "\n## The loop for a large robot (LargeRobotLoop)\n\n"
     << "A generated robot of 100 links (monitor_bench's large_robot_urdf: two 49-link capsule arms on a torso "
        "lift); median CPU time per loop (update and the minimum of every pair class).\n\n"
     << "| obstacles | checked robot pairs | clearance (µs) | FCL mirror (µs) | FCL / clearance |\n"
     << "|--:|--:|--:|--:|--:|\n";
  json rows = json::array();
  for (const auto& [obstacles, engines] : us) {
    const double ours = engines.count("clearance") ? median(engines.at("clearance")) : NAN;
    const double fcl = engines.count("fcl") ? median(engines.at("fcl")) : NAN;
    const double n = pairs.count(obstacles) ? pairs.at(obstacles) : NAN;
    md << "| " << obstacles << " | " << fmt_count(n) << " | " << fmt(ours, 1) << " | " << fmt(fcl, 1) << " | "
       << fmt(fcl / ours, 1) << " |\n";
    rows.push_back({{"obstacles", obstacles},
                    {"robot_pairs", number_or_null(n)},
                    {"clearance_us", number_or_null(ours)},
                    {"fcl_us", number_or_null(fcl)},
                    {"fcl_over_clearance", number_or_null(fcl / ours)}});
  }
  r.summary = rows;
  r.markdown = md.str();
  return r;
}

/// The Batch/<pair>/<count>/<engine> rows of kernel_bench: median CPU ns per
/// pair (items = pairs) of the batch call, the scalar loop and FCL, with
/// the goals (ns per pair at the largest count); nothing when none
/// ran.
std::optional<LargeRobotReport> batch_report(const json& raw) {
  std::map<std::string, std::map<long, std::map<std::string, std::vector<double>>>> ns;  // pair -> count -> engine
  for_each_iteration(raw, [&](const json& b, const std::vector<std::string>& parts) {
    const double pairs = counter(b, "pairs");
    if (parts.size() != 4 || parts[0] != "Batch" || !(pairs > 0)) return;
    ns[parts[1]][std::stol(parts[2])][parts[3]].push_back(cpu_ns(b) / pairs);
  });
  if (ns.empty()) return std::nullopt;
  const std::map<std::string, double> goals = {{"sphere-sphere", 1.0},
                                               {"sphere-capsule", 1.0},
                                               {"capsule-capsule", 2.0},
                                               {"capsule-capsule-pairs", 2.0},
                                               {"capsule-box", 6.0}};
  const std::string target =
      raw.contains("context") ? raw["context"].value("batch_target", std::string("?")) : std::string("?");
  LargeRobotReport r;
  std::ostringstream md;
  md << "\n## Batched kernels (Batch)\n\n"
     << "One shape against `count` primitives (batch_distances), or `count` independent pairs (-pairs), on the "
        "instruction set "
     << target << "; median CPU ns per pair.\n\n"
     << "| pair | count | batch | scalar loop | FCL | scalar / batch | FCL / batch | goal | met |\n"
     << "|---|--:|--:|--:|--:|--:|--:|--:|---|\n";
  json rows = json::array();
  for (const auto& [pair, counts] : ns) {
    for (const auto& [count, engines] : counts) {
      const auto med = [&](const char* e) { return engines.count(e) ? median(engines.at(e)) : NAN; };
      const double batch = med("clearance"), scalar = med("clearance_scalar"), fcl = med("fcl");
      const bool has_goal = goals.count(pair) > 0 && count == counts.rbegin()->first;
      const double goal = has_goal ? goals.at(pair) : NAN;
      md << "| " << pair << " | " << count << " | " << fmt(batch, 2) << " | " << fmt(scalar, 2) << " | " << fmt(fcl, 1)
         << " | " << fmt(scalar / batch, 1) << " | " << fmt(fcl / batch, 0) << " | "
         << (has_goal ? "<= " + fmt(goal, 0) : "") << " | " << (has_goal ? (batch <= goal ? "yes" : "no") : "")
         << " |\n";
      rows.push_back({{"pair", pair},
                      {"count", count},
                      {"clearance_ns_per_pair", number_or_null(batch)},
                      {"scalar_ns_per_pair", number_or_null(scalar)},
                      {"fcl_ns_per_pair", number_or_null(fcl)},
                      {"goal_ns_per_pair", number_or_null(goal)}});
    }
  }
  r.summary = {{"target", target}, {"rows", rows}};
  r.markdown = md.str();
  return r;
}

/// The perceived-obstacle rows: PointCloud/<engine>/<points> and
/// Octomap/<engine>/<leaves> (median CPU time per loop, µs, FCL's over
/// ours) and OctomapBuild/<leaves> (ms); nothing when none ran. Goals
/// (issue on perception): the loop against 10^5 points at most 20 µs,
/// against an OctoMap at least 50x faster than FCL's OcTree, a map loaded
/// and built in at most 50 ms.
std::optional<LargeRobotReport> perception_report(const json& raw) {
  // kind -> size -> engine -> samples
  std::map<std::string, std::map<long, std::map<std::string, std::vector<double>>>> us;
  for_each_iteration(raw, [&](const json& b, const std::vector<std::string>& parts) {
    const double t = cpu_ns(b) / 1e3;
    if (parts.size() == 3 && (parts[0] == "PointCloud" || parts[0] == "Octomap")) {
      us[parts[0]][std::stol(parts[2])][parts[1]].push_back(t);
    } else if (parts.size() == 2 && parts[0] == "OctomapBuild") {
      us[parts[0]][std::stol(parts[1])]["clearance"].push_back(t);
    }
  });
  if (us.empty()) return std::nullopt;
  LargeRobotReport r;
  std::ostringstream md;
  json summary = json::object();
  md << "\n## Perceived obstacles (PointCloud, Octomap)\n\n"
     << "The dual-arm mobile manipulator's loop (update and the minimum of every pair class) against a scanned "
        "room: a point cloud (1 cm spheres) or the OcTree of the scan (5 cm leaves, each a box); median CPU time "
        "per loop. FCL: the points as spheres in the FclMonitor mirror, or FCL's OcTree distance per element.\n\n"
     << "| obstacles | size | clearance (µs) | FCL (µs) | FCL / clearance | goal |\n|---|--:|--:|--:|--:|---|\n";
  for (const char* kind : {"PointCloud", "Octomap"}) {
    json rows = json::array();
    if (!us.count(kind)) continue;
    for (const auto& [size, engines] : us.at(kind)) {
      const double ours = engines.count("clearance") ? median(engines.at("clearance")) : NAN;
      const double fcl = engines.count("fcl") ? median(engines.at("fcl")) : NAN;
      std::string goal;
      if (std::string(kind) == "PointCloud" && size == 100000)
        goal = ours <= 20.0 ? "<= 20 µs: met" : "<= 20 µs: not met";
      if (std::string(kind) == "Octomap") goal = fcl / ours >= 50.0 ? ">= 50x: met" : ">= 50x: not met";
      md << "| " << (std::string(kind) == "PointCloud" ? "points" : "OctoMap leaves") << " | " << size << " | "
         << fmt(ours, 1) << " | " << fmt(fcl, 1) << " | " << fmt(fcl / ours, 1) << " | " << goal << " |\n";
      rows.push_back({{"size", size},
                      {"clearance_us", number_or_null(ours)},
                      {"fcl_us", number_or_null(fcl)},
                      {"fcl_over_clearance", number_or_null(fcl / ours)}});
    }
    summary[kind] = rows;
  }
  if (us.count("OctomapBuild")) {
    json rows = json::array();
    md << "\nLoading a map's .bt file and building its ShapeSet (goal <= 50 ms):\n\n| leaves | ms |\n|--:|--:|\n";
    for (const auto& [size, engines] : us.at("OctomapBuild")) {
      const double ms = median(engines.at("clearance")) / 1e3;
      md << "| " << size << " | " << fmt(ms, 1) << " |\n";
      rows.push_back({{"leaves", size}, {"ms", number_or_null(ms)}});
    }
    summary["OctomapBuild"] = rows;
  }
  r.summary = summary;
  r.markdown = md.str();
  return r;
}

struct MonitorRun {
  std::optional<MonitorReport> monitor;         // nothing when no monitor row ran (--latency)
  std::optional<LargeRobotReport> large_robot;  // nothing when no LargeRobotLoop row ran
  std::optional<LargeRobotReport> perception;   // nothing when no perceived-obstacle row ran
  std::optional<LatencyReport> latency;         // nothing when no MonitorLatency row ran
};

/// Runs monitor_bench with `filter` (the latency histograms written into the
/// plots folder) and summarises it; nothing (reason on stderr) if it cannot
/// run.
std::optional<MonitorRun> run_monitor_bench(const BenchArgs& args, const std::string& filter, bool with_monitor) {
  const fs::path program =
      args.monitor_bench.empty() ? sibling_executable("monitor_bench") : fs::path(args.monitor_bench);
  if (!fs::is_regular_file(program) || access(program.c_str(), X_OK) != 0) {
    std::cerr << "clearance bench: monitor_bench not found (or not executable) at " << program.string()
              << "\n  build the target monitor_bench, pass --monitor-bench PATH, or --skip-monitor\n";
    return std::nullopt;
  }
  const std::string histogram = (fs::path(args.plots_dir) / kLatencyHistogram).string();
  const std::optional<json> raw = run_google_benchmark(program.string(), args.repetitions, args.min_time_s, filter,
                                                       {"--latency_histogram=" + histogram});
  if (!raw) return std::nullopt;
  MonitorRun out;
  if (with_monitor) out.monitor = monitor_report(*raw, kMonitorPlot);
  out.large_robot = large_robot_report(*raw);
  out.perception = perception_report(*raw);
  out.latency = latency_report(*raw, kLatencyPlot);
  return out;
}

/// The latency histogram PNG from the histogram JSON monitor_bench wrote;
/// false (reason on stderr) if plotting failed.
bool plot_latency(const BenchArgs& args) {
  const fs::path script = tool_script("plot_bench.py");
  const fs::path histogram = fs::path(args.plots_dir) / kLatencyHistogram;
  const fs::path png = fs::path(args.plots_dir) / kLatencyPlot;
  if (const auto failure = run_program({args.python, script.string(), "--latency", histogram.string(), png.string()})) {
    std::cerr << "clearance bench: latency plot failed: " << *failure << "\n";
    return false;
  }
  std::cout << "clearance bench: wrote " << png.string() << "\n";
  return true;
}

void create_plots_dir(const BenchArgs& args) {
  std::error_code ec;
  fs::create_directories(args.plots_dir, ec);
  if (ec) throw std::runtime_error("cannot create " + args.plots_dir + ": " + ec.message());
}

/// `clearance bench --latency`: the MonitorLatency rows alone.
int run_latency(const BenchArgs& args) {
  if (args.repetitions < 1) throw std::invalid_argument("--repetitions must be >= 1");
  create_plots_dir(args);
  const std::optional<MonitorRun> ran =
      run_monitor_bench(args, args.monitor_filter.empty() ? "^MonitorLatency/" : args.monitor_filter, false);
  if (!ran) return 1;
  if (!ran->latency) {
    std::cerr << "clearance bench: no MonitorLatency/<loop>/<obstacles> row ran\n";
    return 1;
  }
  json summary = {{"generator", "clearance bench --latency"}, {"latency", ran->latency->summary}};
  const std::string md = "# clearance monitor latency\n" + ran->latency->markdown;
  write_file(args.json_path, summary.dump(2) + "\n");
  write_file(args.markdown_path, md);
  std::cout << "\n" << md << "\n";
  int status = plot_latency(args) ? 0 : 1;
  std::cout << "clearance bench: wrote " << args.json_path << ", " << args.markdown_path << "\n";
  if (args.check_goals && status == 0 && !ran->latency->all_goals_met) {
    std::cerr << "clearance bench: not every latency goal is met\n";
    status = 3;
  }
  return status;
}

int run(const BenchArgs& args) {
  if (args.latency) return run_latency(args);
  const fs::path kernel_bench =
      args.kernel_bench.empty() ? sibling_executable("kernel_bench") : fs::path(args.kernel_bench);
  if (!fs::is_regular_file(kernel_bench) || access(kernel_bench.c_str(), X_OK) != 0) {
    std::cerr << "clearance bench: kernel_bench not found (or not executable) at " << kernel_bench.string()
              << "\n  build it: configure with -DCLEARANCE_BUILD_BENCHMARKS=ON and build the target kernel_bench,"
                 " or pass --kernel-bench PATH\n";
    return 2;
  }
  if (args.repetitions < 1) throw std::invalid_argument("--repetitions must be >= 1");

  const std::optional<json> ran =
      run_google_benchmark(kernel_bench.string(), args.repetitions, args.min_time_s, args.filter);
  if (!ran) return 1;
  const json& raw = *ran;
  const Parsed parsed = parse_benchmarks(raw);
  if (parsed.cases.empty() && parsed.errors.empty()) {
    std::cerr << "clearance bench: no Kernel/<pair>/<state>/<engine> case ran"
              << (args.filter.empty() ? "" : " (check --filter '" + args.filter + "')") << "\n";
    return 1;
  }

  std::vector<GoalResult> goals;
  for (const auto& key : ordered_cases(parsed)) {
    const auto& m = parsed.cases.at(key);
    for (const auto& g : goals_for(key.pair, key.state)) {
      GoalResult r{key, g, std::nullopt};
      if (m.count("clearance") && m.count(g.versus)) r.measured = m.at(g.versus).cpu_ns / m.at("clearance").cpu_ns;
      goals.push_back(r);
    }
  }

  json summary = summary_json(parsed, goals, raw, args, kernel_bench.string());
  std::string md = markdown(parsed, goals, raw, args);
  if (const std::optional<LargeRobotReport> batch = batch_report(raw)) {
    summary["batch"] = batch->summary;
    md += batch->markdown;
  }
  int status = 0;
  create_plots_dir(args);
  const std::optional<MonitorRun> monitor_run =
      args.skip_monitor ? std::nullopt : run_monitor_bench(args, args.monitor_filter, true);
  const std::optional<MonitorReport> monitor = monitor_run ? monitor_run->monitor : std::nullopt;
  const std::optional<LatencyReport> latency = monitor_run ? monitor_run->latency : std::nullopt;
  if (monitor) {
    summary["monitor"] = monitor->summary;
    md += monitor->markdown;
  } else if (!args.skip_monitor) {
    status = 1;
  }
  if (monitor_run && monitor_run->large_robot) {
    summary["large_robot_loop"] = monitor_run->large_robot->summary;
    md += monitor_run->large_robot->markdown;
  }
  if (monitor_run && monitor_run->perception) {
    summary["perception"] = monitor_run->perception->summary;
    md += monitor_run->perception->markdown;
  }
  if (latency) {
    summary["latency"] = latency->summary;
    md += latency->markdown;
  }
  write_file(args.json_path, summary.dump(2) + "\n");
  write_file(args.markdown_path, md);
  std::cout << "\n" << md << "\n";

  const fs::path script = tool_script("plot_bench.py");
  const fs::path png = fs::path(args.plots_dir) / "kernel_bench.png";
  const fs::path speedup_png = fs::path(args.plots_dir) / "kernel_bench_speedup.png";
  bool plotted = false;
  if (!fs::is_regular_file(script)) {
    std::cerr << "clearance bench: plotting script not found at " << script.string() << "\n";
    status = 1;
  } else if (const auto failure =
                 run_program({args.python, script.string(), args.json_path, png.string(), speedup_png.string()})) {
    std::cerr << "clearance bench: plotting failed: " << *failure << " (needs matplotlib for " << args.python << ")\n";
    status = 1;
  } else {
    plotted = true;
  }

  const fs::path monitor_script = tool_script("plot_monitor.py");
  const fs::path monitor_png = fs::path(args.plots_dir) / kMonitorPlot;
  bool monitor_plotted = false;
  if (monitor) {
    if (const auto failure =
            run_program({args.python, monitor_script.string(), args.json_path, monitor_png.string()})) {
      std::cerr << "clearance bench: monitor plot failed: " << *failure << "\n";
      status = 1;
    } else {
      monitor_plotted = true;
    }
  }

  if (latency && !plot_latency(args)) status = 1;
  const fs::path perception_png = fs::path(args.plots_dir) / "perception_loop.png";
  if (monitor_run && monitor_run->perception) {
    if (const auto failure =
            run_program({args.python, script.string(), "--perception", args.json_path, perception_png.string()})) {
      std::cerr << "clearance bench: perception plot failed: " << *failure << "\n";
      status = 1;
    } else {
      std::cout << "clearance bench: wrote " << perception_png.string() << "\n";
    }
  }

  std::cout << "clearance bench: wrote " << args.json_path << ", " << args.markdown_path;
  if (plotted) std::cout << ", " << png.string() << ", " << speedup_png.string();
  if (monitor_plotted) std::cout << ", " << monitor_png.string();
  std::cout << "\n";
  if (!parsed.errors.empty()) {
    std::cerr << "clearance bench: " << parsed.errors.size() << " case(s) failed:\n";
    for (const auto& e : parsed.errors) std::cerr << "  " << e << "\n";
    status = 1;
  }
  if (args.check_goals && status == 0 &&
      (!summary.at("all_goals_met").get<bool>() || (monitor && !monitor->all_goals_met))) {
    std::cerr << "clearance bench: not every goal is met\n";
    status = 3;
  }
  return status;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time the kernels and the monitor against FCL and libccd (runs kernel_bench and monitor_bench)");
  cmd->add_option("--json", args->json_path, "Summary JSON to write")->required();
  cmd->add_option("--markdown", args->markdown_path, "Markdown report to write")->required();
  cmd->add_option("--plots", args->plots_dir, "Folder for the PNG bar charts (created)")->required();
  cmd->add_option("--min-time", args->min_time_s, "Minimum seconds per case and repetition (kernel_bench default 0.5)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--filter", args->filter,
                  "Regex on case names Kernel/<pair>/<state>/<engine> and Batch/<pair>/<count>/<engine>");
  cmd->add_option("--repetitions", args->repetitions, "Repetitions per case; medians are reported")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--kernel-bench", args->kernel_bench, "kernel_bench executable (default: next to clearance)");
  cmd->add_option("--monitor-bench", args->monitor_bench, "monitor_bench executable (default: next to clearance)");
  cmd->add_option(
      "--monitor-filter", args->monitor_filter,
      "Regex on monitor case names Seed/<operation>/<engine>, MonitorLoop/<engine>/<obstacles>, "
      "LargeRobotLoop/<engine>/<obstacles>, MonitorLatency/<loop>/<obstacles>, PointCloud/<engine>/<points>, "
      "Octomap/<engine>/<leaves>, OctomapBuild/<leaves>");
  cmd->add_flag("--skip-monitor", args->skip_monitor, "Time the kernels only");
  cmd->add_option("--python", args->python, "Python with matplotlib for the charts");
  cmd->add_flag("--check-goals", args->check_goals, "Exit with status 3 when a speed goal is not met");
  cmd->add_flag("--latency", args->latency,
                "Only the monitor loop's latency distribution (MonitorLatency rows of monitor_bench, 10^6 cycles "
                "each) and its histogram PNG");
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace clearance::tools
