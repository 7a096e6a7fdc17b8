#include "monitor_report.h"

#include <array>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

#include "bench_support.h"

namespace clearance::tools {
namespace {

using nlohmann::json;

// The published table of the system we grow from (Intel i5-7200U), in
// microseconds; its loop is update + distance to obstacles + own links.
struct SeedRow {
  const char* operation;
  const char* label;
  double seed_us;
};
constexpr std::array<SeedRow, 6> kSeedTable = {{
    {"initialise", "initialise arm and monitor", 1040.0},
    {"add_obstacle", "add an obstacle", 2.76},
    {"update_pose", "update pose", 128.7},
    {"distance_to_obstacles", "distance to obstacle", 260.0},
    {"distance_to_own_links", "distance to own links", 1992.0},
    {"loop", "whole loop (update + all pair classes)", 2400.0},
}};
constexpr std::array<int, 5> kObstacleCounts = {1, 10, 100, 1000, 10000};
// Goals: the seed loop under 1/1000 of the seed's; FCL mirror at least this
// many times slower at 100 obstacles; 10,000 obstacles at most this many
// times the cost of 100.
constexpr double kSeedLoopFraction = 1e-3;
constexpr double kFclRatioAt100 = 20.0;
constexpr double kScalingLimit = 10.0;

// Three significant figures without exponents: 2400, 129, 2.54, 0.0121.
std::string fmt(double x) {
  if (!std::isfinite(x)) return "—";
  const double magnitude = std::abs(x);
  const int decimals = magnitude >= 100 ? 0 : magnitude >= 10 ? 1 : magnitude >= 1 ? 2 : magnitude >= 0.1 ? 3 : 4;
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << x;
  return s.str();
}

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

}  // namespace

MonitorReport monitor_report(const json& raw, const std::string& plot_file) {
  std::map<std::string, std::vector<double>> cpu_us;  // run name -> CPU time per iteration
  for_each_iteration(raw, [&](const json& b, const std::vector<std::string>&) {
    cpu_us[b.value("run_name", b.value("name", ""))].push_back(cpu_ns(b) * 1e-3);
  });
  auto time_us = [&](const std::string& name) {
    const auto it = cpu_us.find(name);
    return it == cpu_us.end() ? NAN : median(it->second);
  };

  MonitorReport report;
  std::ostringstream md;
  md << "\n## Monitor: the seed's table\n\n"
     << "One Gen3 arm (`robots/gen3.urdf`, 9 links) and one sphere. Median CPU time per call over the repetitions, "
        "µs. The seed's figures are its published ones (Intel i5-7200U); FCL is the same scene mirrored into FCL "
        "0.7 (`adapters/fcl/fcl_monitor.h`: GST_INDEP, unsigned, obstacles in a DynamicAABBTreeCollisionManager), "
        "timed in the same run. FCL's update is our forward kinematics plus the mirror's pose sync.\n\n"
     << "| operation | seed µs | clearance µs | seed / clearance | fcl µs | fcl / clearance |\n"
     << "|---|--:|--:|--:|--:|--:|\n";
  json seed = json::array();
  for (const SeedRow& row : kSeedTable) {
    const double ours = time_us(std::string("Seed/") + row.operation + "/clearance");
    const double fcl = time_us(std::string("Seed/") + row.operation + "/fcl");
    md << "| " << row.label << " | " << fmt(row.seed_us) << " | " << fmt(ours) << " | " << fmt(row.seed_us / ours)
       << "× | " << fmt(fcl) << " | " << fmt(fcl / ours) << "× |\n";
    seed.push_back({{"operation", row.operation},
                    {"seed_us", row.seed_us},
                    {"clearance_us", number_or_null(ours)},
                    {"fcl_us", number_or_null(fcl)}});
  }

  md << "\n## Monitor: the loop among obstacles\n\n"
     << "`robots/mobile_manipulator.urdf` with its SRDF (two Gen3 arms on a torso lift, a box base with wheels, casters "
        "and a pan-tilt head; 31 links, 25 joints): update and the "
        "minimum of all five pair classes, per loop. Obstacles: spheres, capsules and boxes of 2–40 cm in a 10 × 10 × "
        "2 m room, none within 1.3 m of the base centre. Median CPU µs per loop.\n\n"
     << "| obstacles | clearance µs | fcl µs | fcl / clearance |\n|--:|--:|--:|--:|\n";
  json loop = json::array();
  std::map<int, double> ours_at;
  std::map<int, double> fcl_at;
  for (int n : kObstacleCounts) {
    const double ours = time_us("MonitorLoop/clearance/" + std::to_string(n));
    const double fcl = time_us("MonitorLoop/fcl/" + std::to_string(n));
    ours_at[n] = ours;
    fcl_at[n] = fcl;
    md << "| " << n << " | " << fmt(ours) << " | " << fmt(fcl) << " | " << fmt(fcl / ours) << "× |\n";
    loop.push_back({{"obstacles", n}, {"clearance_us", number_or_null(ours)}, {"fcl_us", number_or_null(fcl)}});
  }
  md << "\n![loop time against obstacle count](" << plot_file << ")\n";

  struct Goal {
    std::string what;
    double measured;
    double limit;
    bool at_most;  // measured <= limit, else measured >= limit
  };
  const double seed_loop = time_us("Seed/loop/clearance");
  const std::vector<Goal> goals = {
      {"seed loop (one arm, one sphere) µs, at most 1/1000 of the seed's 2400", seed_loop,
       kSeedTable.back().seed_us * kSeedLoopFraction, true},
      {"mobile manipulator, 100 obstacles: fcl / clearance", fcl_at[100] / ours_at[100], kFclRatioAt100, false},
      {"clearance loop at 10,000 obstacles / at 100", ours_at[10000] / ours_at[100], kScalingLimit, true},
  };
  md << "\n| goal | measured | limit | met |\n|---|--:|--:|---|\n";
  json goal_json = json::array();
  report.all_goals_met = true;
  for (const Goal& g : goals) {
    const bool met = std::isfinite(g.measured) && (g.at_most ? g.measured <= g.limit : g.measured >= g.limit);
    report.all_goals_met = report.all_goals_met && met;
    md << "| " << g.what << " | " << fmt(g.measured) << " | " << (g.at_most ? "≤ " : "≥ ") << fmt(g.limit) << " | "
       << (met ? "yes" : "**no**") << " |\n";
    goal_json.push_back({{"goal", g.what}, {"measured", number_or_null(g.measured)}, {"limit", g.limit}, {"met", met}});
  }
  report.summary = {{"seed_table", seed},
                    {"loop", loop},
                    {"goals", goal_json},
                    {"all_goals_met", report.all_goals_met},
                    {"context", raw.value("context", json::object())}};
  report.markdown = md.str();
  return report;
}

}  // namespace clearance::tools
