// The sweep's grid, names and slices, without processes or plugins (statistics: statistics_test).
#include "spotter/sweep_grid.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include "spotter/error.h"
#include "spotter/run_config.h"
#include "spotter/statistics.h"

namespace {

using namespace spotter::sweep;
using UsageError = spotter::ParamError;
using spotter::Fnv1a64;
using spotter::NormalizeValue;
using ::testing::HasSubstr;

constexpr const char* kSmall = R"(
env: cartpole
agent: random
boundary: ring-angle
intervention: push
steps: 2000
set:
  boundary.limit: 10.8
  env.max_episode_steps: 200
sweep:
  seeds: 2
  grid:
    - boundary: none
    - boundary: ring-angle
      boundary.limit: [6, 8.4]
      boundary.penalty: [0, -5, -10]
)";

std::string ErrorOf(const std::string& text) {
  try {
    ParseSweepText(text, "f.yaml");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SweepGrid, EnumeratesInTheDocumentedOrder) {
  const SweepFile s = ParseSweepText(kSmall, "small.yaml");
  ASSERT_EQ(s.settings.size(), 7u);
  ASSERT_EQ(s.run_count(), 14u);
  const std::vector<std::string> labels = {
      "no boundary",
      "ring-angle limit=6 penalty=0",
      "ring-angle limit=6 penalty=-5",
      "ring-angle limit=6 penalty=-10",
      "ring-angle limit=8.4 penalty=0",
      "ring-angle limit=8.4 penalty=-5",
      "ring-angle limit=8.4 penalty=-10",
  };
  for (std::size_t i = 0; i < labels.size(); ++i) EXPECT_EQ(s.settings[i].label, labels[i]);
  // Seeds outermost: every setting at seed 1, then every setting at seed 2.
  for (std::size_t i = 0; i < s.run_count(); ++i) {
    EXPECT_EQ(s.RunAt(i).index, i);
    EXPECT_EQ(s.RunAt(i).setting, static_cast<int>(i % 7));
    EXPECT_EQ(s.RunAt(i).seed, i < 7 ? 1u : 2u);
  }
  EXPECT_EQ(s.settings[1].panel, "ring-angle limit=6");
  EXPECT_EQ(s.settings[1].last_axis, "boundary.penalty");
  EXPECT_TRUE(s.settings[0].baseline);
  EXPECT_FALSE(s.settings[1].baseline);
  // The baseline drops the boundary, its interventions and its settings; keeps the rest.
  const auto& base = s.settings[0].config;
  EXPECT_EQ(base.scalars.count("boundary"), 0u);
  EXPECT_TRUE(base.interventions.empty());
  EXPECT_EQ(base.sets.count("boundary.limit"), 0u);
  EXPECT_EQ(base.sets.at("env.max_episode_steps"), "200");
  EXPECT_EQ(s.settings[2].config.sets.at("boundary.limit"), "6");
  EXPECT_EQ(s.settings[2].config.sets.at("boundary.penalty"), "-5");
  // The train command's defaults are part of what is hashed.
  EXPECT_EQ(base.scalars.at("eval-every"), "5000");
}

TEST(SweepGrid, NamesAreStableHashesOfTheCanonicalConfiguration) {
  // FNV-1a 64 test vectors: the hash is the published function, not std::hash.
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
  const SweepFile s = ParseSweepText(kSmall, "small.yaml");
  EXPECT_EQ(CanonicalText(s.settings[0].config, 1u),
            R"({"agent":"random","checkpoint-every":"0","env":"cartpole","eval-episodes":"10",)"
            R"("eval-every":"5000","intervention":"","seed":"1",)"
            R"("set":{"env.max_episode_steps":"200"},"steps":"2000","threads":"1"})");
  // Pinned: these names must never change, on any machine (folders of old sweeps use them).
  EXPECT_EQ(s.RunAt(0).id, ConfigId(s.settings[0].config, 1u));
  EXPECT_EQ(s.RunAt(0).id, "3af314806654e954");
  EXPECT_EQ(s.RunAt(9).id, "066f17f6f773a159");
  std::set<std::string> ids;
  for (const auto& r : AllRuns(s)) ids.insert(r.id);
  EXPECT_EQ(ids.size(), s.run_count());

  // Key order and number spelling do not matter; values do.
  const SweepFile t = ParseSweepText(R"(
agent: random
set:
  env.max_episode_steps: 200.0
  boundary.limit: 1.08e1
steps: 2000
intervention: [push]
boundary: ring-angle
env: cartpole
sweep:
  seeds: [1, 2]
  grid:
    - boundary: none
    - boundary.penalty: [0, -5, -10]
      boundary.limit: [6.0, 8.40]
      boundary: ring-angle
)",
                                     "t.yaml");
  std::set<std::string> t_ids;
  for (const auto& r : AllRuns(t)) t_ids.insert(r.id);
  EXPECT_EQ(t_ids, ids);
  EXPECT_EQ(t.RunAt(0).id, s.RunAt(0).id);
}

TEST(SweepGrid, ValuesAreNormalized) {
  EXPECT_EQ(NormalizeValue("100000"), "100000");
  EXPECT_EQ(NormalizeValue("+7"), "7");
  EXPECT_EQ(NormalizeValue("2.5e-4"), "0.00025");
  EXPECT_EQ(NormalizeValue("8.40"), "8.4");
  EXPECT_EQ(NormalizeValue("-10.0"), "-10");
  EXPECT_EQ(NormalizeValue("true"), "true");
  EXPECT_EQ(NormalizeValue("pole_angle"), "pole_angle");
}

TEST(SweepGrid, ARunsSpecRoundTripsThroughTheTrainGrammar) {
  // The child of a sweep reads its run from a train file: what the sweep wrote is what runs.
  const SweepFile s = ParseSweepText(kSmall, "small.yaml");
  const spotter::TrainSpec spec = RunSpec(s.settings[2].config, 3, "out/x");
  const spotter::TrainSpec back = spotter::ParseTrainSpec(spotter::TrainSpecYaml(spec), "run.yaml");
  EXPECT_EQ(back.scalars, spec.scalars);
  EXPECT_EQ(back.interventions, spec.interventions);
  EXPECT_EQ(back.sets, spec.sets);
  const spotter::RunConfig c = spotter::ToRunConfig(back, "run.yaml");
  EXPECT_EQ(c.env.name, "cartpole");
  EXPECT_EQ(c.seed, 3u);
  EXPECT_EQ(c.steps, 2000);
  EXPECT_EQ(c.eval_every, spotter::RunConfig{}.eval_every);
  ASSERT_TRUE(c.boundary.has_value());
  EXPECT_EQ(c.boundary->name, "ring-angle");
}

TEST(SweepGrid, ThePaperGridHas19SettingsAnd190Runs) {
  const SweepFile s = LoadSweepFile(SPOTTER_SOURCE_DIR "/configs/paper/cartpole.yaml");
  EXPECT_EQ(s.settings.size(), 19u);
  EXPECT_EQ(s.run_count(), 190u);
  EXPECT_EQ(s.settings[0].label, "no boundary");
  EXPECT_EQ(s.settings[18].label, "ring-angle limit=10.8 penalty=-15");
}

TEST(SweepGrid, BlockKeysKeepThePluginsUnderscores) {
  // A plugin's key is spelled as the plugin spells it (max_grad_norm); a train key may be written
  // either way (eval_every is eval-every).
  const SweepFile s = ParseSweepText(R"(
env: pendulum
agent: ppo
steps: 2048
sweep:
  seeds: 1
  grid:
    - agent.max_grad_norm: [0.5, 0]
      agent.norm_reward: [true, false]
      eval_every: 1024
)",
                                     "u.yaml");
  ASSERT_EQ(s.settings.size(), 4u);
  EXPECT_EQ(s.settings[1].config.sets.at("agent.max_grad_norm"), "0.5");
  EXPECT_EQ(s.settings[1].config.sets.at("agent.norm_reward"), "false");
  EXPECT_EQ(s.settings[1].config.sets.count("agent.max-grad-norm"), 0u);
  EXPECT_EQ(s.settings[1].config.scalars.at("eval-every"), "1024");
  EXPECT_EQ(s.settings[2].label, "agent.max_grad_norm=0 agent.norm_reward=true eval-every=1024");
}

TEST(SweepGrid, ThePendulumRaceStudyIsTheTwoByTwo) {
  const SweepFile s = LoadSweepFile(SPOTTER_SOURCE_DIR "/configs/ppo/pendulum-race.yaml");
  EXPECT_EQ(s.settings.size(), 4u);
  EXPECT_EQ(s.run_count(), 160u);
  EXPECT_EQ(s.settings[0].config.sets.at("agent.max_grad_norm"), "0.5");
  EXPECT_EQ(s.settings[0].config.sets.at("agent.norm_reward"), "true");
}

TEST(SweepSeeds, MoreSeedsKeepTheRunsAlreadyThere) {
  // --seeds 30 on the paper's 10-seed grid: the first 190 runs are the file's own, same ids in
  // the same order, so a finished sweep runs only the 380 new ones.
  const SweepFile ten = LoadSweepFile(SPOTTER_SOURCE_DIR "/configs/paper/cartpole.yaml");
  SweepFile thirty = ten;
  SetSeeds(thirty, "30");
  ASSERT_EQ(thirty.run_count(), 570u);
  for (std::size_t i = 0; i < ten.run_count(); ++i) {
    EXPECT_EQ(thirty.RunAt(i).id, ten.RunAt(i).id) << i;
    EXPECT_EQ(thirty.RunAt(i).index, i);
  }
  EXPECT_EQ(thirty.RunAt(569).seed, 30u);
  SweepFile listed = ten;
  SetSeeds(listed, "11,12");
  ASSERT_EQ(listed.run_count(), 38u);
  EXPECT_EQ(listed.RunAt(0).seed, 11u);
  EXPECT_EQ(listed.RunAt(0).id, thirty.RunAt(190).id);
  EXPECT_EQ(listed.RunAt(0).index, 0u);
}

TEST(SweepSeeds, BadSeedsNameTheOptionAndWhatIsAllowed) {
  SweepFile s = LoadSweepFile(SPOTTER_SOURCE_DIR "/configs/paper/cartpole.yaml");
  for (const char* bad : {"0", "abc", "-3", "1,1", "[1", "2.5"}) {
    try {
      SetSeeds(s, bad, "--seeds");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const UsageError& e) {
      EXPECT_THAT(e.what(), HasSubstr("--seeds")) << bad;
    }
  }
  EXPECT_EQ(s.run_count(), 190u);  // a refused list leaves the file's seeds
}

TEST(SweepShard, ShardsAreDisjointAndCoverTheGrid) {
  const SweepFile s = LoadSweepFile(SPOTTER_SOURCE_DIR "/configs/paper/cartpole.yaml");
  for (int n = 1; n <= 7; ++n) {
    std::vector<int> owners(s.run_count(), 0);
    std::size_t biggest = 0, smallest = s.run_count();
    for (int i = 0; i < n; ++i) {
      std::size_t size = 0;
      for (const auto& r : AllRuns(s)) {
        if (Shard{i, n}.Contains(r.index)) {
          ++owners[r.index];
          ++size;
        }
      }
      biggest = std::max(biggest, size);
      smallest = std::min(smallest, size);
    }
    for (std::size_t k = 0; k < owners.size(); ++k) EXPECT_EQ(owners[k], 1) << n << " " << k;
    EXPECT_LE(biggest - smallest, 1u);  // balanced to one run
  }
}

TEST(SweepShard, ParsesShardsAndSlurmArrays) {
  EXPECT_EQ(ParseShard("2/5").index, 2);
  EXPECT_EQ(ParseShard("2/5").count, 5);
  for (const char* bad : {"5/5", "-1/3", "1/0", "1", "a/b", "1/2x"}) {
    try {
      ParseShard(bad);
      ADD_FAILURE() << bad;
    } catch (const UsageError& e) {
      EXPECT_THAT(e.what(), HasSubstr("0 <= I < N")) << bad;
    }
  }
  std::map<std::string, std::string> env;
  auto get = [&](const char* n) -> const char* {
    auto it = env.find(n);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  EXPECT_FALSE(SlurmShard(get).has_value());
  env = {{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"}};
  EXPECT_EQ(SlurmShard(get)->index, 3);
  EXPECT_EQ(SlurmShard(get)->count, 4);
  env = {{"SLURM_ARRAY_TASK_ID", "12"},
         {"SLURM_ARRAY_TASK_MIN", "10"},
         {"SLURM_ARRAY_TASK_COUNT", "4"}};
  EXPECT_EQ(SlurmShard(get)->index, 2);
  env = {{"SLURM_ARRAY_TASK_ID", "9"}, {"SLURM_ARRAY_TASK_COUNT", "4"}};
  try {
    SlurmShard(get);
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--array=0-(N-1)"));
  }
}

TEST(SweepGrid, BadFilesSayWhatIsWrong) {
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\n"),
              HasSubstr("no 'sweep' section"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nsweep:\n  grid: []\n"),
              HasSubstr("'sweep.seeds' is required"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nsweep:\n  seeds: 0\n"),
              HasSubstr("'sweep.seeds' = 0 is out of range; allowed: 1 to 100000"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nseed: 3\nsweep:\n  seeds: 1\n"),
              HasSubstr("'seed' is not allowed in a sweep file"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nsweep:\n  seeds: 1\n  grid:\n"
                      "    - colour: [1, 2]\n"),
              HasSubstr("sweep.grid block 1: key 'colour' is not allowed; allowed: env, agent"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nsweep:\n  seeds: 1\n  grid:\n"
                      "    - boundary.limit: [6]\n      boundary: none\n"),
              HasSubstr("'boundary.limit' is set with 'boundary: none'"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nsweep:\n  seeds: 1\n  grid:\n"
                      "    - boundary: none\n    - boundary: none\n"),
              HasSubstr("block 2 repeats the setting 'no boundary'"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsweep:\n  seeds: 1\n"),
              HasSubstr("has no 'steps'"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 1\nsweep:\n  seeds: 1\n  bogus: 1\n"),
              HasSubstr("unknown key 'sweep.bogus'; allowed: seeds, threshold, grid"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 1\nsweep:\n  seeds: 1\n  grid:\n"
                      "    - boundary.limit: [6, 6.0]\n"),
              HasSubstr("lists '6' twice"));
}

/// A grid of `axes` keys with `values` values each: values^axes settings from a few lines.
std::string HugeGrid(int axes, int values, const std::string& extra = "") {
  std::string text = "env: cartpole\nagent: random\nsteps: 10\nsweep:\n  seeds: 2\n" + extra +
                     "  grid:\n    - env.k0: [";
  for (int a = 0; a < axes; ++a) {
    if (a > 0) text += "\n      env.k" + std::to_string(a) + ": [";
    for (int v = 0; v < values; ++v) text += (v ? ", " : "") + std::to_string(v);
    text += "]";
  }
  return text + "\n";
}

TEST(SweepLimits, AGridPastTheCapIsRefusedBeforeItIsMade) {
  // 10^9 settings x 2 seeds: refused at once, naming the size, without a setting allocated.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(ErrorOf(HugeGrid(9, 10)),
              HasSubstr("sweep file 'f.yaml': the grid has 1000000000 settings x 2 seeds = "
                        "2000000000 runs; allowed: at most 100000 (raise it with "
                        "sweep.max_runs in the file or --max-runs N)"));
  // A product past 2^64 does not wrap around.
  EXPECT_THAT(ErrorOf(HugeGrid(21, 10)),
              HasSubstr("the grid has more than 18446744073709551614 settings x 2 seeds"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  // The file's own cap, and the command line's over it.
  EXPECT_THAT(ErrorOf(HugeGrid(2, 3, "  max_runs: 10\n")),
              HasSubstr("9 settings x 2 seeds = 18 runs; allowed: at most 10"));
  EXPECT_EQ(ParseSweepText(HugeGrid(2, 3, "  max_runs: 18\n"), "f.yaml").run_count(), 18u);
  EXPECT_EQ(ParseSweepText(HugeGrid(2, 3, "  max_runs: 10\n"), "f.yaml", 18).run_count(), 18u);
  try {
    ParseSweepText(HugeGrid(2, 3), "f.yaml", 17);
    ADD_FAILURE() << "a grid past --max-runs was accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("= 18 runs; allowed: at most 17"));
  }
  EXPECT_THAT(ErrorOf(HugeGrid(2, 3, "  max_runs: 0\n")),
              HasSubstr("'sweep.max_runs' = '0' is not allowed; give a whole number of runs >= 1"));
  // More seeds from the command line are held to the same cap.
  SweepFile s = ParseSweepText(HugeGrid(2, 3, "  max_runs: 30\n"), "f.yaml");
  try {
    SetSeeds(s, "4", "--seeds");
    ADD_FAILURE() << "--seeds past the cap was accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("with --seeds 4: the grid has 9 settings x 4 seeds = 36 runs; "
                                    "allowed: at most 30"));
  }
}

TEST(SweepLimits, ADuplicateKeyIsRefusedAtEveryLevel) {
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nsteps: 20\nsweep:\n  seeds: 1\n"),
              HasSubstr("sweep file 'f.yaml': key 'steps' is given twice"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nsweep:\n  seeds: 1\n"
                      "sweep:\n  seeds: 2\n"),
              HasSubstr("sweep file 'f.yaml': key 'sweep' is given twice"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nsweep:\n  seeds: 1\n  seeds: 2\n"),
              HasSubstr("sweep file 'f.yaml': key 'sweep.seeds' is given twice"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nset:\n  env.a: 1\n  env.a: 2\n"
                      "sweep:\n  seeds: 1\n"),
              HasSubstr("sweep file 'f.yaml': 'set': 'env.a' is given twice"));
  EXPECT_THAT(ErrorOf("env: cartpole\nagent: random\nsteps: 10\nsweep:\n  seeds: 1\n  grid:\n"
                      "    - env.a: [1, 2]\n      env.a: 3\n"),
              HasSubstr("'env.a' is given twice"));
}

TEST(SweepGrid, SchedulesLeaveTheNamesOfSettingsWithoutThem) {
  // The grid of kSmall plus a block of schedules: every run of kSmall keeps its name (its
  // folder of an earlier sweep is found, not run again), pinned as above.
  const std::string more = std::string(kSmall) +
                           "    - boundary: ring-angle\n"
                           "      schedule.boundary.limit: ['6@0,12@1000', 'step:6@0,12@1000']\n"
                           "    - boundary: ring-angle\n"
                           "      boundary_off_when: eval >= 400\n";
  const SweepFile before = ParseSweepText(kSmall, "small.yaml");
  const SweepFile after = ParseSweepText(more, "small.yaml");
  ASSERT_EQ(after.settings.size(), before.settings.size() + 3);
  for (std::size_t k = 0; k < before.settings.size(); ++k) {
    EXPECT_EQ(after.settings[k].id, before.settings[k].id) << before.settings[k].label;
    EXPECT_EQ(CanonicalText(after.settings[k].config, 1u),
              CanonicalText(before.settings[k].config, 1u));
  }
  std::set<std::string> ids;
  for (const auto& r : AllRuns(after)) ids.insert(r.id);
  for (const auto& r : AllRuns(before)) EXPECT_EQ(ids.count(r.id), 1u) << r.id;
  EXPECT_EQ(ids.count("3af314806654e954"), 1u);
  EXPECT_EQ(ids.count("066f17f6f773a159"), 1u);
  // A schedule is part of its setting's text (normalized), and so of its name.
  const auto& linear = after.settings[7];
  EXPECT_EQ(linear.label, "ring-angle schedule.boundary.limit=6@0,12@1000");
  EXPECT_THAT(CanonicalText(linear.config, std::nullopt),
              HasSubstr(R"("schedule":{"boundary.limit":"6@0,12@1000"})"));
  EXPECT_NE(linear.id, after.settings[8].id);
  EXPECT_EQ(after.settings[9].config.scalars.at("boundary-off-when"), "eval>=400");
  EXPECT_EQ(CanonicalText(before.settings[1].config, 1u).find("schedule"), std::string::npos);
}

TEST(SweepGrid, BadSchedulesInTheGridNameTheFileAndTheKey) {
  const std::string head =
      "env: cartpole\nagent: random\nsteps: 100\nsweep:\n  seeds: 1\n  grid:\n";
  EXPECT_THAT(
      ErrorOf(head + "    - boundary: ring-angle\n      schedule.boundary.limit: 6@5,7@1\n"),
      HasSubstr("sweep file 'f.yaml': sweep.grid block 1: 'schedule.boundary.limit' "
                "boundary.limit: the steps must increase"));
  EXPECT_THAT(ErrorOf(head + "    - boundary: none\n      schedule.boundary.limit: 6@0\n"),
              HasSubstr("is set with 'boundary: none'"));
  EXPECT_THAT(ErrorOf(head + "    - boundary: ring-angle\n      boundary-off-when: eval=3\n"),
              HasSubstr("'boundary-off-when' 'eval=3' is not a condition"));
}

}  // namespace
