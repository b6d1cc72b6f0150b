#include <gtest/gtest.h>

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

}  // namespace
}  // namespace spotter
