// `spotter tune` end to end on the real binary, with the random agent on CartPole (fast): the
// stages' folders, the outputs, a rerun that runs nothing, and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <map>

#include "cli_util.h"

namespace {

using namespace spotter::testing;
using ::testing::HasSubstr;

void Write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

/// 2 boundary settings and the baseline; rung 1 keeps one; 3 held-out seeds.
std::string TinyTune(const std::string& seeds = "heldout_seeds: 101..103") {
  return "env: cartpole\nagent: random\nsteps: 2000\neval-every: 500\neval-episodes: 2\n"
         "boundary: ring-angle\nintervention: push\nset:\n  boundary.signal: pole_angle\n"
         "sweep:\n  grid:\n    - boundary: none\n    - boundary: ring-angle\n"
         "      boundary.limit: [6, 10.8]\n"
         "tune:\n  objective: auc\n  threshold: 20\n  search_seeds: 2\n  " +
         seeds +
         "\n  finalists: 1\n  rungs:\n    - {steps: 1000, seeds: 2, keep: 1/2}\n"
         "    - {steps: 2000, seeds: 2}\n";
}

/// The number of lines of every attempts.log below `dir`: run folder -> launches.
std::map<std::string, int> Attempts(const fs::path& dir) {
  std::map<std::string, int> a;
  for (const auto& file : FindFiles(dir, "attempts.log")) {
    a[file.parent_path().string()] = Lines(Slurp(file));
  }
  return a;
}

TEST(Tune, ATinyTuneRunsItsStagesWritesItsOutputsAndRerunsNothing) {
  const fs::path dir = FreshDir("tune-tiny");
  Write(dir / "tiny.yaml", TinyTune());
  const fs::path out = dir / "out";
  const std::string cmd =
      "tune '" + (dir / "tiny.yaml").string() + "' --jobs 2 --out '" + out.string() + "'";
  const auto o = Spotter(cmd);
  ASSERT_EQ(o.code, 0) << o.err << o.out;
  EXPECT_THAT(o.out, HasSubstr("tune rung 1 (1000 steps x 2 seeds): kept 1:"));
  EXPECT_THAT(o.out, HasSubstr("tune rung 2 (2000 steps x 2 seeds): kept 1:"));
  EXPECT_THAT(o.out, HasSubstr("tune's pick: 'ring-angle limit="));
  for (const char* f : {"tune.md", "tune.csv", "winner.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // The stages: 3 settings x 2 seeds, then the survivor and the baseline x 2 seeds, then the
  // finalist and the baseline x 3 held-out seeds.
  EXPECT_EQ(Attempts(out / "rung-1").size(), 6u);
  EXPECT_EQ(Attempts(out / "rung-2").size(), 4u);
  EXPECT_EQ(Attempts(out / "heldout").size(), 6u);
  const std::string md = Slurp(out / "tune.md");
  EXPECT_THAT(md, HasSubstr("## Rung 1: 1000 steps x 2 seeds, 2 settings and the baseline"));
  EXPECT_THAT(md, HasSubstr("## Held-out: 2000 steps x 3 seeds (101..103"));
  EXPECT_THAT(md, HasSubstr("(tune's pick)"));
  EXPECT_THAT(md, HasSubstr("### The pre-declared comparison"));
  EXPECT_THAT(md, HasSubstr("| rank | setting | seeds | reached | score | tie-break | kept |"));
  EXPECT_THAT(md, HasSubstr("Equal scores: the lower steps to 20"));
  const auto csv = SplitLines(Slurp(out / "tune.csv"));
  ASSERT_EQ(csv.size(), 1u + 3 + 2 + 2);  // header, rung 1, rung 2, held-out
  EXPECT_THAT(csv[0], HasSubstr("stage,steps,seeds,setting"));
  EXPECT_THAT(csv[0], ::testing::EndsWith(",tiebreak"));
  for (const auto& line : csv) EXPECT_EQ(std::count(line.begin(), line.end(), ','), 24) << line;
  EXPECT_THAT(csv.back(), HasSubstr("heldout,2000,3,\"no boundary\""));
  // winner.yaml is a sweep file whose runs are the held-out stage's: nothing left to run.
  const auto w = Spotter("sweep '" + (out / "winner.yaml").string() + "' --out '" +
                         (out / "heldout").string() + "'");
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_THAT(w.out, HasSubstr("6/6 complete (6 finished earlier, 0 now"));

  // A rerun of the finished tune runs nothing and writes the same verdicts.
  const auto before = Attempts(out);
  const auto again = Spotter(cmd);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(Attempts(out), before);
  EXPECT_EQ(Slurp(out / "tune.md"), md);
  EXPECT_THAT(again.out, HasSubstr("(6 finished earlier, 0 now"));
}

TEST(Tune, KilledWithSigkillAndRerunGivesTheSameTune) {
  // Longer runs, so that the kill lands inside a stage; the children checkpoint and exit when
  // the tune dies (their death signal), and the rerun resumes them.
  std::string text = TinyTune();
  auto replace = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  replace("steps: 2000\neval-every: 500", "steps: 40000\neval-every: 5000");
  replace("{steps: 1000,", "{steps: 20000,");
  replace("{steps: 2000,", "{steps: 40000,");
  const fs::path dir = FreshDir("tune-kill");
  Write(dir / "tune.yaml", text);
  const std::string file = "'" + (dir / "tune.yaml").string() + "'";
  const auto clean = Spotter("tune " + file + " --jobs 2 --out '" + (dir / "clean").string() + "'");
  ASSERT_EQ(clean.code, 0) << clean.err;
  // SIGKILL the tune once one run of rung 1 is finished: 15 runs of the tune are still to come.
  const fs::path out = dir / "killed";
  const pid_t pid = StartSpotter(
      {"tune", (dir / "tune.yaml").string(), "--jobs", "2", "--out", out.string()}, dir);
  ASSERT_GT(pid, 0);
  auto one_done = [&] { return !FindFiles(out / "rung-1", "DONE").empty(); };
  EXPECT_TRUE(WaitUntil(one_done, std::chrono::seconds(60))) << Slurp(dir / "spawned.err");
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the tune ended before the kill: " << status;
  EXPECT_FALSE(fs::exists(out / "tune.md")) << "the kill came after the end; make the runs longer";
  // Its children checkpoint and stop (their parent-death signal); the rerun waits for their locks.
  const auto again = Spotter("tune " + file + " --jobs 2 --out '" + out.string() + "'");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(Slurp(out / "tune.csv"), Slurp(dir / "clean" / "tune.csv"));
  EXPECT_EQ(Slurp(out / "winner.yaml"), Slurp(dir / "clean" / "winner.yaml"));
}

TEST(Tune, TwoShardsRunTheirSlicesWaitForEachOtherAndAgree) {
  const fs::path dir = FreshDir("tune-shards");
  Write(dir / "tiny.yaml", TinyTune());
  const std::string file = "'" + (dir / "tiny.yaml").string() + "'";
  const fs::path out = dir / "out";
  const std::string one =
      std::string("'") + SPOTTER_CLI + "' tune " + file + " --out '" + out.string() + "' --shard ";
  const std::string cmd = one + "0/2 >'" + (dir / "0.out").string() + "' 2>&1 & " + one + "1/2 >'" +
                          (dir / "1.out").string() +
                          "' 2>&1; s1=$?; wait $!; s0=$?; exit $((s0 + s1))";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << Slurp(dir / "0.out") << Slurp(dir / "1.out");
  // Each ran half of every stage; both wrote the same verdicts, those of an unsharded tune.
  EXPECT_THAT(Slurp(dir / "0.out"), HasSubstr("slice 0/2 of 6 runs: 3/3 complete"));
  EXPECT_THAT(Slurp(dir / "1.out"), HasSubstr("slice 1/2 of 6 runs: 3/3 complete"));
  const auto whole = Spotter("tune " + file + " --out '" + (dir / "whole").string() + "'");
  ASSERT_EQ(whole.code, 0) << whole.err;
  EXPECT_EQ(Slurp(out / "tune.csv"), Slurp(dir / "whole" / "tune.csv"));
}

TEST(Tune, ListShowsThePlanWithoutRunning) {
  const fs::path dir = FreshDir("tune-list");
  Write(dir / "tiny.yaml", TinyTune());
  const auto o = Spotter("tune '" + (dir / "tiny.yaml").string() + "' --list --out '" +
                         (dir / "out").string() + "'");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("# rung 1: 2 settings and the baseline x 2 seeds at 1000 steps; "
                               "keeps 1"));
  EXPECT_THAT(o.out, HasSubstr("# held-out: 1 finalists and the baseline x 3 seeds at 2000"));
  EXPECT_EQ(Lines(o.out), 3 + 1 + 6);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Tune, EveryShippedTuneFileIsAValidPlan) {
  // --list resolves every setting of every stage against the plugins and plans the rungs: a
  // shipped tune file that has rotted (a renamed parameter, a bad value) fails here, not an hour
  // into a tune.
  int files = 0;
  for (const auto& file : fs::directory_iterator(fs::path(SPOTTER_SOURCE_DIR) / "configs/tune")) {
    if (file.path().extension() != ".yaml") continue;
    const auto o = Spotter("tune '" + file.path().string() + "' --list");
    EXPECT_EQ(o.code, 0) << file.path() << ": " << o.err;
    EXPECT_THAT(o.out, HasSubstr("# held-out: ")) << file.path();
    ++files;
  }
  EXPECT_GE(files, 5);
}

TEST(Tune, BadInputIsOneLineAndExitTwo) {
  const fs::path dir = FreshDir("tune-bad");
  Write(dir / "overlap.yaml", TinyTune("heldout_seeds: [2, 3, 4]"));
  const auto o = Spotter("tune '" + (dir / "overlap.yaml").string() + "'");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("overlap.yaml': 'tune.heldout_seeds' shares seed 2 with "
                               "'tune.search_seeds'"));
  EXPECT_EQ(Lines(o.err), 1) << o.err;
  std::string text = TinyTune();
  text.replace(text.find("limit: [6, 10.8]"), 16, "limit: [6, -3]");
  Write(dir / "value.yaml", text);
  const auto v = Spotter("tune '" + (dir / "value.yaml").string() + "' --out '" +
                         (dir / "out").string() + "'");
  EXPECT_EQ(v.code, 2);
  EXPECT_THAT(v.err, HasSubstr("value.yaml"));
  EXPECT_EQ(Lines(v.err), 1) << v.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "rung-1" / "cartpole"));
  const auto none = Spotter("tune");
  EXPECT_EQ(none.code, 2);
  EXPECT_THAT(none.err, HasSubstr("no tune file given"));
}

}  // namespace
