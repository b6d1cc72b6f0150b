#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "spotter/error.h"
#include "spotter/io.h"

namespace spotter {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path FreshDir(const std::string& name) {
  const auto dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(AtomicFile, WriteReplacesWholeFileAndLeavesNoTemporary) {
  const auto dir = FreshDir("atomic_write");
  WriteFileAtomic(dir / "a.txt", "old");
  WriteFileAtomic(dir / "a.txt", "new content");
  EXPECT_EQ(Read(dir / "a.txt"), "new content");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, AbandonedWriteKeepsTheOldFile) {
  const auto dir = FreshDir("atomic_abandon");
  WriteFileAtomic(dir / "a.txt", "old");
  {
    AtomicFile file(dir / "a.txt");
    file.stream() << "half of a new";
  }
  EXPECT_EQ(Read(dir / "a.txt"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, UnwritableFolderNamesTheFile) {
  try {
    WriteFileAtomic("/nonexistent-folder/x.csv", "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent-folder/x.csv'"), std::string::npos);
  }
}

/// A "full" device (ENOSPC on every write): /dev/full's twin in the scratch folder when this
/// process may make device nodes (so an old build that renames over its target clobbers only
/// the twin), else /dev/full itself.
fs::path FullDevice(const fs::path& dir) {
  const fs::path twin = dir / "full";
  if (::mknod(twin.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) return twin;
  return "/dev/full";
}

TEST(AtomicFile, ANoSpaceFailureSaysSoAndNamesTheFile) {
  const auto dir = FreshDir("atomic_full");
  const fs::path full = FullDevice(dir);
  try {
    WriteFileAtomic(full, "some content\n");
    FAIL() << "writing to " << full << " succeeded";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'" + full.string() + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("No space left on device"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  // The device is written through, never replaced by a regular file.
  EXPECT_TRUE(fs::is_character_file(full));
  AtomicFile file(full);
  file.stream() << std::string(1 << 16, 'x');  // more than a stream buffer
  try {
    file.Commit();
    FAIL() << "writing to " << full << " succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, ADeviceIsWrittenThroughNotReplaced) {
  WriteFileAtomic("/dev/null", "nothing\n");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

}  // namespace
}  // namespace spotter
