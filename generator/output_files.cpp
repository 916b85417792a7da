#include "output_files.h"

#include "remora/io/file_set.h"

#include <fmt/format.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

namespace remora::gen {

namespace fs = std::filesystem;

std::string sha256_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream os;
  os << in.rdbuf();
  const std::string bytes = os.str();
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(),
                                                                    &EVP_MD_CTX_free);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1 ||
      EVP_DigestUpdate(ctx.get(), bytes.data(), bytes.size()) != 1 ||
      EVP_DigestFinal_ex(ctx.get(), digest, &length) != 1)
    throw std::runtime_error("SHA-256 of " + path + " failed");
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

namespace {

fs::path folder_of(const fs::path& file) {
  return file.parent_path().empty() ? fs::path(".") : file.parent_path();
}

// The template of a temporary name beside `file` for mkstemp: `.<file>.[old.]<pid>.XXXXXX`.
std::string temporary_template(const fs::path& file, bool old_version) {
  return (folder_of(file) / fmt::format(".{}.{}{}.XXXXXX", file.filename().string(),
                                        old_version ? "old." : "", ::getpid()))
      .string();
}

// The process id in a temporary name of `file` (as temporary_template makes them), or 0 when
// `name` is not one.
pid_t writer_of(const std::string& name, const std::string& file) {
  const std::string prefix = "." + file + ".";
  if (name.compare(0, prefix.size(), prefix) != 0) return 0;
  std::string rest = name.substr(prefix.size());
  if (rest.compare(0, 4, "old.") == 0) rest.erase(0, 4);
  const std::size_t dot = rest.find('.');
  if (dot == 0 || dot == std::string::npos || dot > 9 || rest.size() - dot - 1 != 6) return 0;
  pid_t pid = 0;
  for (std::size_t i = 0; i < dot; ++i) {
    if (rest[i] < '0' || rest[i] > '9') return 0;
    pid = pid * 10 + (rest[i] - '0');
  }
  return pid;
}

// The generator's way with a file set: temporaries named by the writer's pid (a later writer
// removes those of one no longer running), the old versions kept in place as hard links, every
// text on disk before the first rename.
io::FileSetStyle generator_style() {
  return {[](const fs::path& destination, bool old_version) {
            return io::create_unique_file(temporary_template(destination, old_version));
          },
          /*keep_in_place=*/true, /*sync=*/true};
}

}  // namespace

std::vector<fs::path> remove_stale_temporaries(const std::vector<OutputFile>& files) {
  std::vector<fs::path> removed;
  std::set<fs::path> folders;
  for (const OutputFile& f : files) folders.insert(folder_of(f.path));
  for (const fs::path& folder : folders) {
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      for (const OutputFile& f : files) {
        if (folder_of(f.path) != folder) continue;
        const pid_t pid = writer_of(name, f.path.filename().string());
        // kill(pid, 0) fails with ESRCH only when no such process exists: a writer still
        // running (or one of another user, EPERM) keeps its temporaries.
        if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
        std::error_code ignored;
        if (fs::remove(it->path(), ignored)) removed.push_back(it->path());
        break;
      }
    }
  }
  return removed;
}

void write_files_atomically(const std::vector<OutputFile>& files,
                            const std::function<void()>& before_renames) {
  remove_stale_temporaries(files);
  io::FileSet set(generator_style());
  for (const OutputFile& f : files) set.write(f.path, f.text);
  set.commit(before_renames);
}

}  // namespace remora::gen
