#include "bench_support.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <regex>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace clearance::tools {

namespace fs = std::filesystem;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double to_ns(double t, const std::string& unit) {
  if (unit == "ns") return t;
  if (unit == "us") return t * 1e3;
  if (unit == "ms") return t * 1e6;
  if (unit == "s") return t * 1e9;
  throw std::runtime_error("a benchmark reported an unknown time unit '" + unit + "'");
}

std::vector<std::string> name_parts(const std::string& name) {
  std::vector<std::string> parts;
  std::stringstream ss(name);
  for (std::string p; std::getline(ss, p, '/');) parts.push_back(p);
  return parts;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
  if (!out) throw std::runtime_error("failed writing " + path);
}

fs::path sibling_executable(const std::string& name) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot locate the running executable (/proc/self/exe): " + ec.message());
  return self.parent_path() / name;
}

/// Runs `argv` (argv[0] is the program path) and waits; returns a message
/// describing a failure, or nothing when it exited with status 0.
std::optional<std::string> run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (rc != 0) return "cannot start " + args[0] + ": " + std::strerror(rc);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return "waitpid on " + args[0] + " failed: " + std::strerror(errno);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return std::nullopt;
  if (WIFEXITED(status)) return args[0] + " exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return args[0] + " was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) +
           ")";
  return args[0] + " ended abnormally";
}

TempFile::TempFile() {
  std::string templ = (fs::temp_directory_path() / "clearance-bench-XXXXXX.json").string();
  const int fd = mkstemps(templ.data(), 5);
  if (fd < 0) throw std::runtime_error(std::string("cannot create a temporary file: ") + std::strerror(errno));
  close(fd);
  path_ = templ;
}

TempFile::~TempFile() {
  std::error_code ec;
  fs::remove(path_, ec);
}

std::optional<nlohmann::json> run_google_benchmark(const std::string& program, int repetitions, double min_time_s,
                                                   const std::string& filter,
                                                   const std::vector<std::string>& extra_args) {
  TempFile out;
  std::vector<std::string> cmd = {program, "--benchmark_out=" + out.path(), "--benchmark_out_format=json",
                                  "--benchmark_repetitions=" + std::to_string(repetitions),
                                  "--benchmark_display_aggregates_only=true"};
  if (min_time_s > 0) {
    std::ostringstream s;
    s << std::setprecision(17) << min_time_s;
    cmd.push_back("--benchmark_min_time=" + s.str());
  }
  if (!filter.empty()) cmd.push_back("--benchmark_filter=" + filter);
  cmd.insert(cmd.end(), extra_args.begin(), extra_args.end());
  std::cerr << "clearance bench: running";
  for (const auto& c : cmd) std::cerr << " " << c;
  std::cerr << "\n";
  std::cout.flush();
  if (const auto failure = run_program(cmd)) {
    std::cerr << "clearance bench: " << *failure << "; no report written";
    if (!filter.empty()) std::cerr << " (does the filter '" << filter << "' match any case?)";
    std::cerr << "\n";
    return std::nullopt;
  }
  std::ifstream in(out.path());
  if (!in) throw std::runtime_error(program + " wrote no output file " + out.path());
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find_first_not_of(" \t\r\n") == std::string::npos) {
    std::cerr << "clearance bench: " << program << " ran no case; no report written\n";
    return std::nullopt;
  }
  // Google Benchmark prints a NaN or infinite statistic (the cv of a counter
  // that is 0 in every repetition) as a bare nan/inf, which is not JSON;
  // those statistics are unused, so they become null.
  static const std::regex kNonFinite(R"((:\s*)-?(nan|inf)\b)", std::regex::icase);
  try {
    return nlohmann::json::parse(std::regex_replace(text.str(), kNonFinite, "$1null"));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("cannot parse " + program + " output " + out.path() + ": " + e.what());
  }
}

}  // namespace clearance::tools
