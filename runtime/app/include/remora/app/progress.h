// Progress on the terminal for work that takes more than a second:
// "\r[S3 asmc] ########------------  42%" on standard error, redrawn at most every 100 ms,
// and nothing at all when standard error is not a terminal or the user asked for quiet.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace remora {

class Progress {
 public:
  /// Shows progress on stderr when it is a terminal and `quiet` is false.
  explicit Progress(bool quiet);
  /// Writes to `out` when `enabled` (tests; the caller decides about terminals).
  Progress(std::FILE* out, bool enabled);
  ~Progress();  // clears the line if anything was shown
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// `fraction` in [0, 1] of the work labelled `label` is done. Cheap when nothing is redrawn.
  void update(const std::string& label, double fraction);
  /// Clears the progress line, so that what is printed next starts on a clean line.
  void clear();
  bool enabled() const { return out_ != nullptr; }

 private:
  std::FILE* out_ = nullptr;  // null: silent
  std::string label_;
  int percent_ = -1;
  std::size_t width_ = 0;  // characters of the line last drawn
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace remora
