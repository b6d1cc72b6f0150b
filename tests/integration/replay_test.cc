// `spotter rollout --run DIR` end to end: a trained run's own policy on its own env, reproducing
// its final evaluation; and `rollout --agent ppo` with a fresh policy.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_util.h"

namespace {

using namespace spotter::testing;
using ::testing::HasSubstr;
using ::testing::Not;

/// A short cartpole run of `agent` into a fresh folder `name` (trained once per test binary).
fs::path TrainedRun(const std::string& name, const std::string& agent_and_more) {
  const fs::path out = FreshDir(name);
  const auto o = Spotter("train --env cartpole --agent " + agent_and_more +
                         " --steps 4096 --seed 5 --eval-every 2048 --eval-episodes 6 --out '" +
                         out.string() + "'");
  EXPECT_EQ(o.code, 0) << o.err;
  return out;
}

const fs::path& PpoRun() {
  static const fs::path run = TrainedRun("replay_ppo", "ppo --set agent.norm_obs=true");
  return run;
}
const fs::path& RandomRun() {
  static const fs::path run = TrainedRun("replay_random", "random");
  return run;
}
const fs::path& GuardedRun() {
  static const fs::path run =
      TrainedRun("replay_guarded",
                 "random --boundary ring-angle --set boundary.limit=6 --set boundary.penalty=-1");
  return run;
}

/// The mean return the last row of the run's eval.csv holds, as written.
std::string LastEvalMean(const fs::path& run) {
  const auto rows = SplitLines(Slurp(run / "eval.csv"));
  const std::string& last = rows.back();
  const auto a = last.find(','), b = last.find(',', a + 1);
  return last.substr(a + 1, b - a - 1);
}

/// The mean return a `rollout --run` printed.
std::string PrintedMean(const std::string& out) {
  // (No std::regex: GCC 12 warns inside <regex> under the sanitizers' -O2, and warnings fail.)
  const std::string key = "mean return ";
  const auto start = out.find(key);
  if (start == std::string::npos) return "(none)";
  const auto from = start + key.size(), end = out.find(" \u00b1", from);
  return end == std::string::npos ? "(none)" : out.substr(from, end - from);
}

std::string Rollout(const fs::path& run, const std::string& extra = "") {
  return "rollout --run '" + run.string() + "' " + extra;
}

TEST(Replay, ReproducesTheFinalEvaluationOfPpo) {
  const auto o = Spotter(Rollout(PpoRun()));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(PrintedMean(o.out), LastEvalMean(PpoRun())) << o.out;
  EXPECT_THAT(o.out, HasSubstr("(final, deterministic, without boundary)"));
  EXPECT_THAT(o.out, HasSubstr("over 6 episodes"));
  EXPECT_THAT(o.out, HasSubstr("episode 5: return"));
  EXPECT_THAT(o.out, Not(HasSubstr("episode 6:")));
}

TEST(Replay, ReproducesTheFinalEvaluationOfRandom) {
  const auto o = Spotter(Rollout(RandomRun()));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(PrintedMean(o.out), LastEvalMean(RandomRun())) << o.out;
}

TEST(Replay, TheRunsOwnSeedIsTheDefaultAndAnotherSeedPlaysOtherEpisodes) {
  const auto own = Spotter(Rollout(PpoRun(), "--csv -"));
  ASSERT_EQ(own.code, 0) << own.err;
  EXPECT_EQ(Spotter(Rollout(PpoRun(), "--seed 5 --csv -")).out, own.out);
  const auto other = Spotter(Rollout(PpoRun(), "--seed 6 --csv -"));
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_NE(other.out, own.out);
  EXPECT_EQ(Spotter(Rollout(PpoRun(), "--seed 6 --csv -")).out, other.out);  // same bytes
  EXPECT_EQ(SplitLines(own.out)[0],
            "episode,step,obs_0,obs_1,obs_2,obs_3,action_0,reward,"
            "terminated,truncated");
}

TEST(Replay, StochasticSamplesTheTrainedPolicyReproducibly) {
  const auto a = Spotter(Rollout(PpoRun(), "--stochastic --episodes 2"));
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_THAT(a.out, HasSubstr("(final, stochastic, without boundary)"));
  EXPECT_THAT(a.out, HasSubstr("over 2 episodes"));
  EXPECT_EQ(Spotter(Rollout(PpoRun(), "--stochastic --episodes 2")).out, a.out);
}

TEST(Replay, WithBoundaryGuardsTheEpisodesByTheRunsBoundary) {
  const auto guarded = Spotter(Rollout(GuardedRun(), "--with-boundary --episodes 2 --csv -"));
  ASSERT_EQ(guarded.code, 0) << guarded.err;
  EXPECT_THAT(SplitLines(guarded.out)[0], HasSubstr("proposed_action_0,contact,penalty"));
  EXPECT_THAT(guarded.err, HasSubstr("contacts "));
  EXPECT_THAT(guarded.err, HasSubstr("(final, deterministic, with boundary)"));
  const auto plain = Spotter(Rollout(GuardedRun(), "--without-boundary --episodes 2"));
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_THAT(plain.out, Not(HasSubstr("contacts")));
  EXPECT_EQ(PrintedMean(Spotter(Rollout(GuardedRun())).out), LastEvalMean(GuardedRun()));
}

TEST(Replay, LatestCheckpointOfAStoppedRun) {
  const fs::path out = FreshDir("replay_stopped");
  ASSERT_EQ(Spotter(StoppedTrain(out)).code, 3);
  const auto final_one = Spotter(Rollout(out));
  EXPECT_EQ(final_one.code, 2);
  EXPECT_THAT(final_one.err, HasSubstr("has no checkpoint 'final'"));
  EXPECT_THAT(final_one.err, HasSubstr("try --checkpoint latest"));
  const auto latest = Spotter(Rollout(out, "--checkpoint latest"));
  ASSERT_EQ(latest.code, 0) << latest.err;
  EXPECT_THAT(latest.out, HasSubstr("(latest, deterministic, without boundary)"));
  EXPECT_THAT(latest.out, HasSubstr("over 2 episodes"));
}

TEST(Replay, AFreshPpoActsInARollout) {
  // A training Act() of ppo wants one column per env instance (4 by default).
  const std::string args = "rollout --env cartpole --agent ppo --seed 3 --episodes 2 --csv -";
  const auto a = Spotter(args);
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_THAT(a.err, HasSubstr("episode 1: return"));
  EXPECT_EQ(Spotter(args).out, a.out);
  const auto mode = Spotter(args + " --deterministic");
  ASSERT_EQ(mode.code, 0) << mode.err;
  EXPECT_EQ(Spotter("rollout --env cartpole --agent a2c --set agent.num_envs=3 --episodes 2").code,
            0);
}

struct BadReplay {
  std::string args, message;
};

TEST(Replay, BadInputIsOneLineAndExitStatus2) {
  const std::string run = "'" + RandomRun().string() + "'";
  const fs::path not_run = FreshDir("replay_not_a_run");
  fs::create_directories(not_run);
  for (const auto& [args, message] : std::vector<BadReplay>{
           {"rollout --run " + run + " --checkpoint best",
            "checkpoint 'best' is not one a run folder has; allowed: final, latest"},
           {"rollout --run '" + not_run.string() + "'", "is not a run folder (no config.json)"},
           {"rollout --run " + run + " --env cartpole", "--env cannot go with --run"},
           {"rollout --run " + run + " --agent ppo", "--agent cannot go with --run"},
           {"rollout --run " + run + " --boundary ring-angle", "--boundary cannot go with --run"},
           {"rollout --run " + run + " --set env.gravity=3", "--set cannot go with --run"},
           {"rollout --run " + run + " --with-boundary",
            "was trained without a boundary; there is none to replay with"},
           {"rollout --run " + run + " --deterministic --stochastic",
            "--deterministic and --stochastic exclude each other"},
           {"rollout --run " + run + " --with-boundary --without-boundary",
            "--with-boundary and --without-boundary exclude each other"},
           {"rollout --run " + run + " --episodes 0", "--episodes 0 must be at least 1"},
           {"rollout --env cartpole --checkpoint latest", "--checkpoint needs --run DIR"},
           {"rollout --env cartpole --with-boundary", "--with-boundary needs --run DIR"},
       }) {
    const auto o = Spotter(args);
    EXPECT_EQ(o.code, 2) << args << "\n" << o.err;
    EXPECT_THAT(o.err, HasSubstr(message)) << args;
    EXPECT_EQ(Lines(o.err), 1) << args << "\n" << o.err;
    EXPECT_EQ(o.out, "") << args;
  }
}

}  // namespace
