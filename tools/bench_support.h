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
