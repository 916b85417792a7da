// CSV time series written to a temporary file and renamed into place when finished, so a reader
// never sees a half-written file; a run that stops early finishes what it wrote so far.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace remora {

class TimeSeriesWriter {
 public:
  /// Opens PATH.tmp for writing and writes the header. Throws std::runtime_error naming the path.
  TimeSeriesWriter(std::string path, const std::vector<std::string>& columns);
  ~TimeSeriesWriter();  // removes the temporary file unless finish() was called
  TimeSeriesWriter(const TimeSeriesWriter&) = delete;
  TimeSeriesWriter& operator=(const TimeSeriesWriter&) = delete;

  /// Appends one row; `count` must equal the number of columns.
  void row(const double* values, std::size_t count);
  /// Flushes, closes and renames PATH.tmp to PATH.
  void finish();
  const std::string& path() const { return path_; }

 private:
  void flush();
  std::string path_, temporary_;
  std::size_t columns_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
};

/// Writes `text` to PATH.tmp and renames it to PATH.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace remora
