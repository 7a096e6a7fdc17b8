#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace clearance::tools {
namespace {
constexpr int kBarWidth = 30;
}

ProgressBar::ProgressBar(std::string label, long total, bool quiet)
    : label_(std::move(label)),
      total_(std::max(total, 1L)),
      quiet_(quiet),
      terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(long done) {
  if (quiet_ || finished_) return;
  done = std::clamp(done, 0L, total_);
  if (terminal_) {
    const int width = static_cast<int>(kBarWidth * done / total_);
    if (width != last_width_ || done == total_) draw(done);
    last_width_ = width;
  } else {
    const int tenth = static_cast<int>(10 * done / total_);
    if (tenth != last_tenth_) draw(done);
    last_tenth_ = tenth;
  }
}

void ProgressBar::draw(long done) {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int width = static_cast<int>(kBarWidth * done / total_);
  const int percent = static_cast<int>(100 * done / total_);
  if (terminal_) {
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %ld/%ld %.1f s", label_.c_str(), width,
                 "##############################", kBarWidth - width, "", percent, done, total_, seconds);
  } else {
    std::fprintf(stderr, "%s: %3d%% (%ld/%ld, %.1f s)\n", label_.c_str(), percent, done, total_, seconds);
  }
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (quiet_ || finished_) return;
  update(total_);
  if (terminal_) std::fputc('\n', stderr);
  finished_ = true;
}

}  // namespace clearance::tools
