#include "remora/io/file_set.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace remora::io {

namespace fs = std::filesystem;

namespace {

std::string system_error(const std::string& what, const fs::path& path, int error) {
  return "cannot " + what + " " + path.string() + ": " + std::strerror(error);
}

bool exists_no_follow(const fs::path& path, bool* is_directory = nullptr) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) return false;
  if (is_directory != nullptr) *is_directory = S_ISDIR(info.st_mode);
  return true;
}

// `text` into the file at `path` (created already), flushed to disk when `sync`.
void write_text(const fs::path& path, const std::string& text, bool sync) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(system_error("write", path, errno));
  const char* data = text.data();
  std::size_t left = text.size();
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
  ok = ok && (!sync || ::fsync(fd) == 0);
  int error = ok ? 0 : (errno != 0 ? errno : EIO);
  if (::close(fd) != 0 && ok) error = errno;
  if (error != 0) throw std::runtime_error(system_error("write", path, error));
}

}  // namespace

fs::path create_unique_file(std::string path_template, int suffix_length) {
  const int fd = ::mkstemps(path_template.data(), suffix_length);
  if (fd < 0) {
    const fs::path folder = fs::path(path_template).parent_path();
    throw std::runtime_error(
        system_error("create a temporary file in", folder.empty() ? fs::path(".") : folder, errno));
  }
  // mkstemp creates the file 0600; give it the mode a plain create would (0666 less the umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  static_cast<void>(::fchmod(fd, 0666 & ~mask));
  ::close(fd);
  return path_template;
}

FileSet::FileSet(FileSetStyle style) : style_(std::move(style)) {}

FileSet::~FileSet() {
  if (committed_) return;
  for (const Entry& e : entries_) ::unlink(e.temporary.c_str());
}

fs::path FileSet::add(const fs::path& destination, bool marker) {
  fs::path temporary = style_.temporary(destination, false);
  entries_.push_back({destination, temporary, marker});
  return temporary;
}

void FileSet::write(const fs::path& destination, const std::string& text, bool marker) {
  write_text(add(destination, marker), text, style_.sync);  // the destructor removes it
}

void FileSet::adopt(const fs::path& temporary, const fs::path& destination) {
  entries_.push_back({destination, temporary, false});
}

void FileSet::remove_at_commit(const fs::path& destination) { removals_.push_back(destination); }

fs::path FileSet::temporary(const fs::path& destination) const {
  for (const Entry& e : entries_)
    if (e.destination == destination) return e.temporary;
  return {};
}

std::vector<const FileSet::Entry*> FileSet::rename_order() const {
  std::vector<const Entry*> order;
  for (const Entry& e : entries_)
    if (!e.marker) order.push_back(&e);
  for (const Entry& e : entries_)
    if (e.marker) order.push_back(&e);
  return order;
}

// The files the commit replaces or removes, kept until every rename is done: the old markers
// first, then the data files, then the removals (always moved aside: they must vanish).
std::vector<FileSet::Kept> FileSet::keep_replaced(const std::vector<const Entry*>& order) const {
  std::vector<std::pair<fs::path, bool>> replaced;  // (destination, moved aside)
  for (const bool markers : {true, false})
    for (const Entry* e : order)
      if (e->marker == markers && exists_no_follow(e->destination))
        replaced.emplace_back(e->destination, !style_.keep_in_place);
  for (const fs::path& path : removals_) {
    bool is_directory = false;
    bool listed = false;
    for (const auto& r : replaced) listed = listed || r.first == path;
    if (exists_no_follow(path, &is_directory) && !is_directory && !listed)
      replaced.emplace_back(path, true);
  }
  std::vector<Kept> kept;
  for (const auto& [destination, moved] : replaced) {
    const char* const left_as_it_was = " (the folder was left as it was)";
    fs::path old_version;
    try {
      old_version = style_.temporary(destination, true);
    } catch (const std::exception& e) {
      roll_back(kept, {});
      throw std::runtime_error(e.what() + std::string(moved ? left_as_it_was : ""));
    }
    const bool ok = moved ? ::rename(destination.c_str(), old_version.c_str()) == 0
                          : ::unlink(old_version.c_str()) == 0 &&
                                ::link(destination.c_str(), old_version.c_str()) == 0;
    if (!ok) {
      const int error = errno;
      ::unlink(old_version.c_str());
      roll_back(kept, {});
      throw std::runtime_error(moved ? "cannot move " + destination.string() +
                                           " aside: " + std::strerror(error) + left_as_it_was
                                     : system_error("keep the old version of", destination, error));
    }
    kept.push_back({destination, old_version, moved});
  }
  return kept;
}

// Puts the folder back as it was: the new files placed are taken back (their old versions
// renamed over them, or they are removed), the files moved aside are moved back, the hard links
// of the others dropped.
void FileSet::roll_back(const std::vector<Kept>& kept, const std::vector<fs::path>& placed) const {
  std::vector<bool> restored(kept.size(), false);
  for (auto p = placed.rbegin(); p != placed.rend(); ++p) {
    bool had_old = false;
    for (std::size_t k = 0; k < kept.size(); ++k)
      if (kept[k].destination == *p && !restored[k]) {
        static_cast<void>(::rename(kept[k].old_version.c_str(), p->c_str()));
        restored[k] = had_old = true;
      }
    if (!had_old) ::unlink(p->c_str());
  }
  for (std::size_t k = kept.size(); k-- > 0;) {
    if (restored[k]) continue;
    if (kept[k].moved)
      static_cast<void>(::rename(kept[k].old_version.c_str(), kept[k].destination.c_str()));
    else
      ::unlink(kept[k].old_version.c_str());
  }
}

void FileSet::commit(const std::function<void()>& before_renames) {
  if (committed_) throw std::logic_error("a file set committed twice");
  const std::vector<const Entry*> order = rename_order();
  for (const Entry* e : order) {
    bool is_directory = false;
    if (exists_no_follow(e->destination, &is_directory) && is_directory)
      throw std::runtime_error("cannot write " + e->destination.string() +
                               ": a directory is in the way (nothing was written)");
  }
  // One file alone is replaced by its rename: there is nothing to put back.
  const bool alone = entries_.size() == 1 && removals_.empty();
  const std::vector<Kept> kept = alone ? std::vector<Kept>{} : keep_replaced(order);
  if (before_renames) before_renames();
  std::vector<fs::path> placed;
  for (const Entry* e : order) {
    if (::rename(e->temporary.c_str(), e->destination.c_str()) != 0) {
      const int error = errno;
      roll_back(kept, placed);
      throw std::runtime_error(
          system_error("rename " + e->temporary.string() + " to", e->destination, error) +
          (style_.keep_in_place ? " (no file was replaced)" : " (the folder was left as it was)"));
    }
    placed.push_back(e->destination);
  }
  for (const Kept& k : kept) ::unlink(k.old_version.c_str());
  committed_ = true;
}

}  // namespace remora::io
