// Running a command-line program from a test: exit status, standard output and standard error.
#pragma once

#include <sys/wait.h>

#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace remora::test {

struct CommandResult {
  int status = -1;  // exit status, or -1 when the program did not exit normally
  std::string out;
  std::string err;
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

/// Runs `command` through the shell with standard input from `input_file` (or /dev/null).
inline CommandResult run_command(const std::string& command, const std::filesystem::path& scratch,
                                 const std::string& input_file = "/dev/null") {
  const auto out = scratch / "stdout.txt";
  const auto err = scratch / "stderr.txt";
  const std::string full =
      command + " < '" + input_file + "' > '" + out.string() + "' 2> '" + err.string() + "'";
  const int raw = std::system(full.c_str());
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

/// `p` in single quotes, for a shell command line (p holds no single quote).
inline std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

/// s with the first `from` replaced by `to` (s unchanged when it has none).
inline std::string replace_first(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  if (pos == std::string::npos) return s;
  return s.replace(pos, from.size(), to);
}

/// The 1-based line of `text` that holds the character at `pos` (the last line past the end).
inline int line_at(const std::string& text, std::size_t pos) {
  int line = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

/// The 1-based line of `text` on which `what` first appears.
inline int line_at(const std::string& text, const std::string& what) {
  return line_at(text, text.find(what));
}

#ifdef REMORA_EXE
/// The `remora` program of this build with `args` (a test target declared with RUNS remora).
inline std::string remora_cmd(const std::string& args) { return quoted(REMORA_EXE) + " " + args; }
#endif
#ifdef REMORA_GEN
/// `remora-gen VEHICLE --out OUT --quiet` of this build (a test target with RUNS remora-gen).
inline std::string gen_cmd(const std::filesystem::path& vehicle, const std::filesystem::path& out) {
  return quoted(REMORA_GEN) + " " + quoted(vehicle) + " --out " + quoted(out) + " --quiet";
}
#endif

/// A fresh, empty temporary folder for one test, removed at destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() /
            ("remora-test-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace remora::test
