// Faults a run must survive: SIGKILL at every write point of its checkpoints (as an OOM kill or
// a lost node), a full disk (a small tmpfs, when the test runs as root), damaged checkpoint
// files. After each, the run resumes and its CSVs equal those of a run never interrupted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "cli_util.h"

namespace {

using namespace spotter::testing;
using ::testing::HasSubstr;

fs::path RunDir(const std::string& name) { return FreshDir("fault_" + name); }

/// A training run of `env` with `agent`, short and with many checkpoints.
std::string Train(const fs::path& out, const std::string& agent = "random",
                  const std::string& env = "cartpole") {
  // PPO updates every 512 steps (4 envs x 128): its checkpoints fall between and across updates.
  const std::string plan = agent == "ppo" ? " --steps 1536 --eval-every 768 --checkpoint-every 768"
                                          : " --steps 3000 --eval-every 500 --checkpoint-every 500";
  return "train --env " + env + " --agent " + agent + plan + " --eval-episodes 2 --seed 3 --out '" +
         out.string() + "'";
}

void ExpectSameTables(const fs::path& a, const fs::path& b, const std::string& what) {
  for (const char* f : {"episodes.csv", "eval.csv", "updates.csv"}) {
    EXPECT_EQ(Slurp(a / f), Slurp(b / f)) << what << ": " << f;
  }
}

/// One env with one agent, killed at every write point.
struct KillCase {
  std::string env, agent;
  int min_points;  ///< At least this many write points (every checkpoint has several).
};

// ctest's names show it so, not as bytes.
void PrintTo(const KillCase& c, std::ostream* os) { *os << c.env << " with " << c.agent; }

std::string CaseName(const ::testing::TestParamInfo<KillCase>& info) {
  std::string name = info.param.env + "_" + info.param.agent;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

/// Kills the run at write point 1, 2, ... until a run gets through; each killed run resumes.
int KillAtEveryWritePoint(const KillCase& c, const fs::path& whole) {
  int points = 0;
  for (int n = 1; n < 400; ++n) {
    const auto out = RunDir(c.env + "_" + c.agent + "_killed");
    ::setenv("SPOTTER_FAULT_KILL_AT_WRITE", std::to_string(n).c_str(), 1);
    const auto killed = Spotter(Train(out, c.agent, c.env));
    ::unsetenv("SPOTTER_FAULT_KILL_AT_WRITE");
    if (killed.code == 0) break;  // past the last write point
    ++points;
    EXPECT_TRUE(killed.code == 137 || killed.code == 128) << n << ": " << killed.err;
    const auto resumed = Spotter("train --resume '" + out.string() + "'");
    if (resumed.code != 0) {
      ADD_FAILURE() << "write point " << n << ": " << resumed.err;
      break;
    }
    ExpectSameTables(out, whole, "killed at write point " + std::to_string(n));
  }
  return points;
}

class SigkillAtEveryCheckpointWrite : public ::testing::TestWithParam<KillCase> {};

// Every built-in env has an exact saved state: killed at any write point, the run resumes to the
// numbers of a run never interrupted.
TEST_P(SigkillAtEveryCheckpointWrite, LosesNothing) {
  const KillCase& c = GetParam();
  const auto whole = RunDir(c.env + "_" + c.agent + "_whole");
  ASSERT_EQ(Spotter(Train(whole, c.agent, c.env)).code, 0);
  EXPECT_GE(KillAtEveryWritePoint(c, whole), c.min_points);
}

INSTANTIATE_TEST_SUITE_P(
    BuiltInEnvs, SigkillAtEveryCheckpointWrite,
    ::testing::Values(KillCase{"cartpole", "random", 40}, KillCase{"pendulum", "random", 40},
                      KillCase{"inverted-pendulum", "random", 40},
                      KillCase{"inverted-double-pendulum", "random", 40},
                      KillCase{"hopper", "random", 40}, KillCase{"walker2d", "random", 40},
                      KillCase{"cartpole", "ppo", 20}, KillCase{"hopper", "ppo", 20}),
    CaseName);

TEST(Faults, AFullDiskStopsTheRunWhichThenResumes) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const fs::path disk = RunDir("disk");
  fs::create_directories(disk);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=40k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  }
  const auto whole = RunDir("disk_whole");
  ASSERT_EQ(Spotter(Train(whole)).code, 0);
  const auto full = Spotter(Train(disk / "run"));
  EXPECT_NE(full.code, 0);
  EXPECT_THAT(full.err, HasSubstr("No space left on device"));
  ASSERT_EQ(::mount("tmpfs", disk.c_str(), "tmpfs", MS_REMOUNT, "size=16m"), 0);
  const auto resumed = Spotter("train --resume '" + (disk / "run").string() + "'");
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  ExpectSameTables(disk / "run", whole, "after a full disk");
  ::umount(disk.c_str());
}

TEST(Faults, DamagedCheckpointFilesAreNamed) {
  const auto out = RunDir("damaged");
  ASSERT_EQ(Spotter(Train(out) + " --stop-at-step 1500").code, 3);
  const fs::path latest = out / "checkpoints" / "latest";
  const std::string state = Slurp(latest / "trainer.json");
  std::ofstream(latest / "trainer.json", std::ios::app) << " ";
  auto o = Spotter("train --resume '" + out.string() + "'");
  EXPECT_NE(o.code, 0);
  EXPECT_THAT(o.err, HasSubstr("trainer.json' does not match its checksum"));
  std::ofstream(latest / "trainer.json") << state;
  std::ofstream(latest / "env_0.state", std::ios::app) << "x";
  o = Spotter("train --resume '" + out.string() + "'");
  EXPECT_NE(o.code, 0);
  EXPECT_THAT(o.err, HasSubstr("env_0.state' does not match the checksum"));
}

TEST(Faults, APluginThatCrashesIsNamed) {
  const fs::path plugin = fs::path(SPOTTER_FIXTURE_DIR) / "throwing_check.so";
  const auto out = RunDir("segv");
  const auto o = Spotter(
      "train --env cartpole --agent random --steps 2000 --boundary "
      "fixture-throws-in-check --set boundary.what=segv --plugin-path '" +
      plugin.string() + "' --out '" + out.string() + "'");
  EXPECT_NE(o.code, 0);
  EXPECT_THAT(o.err, HasSubstr("crashed with Segmentation fault in boundary "
                               "'fixture-throws-in-check' (Check)"));
}

}  // namespace

namespace {

TEST(Faults, AStopDuringAnEvaluationEndsItAndTheEvaluationRunsAgainOnResume) {
  const auto out = RunDir("long_eval"), whole = RunDir("long_eval_whole");
  const std::string args =
      "train --env cartpole --agent random --steps 2000 --eval-every 1000 "
      "--eval-episodes 50 --seed 4 --out '";
  ::setenv("SPOTTER_FAULT_STOP_IN_EVAL", "20", 1);  // SIGTERM before evaluation episode 20
  const auto stopped = Spotter(args + out.string() + "'");
  ::unsetenv("SPOTTER_FAULT_STOP_IN_EVAL");
  EXPECT_EQ(stopped.code, 128 + SIGTERM) << stopped.err;
  EXPECT_THAT(Slurp(out / "checkpoints" / "latest" / "trainer.json"),
              HasSubstr("\"eval_pending\": true"));
  EXPECT_EQ(SplitLines(Slurp(out / "eval.csv")).size(), 1u) << "the cut evaluation left no row";
  const auto resumed = Spotter("train --resume '" + out.string() + "'");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  ASSERT_EQ(Spotter(args + whole.string() + "'").code, 0);
  ExpectSameTables(out, whole, "stopped during an evaluation");
}

}  // namespace

namespace {

// An env that hands back NaN or an observation of the wrong size ends the run with a message
// naming it and the call; it never trains on garbage and exits 0.
TEST(Faults, AnEnvThatReturnsNanOrTheWrongSizeEndsTheRunNamingIt) {
  const std::vector<std::vector<std::string>> cases = {
      {"nan_obs.so", "fixture-nan-obs", "returned a NaN or infinite observation or reward"},
      {"wrong_size_obs.so", "fixture-wrong-size-obs",
       "returned an observation of size 3; its observation space has 1"}};
  for (const auto& c : cases) {
    const fs::path plugin = fs::path(SPOTTER_FIXTURE_DIR) / c[0];
    const auto out = RunDir(c[1]);
    const auto o = Spotter("train --env " + c[1] + " --agent random --steps 2000 --plugin-path '" +
                           plugin.string() + "' --out '" + out.string() + "'");
    EXPECT_EQ(o.code, 1) << c[1] << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr("env '" + c[1] + "'")) << o.err;
    EXPECT_THAT(o.err, HasSubstr(c[2])) << o.err;
  }
}

}  // namespace
