#include "remora/app/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace remora {

namespace {

constexpr auto kRedrawInterval = std::chrono::milliseconds(100);
constexpr int kBarWidth = 20;

}  // namespace

Progress::Progress(bool quiet) : Progress(stderr, !quiet && ::isatty(::fileno(stderr)) == 1) {}

Progress::Progress(std::FILE* out, bool enabled) : out_(enabled ? out : nullptr) {}

Progress::~Progress() { clear(); }

void Progress::update(const std::string& label, double fraction) {
  if (out_ == nullptr) return;
  const int percent = static_cast<int>(
      std::floor(100.0 * std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0)));
  const auto now = std::chrono::steady_clock::now();
  const bool new_label = label != label_;
  if (!new_label && (percent == percent_ || (percent < 100 && now - last_draw_ < kRedrawInterval)))
    return;
  label_ = label;
  percent_ = percent;
  last_draw_ = now;
  const int filled = percent * kBarWidth / 100;
  std::string line = "\r[" + label + "] " + std::string(static_cast<std::size_t>(filled), '#') +
                     std::string(static_cast<std::size_t>(kBarWidth - filled), '-') + " ";
  char number[8];
  std::snprintf(number, sizeof number, "%3d%%", percent);
  line += number;
  const std::size_t width = line.size() - 1;
  if (width < width_) line += std::string(width_ - width, ' ');  // cover a longer old line
  width_ = width;
  std::fputs(line.c_str(), out_);
  std::fflush(out_);
}

void Progress::clear() {
  if (out_ == nullptr || width_ == 0) return;
  std::fputs(("\r" + std::string(width_, ' ') + "\r").c_str(), out_);
  std::fflush(out_);
  width_ = 0;
  label_.clear();
  percent_ = -1;
}

}  // namespace remora
