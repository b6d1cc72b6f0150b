// Running the real `spotter` binary from a test.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
