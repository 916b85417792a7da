// What the generator reads and writes as files, apart from templates: the SHA-256 of the vehicle
// file (the banner shows it, docs/model.md, "The generator") and the atomic write of the outputs.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace remora::gen {

/// SHA-256 of a file's bytes (OpenSSL EVP), lower-case hex. Throws when the file is unreadable.
std::string sha256_of_file(const std::string& path);

/// A file to write: its destination and its full text.
struct OutputFile {
  std::filesystem::path path;
  std::string text;
};

/// Writes every file or none, as one io::FileSet (remora/io/file_set.h) kept in place: each text
/// goes first to a fresh temporary file in its destination folder (flushed to disk), and only
/// when all of them are complete are they renamed over their
/// destinations. On any failure the temporary files are removed and an exception names the file;
/// a destination is never left half-written or truncated, and when a rename fails (a folder in
/// the way is refused before any), the files already renamed are restored to their old versions
/// (kept as hard links until all renames succeed): the set is all old or all new. The folders
/// must exist.
///
/// The temporary names carry the writer's process id: `.<file>.<pid>.XXXXXX` (the new text) and
/// `.<file>.old.<pid>.XXXXXX` (the old version). A writer killed before it could remove them
/// (SIGKILL) leaves them behind; the next write of the same files removes every such temporary
/// whose process is gone, and never one of a writer still running. `before_renames`, when set,
/// is called once everything is staged, before the first rename.
void write_files_atomically(const std::vector<OutputFile>& files,
                            const std::function<void()>& before_renames = {});

/// Removes the temporaries that writers no longer running left beside `files` (the names above);
/// the names of the removed ones. write_files_atomically calls it first.
std::vector<std::filesystem::path> remove_stale_temporaries(const std::vector<OutputFile>& files);

}  // namespace remora::gen
