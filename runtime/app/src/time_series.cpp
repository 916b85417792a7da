#include "remora/app/time_series.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "remora/app/shortest_decimal.h"
#include "remora/io/csv.h"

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

}  // namespace

bool is_remora_temporary(const std::string& file_name) {
  return file_name.rfind(kTemporaryPrefix, 0) == 0;
}

std::string make_temporary(const std::string& dir, const std::string& suffix) {
  return io::create_unique_file(
             (dir.empty() ? std::string(".") : dir) + "/" + kTemporaryPrefix + "XXXXXX" + suffix,
             static_cast<int>(suffix.size()))
      .string();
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
        throw std::runtime_error("output folder " + dir + " is in use by another remora process" +
                                 (holder.empty() ? std::string() : " (pid " + holder + ")") +
                                 "; wait for it to finish or choose another output folder");
      }
      errno = error;
      io_error("cannot lock", path_);
    }
    struct stat opened {
    }, named{};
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

namespace {

// The application's way with a file set: kTemporaryPrefix temporaries in the destination's
// folder (an OutputFolderLock removes those of a killed run), what is replaced moved aside.
io::FileSetStyle output_folder_style() {
  return {[](const fs::path& destination, bool) {
            return fs::path(make_temporary(folder_of(destination.string())));
          },
          /*keep_in_place=*/false, /*sync=*/false};
}

}  // namespace

OutputTransaction::OutputTransaction(std::string dir)
    : dir_(std::move(dir)), files_(output_folder_style()) {}

std::string OutputTransaction::add(const std::string& name, bool marker) {
  return files_.add(path_of(name), marker).string();
}

void OutputTransaction::write(const std::string& name, const std::string& text, bool marker) {
  files_.write(path_of(name), text, marker);
}

void OutputTransaction::adopt(const std::string& temporary, const std::string& name) {
  files_.adopt(temporary, path_of(name));
}

void OutputTransaction::remove_at_commit(const std::string& name) {
  files_.remove_at_commit(path_of(name));
}

std::string OutputTransaction::temporary(const std::string& name) const {
  return files_.temporary(path_of(name)).string();
}

void OutputTransaction::commit() { files_.commit(); }

// ---------------------------------------------------------------------------------------------
// TimeSeriesWriter

// The formatting thread. It owns the text buffer and the cache of formatted values; the
// producer (row()) and it share only `pending`, `has_pending`, `done` and `error`.
struct TimeSeriesWriter::Formatter {
  Formatter(std::FILE* file, std::string temporary, std::size_t columns, std::string header)
      : file(file), temporary(std::move(temporary)), columns(columns), buffer(std::move(header)) {
    buffer.reserve(kBufferBytes);
    formatted.resize(256);
    thread = std::thread([this] { loop(); });
  }
  ~Formatter() { stop(); }

  // Waits until `pending` is free, then hands `block` over (and takes back an empty vector).
  void hand_over(std::vector<double>& block) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      taken.wait(lock, [this] { return !has_pending || error != nullptr; });
      if (error != nullptr) std::rethrow_exception(error);
      pending.swap(block);
      has_pending = true;
    }
    given.notify_one();
    block.clear();
  }

  // Formats what was handed over, stops the thread and writes the rest; throws its error.
  void finish() {
    stop();
    if (error != nullptr) std::rethrow_exception(error);
    flush();
  }

  void stop() {
    if (!thread.joinable()) return;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      done = true;
    }
    given.notify_one();
    thread.join();
  }

  void loop() {
    std::vector<double> work;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        given.wait(lock, [this] { return has_pending || done; });
        if (!has_pending) return;  // done, and every block written
        work.swap(pending);
        has_pending = false;
      }
      taken.notify_one();
      try {
        for (std::size_t k = 0; k + columns <= work.size(); k += columns) format_row(&work[k]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        error = std::current_exception();
        taken.notify_one();
        return;
      }
      work.clear();
    }
  }

  void format_row(const double* values) {
    // The shortest decimal that reads back as the same double (fmt's "{}" text, the digits of
    // std::to_chars): every value round-trips exactly through strtod. At most 24 characters
    // ("-2.2250738585072014e-308"), so the row is written in place with room for 24 characters
    // and a separator per value.
    constexpr std::size_t kWidest = kShortestDecimalWidest;
    const std::size_t start = buffer.size();
    buffer.resize(start + columns * (kWidest + 1));
    char* p = &buffer[start];
    for (std::size_t i = 0; i < columns; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, &values[i], sizeof bits);
      FormattedValue& f = formatted[(bits * 0x9E3779B97F4A7C15ull) >> 56];  // 256 entries
      if (f.bits != bits) {
        f.bits = bits;
        f.size = static_cast<unsigned char>(write_shortest_decimal(values[i], f.text) - f.text);
      }
      std::memcpy(p, f.text, kWidest);  // a fixed size: copied inline
      p += f.size;
      *p++ = ',';
    }
    p[-1] = '\n';
    buffer.resize(static_cast<std::size_t>(p - buffer.data()));
    if (buffer.size() > kBufferBytes - 4096) flush();
  }

  void flush() {
    if (!buffer.empty() && std::fwrite(buffer.data(), 1, buffer.size(), file) != buffer.size())
      io_error("cannot write", temporary);
    buffer.clear();
  }

  static constexpr std::size_t kBufferBytes = 1u << 18;  // written in chunks of 256 KiB
  std::FILE* file;
  std::string temporary;
  std::size_t columns;
  std::string buffer;
  // The text of recently formatted values, by their bits (direct-mapped): a value seen again
  // (a constant column, tau applied equal to tau commanded) is copied, not formatted again.
  struct FormattedValue {
    std::uint64_t bits = 0;  // every entry is valid: it starts as +0.0, written "0"
    unsigned char size = 1;
    char text[kShortestDecimalRoom] = {'0'};
  };
  std::vector<FormattedValue> formatted;

  std::mutex mutex;
  std::condition_variable given, taken;
  std::vector<double> pending;
  bool has_pending = false, done = false;
  std::exception_ptr error;
  std::thread thread;
};

namespace {
// Rows are handed to the formatter in blocks of about this many values (32 KiB): small, so
// that finish() waits for little.
constexpr std::size_t kBlockValues = 4096;
}  // namespace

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
  // No columns, no header line (and no rows).
  std::string header = columns.empty() ? std::string() : csv::line(columns);
  const std::size_t rows_per_block =
      std::max<std::size_t>(1, kBlockValues / std::max<std::size_t>(1, columns_));
  block_.reserve(rows_per_block * columns_);
  try {
    formatter_ = std::make_unique<Formatter>(file_, temporary_, columns_, std::move(header));
  } catch (...) {  // no thread: nothing written, nothing left
    std::fclose(file_);
    if (own_temporary_) ::unlink(temporary_.c_str());
    throw;
  }
}

TimeSeriesWriter::~TimeSeriesWriter() {
  formatter_.reset();  // joins the thread (after it formats what it was given)
  if (file_ != nullptr) {
    std::fclose(file_);
    if (own_temporary_) std::remove(temporary_.c_str());
  }
}

void TimeSeriesWriter::row(const double* values, std::size_t count) {
  if (count != columns_)
    throw std::logic_error(
        fmt::format("time series {}: row of {} values for {} columns", path_, count, columns_));
  if (count == 0) return;  // no columns: no rows (as the header is empty)
  block_.insert(block_.end(), values, values + count);
  if (block_.size() + count > block_.capacity()) hand_over();
}

void TimeSeriesWriter::hand_over() {
  const std::size_t capacity = block_.capacity();
  formatter_->hand_over(block_);
  block_.reserve(capacity);
}

void TimeSeriesWriter::finish() {
  if (!block_.empty()) hand_over();
  formatter_->finish();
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
  io::FileSet file(output_folder_style());
  file.write(path, text);
  file.commit();
}

}  // namespace remora
