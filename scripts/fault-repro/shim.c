// An LD_PRELOAD library for scripts/fault-repro.sh: it puts a fault at an exact moment of a run
// folder's writes, the same way for any build of spotter (old builds have no test hooks).
//
//   FAULT_AFTER_RENAME_TO=SUFFIX  the moment: right after the Nth rename() (FAULT_NTH, default 1)
//                                 whose new path ends with SUFFIX
//   FAULT_ACTION=kill             then the process sends itself SIGKILL (an OOM kill, a lost node)
//   FAULT_ACTION=enospc           then every later write() to a file returns ENOSPC (a full disk)
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int disk_full = 0;

static int EndsWith(const char* s, const char* suffix) {
  const size_t n = strlen(s), m = strlen(suffix);
  return n >= m && strcmp(s + n - m, suffix) == 0;
}

int rename(const char* from, const char* to) {
  static int (*real)(const char*, const char*) = NULL;
  static int seen = 0;
  if (real == NULL) real = (int (*)(const char*, const char*))dlsym(RTLD_NEXT, "rename");
  const int result = real(from, to);
  const char* suffix = getenv("FAULT_AFTER_RENAME_TO");
  const char* nth = getenv("FAULT_NTH");
  if (result == 0 && suffix != NULL && EndsWith(to, suffix) &&
      ++seen == (nth != NULL ? atoi(nth) : 1)) {
    const char* action = getenv("FAULT_ACTION");
    if (action != NULL && strcmp(action, "enospc") == 0) {
      disk_full = 1;
    } else {
      raise(SIGKILL);
    }
  }
  return result;
}

ssize_t write(int fd, const void* buffer, size_t size) {
  static ssize_t (*real)(int, const void*, size_t) = NULL;
  if (real == NULL) real = (ssize_t (*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
  struct stat st;
  if (disk_full && fd > 2 && fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd, buffer, size);
}
