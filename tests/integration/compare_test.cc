// `spotter compare` end to end on short runs of the random agent on CartPole: runs are grouped by
// their full setting and labelled by what differs, runs of different trainings are refused
// unless --mixed, --threshold replaces the env's, and folders that are not finished runs are
// one line and exit 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cli_util.h"

namespace {

using namespace spotter::testing;
using ::testing::HasSubstr;
using ::testing::Not;

/// Trains (once per test process) a short run into Scratch()/NAME and returns its folder.
fs::path Train(const std::string& name, const std::string& extra, int steps = 2000) {
  const fs::path out = Scratch() / "compare" / name;
  if (fs::exists(out / "summary.json")) return out;
  fs::remove_all(out);
  const auto o = Spotter("train --env cartpole --agent random --steps " + std::to_string(steps) +
                         " --eval-every 1000 "
                         "--eval-episodes 2 --seed 1 --out '" +
                         out.string() + "' " + extra);
  EXPECT_EQ(o.code, 0) << o.err;
  return out;
}

std::string Quote(const fs::path& p) { return "'" + p.string() + "'"; }

fs::path PoleRing() {
  return Train("pole", "--boundary ring-angle --set boundary.signal=pole_angle");
}
fs::path CartRing() {
  return Train("cart", "--boundary ring-angle --set boundary.signal=cart_position");
}
fs::path Baseline() { return Train("base", ""); }

TEST(Compare, GroupsByTheFullSettingAndNamesWhatDiffers) {
  const auto o = Spotter("compare " + Quote(PoleRing()) + " " + Quote(CartRing()));
  ASSERT_EQ(o.code, 0) << o.err;
  // Same limit and penalty: only the signal tells them apart, and it is named.
  EXPECT_THAT(o.out, HasSubstr("settings differ in: boundary.signal\n"));
  EXPECT_THAT(o.out, HasSubstr("  ring-angle signal=cart_position "));
  EXPECT_THAT(o.out, HasSubstr("  ring-angle signal=pole_angle "));
  EXPECT_THAT(o.out, HasSubstr("contacts/episode, first 10%"));
  // Two setting rows under the medians, one per signal.
  const auto lines = SplitLines(o.out);
  int medians = 0;
  for (const auto& line : lines) medians += line.find("seeds reached it") != std::string::npos;
  EXPECT_EQ(medians, 2) << o.out;
  EXPECT_THAT(o.out, HasSubstr("no baseline"));
  // Falls: the run's terminated episodes (column 8 of episodes.csv), counted from the file; the
  // random agent never reaches 475, so its falls to the threshold are not reached either.
  int falls = 0;
  const auto rows = SplitLines(Slurp(PoleRing() / "episodes.csv"));
  for (std::size_t k = 1; k < rows.size(); ++k) {
    std::stringstream row(rows[k]);
    std::string cell;
    for (int c = 0; c < 8; ++c) std::getline(row, cell, ',');
    falls += cell == "1";
  }
  ASSERT_GT(falls, 0);
  const std::string n = std::to_string(falls) + ".0";
  EXPECT_THAT(o.out, HasSubstr("falls to threshold not reached [not reached, not reached], "
                               "falls, whole run " +
                               n + " [" + n + ", " + n + "]"));
}

TEST(Compare, RatioToTheBaselineOfTheSameTraining) {
  const auto o = Spotter("compare " + Quote(Baseline()) + " " + Quote(PoleRing()));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("settings differ in: boundary"));
  EXPECT_THAT(o.out, HasSubstr("  no boundary "));
  // Random never reaches 475: neither the ring nor its baseline, so there is no ratio (not 1):
  // every resample's baseline median is not reached.
  EXPECT_THAT(o.out, HasSubstr("cartpole: threshold 475 (the env's reward_threshold in "
                               "summary.json)"));
  EXPECT_THAT(o.out, HasSubstr("ratio to no boundary undefined [undefined, undefined] (baseline "
                               "not reached in 100% of resamples)  baseline not reached"));
}

TEST(Compare, ThresholdReplacesTheEnvs) {
  const auto before = Spotter("compare " + Quote(PoleRing()));
  ASSERT_EQ(before.code, 0) << before.err;
  EXPECT_THAT(before.out, HasSubstr("not reached"));
  // The random agent's evaluation returns are above 1: reached at the first evaluation.
  const auto after = Spotter("compare " + Quote(PoleRing()) + " --threshold 1");
  ASSERT_EQ(after.code, 0) << after.err;
  EXPECT_THAT(after.out, HasSubstr("threshold 1 (--threshold)"));
  EXPECT_THAT(after.out, HasSubstr("1     1000 "));  // seed, then steps to threshold
  EXPECT_THAT(after.out, HasSubstr("1000  (1/1 seeds reached it"));
  const auto bad = Spotter("compare " + Quote(PoleRing()) + " --threshold abc");
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--threshold 'abc' is not allowed"));
}

TEST(Compare, RefusesDifferentTrainingsUnlessMixed) {
  const fs::path longer = Train("base-3000", "", 3000);
  const std::string runs = Quote(PoleRing()) + " " + Quote(Baseline()) + " " + Quote(longer);
  const auto refused = Spotter("compare " + runs);
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(Lines(refused.err), 1) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("the runs differ in more than the boundary: steps (2000, "
                                     "3000)"));
  EXPECT_THAT(refused.err, HasSubstr("--mixed"));
  const auto mixed = Spotter("compare " + runs + " --mixed");
  ASSERT_EQ(mixed.code, 0) << mixed.err;
  EXPECT_THAT(mixed.out, HasSubstr("settings differ in: boundary, steps"));
  EXPECT_THAT(mixed.out, HasSubstr("  no boundary steps=3000 "));
  EXPECT_THAT(mixed.out, HasSubstr("  no boundary steps=2000 "));
  // The ring's baseline is the 2000-step one: a ratio, not "no baseline".
  EXPECT_THAT(mixed.out, HasSubstr("ring-angle steps=2000 "));
  EXPECT_THAT(mixed.out, Not(HasSubstr("no baseline")));
}

TEST(Compare, FoldersThatAreNotFinishedRunsAreOneLine) {
  const fs::path empty = Scratch() / "compare" / "empty";
  fs::create_directories(empty);
  auto o = Spotter("compare " + Quote(empty));
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(Lines(o.err), 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("'" + empty.string() + "' is not a run folder (no config.json)"));
  const fs::path unfinished = Scratch() / "compare" / "unfinished";
  fs::remove_all(unfinished);
  fs::create_directories(unfinished);
  fs::copy_file(PoleRing() / "config.json", unfinished / "config.json");
  o = Spotter("compare " + Quote(unfinished));
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(Lines(o.err), 1) << o.err;
  EXPECT_THAT(o.err,
              HasSubstr("'" + unfinished.string() + "' is not a finished run (no summary.json)"));
  o = Spotter("compare");
  EXPECT_EQ(o.code, 2);
}

/// A copy of a finished run whose `file` holds `text`.
fs::path CopyWith(const std::string& name, const std::string& file, const std::string& text) {
  const fs::path copy = Scratch() / "compare" / name;
  fs::remove_all(copy);
  fs::copy(PoleRing(), copy, fs::copy_options::recursive);
  std::ofstream(copy / file) << text;
  return copy;
}

TEST(Compare, ACorruptSummaryIsOneLineNamingTheFile) {
  for (const std::string& text : {std::string("{\"steps\": 2000,\n  \"wall"),
                                  std::string("{\"steps\": \"many\"}\n"), std::string("")}) {
    const fs::path run = CopyWith("corrupt", "summary.json", text);
    const auto o = Spotter("compare " + Quote(run));
    EXPECT_NE(o.code, 0) << text;
    EXPECT_EQ(Lines(o.err), 1) << o.err;
    EXPECT_THAT(o.err, HasSubstr("'" + (run / "summary.json").string() + "'")) << text;
  }
}

TEST(Compare, NonFiniteEvaluationReturnsReachNoThresholdAndAreWarnedAbout) {
  // An inf row would otherwise be the first to reach any threshold.
  const fs::path run = CopyWith("inf", "eval.csv",
                                "step,mean_return,std_return,episodes,mean_length\n"
                                "1000,inf,0,2,10\n2000,nan,0,2,10\n");
  auto o = Spotter("compare " + Quote(run) + " --threshold 100");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_THAT(o.err, HasSubstr("'" + run.string() +
                               "' has no evaluation rows with a finite mean return; nothing to "
                               "compare"));
  const fs::path some = CopyWith("some-inf", "eval.csv",
                                 "step,mean_return,std_return,episodes,mean_length\n"
                                 "1000,inf,0,2,10\n2000,20,0,2,10\n");
  o = Spotter("compare " + Quote(some) + " --threshold 100");
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("1 of 2 evaluation rows have a mean return that is not a finite "
                               "number (inf or nan); they are left out and reach no threshold"));
  EXPECT_THAT(o.out, HasSubstr("(0/1 seeds reached it"));
}

}  // namespace
