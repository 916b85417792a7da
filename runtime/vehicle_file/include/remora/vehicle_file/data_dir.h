// Where an installed Remora keeps its data (templates, scenarios, gnuplot scripts, vehicle
// files): <prefix>/share/remora/<name>, found from the running executable <prefix>/bin/<exe>, so
// the installed package is relocatable. Shared by remora-gen and remora.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace remora {

/// <exe_dir>/../share/remora/NAME when that folder exists (an installed executable), else
/// `compiled_in` (an executable in the build tree, which uses the source tree's folder).
inline std::string data_dir(const std::string& name, const std::string& compiled_in) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "remora" / name;
    if (fs::is_directory(installed, ec)) return installed.lexically_normal().string();
  }
  return compiled_in;
}

}  // namespace remora
