#include "remora/app/time_series.h"

#include <fcntl.h>
#include <fmt/compile.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace remora {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void io_error(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}

std::string folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

bool exists_no_follow(const std::string& path, bool* is_directory = nullptr) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) return false;
  if (is_directory) *is_directory = S_ISDIR(info.st_mode);
  return true;
}

}  // namespace

bool is_remora_temporary(const std::string& file_name) {
  return file_name.rfind(kTemporaryPrefix, 0) == 0;
}

std::string make_temporary(const std::string& dir, const std::string& suffix) {
  std::string name = (dir.empty() ? std::string(".") : dir) + "/" + kTemporaryPrefix + "XXXXXX" +
                     suffix;
  const int fd = ::mkstemps(name.data(), static_cast<int>(suffix.size()));
  if (fd < 0) io_error("cannot create a temporary file in", dir.empty() ? "." : dir);
  // mkstemp creates the file 0600; give it the mode a plain create would (0666 less the umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  static_cast<void>(::fchmod(fd, 0666 & ~mask));
  ::close(fd);
  return name;
}

// ---------------------------------------------------------------------------------------------
// OutputFolderLock

OutputFolderLock::OutputFolderLock(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the output folder " + dir + ": " + ec.message());
  path_ = dir + "/" + kLockFileName;
  // The holder removes the lock file when it is done: a lock taken on a file that was removed
  // meanwhile is no lock, so check that the path still names the locked file, else retry.
  for (int attempt = 0;; ++attempt) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd_ < 0) io_error("cannot write to the output folder", dir);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      char pid[32] = {0};
      const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK) {
        const std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : "";
        throw std::runtime_error(
            "output folder " + dir + " is in use by another remora process" +
            (holder.empty() ? std::string() : " (pid " + holder + ")") +
            "; wait for it to finish or choose another output folder");
      }
      errno = error;
      io_error("cannot lock", path_);
    }
    struct stat opened {}, named {};
    if (::fstat(fd_, &opened) == 0 && ::stat(path_.c_str(), &named) == 0 &&
        opened.st_dev == named.st_dev && opened.st_ino == named.st_ino)
      break;
    ::close(fd_);
    fd_ = -1;
    if (attempt > 100) throw std::runtime_error("cannot lock " + path_ + ": it keeps changing");
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) static_cast<void>(::pwrite(fd_, pid.data(), pid.size(), 0));
  // Temporaries of a killed run: nobody else can be writing here now.
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (is_remora_temporary(entry.path().filename().string()) && !entry.is_directory(ec))
      fs::remove(entry.path(), ec);
  }
}

OutputFolderLock::~OutputFolderLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding the lock: see the constructor
  ::close(fd_);             // releases the flock
}

// ---------------------------------------------------------------------------------------------
// OutputTransaction

OutputTransaction::OutputTransaction(std::string dir) : dir_(std::move(dir)) {}

OutputTransaction::~OutputTransaction() {
  if (committed_) return;
  for (const Entry& e : entries_) ::unlink(e.temporary.c_str());
}

std::string OutputTransaction::add(const std::string& name, bool marker) {
  std::string tmp = make_temporary(dir_);
  entries_.push_back({name, tmp, marker});
  return tmp;
}

void OutputTransaction::adopt(const std::string& temporary, const std::string& name) {
  entries_.push_back({name, temporary, false});
}

void OutputTransaction::remove_at_commit(const std::string& name) { removals_.push_back(name); }

std::string OutputTransaction::temporary(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return e.temporary;
  return {};
}

void OutputTransaction::write(const std::string& name, const std::string& text, bool marker) {
  const std::string tmp = add(name, marker);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) io_error("cannot write", tmp);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) io_error("cannot write", tmp);  // the destructor removes it
}

void OutputTransaction::commit() {
  if (committed_) throw std::logic_error("output transaction committed twice");
  // The data files first, the markers last.
  std::vector<const Entry*> order;
  for (const Entry& e : entries_)
    if (!e.marker) order.push_back(&e);
  for (const Entry& e : entries_)
    if (e.marker) order.push_back(&e);
  auto destination = [&](const std::string& name) { return dir_ + "/" + name; };
  for (const Entry* e : order) {
    bool is_directory = false;
    if (exists_no_follow(destination(e->name), &is_directory) && is_directory)
      throw std::runtime_error("cannot write " + destination(e->name) +
                               ": a directory is in the way (nothing was written)");
  }
  // Move aside what is replaced or removed, the old markers first: from now on until the new
  // markers are in place, no marker describes the folder.
  std::vector<std::string> aside;  // destinations that exist, markers first
  for (const Entry* e : order)
    if (e->marker && exists_no_follow(destination(e->name))) aside.push_back(destination(e->name));
  for (const Entry* e : order)
    if (!e->marker && exists_no_follow(destination(e->name))) aside.push_back(destination(e->name));
  for (const std::string& name : removals_) {
    bool is_directory = false;
    const std::string path = destination(name);
    if (exists_no_follow(path, &is_directory) && !is_directory &&
        std::find(aside.begin(), aside.end(), path) == aside.end())
      aside.push_back(path);
  }
  std::vector<std::pair<std::string, std::string>> moved;  // (destination, backup)
  std::vector<std::string> placed;
  auto roll_back = [&](const std::string& message) {
    const int error = errno;
    for (auto p = placed.rbegin(); p != placed.rend(); ++p) ::unlink(p->c_str());
    for (auto m = moved.rbegin(); m != moved.rend(); ++m)
      static_cast<void>(::rename(m->second.c_str(), m->first.c_str()));
    throw std::runtime_error(message + ": " + std::strerror(error) +
                             " (the folder was left as it was)");
  };
  for (const std::string& path : aside) {
    std::string backup;
    try {
      backup = make_temporary(dir_);
    } catch (const std::exception& e) {
      errno = EIO;
      roll_back(e.what());
    }
    if (::rename(path.c_str(), backup.c_str()) != 0) {
      const int error = errno;
      ::unlink(backup.c_str());
      errno = error;
      roll_back("cannot move " + path + " aside");
    }
    moved.emplace_back(path, backup);
  }
  for (const Entry* e : order) {
    if (::rename(e->temporary.c_str(), destination(e->name).c_str()) != 0)
      roll_back("cannot rename " + e->temporary + " to " + destination(e->name));
    placed.push_back(destination(e->name));
  }
  for (const auto& m : moved) ::unlink(m.second.c_str());
  committed_ = true;
}

// ---------------------------------------------------------------------------------------------
// TimeSeriesWriter

TimeSeriesWriter::TimeSeriesWriter(std::string path, const std::vector<std::string>& columns,
                                   std::string temporary)
    : path_(std::move(path)), temporary_(std::move(temporary)), columns_(columns.size()) {
  own_temporary_ = temporary_.empty();
  if (own_temporary_) temporary_ = make_temporary(folder_of(path_));
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (file_ == nullptr) {
    const int error = errno;
    if (own_temporary_) ::unlink(temporary_.c_str());
    errno = error;
    io_error("cannot write", temporary_);
  }
  buffer_.reserve(1 << 20);
  formatted_.resize(256);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    buffer_ += columns[i];
    buffer_ += i + 1 < columns.size() ? ',' : '\n';
  }
}

TimeSeriesWriter::~TimeSeriesWriter() {
  if (file_ != nullptr) {
    std::fclose(file_);
    if (own_temporary_) std::remove(temporary_.c_str());
  }
}

void TimeSeriesWriter::row(const double* values, std::size_t count) {
  if (count != columns_)
    throw std::logic_error(fmt::format("time series {}: row of {} values for {} columns", path_,
                                       count, columns_));
  // The shortest decimal that reads back as the same double (fmt's "{}", Dragonbox): every
  // value round-trips exactly through strtod. At most 24 characters ("-2.2250738585072014e-308"),
  // so the row is written in place with room for 24 characters and a separator per value.
  constexpr std::size_t kWidest = 24;
  if (count == 0) return;  // no columns: no rows (as the header is empty)
  const std::size_t start = buffer_.size();
  buffer_.resize(start + count * (kWidest + 1));
  char* p = &buffer_[start];
  for (std::size_t i = 0; i < count; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[i], sizeof bits);
    FormattedValue& f = formatted_[(bits * 0x9E3779B97F4A7C15ull) >> 56];  // 256 entries
    if (f.bits != bits) {
      f.bits = bits;
      f.size = static_cast<unsigned char>(fmt::format_to(f.text, FMT_COMPILE("{}"), values[i]) -
                                          f.text);
    }
    std::memcpy(p, f.text, kWidest);  // a fixed size: copied inline
    p += f.size;
    *p++ = ',';
  }
  p[-1] = '\n';
  buffer_.resize(static_cast<std::size_t>(p - buffer_.data()));
  if (buffer_.size() > (1u << 20) - 4096) flush();
}

void TimeSeriesWriter::flush() {
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    io_error("cannot write", temporary_);
  buffer_.clear();
}

void TimeSeriesWriter::finish() {
  flush();
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!closed) {
    const int error = errno;
    if (own_temporary_) std::remove(temporary_.c_str());
    errno = error;
    io_error("cannot write", temporary_);
  }
  if (own_temporary_ && ::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary_.c_str());
    errno = error;
    io_error("cannot rename " + temporary_ + " to", path_);
  }
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = make_temporary(folder_of(path));
  std::FILE* f = std::fopen(temporary.c_str(), "wb");
  if (f == nullptr) {
    const int error = errno;
    std::remove(temporary.c_str());
    errno = error;
    io_error("cannot write", temporary);
  }
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) {
    const int error = errno;
    std::remove(temporary.c_str());
    errno = error;
    io_error("cannot write", path);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    errno = error;
    io_error("cannot rename " + temporary + " to", path);
  }
}

}  // namespace remora
