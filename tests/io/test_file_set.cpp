// The atomic file set (remora/io/file_set.h): every file of a set or none, the old set back
// after any failure, and no temporary left behind.
#include "remora/io/file_set.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using remora::io::FileSet;
using remora::io::FileSetStyle;

// A fresh folder, removed at the end.
struct Folder {
  Folder() {
    std::string name = (fs::temp_directory_path() / "remora-file-set.XXXXXX").string();
    path = ::mkdtemp(name.data());
  }
  ~Folder() { fs::remove_all(path); }
  fs::path path;
};

// The temporaries of these tests are `.t.XXXXXX` (new) and `.t.old.XXXXXX` (kept).
FileSetStyle style(bool keep_in_place) {
  return {
      [](const fs::path& destination, bool old_version) {
        return remora::io::create_unique_file(
            (destination.parent_path() / (old_version ? ".t.old.XXXXXX" : ".t.XXXXXX")).string());
      },
      keep_in_place, /*sync=*/keep_in_place};
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::vector<std::string> names_in(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

class FileSetTest : public ::testing::TestWithParam<bool> {};

TEST_P(FileSetTest, WritesEveryFileAndLeavesNoTemporary) {
  const Folder dir;
  write(dir.path / "b.csv", "old b");
  {
    FileSet set(style(GetParam()));
    set.write(dir.path / "a.csv", "new a");
    set.write(dir.path / "b.csv", "new b");
    set.write(dir.path / "c.json", "new c", /*marker=*/true);
    set.commit();
  }
  EXPECT_EQ(read(dir.path / "a.csv"), "new a");
  EXPECT_EQ(read(dir.path / "b.csv"), "new b");
  EXPECT_EQ(read(dir.path / "c.json"), "new c");
  EXPECT_EQ(names_in(dir.path), (std::vector<std::string>{"a.csv", "b.csv", "c.json"}));
}

TEST_P(FileSetTest, WithoutCommitNothingIsWrittenAndNoTemporaryStays) {
  const Folder dir;
  write(dir.path / "a.csv", "old a");
  {
    FileSet set(style(GetParam()));
    set.write(dir.path / "a.csv", "new a");
    set.write(dir.path / "b.csv", "new b");
  }
  EXPECT_EQ(read(dir.path / "a.csv"), "old a");
  EXPECT_EQ(names_in(dir.path), std::vector<std::string>{"a.csv"});
}

TEST_P(FileSetTest, AFailedWriteLeavesNoHalfWrittenFileAndNoTemporary) {
  const Folder dir;
  write(dir.path / "a.csv", "old a");
  // Files above 64 bytes cannot be written (EFBIG, the signal ignored).
  const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit previous{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &previous), 0);
  rlimit small = previous;
  small.rlim_cur = 64;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    FileSet set(style(GetParam()));
    set.write(dir.path / "b.csv", "short");
    set.write(dir.path / "a.csv", std::string(1000, 'x'));
    set.commit();
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &previous);
  std::signal(SIGXFSZ, previous_handler);
  EXPECT_EQ(message.rfind("cannot write " + (dir.path / ".t.").string(), 0), 0u) << message;
  EXPECT_EQ(read(dir.path / "a.csv"), "old a");
  EXPECT_EQ(names_in(dir.path), std::vector<std::string>{"a.csv"});
}

TEST_P(FileSetTest, ADirectoryInTheWayIsRefusedBeforeAnyRename) {
  const Folder dir;
  write(dir.path / "a.csv", "old a");
  fs::create_directory(dir.path / "b.json");
  FileSet set(style(GetParam()));
  set.write(dir.path / "a.csv", "new a");
  set.write(dir.path / "b.json", "new b", /*marker=*/true);
  try {
    set.commit();
    FAIL() << "committed over a directory";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + (dir.path / "b.json").string() +
                                         ": a directory is in the way (nothing was written)");
  }
  EXPECT_EQ(read(dir.path / "a.csv"), "old a");
}

TEST_P(FileSetTest, ARenameThatFailsPutsTheOldSetBackAndLeavesNoTemporary) {
  const Folder dir;
  write(dir.path / "a.csv", "old a");
  write(dir.path / "c.json", "old c");
  std::string message;
  {
    FileSet set(style(GetParam()));
    set.write(dir.path / "a.csv", "new a");
    set.write(dir.path / "b.csv", "new b");
    set.write(dir.path / "c.json", "new c", /*marker=*/true);
    try {
      // After the checks, before the renames: b.csv's rename, the second, cannot succeed.
      set.commit([&] {
        fs::create_directory(dir.path / "b.csv");
        write(dir.path / "b.csv" / "inside", "");
      });
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
  }
  EXPECT_NE(message.find("cannot rename"), std::string::npos) << message;
  EXPECT_EQ(read(dir.path / "a.csv"), "old a");
  EXPECT_EQ(read(dir.path / "c.json"), "old c");
  EXPECT_TRUE(fs::is_directory(dir.path / "b.csv"));
  EXPECT_EQ(names_in(dir.path), (std::vector<std::string>{"a.csv", "b.csv", "c.json"}));
}

TEST_P(FileSetTest, RemovalsHappenAtTheCommitAndComeBackWhenItFails) {
  const Folder dir;
  write(dir.path / "stale.svg", "old figure");
  {
    FileSet set(style(GetParam()));
    set.write(dir.path / "a.csv", "new a");
    set.remove_at_commit(dir.path / "stale.svg");
    EXPECT_TRUE(fs::exists(dir.path / "stale.svg"));
    set.commit();
  }
  EXPECT_EQ(names_in(dir.path), std::vector<std::string>{"a.csv"});
  write(dir.path / "stale.svg", "old figure");
  {
    FileSet set(style(GetParam()));
    set.write(dir.path / "b.csv", "new b");
    set.remove_at_commit(dir.path / "stale.svg");
    EXPECT_THROW(set.commit([&] { fs::create_directory(dir.path / "b.csv"); }), std::runtime_error);
  }
  EXPECT_EQ(read(dir.path / "stale.svg"), "old figure");
  EXPECT_EQ(names_in(dir.path), (std::vector<std::string>{"a.csv", "b.csv", "stale.svg"}));
}

INSTANTIATE_TEST_SUITE_P(KeepInPlaceOrAside, FileSetTest, ::testing::Values(true, false));

TEST(FileSet, KeptInPlaceADestinationIsNeverMissing) {
  const Folder dir;
  write(dir.path / "a.hpp", "old a");
  write(dir.path / "b.cpp", "old b");
  FileSet set(style(true));
  set.write(dir.path / "a.hpp", "new a");
  set.write(dir.path / "b.cpp", "new b");
  set.commit([&] {
    EXPECT_EQ(read(dir.path / "a.hpp"), "old a");
    EXPECT_EQ(read(dir.path / "b.cpp"), "old b");
  });
  EXPECT_EQ(read(dir.path / "a.hpp"), "new a");
}

TEST(FileSet, MovedAsideNoOldMarkerDescribesTheFolderDuringTheRenames) {
  const Folder dir;
  write(dir.path / "run.csv", "old csv");
  write(dir.path / "run.json", "old json");
  FileSet set(style(false));
  set.write(dir.path / "run.json", "new json", /*marker=*/true);
  set.write(dir.path / "run.csv", "new csv");
  set.commit([&] { EXPECT_FALSE(fs::exists(dir.path / "run.json")); });
  EXPECT_EQ(read(dir.path / "run.json"), "new json");
  EXPECT_EQ(read(dir.path / "run.csv"), "new csv");
}

TEST(FileSet, ATemporaryHasTheModeOfAPlainCreate) {
  const Folder dir;
  const mode_t mask = ::umask(022);
  const fs::path made = remora::io::create_unique_file((dir.path / ".t.XXXXXX.svg").string(), 4);
  ::umask(mask);
  EXPECT_EQ(made.extension(), ".svg");
  EXPECT_EQ(fs::status(made).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::others_read);
}

}  // namespace
