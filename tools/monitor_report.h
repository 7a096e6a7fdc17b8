#pragma once
// The monitor part of `clearance bench`: monitor_bench's JSON summarised as
// the seed's table side by side with ours and FCL's, the loop's scaling with
// obstacle count, and the goals.

#include <nlohmann/json.hpp>
#include <string>

namespace clearance::tools {

struct MonitorReport {
  nlohmann::json summary;  ///< seed table, loop times, goals (times in microseconds)
  std::string markdown;    ///< sections to append to the bench report
  bool all_goals_met = false;
};

/// @param raw monitor_bench's --benchmark_out JSON (every repetition).
/// @param plot_file the PNG the Markdown links to (name only).
MonitorReport monitor_report(const nlohmann::json& raw, const std::string& plot_file);

}  // namespace clearance::tools
