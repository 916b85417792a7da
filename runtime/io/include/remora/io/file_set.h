// A set of files that appears whole or not at all: each file is staged under a unique temporary
// name in its destination folder and renamed into place only when every file of the set is
// complete; a failure puts back what was replaced and removes every temporary. The generator's
// outputs and the application's output folders are both written through it; each names its
// temporaries its own way (FileSetStyle).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace remora::io {

/// Creates a new, empty file from an mkstemps template whose last `suffix_length` characters
/// follow the XXXXXX (mode 0666 less the umask, as a plain create), and returns its path. Throws
/// std::runtime_error "cannot create a temporary file in FOLDER: why".
std::filesystem::path create_unique_file(std::string path_template, int suffix_length = 0);

/// How a set names its temporaries and keeps the files it replaces until every rename is done.
struct FileSetStyle {
  /// A new, empty temporary beside `destination` (create_unique_file): for its new text, or
  /// (`old_version`) for the version it replaces.
  std::function<std::filesystem::path(const std::filesystem::path& destination, bool old_version)>
      temporary;
  /// true: a replaced file stays in place until its new version is renamed over it, its old
  /// version kept as a hard link (a destination is never missing). false: every replaced file is
  /// moved aside before the first rename, the markers first, so that no old marker describes a
  /// folder whose files are being replaced.
  bool keep_in_place = false;
  /// Each staged text is flushed to disk (fsync) before the renames.
  bool sync = false;
};

/// The files of one set, staged, then renamed into place by commit(): the data files first, the
/// markers last. Without commit() the destructor removes every temporary.
class FileSet {
 public:
  explicit FileSet(FileSetStyle style);
  ~FileSet();
  FileSet(const FileSet&) = delete;
  FileSet& operator=(const FileSet&) = delete;

  /// A new empty temporary for `destination`; returns its path (write it, then commit()).
  std::filesystem::path add(const std::filesystem::path& destination, bool marker = false);
  /// Stages `text` as `destination`. Throws std::runtime_error "cannot write TEMPORARY: why".
  void write(const std::filesystem::path& destination, const std::string& text,
             bool marker = false);
  /// Takes over an existing temporary file (one of the style's) as `destination`.
  void adopt(const std::filesystem::path& temporary, const std::filesystem::path& destination);
  /// `destination` is removed at commit (it is put back when the commit fails).
  void remove_at_commit(const std::filesystem::path& destination);
  /// The temporary staged for `destination`, or an empty path.
  std::filesystem::path temporary(const std::filesystem::path& destination) const;

  /// Renames the set into place. A destination that is a folder is refused before anything is
  /// renamed ("cannot write PATH: a directory is in the way (nothing was written)"); a rename
  /// that fails puts every file back as it was and throws std::runtime_error naming the file.
  /// `before_renames`, when set, is called once everything is staged and kept, before the first
  /// rename. A set of one file without removals is renamed directly over its destination.
  void commit(const std::function<void()>& before_renames = {});

 private:
  struct Entry {
    std::filesystem::path destination, temporary;
    bool marker = false;
  };
  struct Kept {
    std::filesystem::path destination, old_version;
    bool moved = false;  // moved aside (else a hard link, the destination still in place)
  };
  std::vector<const Entry*> rename_order() const;
  std::vector<Kept> keep_replaced(const std::vector<const Entry*>& order) const;
  void roll_back(const std::vector<Kept>& kept,
                 const std::vector<std::filesystem::path>& placed) const;

  FileSetStyle style_;
  std::vector<Entry> entries_;
  std::vector<std::filesystem::path> removals_;
  bool committed_ = false;
};

}  // namespace remora::io
