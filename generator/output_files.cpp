#include "output_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <fmt/format.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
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

std::string system_error(const std::string& what, const fs::path& path) {
  return fmt::format("cannot {} {}: {}", what, path.string(), std::strerror(errno));
}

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

// A new temporary file beside `destination` holding `text`, flushed to disk; its path.
fs::path stage(const OutputFile& file) {
  const fs::path folder = folder_of(file.path);
  std::string name = temporary_template(file.path, false);
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw std::runtime_error(system_error("create a temporary file in", folder));
  fs::path tmp = name;
  const char* data = file.text.data();
  std::size_t left = file.text.size();
  bool ok = true;
  while (ok && left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) {
      data += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  // mkstemp creates the file 0600; give it the mode a plain create would (0666 less the umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ok = ok && ::fchmod(fd, 0666 & ~mask) == 0 && ::fsync(fd) == 0;
  const std::string error = ok ? "" : system_error("write", tmp);
  if (::close(fd) != 0 && ok) {
    fs::remove(tmp);
    throw std::runtime_error(system_error("write", tmp));
  }
  if (!ok) {
    fs::remove(tmp);
    throw std::runtime_error(error);
  }
  return tmp;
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
  std::vector<fs::path> staged;
  auto remove_staged = [&staged](std::size_t from) {
    std::error_code ignored;
    for (std::size_t i = from; i < staged.size(); ++i) fs::remove(staged[i], ignored);
  };
  // A folder in the way of a destination would fail its rename after others succeeded.
  for (const OutputFile& f : files) {
    std::error_code ec;
    if (fs::is_directory(fs::symlink_status(f.path, ec)))
      throw std::runtime_error(
          fmt::format("cannot write {}: a directory is in the way (nothing was written)",
                      f.path.string()));
  }
  try {
    for (const OutputFile& f : files) staged.push_back(stage(f));
  } catch (...) {
    remove_staged(0);
    throw;
  }
  // Each replaced file is kept under a temporary name (a hard link) until every rename has
  // succeeded: when one fails, the renamed ones are put back as they were, so a new params.hpp
  // never sits beside an old model.cpp.
  std::vector<std::pair<fs::path, fs::path>> kept;  // (destination, its old version)
  auto drop_kept = [&kept] {
    std::error_code ignored;
    for (const auto& k : kept) fs::remove(k.second, ignored);
  };
  for (const OutputFile& f : files) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(f.path, ec))) continue;
    std::string name = temporary_template(f.path, true);
    const int fd = ::mkstemp(name.data());
    if (fd >= 0) ::close(fd);
    if (fd < 0 || ::unlink(name.c_str()) != 0 || ::link(f.path.c_str(), name.c_str()) != 0) {
      const std::string message = system_error("keep the old version of", f.path);
      drop_kept();
      remove_staged(0);
      throw std::runtime_error(message);
    }
    kept.emplace_back(f.path, name);
  }
  if (before_renames) before_renames();
  for (std::size_t i = 0; i < staged.size(); ++i) {
    std::error_code ec;
    fs::rename(staged[i], files[i].path, ec);
    if (ec) {
      std::error_code ignored;
      for (std::size_t j = 0; j < i; ++j) {  // undo the renames done
        bool restored = false;
        for (const auto& k : kept)
          if (k.first == files[j].path) restored = (fs::rename(k.second, k.first, ignored), true);
        if (!restored) fs::remove(files[j].path, ignored);
      }
      drop_kept();
      remove_staged(i);
      throw std::runtime_error(fmt::format("cannot rename {} to {}: {} (no file was replaced)",
                                           staged[i].string(), files[i].path.string(),
                                           ec.message()));
    }
  }
  drop_kept();
}

}  // namespace remora::gen
