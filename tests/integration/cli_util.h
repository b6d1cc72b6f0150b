// Running the real `spotter` binary from a test.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace spotter::testing {

namespace fs = std::filesystem;

struct Output {
  int code = -1;
  std::string out, err;
};

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline fs::path Scratch() {
  static const fs::path dir = [] {
    auto d = fs::path(::testing::TempDir()) / ("spotter-cli-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

/// Scratch() / name, emptied: a run folder no earlier test left behind.
inline fs::path FreshDir(const std::string& name) {
  const fs::path dir = Scratch() / name;
  fs::remove_all(dir);
  return dir;
}

/// Runs `spotter ARGS` through the shell; stdout and stderr are captured apart.
inline Output Spotter(const std::string& args) {
  const fs::path out = Scratch() / "stdout", err = Scratch() / "stderr";
  const std::string cmd = std::string("'") + SPOTTER_CLI + "' " + args + " >'" + out.string() +
                          "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  Output o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  o.out = Slurp(out);
  o.err = Slurp(err);
  return o;
}

/// Starts `spotter ARGS` in the background (no shell), stdout and stderr into dir/spawned.out
/// and dir/spawned.err; returns its pid, or -1 with a test failure.
inline pid_t StartSpotter(const std::vector<std::string>& args, const fs::path& dir) {
  std::vector<std::string> argv = {SPOTTER_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> a;
  for (auto& s : argv) a.push_back(s.data());
  a.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, (dir / "spawned.out").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, (dir / "spawned.err").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, a.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

/// Every file named `name` below `dir` (none if `dir` does not exist). Safe while another process
/// creates and renames files there: a scan broken by an entry vanishing under it starts again.
inline std::vector<fs::path> FindFiles(const fs::path& dir, const std::string& name) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    std::vector<fs::path> found;
    std::error_code ec;
    fs::recursive_directory_iterator it(dir, ec);
    if (ec) return found;
    const fs::recursive_directory_iterator end;
    while (it != end) {
      if (it->path().filename() == name) found.push_back(it->path());
      it.increment(ec);
      if (ec) break;
    }
    if (!ec) return found;
  }
  ADD_FAILURE() << "cannot scan " << dir << ": entries keep vanishing";
  return {};
}

/// Polls `ready` every 5 ms until it holds or `limit` passes; returns its last value. A test
/// that kills a process "in the middle" waits for a state, never for a time.
template <class Pred>
bool WaitUntil(Pred ready, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

/// A `spotter train` that stops itself halfway (exit status 3): a random agent on cartpole,
/// 4000 steps stopped at 2000, so `out` holds checkpoint 'latest' and no 'final'.
inline std::string StoppedTrain(const fs::path& out) {
  return "train --env cartpole --agent random --steps 4000 --eval-every 1000 --eval-episodes 2 "
         "--stop-at-step 2000 --out '" +
         out.string() + "'";
}

inline int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

inline std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

}  // namespace spotter::testing
