// Files written atomically: the content goes to a temporary file in the same folder, is flushed
// to disk, and replaces the target by rename(). A reader sees the old file or the new one, never
// a partial one; an interrupted write leaves the old file untouched. An existing target that is
// not a regular file (a device such as /dev/null or /dev/stdout, a FIFO) is written through,
// never replaced. A failure names the file and the system's reason ("No space left on device").
// Many files written together (a checkpoint) can share one flush to disk: see DeferredSync.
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

/// While one lives on a thread, the atomic writes of that thread (the host's and those of the
/// plugins it calls, which write through WriteFileAtomic too) are renamed into place without
/// their own fsync; Finish() then makes all of them durable at once with one syncfs() of the
/// file system that holds `dir`. A checkpoint writes a dozen small files: one flush instead of a
/// dozen. Every write stays atomic for a reader and against a killed process (rename() is);
/// only the moment they reach the disk moves, and it is still before Finish() returns.
class SPOTTER_API DeferredSync {
 public:
  explicit DeferredSync(std::filesystem::path dir);
  ~DeferredSync();
  DeferredSync(const DeferredSync&) = delete;
  DeferredSync& operator=(const DeferredSync&) = delete;

  /// Flushes the file system of `dir`. @throws Error naming `dir` with the system's reason.
  void Finish();

 private:
  std::filesystem::path dir_;
  bool active_ = true;
};

}  // namespace spotter
