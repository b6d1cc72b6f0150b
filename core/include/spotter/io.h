// Files written atomically: the content goes to a temporary file in the same folder, is flushed
// to disk, and replaces the target by rename(). A reader sees the old file or the new one, never
// a partial one; an interrupted write leaves the old file untouched. An existing target that is
// not a regular file (a device such as /dev/null or /dev/stdout, a FIFO) is written through,
// never replaced. A failure names the file and the system's reason ("No space left on device").
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "spotter/export.h"

namespace spotter {

/// The whole text of `file`. @throws ParamError "WHO: cannot read the file (REASON)", the reason
/// being the system's ("No such file or directory") or "it is a folder".
SPOTTER_API std::string ReadTextFile(const std::filesystem::path& file, const std::string& who);

/// Writes `content` to `path` atomically. @throws Error naming the file on failure.
SPOTTER_API void WriteFileAtomic(const std::filesystem::path& path, const std::string& content);

/// A file being written; it appears at its path only on Commit(). Destroyed without Commit(),
/// the temporary file is removed and the target is left as it was.
class SPOTTER_API AtomicFile {
 public:
  /// @throws Error naming the file if the temporary file cannot be created.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, syncs and renames into place. @throws Error naming the file on failure.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace spotter
