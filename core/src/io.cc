#include "spotter/io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <iterator>

#include "spotter/error.h"

namespace spotter {
namespace fs = std::filesystem;
namespace {

/// DeferredSync objects alive on this thread.
thread_local int deferred_syncs = 0;

fs::path TempPathFor(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.parent_path() / ("." + path.filename().string() + ".tmp." +
                               std::to_string(::getpid()) + "." + std::to_string(counter++));
}

/// An existing target that is not a regular file (a device such as /dev/null or /dev/stdout, a
/// FIFO): written through, never replaced by a rename.
bool IsSpecialFile(const fs::path& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

/// fsync of a written file; errno of the failure, 0 on success.
int SyncFile(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return errno;
  int err = ::fsync(fd) == 0 ? 0 : errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  return err;
}

std::string Reason(int err, const char* otherwise = "write failed") {
  return err == 0 ? otherwise : std::strerror(err);
}

}  // namespace

AtomicFile::AtomicFile(fs::path path)
    : path_(std::move(path)), temp_(IsSpecialFile(path_) ? path_ : TempPathFor(path_)) {
  errno = 0;
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw Error("cannot write '" + path_.string() + "': " + Reason(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    if (temp_ != path_) fs::remove(temp_, ec);
  }
}

void AtomicFile::Commit() {
  // A stream that went bad while writing has the write's errno; otherwise the flush's.
  if (out_) errno = 0;
  out_.flush();
  int err = out_ ? 0 : errno;
  bool ok = static_cast<bool>(out_);
  out_.close();
  if (ok && !out_) {
    ok = false;
    err = errno;
  }
  if (!ok) throw Error("cannot write '" + path_.string() + "': " + Reason(err));
  if (temp_ == path_) {
    committed_ = true;  // written through: nothing to sync or rename
    return;
  }
  if (deferred_syncs == 0) {
    if (const int sync_err = SyncFile(temp_); sync_err != 0) {
      throw Error("cannot write '" + path_.string() + "': " + std::strerror(sync_err));
    }
  }
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw Error("cannot write '" + path_.string() + "': " + ec.message());
  committed_ = true;
}

DeferredSync::DeferredSync(fs::path dir) : dir_(std::move(dir)) { ++deferred_syncs; }

DeferredSync::~DeferredSync() {
  if (active_) --deferred_syncs;
}

void DeferredSync::Finish() {
  if (!active_) return;
  active_ = false;
  --deferred_syncs;
  const int fd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY);
  int err = fd < 0 ? errno : (::syncfs(fd) == 0 ? 0 : errno);
  if (fd >= 0 && ::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) throw Error("cannot write '" + dir_.string() + "': " + std::strerror(err));
}

std::string ReadTextFile(const fs::path& file, const std::string& who) {
  std::error_code ec;
  if (fs::is_directory(file, ec)) {
    throw ParamError(who + ": cannot read the file (it is a folder)");
  }
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ParamError(who + ": cannot read the file (" + Reason(errno, "read failed") + ")");
  std::string text;
  try {
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::exception&) {
    in.setstate(std::ios::badbit);
  }
  if (in.bad()) {
    throw ParamError(who + ": cannot read the file (" + Reason(errno, "read failed") + ")");
  }
  return text;
}

void WriteFileAtomic(const fs::path& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.Commit();
}

}  // namespace spotter
