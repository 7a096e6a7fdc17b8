#pragma once
// Helpers the file readers of perception_io share: opening a file with clear
// errors, bounded line reading, whitespace tokens and strict number parsing.
// Internal (lib/src): not installed.

#include <charconv>
#include <cstring>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace clearance::perception_io::detail {

/// A file opened for reading, with its size.
struct OpenedFile {
  std::ifstream stream;
  std::uint64_t size = 0;
};

/// Opens `path` in binary mode. `reader` prefixes the message ("read_pcd").
/// @throws std::invalid_argument if the path is missing, a directory, or
///         cannot be opened or sized.
OpenedFile open_for_reading(const char* reader, const std::string& path);

/// "reader: 'path': " for error messages.
std::string where(const char* reader, const std::string& path);
/// "reader: 'path' line N: ".
std::string where(const char* reader, const std::string& path, std::size_t line);

/// Reads lines of at most `max_length` characters ('\n' ends a line, a
/// trailing '\r' is dropped) and counts them from 1.
class LineReader {
 public:
  /// `lines_before`: lines already read from the stream (the numbering
  /// continues after them).
  LineReader(std::istream& stream, std::size_t max_length, std::size_t lines_before = 0)
      : stream_(stream), max_length_(max_length), line_number_(lines_before) {}
  /// False at end of file with nothing read. Sets `too_long` instead of
  /// reading past max_length characters.
  bool next(std::string& line, bool& too_long);
  std::size_t line_number() const noexcept { return line_number_; }

 private:
  std::istream& stream_;
  std::size_t max_length_;
  std::size_t line_number_;
};

/// The blank-separated tokens (spaces, tabs) of `line`.
std::vector<std::string_view> tokens(std::string_view line);

/// A whole token as a double ("nan", "inf" and a leading '+' accepted).
bool parse_double(std::string_view token, double& out) noexcept;
/// A whole token as an unsigned decimal integer.
bool parse_count(std::string_view token, std::uint64_t& out) noexcept;

/// Little-endian scalar of `size` bytes at `bytes` as double, for the
/// floating-point types (size 4 or 8).
inline double load_float(const unsigned char* bytes, std::size_t size) noexcept {
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the binary readers assume a little-endian host");
  if (size == 4) {
    float f;
    std::memcpy(&f, bytes, 4);
    return static_cast<double>(f);
  }
  double d;
  std::memcpy(&d, bytes, 8);
  return d;
}

}  // namespace clearance::perception_io::detail
