#include "perception_io/file_reading.h"

#include <filesystem>

namespace clearance::perception_io::detail {

std::string where(const char* reader, const std::string& path) { return std::string(reader) + ": '" + path + "': "; }

std::string where(const char* reader, const std::string& path, std::size_t line) {
  return std::string(reader) + ": '" + path + "' line " + std::to_string(line) + ": ";
}

OpenedFile open_for_reading(const char* reader, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw std::invalid_argument(where(reader, path) + "no such file");
  if (fs::is_directory(status)) throw std::invalid_argument(where(reader, path) + "is a directory, not a file");
  if (!fs::is_regular_file(status)) throw std::invalid_argument(where(reader, path) + "is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw std::invalid_argument(where(reader, path) + "cannot read its size: " + ec.message());
  OpenedFile file;
  file.stream.open(path, std::ios::binary);
  if (!file.stream) throw std::invalid_argument(where(reader, path) + "cannot be opened for reading");
  file.size = size;
  return file;
}

bool LineReader::next(std::string& line, bool& too_long) {
  line.clear();
  too_long = false;
  std::streambuf* buf = stream_.rdbuf();
  bool any = false;
  for (;;) {
    const int c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) break;
    any = true;
    if (c == '\n') break;
    if (line.size() == max_length_) {
      too_long = true;
      ++line_number_;
      return true;
    }
    line.push_back(static_cast<char>(c));
  }
  if (!any) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  ++line_number_;
  return true;
}

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool parse_double(std::string_view token, double& out) noexcept {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const std::from_chars_result r = std::from_chars(token.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

bool parse_count(std::string_view token, std::uint64_t& out) noexcept {
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const std::from_chars_result r = std::from_chars(token.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

}  // namespace clearance::perception_io::detail
