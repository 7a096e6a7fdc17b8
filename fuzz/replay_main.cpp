// The regular build's stand-in for libFuzzer's main: feeds every file named
// on the command line (a folder: every file in it, recursively, sorted) to
// the harness's LLVMFuzzerTestOneInput once, and fails when one takes longer
// than --max-seconds (default 5). A crash or abort() in the harness is the
// runner's crash, so CTest reports it.
//
//   <harness>_fuzz_replay [--max-seconds=S] PATH...

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  double max_seconds = 5.0;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--max-seconds=", 0) == 0) {
      max_seconds = std::atof(arg.c_str() + 14);
      continue;
    }
    if (fs::is_directory(arg)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::recursive_directory_iterator(arg)) {
        if (entry.is_regular_file()) found.push_back(entry.path());
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(arg)) {
      files.emplace_back(arg);
    } else {
      std::fprintf(stderr, "replay: %s: no such file or folder\n", arg.c_str());
      return 2;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "replay: no input files\n");
    return 2;
  }
  int slow = 0;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto start = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool too_slow = seconds > max_seconds;
    std::printf("%s %s: %zu bytes, %.3f s\n", too_slow ? "SLOW" : "ok  ", file.string().c_str(), bytes.size(),
                seconds);
    if (too_slow) ++slow;
  }
  std::printf("replay: %zu inputs, %d over %.1f s\n", files.size(), slow, max_seconds);
  return slow == 0 ? 0 : 1;
}
