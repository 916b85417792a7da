#include "remora/app/time_series.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace remora {

namespace {
[[noreturn]] void io_error(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}
}  // namespace

TimeSeriesWriter::TimeSeriesWriter(std::string path, const std::vector<std::string>& columns)
    : path_(std::move(path)), temporary_(path_ + ".tmp"), columns_(columns.size()) {
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (file_ == nullptr) io_error("cannot write", temporary_);
  buffer_.reserve(1 << 20);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    buffer_ += columns[i];
    buffer_ += i + 1 < columns.size() ? ',' : '\n';
  }
}

TimeSeriesWriter::~TimeSeriesWriter() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(temporary_.c_str());
  }
}

void TimeSeriesWriter::row(const double* values, std::size_t count) {
  if (count != columns_)
    throw std::logic_error(fmt::format("time series {}: row of {} values for {} columns", path_,
                                       count, columns_));
  for (std::size_t i = 0; i < count; ++i) {
    fmt::format_to(std::back_inserter(buffer_), "{:.9g}", values[i]);
    buffer_ += i + 1 < count ? ',' : '\n';
  }
  if (buffer_.size() > (1u << 20) - 4096) flush();
}

void TimeSeriesWriter::flush() {
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    io_error("cannot write", temporary_);
  buffer_.clear();
}

void TimeSeriesWriter::finish() {
  flush();
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    io_error("cannot close", temporary_);
  }
  file_ = nullptr;
  std::filesystem::rename(temporary_, path_);
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  std::FILE* f = std::fopen(temporary.c_str(), "wb");
  if (f == nullptr) io_error("cannot write", temporary);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) {
    std::remove(temporary.c_str());
    io_error("cannot write", temporary);
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace remora
