#pragma once
// The latency part of `clearance bench`: monitor_bench's MonitorLatency rows
// (the monitor loop's cycle-time distribution and a pure-arithmetic loop of
// the same median beside it) summarised against the goals.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace clearance::tools {

struct LatencyReport {
  nlohmann::json summary;  ///< per loop: percentiles (ns), getrusage counts; goals
  std::string markdown;    ///< a section to append to the bench report
  bool all_goals_met = false;
};

/// Goals: the monitor's p99 at most kLatencyP99OverP50 times its p50; its
/// p99.9 and max at most kLatencyOverNull times the null loop's.
inline constexpr double kLatencyP99OverP50 = 1.2;
inline constexpr double kLatencyOverNull = 1.2;

/// @param raw monitor_bench's --benchmark_out JSON (every repetition).
/// @param plot_file the histogram PNG the Markdown links to (name only).
/// Nothing when `raw` holds no MonitorLatency row.
std::optional<LatencyReport> latency_report(const nlohmann::json& raw, const std::string& plot_file);

}  // namespace clearance::tools
