#include "remora/app/reading.h"

namespace remora {

namespace {

// The rule of every reading label: the uniform mode followed by its sign's mark, every other
// mode by its name alone.
std::string signed_label(const std::string& mode, int sign, const char* plus, const char* minus) {
  if (mode != to_string(UncertaintyParams::Mode::uniform)) return mode;
  return mode + (sign > 0 ? plus : minus);
}

}  // namespace

std::string campaign_mode_label(const std::string& mode, int sign) {
  return signed_label(mode, sign, "+", "-");
}

std::string reading_label(const Reading& reading) {
  return signed_label(to_string(reading.mode), reading.sign, ", s = +1", ", s = −1");
}

std::string reading_label_of_mode_label(const std::string& mode_label) {
  for (const int sign : {1, -1}) {
    const Reading uniform{UncertaintyParams::Mode::uniform, sign};
    if (mode_label == campaign_mode_label(to_string(uniform.mode), sign))
      return reading_label(uniform);
  }
  return mode_label;
}

}  // namespace remora
