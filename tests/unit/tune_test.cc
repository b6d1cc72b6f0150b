// The tune's logic without processes or plugins: the tune section and its bad input, the seeds,
// the stages' names, rung selection with ties, the Holm correction and the held-out verdicts.
#include "spotter/tune.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "spotter/error.h"
#include "spotter/statistics.h"

namespace {

using namespace spotter::tune;
using spotter::ParamError;
using spotter::RunMetrics;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string TuneText(const std::string& tune_section, const std::string& grid_extra = "") {
  return R"(
env: cartpole
agent: random
boundary: ring-angle
intervention: push
steps: 4000
eval-every: 1000
set:
  boundary.signal: pole_angle
sweep:
  threshold: 20
  grid:
    - boundary: none
    - boundary: ring-angle
      boundary.limit: [6, 8.4, 10.8]
      boundary.penalty: [0, -5]
)" + grid_extra +
         "tune:\n" + tune_section;
}

constexpr const char* kGoodTune = R"(  objective: steps
  search_seeds: 3
  heldout_seeds: 101..105
  finalists: 2
  rungs:
    - {steps: 1000, seeds: 2, keep: 1/3}
    - {steps: 2000, seeds: 3, keep: 0.5}
    - {steps: 4000, seeds: 3}
)";

std::string Error(const std::string& text) {
  try {
    ParseTuneText(text, "t.yaml");
  } catch (const ParamError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TuneFile, ReadsTheSectionAndTheGrid) {
  const TuneFile t = ParseTuneText(TuneText(kGoodTune), "t.yaml");
  EXPECT_EQ(t.objective, Objective::kSteps);
  ASSERT_TRUE(t.threshold.has_value());
  EXPECT_EQ(*t.threshold, 20);  // from sweep.threshold
  EXPECT_EQ(t.search_seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(t.heldout_seeds, (std::vector<std::uint64_t>{101, 102, 103, 104, 105}));
  EXPECT_EQ(t.finalists, 2u);
  ASSERT_EQ(t.rungs.size(), 3u);
  EXPECT_EQ(t.rungs[0].steps, 1000);
  EXPECT_NEAR(t.rungs[0].keep, 1.0 / 3, 1e-12);
  EXPECT_FALSE(t.rungs[0].keep_count);
  EXPECT_EQ(t.steps, 4000);
  EXPECT_EQ(t.baseline, 0);
  EXPECT_EQ(t.sweep.settings.size(), 7u);
  // Counts and shares.
  EXPECT_EQ(KeepCount(t.rungs[0], 6), 2u);
  EXPECT_EQ(KeepCount(t.rungs[1], 2), 1u);
  EXPECT_EQ(KeepCount(t.rungs[1], 3), 2u);
  Rung four;
  four.keep = 4;
  four.keep_count = true;
  EXPECT_EQ(KeepCount(four, 10), 4u);
  EXPECT_EQ(KeepCount(four, 3), 3u);
}

TEST(TuneFile, BadInputNamesTheFileAndTheKey) {
  const std::string rungs = "  rungs:\n    - {steps: 1000, seeds: 2}\n";
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {TuneText("  search_seeds: 3\n  heldout_seeds: [3, 4]\n" + rungs),
       "tune file 't.yaml': 'tune.heldout_seeds' shares seed 3 with 'tune.search_seeds'"},
      {TuneText("  search_seeds: 3\n  heldout_seeds: 2..4\n" + rungs), "shares seed 2"},
      {TuneText("  objective: speed\n  search_seeds: 3\n  heldout_seeds: [9]\n" + rungs),
       "'tune.objective' = 'speed' is not allowed; allowed: steps, auc"},
      {TuneText("  search_seeds: 3\n  heldout_seeds: [9]\n  colour: red\n" + rungs),
       "unknown key 'tune.colour'; allowed: objective"},
      {TuneText("  search_seeds: 3\n  search_seeds: 4\n  heldout_seeds: [9]\n" + rungs),
       "'tune.search_seeds' is given twice"},
      {TuneText("  search_seeds: 3\n" + rungs), "'tune.heldout_seeds' is required"},
      {TuneText("  search_seeds: 3\n  heldout_seeds: [9]\n  rungs:\n    - {steps: 1000, seeds: "
                "4}\n"),
       "'tune.rungs[1]' asks for 4 seeds; allowed: at most 3"},
      {TuneText("  search_seeds: 3\n  heldout_seeds: [9]\n  rungs:\n    - {steps: 9000, seeds: "
                "2}\n"),
       "'tune.rungs[1]' has steps 9000; allowed: from 0 (the rung before) to 4000"},
      {TuneText("  search_seeds: 3\n  heldout_seeds: [9]\n  rungs:\n    - {steps: 2000, seeds: "
                "2}\n    - {steps: 1000, seeds: 2}\n"),
       "'tune.rungs[2]' has steps 1000; allowed: from 2000"},
      {TuneText("  search_seeds: 3\n  heldout_seeds: [9]\n  rungs:\n    - {steps: 1000, seeds: "
                "2, keep: 0}\n"),
       "'tune.rungs[1].keep' = '0' is not allowed"},
      {TuneText("  search_seeds: [1, 1]\n  heldout_seeds: [9]\n" + rungs),
       "'tune.search_seeds' lists seed 1 twice"},
      {TuneText("  search_seeds: 3\n  heldout_seeds: [9]\n" + rungs,
                "    - boundary: ring-angle\n      steps: [100, 200]\n"),
       "sets 'steps'; in a tune file the rungs decide the steps"},
      {"env: cartpole\nagent: random\nsteps: 1000\nsweep:\n  grid:\n    - boundary: ring-angle\n"
       "tune:\n  search_seeds: 3\n  heldout_seeds: [9]\n" +
           rungs,
       "the grid has no 'boundary: none' block"},
      {"env: cartpole\nagent: random\nsteps: 10\nsweep:\n  seeds: 3\ntune:\n  search_seeds: 3\n"
       "  heldout_seeds: [9]\n" +
           rungs,
       "'sweep.seeds' is not used by a tune"},
  };
  // A sweep of a tune file says what it is.
  try {
    spotter::sweep::ParseSweepText(TuneText(kGoodTune), "t.yaml");
    ADD_FAILURE() << "a tune file read as a sweep file";
  } catch (const ParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'t.yaml' has a 'tune' section: it is a tune file; run it "
                                    "with spotter tune"));
  }
  for (const auto& c : cases) {
    const std::string e = Error(c.text);
    EXPECT_THAT(e, HasSubstr(c.message)) << c.text;
    EXPECT_THAT(e, HasSubstr("t.yaml")) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(TuneStages, HeldoutSeedsAreDisjointAndBudgetsNameNewFolders) {
  const TuneFile t = ParseTuneText(TuneText(kGoodTune), "t.yaml");
  std::vector<int> all;
  for (const auto& s : t.sweep.settings) all.push_back(s.index);
  std::set<std::string> ids;
  std::set<std::uint64_t> search;
  for (std::size_t r = 0; r < t.rungs.size(); ++r) {
    const auto stage = RungSweep(t, r, all);
    EXPECT_EQ(stage.seeds.size(), t.rungs[r].seeds);
    for (const auto& run : spotter::sweep::AllRuns(stage)) {
      EXPECT_TRUE(ids.insert(run.id).second) << "rung " << r + 1 << " reuses a folder";
      search.insert(run.seed);
    }
  }
  const auto held = HeldoutSweep(t, {3, 1});
  ASSERT_EQ(held.settings.size(), 3u);
  EXPECT_EQ(StageOrigins(t, held), (std::vector<int>{3, 1, 0}));
  EXPECT_EQ(held.settings[1].index, 1);    // numbered by its place, as a sweep's runs need
  EXPECT_TRUE(held.settings[2].baseline);  // always carried
  for (const auto& run : spotter::sweep::AllRuns(held)) {
    EXPECT_EQ(search.count(run.seed), 0u) << "seed " << run.seed << " was searched on";
    EXPECT_TRUE(ids.insert(run.id).second);
  }
  // At the full budget a setting is the sweep's own setting: the same folder names.
  EXPECT_EQ(held.settings[0].id, t.sweep.settings[3].id);
  // winner.yaml is a sweep file of the baseline and the winner with these very runs.
  const auto w = spotter::sweep::ParseSweepText(WinnerSweepYaml(t, 3, 20.0), "winner.yaml");
  ASSERT_EQ(w.settings.size(), 2u);
  EXPECT_TRUE(w.settings[0].baseline);
  EXPECT_EQ(w.settings[1].id, held.settings[0].id);
  EXPECT_EQ(w.settings[0].id, held.settings[2].id);
  EXPECT_EQ(w.seeds, t.heldout_seeds);
}

RunMetrics Reached(double steps) {
  RunMetrics m;
  m.steps_to_threshold = steps;
  m.auc = 100 - steps / 100;
  return m;
}
RunMetrics Unreached() {
  RunMetrics m;
  m.auc = 1;
  m.falls_to_threshold = kInf;
  return m;
}

TEST(TuneRungs, SelectionIsDeterministicWithTiesBrokenBySettingOrder) {
  const TuneFile t = ParseTuneText(TuneText(kGoodTune), "t.yaml");
  std::vector<int> all;
  for (const auto& s : t.sweep.settings) all.push_back(s.index);
  const auto stage = RungSweep(t, 0, all);
  StageResult r;
  r.metrics = {
      {Reached(500), Reached(500)},   // 0: the baseline, best of all: not a competitor
      {Reached(900), Reached(700)},   // 1: 800
      {Reached(600), Reached(1000)},  // 2: 800, a tie with 1
      {Reached(400), Unreached()},    // 3: (400 + 2 x 1000) / 2 = 1200
      {Reached(800), Reached(800)},   // 4: 800, a tie with 1 and 2
      {Unreached(), Unreached()},     // 5: 2000
      {Reached(300), Reached(1000)},  // 6: 650, the best
  };
  r.finished = r.total = 14;
  EXPECT_DOUBLE_EQ(Score(Objective::kSteps, r.metrics[3], 1000, 2), 1200);
  const auto ranked = RankStage(t, stage, r, 1000, 3);
  ASSERT_EQ(ranked.size(), 7u);
  EXPECT_EQ(ranked[0].rank, 0);
  EXPECT_FALSE(ranked[0].kept);
  EXPECT_EQ(ranked[6].rank, 1);
  EXPECT_EQ(ranked[1].rank, 2);
  EXPECT_EQ(ranked[2].rank, 3);
  EXPECT_EQ(ranked[4].rank, 4);
  EXPECT_EQ(ranked[3].rank, 5);
  EXPECT_EQ(ranked[5].rank, 6);
  EXPECT_EQ(Kept(ranked), (std::vector<int>{6, 1, 2, 0}));  // rank order, then the baseline
  // The same results give the same choice, every time.
  for (int k = 0; k < 5; ++k) EXPECT_EQ(Kept(RankStage(t, stage, r, 1000, 3)), Kept(ranked));
  // AUC: higher is better.
  TuneFile a = t;
  a.objective = Objective::kAuc;
  // AUCs 92 (1), 92 (2), 93.5 (6), 92 (4): the best, then the tie of three by setting order.
  const auto by_auc = RankStage(a, stage, r, 1000, 2);
  EXPECT_EQ(Kept(by_auc), (std::vector<int>{6, 1, 0}));
}

TEST(TuneRungs, EqualScoresAreBrokenByTheOtherObjective) {
  // A rung too short for anyone to reach the threshold: every steps score is 2 x 1000, and the
  // AUC decides (higher first), the grid's order only where the AUCs tie too.
  const TuneFile t = ParseTuneText(TuneText(kGoodTune), "t.yaml");
  std::vector<int> all;
  for (const auto& s : t.sweep.settings) all.push_back(s.index);
  const auto stage = RungSweep(t, 0, all);
  const auto missed = [](double auc) {
    RunMetrics m = Unreached();
    m.auc = auc;
    return m;
  };
  StageResult r;
  r.metrics = {{missed(50), missed(50)}, {missed(10), missed(20)}, {missed(30), missed(40)},
               {missed(15), missed(15)}, {missed(60), missed(0)},  {missed(5), missed(5)},
               {missed(35), missed(35)}};
  r.finished = r.total = 14;
  const auto ranked = RankStage(t, stage, r, 1000, 3);
  for (std::size_t i = 1; i < ranked.size(); ++i) EXPECT_DOUBLE_EQ(ranked[i].score, 2000);
  EXPECT_DOUBLE_EQ(ranked[2].tiebreak, 35);
  // AUCs 15 (1), 35 (2), 15 (3), 30 (4), 5 (5), 35 (6): 2 and 6 by grid order, then 4.
  EXPECT_EQ(Kept(ranked), (std::vector<int>{2, 6, 4, 0}));
  EXPECT_EQ(ranked[1].rank, 4);  // 15, before setting 3's equal 15 by grid order
  EXPECT_EQ(ranked[3].rank, 5);
  // Objective auc: equal AUCs are broken by steps to the threshold (lower first).
  TuneFile a = t;
  a.objective = Objective::kAuc;
  StageResult q;
  RunMetrics slow = Reached(900), fast = Reached(300);
  slow.auc = fast.auc = 70;
  q.metrics = {{fast}, {slow}, {fast}, {Unreached()}, {slow}, {slow}, {slow}};
  q.finished = q.total = 7;
  EXPECT_EQ(Kept(RankStage(a, stage, q, 1000, 2)), (std::vector<int>{2, 1, 0}));
}

TEST(TuneStatistics, HolmAndTheRatioTest) {
  const auto h = spotter::HolmAdjust({0.01, 0.04, 0.03});
  ASSERT_EQ(h.size(), 3u);
  EXPECT_DOUBLE_EQ(h[0], 0.03);
  EXPECT_DOUBLE_EQ(h[2], 0.06);
  EXPECT_DOUBLE_EQ(h[1], 0.06);  // monotone: not below the one before
  const std::vector<double> fast = {100, 110, 120, 130, 140}, slow = {400, 410, 420, 430, 440};
  const auto t = spotter::BootstrapRatioTest(fast, slow, 7);
  const auto e = spotter::BootstrapRatio(fast, slow, 7);
  EXPECT_EQ(t.ratio.low, e.low);  // the same resamples as the report's interval
  EXPECT_EQ(t.ratio.high, e.high);
  EXPECT_LT(t.p, 0.05);
  EXPECT_EQ(TestVerdict(t, t.p, 5, 5, true, true), "faster");
  EXPECT_EQ(TestVerdict(t, 0.2, 5, 5, true, true), "no clear difference");
  EXPECT_THAT(TestVerdict(t, t.p, 2, 5, true, true), HasSubstr("too few seeds"));
  const auto same = spotter::BootstrapRatioTest(fast, fast, 7);
  EXPECT_GT(same.p, 0.5);
  // A baseline that never got there: every resample undefined, no evidence either way.
  const auto undefined = spotter::BootstrapRatioTest(fast, {kInf, kInf, kInf}, 7);
  EXPECT_DOUBLE_EQ(undefined.p, 1);
}

TEST(TuneHeldout, HolmOverTheFinalistsAndThePickAlone) {
  const TuneFile t = ParseTuneText(TuneText(kGoodTune), "t.yaml");
  const auto held = HeldoutSweep(t, {2, 5});
  StageResult r;
  const std::vector<RunMetrics> fast = {Reached(1000), Reached(1100), Reached(1200), Reached(1000),
                                        Reached(1100)};
  const std::vector<RunMetrics> base = {Reached(3000), Reached(3100), Reached(3200), Reached(3000),
                                        Reached(3100)};
  r.metrics = {fast, {Unreached(), Unreached(), Unreached(), Unreached(), Unreached()}, base};
  r.finished = r.total = 15;
  const auto rows = HeldoutVerdicts(t, held, r);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows[0].pick);
  EXPECT_FALSE(rows[1].pick);
  EXPECT_TRUE(rows[2].baseline);
  EXPECT_EQ(rows[0].verdict, "faster");
  EXPECT_EQ(rows[0].verdict_own, "faster");
  EXPECT_GE(rows[0].p_holm, rows[0].test.p);
  EXPECT_EQ(rows[1].verdict, "not reached");
  EXPECT_EQ(rows[0].seeds, 5);
  EXPECT_EQ(rows[0].reached, 5);
}

}  // namespace
