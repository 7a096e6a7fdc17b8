#pragma once
// A progress bar on stderr: redrawn in place on a terminal, and on anything
// else (a CI log, a file) one line per tenth of the work, so logs stay short.

#include <chrono>
#include <string>

namespace clearance::tools {

class ProgressBar {
 public:
  /// `quiet` draws nothing.
  ProgressBar(std::string label, long total, bool quiet = false);
  /// `done` items of total; cheap when nothing needs drawing.
  void update(long done);
  /// Draws the final state and ends the line.
  void finish();

 private:
  void draw(long done);

  std::string label_;
  long total_;
  bool quiet_;
  bool terminal_;
  int last_tenth_ = -1;
  int last_width_ = -1;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace clearance::tools
