// Schedules end to end through `spotter train` (and a sweep): the values reach the boundary,
// schedule.csv records each change, config.json records the schedules, a resume across a
// change gives the uninterrupted numbers, the off condition takes the boundary off, and bad
// input is one line with exit status 2. On the random agent: fast, and learning is not the
// point.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"

namespace {

using namespace spotter::testing;
using ::testing::HasSubstr;

fs::path RunDir(const std::string& name) { return FreshDir(name); }

std::string Train(const fs::path& out, const std::string& extra) {
  return "train --env cartpole --agent random --boundary ring-angle --steps 5000 --seed 3 "
         "--eval-every 1000 --eval-episodes 2 --out '" +
         out.string() + "' " + extra;
}

/// The rows of episodes.csv (without header) that end at or before `step`.
std::vector<std::string> EpisodesUpTo(const fs::path& run, long step) {
  std::vector<std::string> rows;
  const auto lines = SplitLines(Slurp(run / "episodes.csv"));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (std::stol(lines[i]) <= step) rows.push_back(lines[i]);
  }
  return rows;
}

/// The contacts column of each episodes.csv row ending after `step`.
std::vector<long> ContactsAfter(const fs::path& run, long step) {
  std::vector<long> contacts;
  const auto lines = SplitLines(Slurp(run / "episodes.csv"));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> cells;
    std::stringstream s(lines[i]);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (std::stol(cells[0]) > step) contacts.push_back(std::stol(cells[5]));
  }
  return contacts;
}

TEST(Schedule, ChangesAreRecordedWrittenToConfigAndReachTheBoundary) {
  const auto run = RunDir("linear");
  const auto o = Spotter(Train(run, "--schedule boundary.limit=2@0,11@3000"));
  ASSERT_EQ(o.code, 0) << o.err;
  // One row per change, every kScheduleEvery (1000) env steps along the line.
  EXPECT_EQ(Slurp(run / "schedule.csv"),
            "step,key,value\n0,boundary.limit,2\n1000,boundary.limit,5\n2000,boundary.limit,8\n"
            "3000,boundary.limit,11\n");
  const auto config = nlohmann::json::parse(Slurp(run / "config.json"));
  EXPECT_EQ(config["schedules"]["boundary.limit"], "2@0,11@3000");
  EXPECT_EQ(config["format"], 3);
  EXPECT_FALSE(config.contains("boundary_off_when"));

  // A schedule's value is the boundary's, exactly as --set gives it: a step schedule holding 11
  // until 2000 trains as the static ring of 11 until then.
  const auto fixed = RunDir("fixed11"), stepped = RunDir("stepped");
  ASSERT_EQ(Spotter(Train(fixed, "--set boundary.limit=11")).code, 0);
  ASSERT_EQ(Spotter(Train(stepped, "--schedule boundary.limit=step:11@0,2@2000")).code, 0);
  const auto before = EpisodesUpTo(fixed, 1999);
  ASSERT_GT(before.size(), 10u);
  EXPECT_EQ(EpisodesUpTo(stepped, 1999), before);
  EXPECT_NE(Slurp(stepped / "episodes.csv"), Slurp(fixed / "episodes.csv"));
  // A run without schedules has no schedule.csv and stays format 2.
  EXPECT_FALSE(fs::exists(fixed / "schedule.csv"));
  EXPECT_EQ(nlohmann::json::parse(Slurp(fixed / "config.json"))["format"], 2);
}

TEST(Schedule, AnInterventionParameterIsScheduledAsABoundarys) {
  // push at full strength until 2000 steps, then at a fifth, on an env with a continuous action
  // (on CartPole's two actions the magnitude does nothing): the same episodes as the static
  // push until then, others after. "intervention.magnitude" reaches every intervention that
  // declares it, "intervention.push.magnitude" push only.
  auto train = [](const fs::path& out, const std::string& extra) {
    return Spotter(
        "train --env inverted-pendulum --agent random --boundary ring-angle "
        "--intervention push --set boundary.limit=2 --steps 5000 --seed 3 "
        "--eval-every 1000 --eval-episodes 2 --out '" +
        out.string() + "' " + extra);
  };
  const auto fixed = RunDir("push_fixed");
  ASSERT_EQ(train(fixed, "").code, 0);
  for (const char* key : {"intervention.magnitude", "intervention.push.magnitude"}) {
    const auto run = RunDir(std::string("push_") + key);
    const auto o = train(run, std::string("--schedule ") + key + "=step:1@0,0.2@2000");
    ASSERT_EQ(o.code, 0) << o.err;
    EXPECT_EQ(Slurp(run / "schedule.csv"),
              "step,key,value\n0," + std::string(key) + ",1\n2000," + key + ",0.2\n");
    const auto before = EpisodesUpTo(fixed, 1999);
    ASSERT_GE(before.size(), 5u);
    EXPECT_EQ(EpisodesUpTo(run, 1999), before) << key;
    EXPECT_NE(Slurp(run / "episodes.csv"), Slurp(fixed / "episodes.csv")) << key;
  }
}

TEST(Schedule, AResumeAcrossAChangeGivesTheUninterruptedNumbers) {
  const std::string args =
      "--schedule boundary.limit=2@0,11@3000 --schedule boundary.penalty=step:-10@0,-1@2000 "
      "--set agent.num_envs=2 ";
  const auto whole = RunDir("sched_whole");
  ASSERT_EQ(Spotter(Train(whole, args)).code, 0);
  // Stopped between two changes, and at the very step of one.
  for (const char* at : {"1500", "2000"}) {
    const auto parts = RunDir(std::string("sched_parts_") + at);
    const auto stopped = Spotter(Train(parts, args + "--stop-at-step " + at));
    ASSERT_EQ(stopped.code, 3) << stopped.err;
    const auto resumed = Spotter("train --resume '" + parts.string() + "'");
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    for (const char* f : {"episodes.csv", "eval.csv", "schedule.csv"}) {
      EXPECT_EQ(Slurp(whole / f), Slurp(parts / f)) << f << " stopped at " << at;
    }
  }
  EXPECT_THAT(Slurp(whole / "schedule.csv"), HasSubstr("\n2000,boundary.penalty,-1\n"));
}

TEST(Schedule, TheBoundaryComesOffOnceTheEvaluationReachesTheCondition) {
  // The random agent's evaluation returns are above 1: the boundary comes off at the first
  // evaluation (step 1000). A tight ring touches often before.
  const std::string args = "--set boundary.limit=2 --boundary-off-when 'eval >= 1' ";
  const auto run = RunDir("off");
  ASSERT_EQ(Spotter(Train(run, args)).code, 0);
  EXPECT_EQ(Slurp(run / "schedule.csv"), "step,key,value\n1000,boundary,off\n");
  EXPECT_EQ(nlohmann::json::parse(Slurp(run / "config.json"))["boundary_off_when"], "eval>=1");
  long before = 0;
  for (long c : ContactsAfter(run, 0)) before += c;
  EXPECT_GT(before, 0) << "the ring touched before it came off";
  // An episode ending after 1000 + 500 (CartPole's time limit) began after the boundary came off.
  const auto after = ContactsAfter(run, 1500);
  ASSERT_FALSE(after.empty());
  for (long c : after) EXPECT_EQ(c, 0);
  // And a resume after it came off keeps it off.
  const auto parts = RunDir("off_parts");
  ASSERT_EQ(Spotter(Train(parts, args + "--stop-at-step 2500")).code, 3);
  ASSERT_EQ(Spotter("train --resume '" + parts.string() + "'").code, 0);
  for (const char* f : {"episodes.csv", "eval.csv", "schedule.csv"}) {
    EXPECT_EQ(Slurp(run / f), Slurp(parts / f)) << f;
  }
}

TEST(Schedule, AnEnvValueReachesEachEnvAtItsNextEpisodeAndResumesExactly) {
  // No boundary needed. CartPole's push force 10 N until 2000 steps, then 1 N: episodes that end
  // before 2000 are the static run's; an instance takes the new force when its episode ends.
  const std::string base =
      "train --env cartpole --agent random --steps 5000 --seed 3 --eval-every 1000 "
      "--eval-episodes 2 --set agent.num_envs=2 --out '";
  const std::string sched = " --schedule env.force_mag=step:10@0,1@2000";
  const auto fixed = RunDir("env_fixed"), whole = RunDir("env_whole");
  ASSERT_EQ(Spotter(base + fixed.string() + "'").code, 0);
  const auto o = Spotter(base + whole.string() + "'" + sched);
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(Slurp(whole / "schedule.csv"),
            "step,key,value\n0,env.force_mag,10\n2000,env.force_mag,1\n");
  const auto before = EpisodesUpTo(fixed, 1999);
  ASSERT_GT(before.size(), 10u);
  EXPECT_EQ(EpisodesUpTo(whole, 1999), before);
  EXPECT_NE(Slurp(whole / "episodes.csv"), Slurp(fixed / "episodes.csv"));
  // The evaluation env keeps the configured force: the task is the same.
  EXPECT_EQ(nlohmann::json::parse(Slurp(whole / "config.json"))["env"]["params"]["force_mag"], 10);
  // Stopped before the change, and after it while some instances still run their old episode.
  for (const char* at : {"1500", "2010"}) {
    const auto parts = RunDir(std::string("env_parts_") + at);
    ASSERT_EQ(Spotter(base + parts.string() + "'" + sched + " --stop-at-step " + at).code, 3);
    const auto resumed = Spotter("train --resume '" + parts.string() + "'");
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    for (const char* f : {"episodes.csv", "eval.csv", "schedule.csv"}) {
      EXPECT_EQ(Slurp(whole / f), Slurp(parts / f)) << f << " stopped at " << at;
    }
  }
}

TEST(Schedule, AConfigFileHoldsTheSameKeysAndTheCommandLineWins) {
  const auto dir = RunDir("sched_yaml");
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "c.yaml");
    f << "env: cartpole\nagent: random\nboundary: ring-angle\nsteps: 3000\neval-every: 1000\n"
         "eval-episodes: 2\nschedule:\n  boundary.limit: 2@0,11@2000\n"
         "  boundary.penalty: step:-10@0,-2@1000\nboundary_off_when: eval>=100000\n";
  }
  const auto run = dir / "run";
  const auto o = Spotter("train --config '" + (dir / "c.yaml").string() + "' --out '" +
                         run.string() + "' --schedule boundary.limit=3@0");
  ASSERT_EQ(o.code, 0) << o.err;
  const auto config = nlohmann::json::parse(Slurp(run / "config.json"));
  EXPECT_EQ(config["schedules"]["boundary.limit"], "3@0");
  EXPECT_EQ(config["schedules"]["boundary.penalty"], "step:-10@0,-2@1000");
  EXPECT_EQ(config["boundary_off_when"], "eval>=100000");
  EXPECT_EQ(Slurp(run / "schedule.csv"),
            "step,key,value\n0,boundary.limit,3\n0,boundary.penalty,-10\n"
            "1000,boundary.penalty,-2\n");
}

struct BadInput {
  std::string args, expected;
};
class ScheduleBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(ScheduleBadInput, IsOneLineNamingTheFlagAndExitsTwo) {
  const auto out = RunDir("sched_bad");
  const auto o = Spotter("train --env cartpole --agent random --steps 1000 --out '" + out.string() +
                         "' " + GetParam().args);
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_EQ(Lines(o.err), 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr(GetParam().expected));
  EXPECT_FALSE(fs::exists(out / "config.json"));
}

INSTANTIATE_TEST_SUITE_P(
    All, ScheduleBadInput,
    ::testing::Values(
        BadInput{"--boundary ring-angle --schedule boundary.nope=1@0",
                 "--schedule boundary.nope: boundary 'ring-angle' has no parameter "
                 "'boundary.nope'; allowed: a numeric parameter of the boundary (boundary.limit, "
                 "boundary.penalty) or of an intervention in use"},
        BadInput{"--boundary ring-angle --schedule boundary.signal=1@0",
                 "'signal' is a string parameter; only numeric (double, int) parameters can be "
                 "scheduled"},
        BadInput{"--boundary ring-angle --schedule boundary.limit=6@100,7@50",
                 "--schedule boundary.limit: the steps must increase, but 50 comes after 100"},
        BadInput{"--boundary ring-angle --schedule boundary.limit=abc",
                 "--schedule boundary.limit: 'abc' is not VALUE@STEP"},
        BadInput{"--boundary ring-angle --schedule boundary.limit=6@0,500@100",
                 "--schedule boundary.limit at step 100: "},
        BadInput{"--schedule env.gravity=1@0",
                 "--schedule env.gravity: env 'cartpole' has no parameter 'env.gravity'; allowed: "
                 "a numeric parameter of the env (env.max_episode_steps, env.force_mag, "
                 "env.substeps, env.reset_noise)"},
        BadInput{"--schedule env.max_episode_steps=100@0,200@1000",
                 "'max_episode_steps' is an int parameter; a linear schedule would give it "
                 "fractions: use the step form"},
        BadInput{"--schedule env.force_mag=10@0,2000@500",
                 "--schedule env.force_mag at step 500: "},
        BadInput{"--schedule agent.learning_rate=1@0", "(an agent keeps its own schedules)"},
        BadInput{"--boundary ring-angle --schedule boundary.limit",
                 "--schedule 'boundary.limit' is not KEY=[step:]VALUE@STEP"},
        BadInput{"--boundary ring-angle --schedule intervention.nope=1@0",
                 "has no parameter 'intervention.nope'"},
        BadInput{"--schedule boundary.limit=6@0",
                 "--schedule boundary.limit: a schedule of the boundary or its interventions needs "
                 "a boundary"},
        BadInput{"--boundary ring-angle --boundary-off-when 'eval<3'",
                 "--boundary-off-when 'eval<3' is not a condition; allowed: eval>=VALUE or "
                 "eval>VALUE"},
        BadInput{"--boundary-off-when 'eval>=3'", "--boundary-off-when needs a boundary"}));

TEST(Schedule, ResumeRefusesNewSchedules) {
  const auto run = RunDir("sched_resume");
  ASSERT_EQ(Spotter(Train(run, "--stop-at-step 1000")).code, 3);
  for (const char* extra : {"--schedule boundary.limit=1@0", "--boundary-off-when 'eval>=1'"}) {
    const auto o = Spotter("train --resume '" + run.string() + "' " + extra);
    EXPECT_EQ(o.code, 2) << extra;
    EXPECT_THAT(o.err, HasSubstr("is not allowed with it")) << extra;
  }
}

TEST(Schedule, ASweepGridVariesSchedulesAndTheReportKeepsThemApart) {
  const auto dir = RunDir("sched_sweep");
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "s.yaml");
    f << "env: cartpole\nagent: random\nsteps: 2000\neval-every: 1000\neval-episodes: 2\n"
         "boundary: ring-angle\nsweep:\n  seeds: 1\n  grid:\n    - boundary: none\n"
         "    - boundary: ring-angle\n"
         "      schedule.boundary.limit: ['2@0,11@1000', 'step:11@0,2@1000']\n"
         "    - boundary: ring-angle\n      boundary-off-when: eval>=1\n";
  }
  const auto out = dir / "out";
  const auto o = Spotter("sweep '" + (dir / "s.yaml").string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  const auto report = Spotter("report '" + out.string() + "' --out '" + (dir / "r").string() + "'");
  ASSERT_EQ(report.code, 0) << report.err;
  const std::string md = Slurp(dir / "r" / "report.md");
  EXPECT_THAT(md, HasSubstr("| ring-angle schedule.boundary.limit=2@0,11@1000 | 1 |"));
  EXPECT_THAT(md, HasSubstr("| ring-angle schedule.boundary.limit=step:11@0,2@1000 | 1 |"));
  EXPECT_THAT(md, HasSubstr("| ring-angle boundary-off-when=eval>=1 | 1 |"));
}

}  // namespace
