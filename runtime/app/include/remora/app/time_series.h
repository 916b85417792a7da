// Output files that appear whole or not at all, even with several processes and killed runs:
// every file is written under a unique temporary name in its destination folder
// (".remora-tmp.XXXXXX", mkstemp) and renamed into place only when complete. A run's files (CSV,
// JSON, figures) form one OutputTransaction, committed together with the JSON summary renamed
// last (the commit marker); an OutputFolderLock keeps a second remora process out of the folder
// and removes the temporaries a killed run left.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "remora/io/file_set.h"

namespace remora {

/// The prefix of every temporary file name Remora creates in an output folder.
inline constexpr const char* kTemporaryPrefix = ".remora-tmp.";
/// The lock file of an output folder (OutputFolderLock): it holds the holder's pid and is removed
/// when the holder is done (a killed holder leaves it; it locks nothing then).
inline constexpr const char* kLockFileName = ".remora.lock";

/// Whether a file name (no folder) is one of Remora's temporaries.
bool is_remora_temporary(const std::string& file_name);

/// Creates a new, empty file `DIR/.remora-tmp.XXXXXX<suffix>` (unique, mode 0666 less the umask)
/// and returns its path. Throws std::runtime_error naming the folder.
std::string make_temporary(const std::string& dir, const std::string& suffix = "");

/// Exclusive use of an output folder by this process (flock on DIR/.remora.lock, released at
/// destruction, which removes the lock file, or when the process dies, even by kill -9).
/// Creates the folder. A second writer is
/// refused, not queued: the constructor throws std::runtime_error "output folder DIR is in use by
/// another remora process (pid N)". Once the lock is held, the temporaries a killed run left in
/// the folder (kTemporaryPrefix) are removed: no live process can own them.
class OutputFolderLock {
 public:
  explicit OutputFolderLock(const std::string& dir);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
  std::string path_;
};

/// A set of files of one folder written as a unit: an io::FileSet (remora/io/file_set.h) of
/// kTemporaryPrefix temporaries that moves aside what it replaces. Each file is staged under a
/// temporary name; commit() renames them all into place, the markers (the run's JSON summary)
/// last, after moving every file it replaces aside: on any failure (a destination that is a
/// folder, a rename that fails) the files already renamed are taken back, the replaced ones
/// restored and the temporaries removed, so the folder holds the old set or the new set, never a
/// mix. Without commit() the destructor removes every temporary. A process killed midway leaves
/// only temporaries (removed by the next OutputFolderLock) and, at worst, data files without
/// their marker.
class OutputTransaction {
 public:
  explicit OutputTransaction(std::string dir);

  const std::string& dir() const { return dir_; }
  /// A new empty temporary for DIR/name; returns its path (write it, then commit()).
  std::string add(const std::string& name, bool marker = false);
  /// Stages `text` as DIR/name. Throws std::runtime_error when it cannot be written.
  void write(const std::string& name, const std::string& text, bool marker = false);
  /// Takes over an existing temporary file of the folder (make_temporary) as DIR/name.
  void adopt(const std::string& temporary, const std::string& name);
  /// DIR/name is removed at commit (e.g. a stale figure this run could not draw).
  void remove_at_commit(const std::string& name);
  /// The temporary path staged for `name`, or "" when none.
  std::string temporary(const std::string& name) const;
  /// Renames the set into place (see the class). Throws std::runtime_error naming the file.
  void commit();

 private:
  std::string path_of(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
  io::FileSet files_;
};

/// A time-series CSV, written off the simulation's path: row() copies the values into a block,
/// and a thread of the writer's own formats full blocks and writes them while the run goes on
/// (at most two blocks wait; row() waits only when the formatting falls that far behind). The
/// bytes are the same as formatting in place. A write error on that thread is thrown by the next
/// row() or by finish().
class TimeSeriesWriter {
 public:
  /// Opens `temporary` (or, when empty, a new temporary beside PATH) for writing and writes the
  /// header. Throws std::runtime_error naming the path.
  TimeSeriesWriter(std::string path, const std::vector<std::string>& columns,
                   std::string temporary = "");
  ~TimeSeriesWriter();  // stops the thread; removes an own temporary unless finish() was called
  TimeSeriesWriter(const TimeSeriesWriter&) = delete;
  TimeSeriesWriter& operator=(const TimeSeriesWriter&) = delete;

  /// Appends one row; `count` must equal the number of columns.
  void row(const double* values, std::size_t count);
  /// Waits for the rows handed over, flushes and closes; renames an own temporary to PATH (a
  /// given one is an OutputTransaction's, which renames it at commit).
  void finish();
  const std::string& path() const { return path_; }
  const std::string& temporary() const { return temporary_; }

 private:
  struct Formatter;  // the thread, its queue and its buffers (time_series.cpp)
  void hand_over();  // the filled block to the formatter
  std::string path_, temporary_;
  bool own_temporary_ = true;
  std::size_t columns_;
  std::FILE* file_ = nullptr;
  std::vector<double> block_;  // rows not yet handed over
  std::unique_ptr<Formatter> formatter_;
};

/// Writes `text` to a new temporary beside PATH and renames it to PATH (an OutputTransaction of
/// one file); the temporary is removed on any failure. Throws std::runtime_error naming the path.
void write_file_atomically(const std::string& path, const std::string& text);

/// The bytes of the file at PATH. Throws std::runtime_error "PATH: cannot be read".
std::string read_text_file(const std::string& path);

}  // namespace remora
