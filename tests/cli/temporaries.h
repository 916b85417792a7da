// The temporaries Remora's commands leave in an output folder: what a test expects to find none of.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "remora/app/time_series.h"

namespace remora::test {

/// The names in `dir` that are Remora's temporaries or hold ".tmp".
inline std::vector<std::string> temporaries_in(const std::filesystem::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (remora::is_remora_temporary(e.path().filename().string()) ||
        e.path().filename().string().find(".tmp") != std::string::npos)
      found.push_back(e.path().filename().string());
  return found;
}

}  // namespace remora::test
