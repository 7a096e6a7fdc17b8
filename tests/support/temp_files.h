#pragma once
// Scratch files for loader tests: a temporary directory removed with its
// contents when the test ends.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace clearance::testing {

class TempDir {
 public:
  /// Creates a fresh directory <tmp>/<prefix>_XXXXXX.
  explicit TempDir(const std::string& prefix = "clearance_test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    path = mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// Writes text to `name` (relative, may hold subdirectories, created as
  /// needed) and returns the file's path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = path / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file.string();
  }

  std::filesystem::path path;
};

}  // namespace clearance::testing
