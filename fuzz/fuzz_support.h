#pragma once
// What the harnesses share: a scratch folder made once per process (in
// /dev/shm when it is there, else $TMPDIR or /tmp) for the files the loaders
// read, and a reader that turns fuzz bytes into bounded values.
//
// Each harness defines LLVMFuzzerTestOneInput. Built with CLEARANCE_FUZZ=ON
// it links libFuzzer's main; in the regular build fuzz/replay_main.cpp feeds
// it the seed corpus and the regression files (CTest).

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace clearance::fuzz {

/// A contract violation: printed, then abort() so that libFuzzer (or the
/// replay runner's caller) records a finding.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// A clean rejection (a std::exception from the code under test): silent,
/// or printed when CLEARANCE_FUZZ_VERBOSE is set (to check what seeds reach).
inline void rejected(const std::exception& e) {
  static const bool verbose = std::getenv("CLEARANCE_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "rejected: %s\n", e.what());
}

/// The process's scratch folder, removed at exit (a crash leaves it behind,
/// a few KiB).
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::string base = "/dev/shm";
    struct stat st {};
    if (stat(base.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || access(base.c_str(), W_OK) != 0) {
      const char* tmp = std::getenv("TMPDIR");
      base = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
    }
    std::string pattern = base + "/clearance_fuzz_XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    static std::string to_remove;
    to_remove = pattern;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(to_remove, ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

/// Writes bytes to scratch_dir()/name (replacing it) and returns its path.
inline std::string write_scratch(const std::string& name, const void* data, std::size_t size) {
  const std::filesystem::path path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) finding("cannot write the scratch file " + path.string());
  return path.string();
}

inline std::string write_scratch(const std::string& name, const std::string& text) {
  return write_scratch(name, text.data(), text.size());
}

/// Bytes to values, never failing: past the end every read gives zero bytes.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const noexcept { return at_ >= size_; }
  std::size_t remaining() const noexcept { return at_ < size_ ? size_ - at_ : 0; }

  std::uint8_t u8() noexcept { return at_ < size_ ? data_[at_++] : 0; }

  std::uint64_t u64() noexcept {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | u8();
    return v;
  }

  /// Any double the bytes spell (NaN and infinities included).
  double raw_double() noexcept {
    const std::uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }

  /// A value in [-limit, limit] (or [0, limit] when non_negative), one of:
  /// a small dyadic grid value (exact, so touching, parallel and coincident
  /// configurations come up), or a raw double folded into the range (NaN
  /// and infinities to 0), or the range's end.
  double bounded(double limit, bool non_negative) noexcept {
    const std::uint8_t mode = u8();
    double v = 0.0;
    switch (mode % 4) {
      case 0:
      case 1: {  // (int8) / 2^k, k in 0..7: -128 .. 127 on a fine grid
        const auto numerator = static_cast<std::int8_t>(u8());
        v = std::ldexp(static_cast<double>(numerator), -static_cast<int>((mode >> 2) % 8));
        break;
      }
      case 2: {
        v = raw_double();
        if (!std::isfinite(v)) v = 0.0;
        if (std::abs(v) > limit) v = std::fmod(v, limit);
        break;
      }
      default:
        v = (mode & 0x80) != 0 ? -limit : limit;
        break;
    }
    if (non_negative) v = std::abs(v);
    if (v > limit) v = limit;
    if (v < -limit) v = -limit;
    return v;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace clearance::fuzz
