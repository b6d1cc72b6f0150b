// Limits on every input, through the real binary: numbers past their documented maximum, a
// thread count past the machine's cores, duplicate keys in train files, a folder given where a
// file belongs. Each is one line on stderr naming who, what and what is allowed, exit status 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "cli_util.h"

namespace {

using namespace spotter::testing;
using ::testing::HasSubstr;

fs::path Fresh(const std::string& name) {
  const fs::path dir = Scratch() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void Write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

/// `spotter train ARGS --out DIR`: exit 2, one line holding `expected`, nothing written.
void ExpectRefused(const std::string& args, const std::string& expected,
                   const std::string& env = "") {
  const fs::path out = Fresh("refused");
  const auto start = std::chrono::steady_clock::now();
  const auto o = Spotter(env + (env.empty() ? "" : " ") + "train " + args + " --out '" +
                         (out / "run").string() + "'");
  EXPECT_EQ(o.code, 2) << args << "\n" << o.err;
  EXPECT_EQ(Lines(o.err), 1) << args << "\n" << o.err;
  EXPECT_THAT(o.err, HasSubstr(expected)) << args;
  EXPECT_FALSE(fs::exists(out / "run" / "config.json")) << args;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30)) << args;
}

/// Spotter() runs through the shell: an `env NAME=VALUE` prefix goes before the binary.
Output SpotterWithEnv(const std::string& assignment, const std::string& args) {
  const fs::path out = Scratch() / "stdout-env", err = Scratch() / "stderr-env";
  const std::string cmd = "env " + assignment + " '" + std::string(SPOTTER_CLI) + "' " + args +
                          " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  Output o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  o.out = Slurp(out);
  o.err = Slurp(err);
  return o;
}

const std::string kTrain = "--env cartpole --agent random --steps 1000 --eval-every 500";

TEST(Limits, ThreadsPastTheMachinesCoresAreRefusedUnlessAllowed) {
  const unsigned cores = std::thread::hardware_concurrency();
  if (cores == 0) GTEST_SKIP() << "the machine does not tell its cores";
  ExpectRefused(kTrain + " --threads 100000",
                "threads = 100000 is more than this machine's " + std::to_string(cores) + " cores");
  const std::string over = std::to_string(cores + 1);
  ExpectRefused(kTrain + " --threads " + over,
                "threads = " + over + " is more than this machine's " + std::to_string(cores) +
                    " cores; allowed: 1 to " + std::to_string(cores) +
                    " (set SPOTTER_ALLOW_THREADS=1 to allow up to 1024)");
  // Forced: the run goes ahead.
  const fs::path out = Fresh("forced");
  const auto o =
      SpotterWithEnv("SPOTTER_ALLOW_THREADS=1", "train " + kTrain + " --threads " + over +
                                                    " --out '" + (out / "run").string() + "'");
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(fs::exists(out / "run" / "summary.json"));
  // Even forced, not past the maximum.
  const auto big =
      SpotterWithEnv("SPOTTER_ALLOW_THREADS=1", "train " + kTrain + " --threads 100000 --out '" +
                                                    (out / "big").string() + "'");
  EXPECT_EQ(big.code, 2) << big.err;
  EXPECT_THAT(big.err, HasSubstr("threads = 100000 is too large; allowed: at most 1024"));
}

TEST(Limits, ARunRecordedWithMoreThreadsThanTheCoresResumesAndEvaluatesOnlyWhenAllowed) {
  const unsigned cores = std::thread::hardware_concurrency();
  if (cores == 0) GTEST_SKIP() << "the machine does not tell its cores";
  // As a run made on a bigger machine: recorded with one thread more than this one's cores.
  const std::string over = std::to_string(cores + 1);
  const fs::path run = Fresh("recorded-threads") / "run";
  const std::string allow = "SPOTTER_ALLOW_THREADS=1";
  ASSERT_EQ(SpotterWithEnv(allow, "train " + kTrain + " --threads " + over +
                                      " --stop-at-step 500 --out '" + run.string() + "'")
                .code,
            3);
  const std::string recorded = "run folder '" + run.string() +
                               "' was recorded with threads = " + over +
                               ", more than this machine's " + std::to_string(cores) +
                               " cores; a run keeps its thread count: set " + allow + " to ";
  auto o = Spotter("train --resume '" + run.string() + "'");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_EQ(Lines(o.err), 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr(recorded + "resume it here"));
  // --threads cannot change on resume: the variable is the way on.
  o = Spotter("train --resume '" + run.string() + "' --threads 1");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_THAT(o.err, HasSubstr("--threads is not allowed with it"));
  o = SpotterWithEnv(allow, "train --resume '" + run.string() + "'");
  ASSERT_EQ(o.code, 0) << o.err;
  o = Spotter("eval '" + run.string() + "' --episodes 2");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_THAT(o.err, HasSubstr(recorded + "evaluate it here"));
  o = SpotterWithEnv(allow, "eval '" + run.string() + "' --episodes 2");
  EXPECT_EQ(o.code, 0) << o.err;
}

TEST(Limits, StepsEvalEpisodesAndEvaluationsHaveAMaximum) {
  ExpectRefused("--env cartpole --agent random --steps 1000000000001",
                "steps = 1000000000001 is too large; allowed: at most 1000000000000");
  ExpectRefused(kTrain + " --eval-episodes 100001",
                "eval-episodes = 100001 is too large; allowed: at most 100000");
  ExpectRefused("--env cartpole --agent random --steps 10000000 --eval-every 1",
                "eval-every = 1 gives 10000000 evaluations over 10000000 steps; allowed: at "
                "most 1000000 (eval-every 11 or more)");
  // The same limits hold in a config file.
  const fs::path dir = Fresh("limits-file");
  Write(dir / "big.yaml", "env: cartpole\nagent: random\nsteps: 1000\neval-episodes: 1000000\n");
  ExpectRefused("--config '" + (dir / "big.yaml").string() + "'",
                "eval-episodes = 1000000 is too large; allowed: at most 100000");
}

TEST(Limits, RolloutEpisodesHaveAMaximum) {
  const auto o = Spotter("rollout --env cartpole --episodes 1000000000");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(Lines(o.err), 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("--episodes 1000000000 is too many; allowed: 1 to 1000000"));
}

TEST(Limits, DuplicateKeysInATrainFileAreRefusedNamingFileAndKey) {
  const fs::path dir = Fresh("duplicates");
  Write(dir / "top.yaml", "env: cartpole\nagent: random\nsteps: 1000\nsteps: 2000\n");
  ExpectRefused("--config '" + (dir / "top.yaml").string() + "'",
                "config '" + (dir / "top.yaml").string() + "': key 'steps' is given twice");
  // Two spellings of one key are one key.
  Write(dir / "spelled.yaml",
        "env: cartpole\nagent: random\nsteps: 1000\neval-every: 500\neval_every: 200\n");
  ExpectRefused("--config '" + (dir / "spelled.yaml").string() + "'",
                "key 'eval_every' is given twice");
  Write(dir / "set.yaml",
        "env: cartpole\nagent: random\nsteps: 1000\nset:\n  env.max_episode_steps: 100\n"
        "  env.max_episode_steps: 200\n");
  ExpectRefused("--config '" + (dir / "set.yaml").string() + "'",
                "'set': 'env.max_episode_steps' is given twice");
}

TEST(Limits, AFolderGivenAsAConfigOrSweepFileIsNamed) {
  const fs::path dir = Fresh("folder-config");
  ExpectRefused("--config '" + dir.string() + "'",
                "config '" + dir.string() + "': cannot read the file (it is a folder)");
  const auto o = Spotter("sweep '" + dir.string() + "' --list");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_EQ(Lines(o.err), 1) << o.err;
  EXPECT_THAT(
      o.err, HasSubstr("sweep file '" + dir.string() + "': cannot read the file (it is a folder)"));
  const auto missing = Spotter("train --config '" + (dir / "none.yaml").string() + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.err, HasSubstr("cannot read the file (No such file or directory)"));
}

}  // namespace
