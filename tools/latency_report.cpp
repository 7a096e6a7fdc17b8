#include "latency_report.h"

#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

#include "bench_support.h"

namespace clearance::tools {
namespace {

using nlohmann::json;

constexpr const char* kCounters[] = {"p50_ns",
                                     "p99_ns",
                                     "p999_ns",
                                     "max_ns",
                                     "minor_faults",
                                     "major_faults",
                                     "voluntary_switches",
                                     "involuntary_switches",
                                     "cycles",
                                     "null_steps"};

std::string us(double ns) {
  if (!std::isfinite(ns)) return "—";
  std::ostringstream s;
  s << std::fixed << std::setprecision(ns < 1e4 ? 2 : (ns < 1e5 ? 1 : 0)) << ns / 1e3;
  return s.str();
}

std::string count(double x) { return std::isfinite(x) ? std::to_string(static_cast<long long>(x)) : "—"; }

std::string ratio(double x) {
  if (!std::isfinite(x)) return "—";
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << x << "×";
  return s.str();
}

}  // namespace

std::optional<LatencyReport> latency_report(const json& raw, const std::string& plot_file) {
  // loop name ("clearance", "null") -> counter -> one value per repetition.
  std::map<std::string, std::map<std::string, std::vector<double>>> samples;
  std::string obstacles;
  for_each_iteration(raw, [&](const json& b, const std::vector<std::string>& parts) {
    if (parts.size() != 3 || parts[0] != "MonitorLatency") return;
    obstacles = parts[2];
    for (const char* c : kCounters) {
      if (b.contains(c) && b[c].is_number()) samples[parts[1]][c].push_back(b[c].get<double>());
    }
  });
  if (samples.empty()) return std::nullopt;

  auto value = [&](const std::string& loop, const char* c) -> double {
    const auto l = samples.find(loop);
    if (l == samples.end()) return NAN;
    const auto v = l->second.find(c);
    return v == l->second.end() || v->second.empty() ? NAN : median(v->second);
  };

  LatencyReport report;
  json loops = json::object();
  std::ostringstream md;
  md << "\n## The loop's worst case (MonitorLatency, " << obstacles << " moving obstacles)\n\n"
     << "Every cycle of the dual-arm loop (move every obstacle, update, minimum of every pair class) timed alone "
        "with steady_clock; `null` is a chain of multiply-adds calibrated to the monitor loop's median, so its "
        "tail is the machine's own jitter. Medians over repetitions; page faults and context switches from "
        "getrusage over the timed cycles.";
  if (raw.contains("context") && raw["context"].contains("load_avg")) {
    md << " Load average when monitor_bench started:";
    for (const auto& l : raw["context"]["load_avg"]) md << " " << std::fixed << std::setprecision(2) << l.get<double>();
    md << ".";
  }
  md << "\n\n"
     << "| loop | cycles | p50 (µs) | p99 (µs) | p99.9 (µs) | max (µs) | p99 / p50 | minor faults | major faults | "
        "voluntary switches | involuntary switches |\n"
     << "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const char* loop : {"clearance", "null"}) {
    if (!samples.count(loop)) continue;
    json j = json::object();
    for (const char* c : kCounters) {
      const double v = value(loop, c);
      j[c] = std::isfinite(v) ? json(v) : json(nullptr);
    }
    loops[loop] = j;
    md << "| " << loop << " | " << count(value(loop, "cycles")) << " | " << us(value(loop, "p50_ns")) << " | "
       << us(value(loop, "p99_ns")) << " | " << us(value(loop, "p999_ns")) << " | " << us(value(loop, "max_ns"))
       << " | " << ratio(value(loop, "p99_ns") / value(loop, "p50_ns")) << " | " << count(value(loop, "minor_faults"))
       << " | " << count(value(loop, "major_faults")) << " | " << count(value(loop, "voluntary_switches")) << " | "
       << count(value(loop, "involuntary_switches")) << " |\n";
  }

  struct Goal {
    std::string what;
    double measured;
    double limit;
  };
  const std::vector<Goal> goals = {
      {"clearance p99 / p50", value("clearance", "p99_ns") / value("clearance", "p50_ns"), kLatencyP99OverP50},
      {"clearance p99.9 / null p99.9", value("clearance", "p999_ns") / value("null", "p999_ns"), kLatencyOverNull},
      {"clearance max / null max", value("clearance", "max_ns") / value("null", "max_ns"), kLatencyOverNull},
  };
  md << "\n| goal | measured | limit | met |\n|---|--:|--:|:-:|\n";
  json g = json::array();
  bool all_met = true;
  for (const Goal& goal : goals) {
    const bool measured = std::isfinite(goal.measured);
    const bool met = measured && goal.measured <= goal.limit;
    all_met = all_met && met;
    md << "| " << goal.what << " | " << ratio(goal.measured) << " | ≤ " << ratio(goal.limit) << " | "
       << (measured ? (met ? "yes" : "**no**") : "—") << " |\n";
    g.push_back({{"goal", goal.what},
                 {"measured", measured ? json(goal.measured) : json(nullptr)},
                 {"limit", goal.limit},
                 {"met", measured ? json(met) : json(nullptr)}});
  }
  // What the counters say about an excess over the null loop.
  const double fault_excess = value("clearance", "minor_faults") + value("clearance", "major_faults") -
                              value("null", "minor_faults") - value("null", "major_faults");
  const double switch_excess = value("clearance", "involuntary_switches") - value("null", "involuntary_switches");
  md << "\nPage faults during the timed cycles: "
     << count(value("clearance", "minor_faults") + value("clearance", "major_faults")) << " (monitor) against "
     << count(value("null", "minor_faults") + value("null", "major_faults")) << " (null); involuntary context switches "
     << count(value("clearance", "involuntary_switches")) << " against " << count(value("null", "involuntary_switches"))
     << ". ";
  if (std::isfinite(fault_excess) && fault_excess > 0) {
    md << "The monitor's extra page faults are a cause of its tail. ";
  }
  if (std::isfinite(switch_excess) && switch_excess > 0) {
    md << "Preemptions (involuntary switches) hit both loops; a cycle that is preempted waits a scheduler slice "
          "(milliseconds), which is what p99.9 and max measure on a shared machine. ";
  }
  md << "The obstacle tree is never rebuilt during a move (monitor.h: bounded AVL edits), so rebuilds are no "
        "source.\n\n![latency histogram]("
     << plot_file << ")\n";

  report.summary = {{"obstacles", obstacles}, {"loops", loops}, {"goals", g}, {"all_goals_met", all_met}};
  report.markdown = md.str();
  report.all_goals_met = all_met;
  return report;
}

}  // namespace clearance::tools
