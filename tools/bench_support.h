#pragma once
// What `clearance bench` needs to run a Google Benchmark executable and read
// its JSON: process spawning, a temporary file, medians and units.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace clearance::tools {

double median(std::vector<double> v);
/// A Google Benchmark time in `unit` ("ns", "us", "ms", "s") in nanoseconds.
/// @throws std::runtime_error for another unit.
double to_ns(double t, const std::string& unit);
/// The parts of a benchmark name between '/' ("Batch/sphere-sphere/16/fcl"
/// gives 4).
std::vector<std::string> name_parts(const std::string& name);

/// Calls f(row, parts) for each iteration row of a Google Benchmark JSON
/// (`benchmarks`) that did not fail, parts = name_parts of its run name;
/// aggregate rows are skipped (reports take their own medians).
template <class F>
void for_each_iteration(const nlohmann::json& raw, F&& f) {
  for (const auto& b : raw.at("benchmarks")) {
    if (b.value("run_type", "iteration") != "iteration" || b.value("error_occurred", false)) continue;
    f(b, name_parts(b.value("run_name", b.value("name", ""))));
  }
}

/// A row's CPU time per iteration in nanoseconds.
inline double cpu_ns(const nlohmann::json& row) {
  return to_ns(row.at("cpu_time").get<double>(), row.value("time_unit", "ns"));
}

/// @throws std::runtime_error naming the path.
void write_file(const std::string& path, const std::string& text);
/// `name` in the folder of the running executable.
std::filesystem::path sibling_executable(const std::string& name);
/// Runs `args` (args[0] is the program path) and waits; a message describing
/// a failure, or nothing when it exited with status 0.
std::optional<std::string> run_program(const std::vector<std::string>& args);

/// Temporary file path, created empty; removed by the destructor.
class TempFile {
 public:
  TempFile();
  ~TempFile();
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Runs a Google Benchmark executable with JSON output, `repetitions`
/// repetitions (aggregates only), optional min time and filter, and
/// `extra_args` (the program's own flags) appended; returns the parsed JSON,
/// or nothing with the reason printed to stderr.
std::optional<nlohmann::json> run_google_benchmark(const std::string& program, int repetitions, double min_time_s,
                                                   const std::string& filter,
                                                   const std::vector<std::string>& extra_args = {});

}  // namespace clearance::tools
