#include "remora/app/indicators.h"

namespace remora {

std::string Indicator::labelled() const {
  const std::string text = label;
  return *unit == '\0' ? text : text + " [" + unit + "]";
}

}  // namespace remora
