#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "spotter/error.h"
#include "spotter/io.h"
#include "spotter/run_folder.h"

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

TEST(DeferredSync, WritesInsideItAreInPlaceAndWholeBeforeFinish) {
  const auto dir = FreshDir("deferred_sync");
  {
    DeferredSync sync(dir);
    WriteFileAtomic(dir / "a.txt", "old");
    WriteFileAtomic(dir / "a.txt", "new");
    WriteFileAtomic(dir / "b.txt", "b");
    EXPECT_EQ(Read(dir / "a.txt"), "new");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
    sync.Finish();
    sync.Finish();  // a second Finish does nothing
  }
  WriteFileAtomic(dir / "c.txt", "after");  // outside a scope again
  EXPECT_EQ(Read(dir / "c.txt"), "after");
}

TEST(DeferredSync, AFolderThatIsGoneNamesIt) {
  const auto dir = FreshDir("deferred_gone") / "gone";
  DeferredSync sync(dir);
  try {
    sync.Finish();
    FAIL() << "syncing " << dir << " succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" + dir.string() + "': No such file"),
              std::string::npos)
        << e.what();
  }
}

TEST(LibraryHash, IsWordWiseFnv1a64WithItsTailBytewise) {
  const auto dir = FreshDir("library_hash");
  WriteFileAtomic(dir / "empty", "");
  WriteFileAtomic(dir / "nine", "abcdefghi");
  // FNV-1a 64 over the word 0x6867666564636261 ("abcdefgh", little-endian), then 'i'.
  EXPECT_EQ(LibraryHash(dir / "empty"), "w:cbf29ce484222325");
  EXPECT_EQ(LibraryHash(dir / "nine"), "w:e8f77a2949db571f");
  EXPECT_EQ(FileHash(dir / "nine"), "fb321124e0e3a8cc");  // bytewise, as older runs recorded
  EXPECT_EQ(LibraryHash(dir / "missing"), "");
}

TEST(LibraryHash, SameLibraryReadsEitherForm) {
  const auto dir = FreshDir("same_library");
  WriteFileAtomic(dir / "lib.so", "abcdefghi");
  EXPECT_TRUE(SameLibrary(dir / "lib.so", "w:e8f77a2949db571f"));
  EXPECT_TRUE(SameLibrary(dir / "lib.so", "fb321124e0e3a8cc"));
  EXPECT_FALSE(SameLibrary(dir / "lib.so", "w:fb321124e0e3a8cc"));
  EXPECT_FALSE(SameLibrary(dir / "lib.so", "e8f77a2949db571f"));
}

}  // namespace
}  // namespace spotter
