// The statistics of report and compare (core/include/spotter/statistics.h), by hand.
#include "spotter/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using namespace spotter;

const double kInf = std::numeric_limits<double>::infinity();

TEST(Statistics, Fnv1a64WordsTakesAWordAtATimeAndItsTailByteWise) {
  // The word 0x6867666564636261 ("abcdefgh", little-endian), then 'i' byte-wise.
  EXPECT_EQ(Fnv1a64Words(""), kFnv1a64Basis);
  EXPECT_EQ(Fnv1a64Words("abcdefghi"), 0xe8f77a2949db571fULL);
  EXPECT_EQ(Fnv1a64Words("i", Fnv1a64Words("abcdefgh")), Fnv1a64Words("abcdefghi"));
  EXPECT_EQ(Fnv1a64Words("abcdefg"), Fnv1a64("abcdefg"));  // under a word: byte-wise
}

TEST(Statistics, Fnv1a64IsThePublishedFunction) {
  // FNV-1a 64 test vectors: the hash is the published function, not std::hash.
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(Statistics, MedianCountsUnreachedAsInfinite) {
  EXPECT_EQ(Median({3, 1, 2}), 2);
  EXPECT_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(Median({1, kInf, 2}), 2);
  EXPECT_EQ(Median({1, kInf, kInf}), kInf);
  EXPECT_EQ(Median({1, 2, kInf, kInf}), kInf);  // half never reached: not reached
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST(Statistics, BootstrapIntervalsByHand) {
  // One value: the interval is that value.
  const Estimate one = BootstrapMedian({7}, 1);
  EXPECT_EQ(one.value, 7);
  EXPECT_EQ(one.low, 7);
  EXPECT_EQ(one.high, 7);
  // Two values a < b: resampled medians are a (p 1/4), (a+b)/2 (1/2), b (1/4); the 2.5% and
  // 97.5% points are a and b.
  const Estimate two = BootstrapMedian({10, 20}, 1);
  EXPECT_EQ(two.value, 15);
  EXPECT_EQ(two.low, 10);
  EXPECT_EQ(two.high, 20);
  // Same seed, same interval; a run that never reached makes the upper bound "not reached".
  const Estimate a = BootstrapMedian({1000, 2000, 3000, 4000, kInf}, 42);
  const Estimate b = BootstrapMedian({1000, 2000, 3000, 4000, kInf}, 42);
  EXPECT_EQ(a.value, 3000);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, kInf);
  EXPECT_EQ(a.low, 1000);
  // Ratio: both groups constant -> exact ratio and a degenerate interval.
  const Estimate r = BootstrapRatio({500, 500, 500}, {1000, 1000}, 3);
  EXPECT_EQ(r.value, 0.5);
  EXPECT_EQ(r.low, 0.5);
  EXPECT_EQ(r.high, 0.5);
  EXPECT_EQ(Ratio(kInf, 1000), kInf);
  // A baseline that never reached the threshold gives no ratio, whatever the setting did.
  EXPECT_TRUE(std::isnan(Ratio(1000, kInf)));
  EXPECT_TRUE(std::isnan(Ratio(kInf, kInf)));
  EXPECT_EQ(r.undefined, 0);
  const Estimate none = BootstrapMedian({}, 1);
  EXPECT_TRUE(std::isnan(none.value));
}

EvalRow Eval(std::int64_t step, double mean_return) {
  EvalRow r;
  r.step = step;
  r.mean_return = mean_return;
  return r;
}
EpisodeRow Episode(std::int64_t step, std::int64_t contacts) {
  EpisodeRow r;
  r.step = step;
  r.totals.contacts = contacts;
  return r;
}

TEST(Statistics, RunMetricsByHand) {
  // Eval at 1000, 2000, 3000, 4000 with returns 100, 300, 500, 400; threshold 475.
  const std::vector<EvalRow> eval = {Eval(1000, 100), Eval(2000, 300), Eval(3000, 500),
                                     Eval(4000, 400)};
  // Episodes end at these steps with these contacts; 10% of 4000 steps is 400.
  const std::vector<EpisodeRow> episodes = {Episode(100, 4),  Episode(250, 2),  Episode(400, 6),
                                            Episode(2000, 1), Episode(3700, 0), Episode(3900, 3),
                                            Episode(4000, 1)};
  const RunMetrics m = ComputeRunMetrics(eval, episodes, 4000, 475);
  ASSERT_TRUE(m.steps_to_threshold.has_value());
  EXPECT_EQ(*m.steps_to_threshold, 3000);
  // Trapezoids: (100+300)/2*1000 + (300+500)/2*1000 + (500+400)/2*1000 = 1050000 over 3000.
  EXPECT_DOUBLE_EQ(m.auc, 350);
  EXPECT_EQ(m.final_return, 400);
  EXPECT_DOUBLE_EQ(m.contacts_early, 4);       // (4+2+6)/3
  EXPECT_DOUBLE_EQ(m.contacts_late, 4.0 / 3);  // steps > 3600: (0+3+1)/3
  const RunMetrics never = ComputeRunMetrics(eval, episodes, 4000, 501);
  EXPECT_FALSE(never.steps_to_threshold.has_value());
  // No episode in the first 10%: the first episode's contacts.
  const RunMetrics late_only =
      ComputeRunMetrics(eval, {Episode(2000, 7), Episode(4000, 1)}, 4000, 475);
  EXPECT_EQ(late_only.contacts_early, 7);
  const RunMetrics empty = ComputeRunMetrics({}, {}, 4000, 475);
  EXPECT_TRUE(std::isnan(empty.auc));
  EXPECT_TRUE(std::isnan(empty.contacts_early));
}

EpisodeRow Ended(std::int64_t step, bool terminated, bool truncated) {
  EpisodeRow r;
  r.step = step;
  r.totals.terminated = terminated;
  r.totals.truncated = truncated;
  return r;
}

TEST(Statistics, FallsAreTerminatedEpisodesUpToTheThreshold) {
  // Threshold 475 first reached at 3000. Falls: the terminated episodes (also one terminated at
  // its time limit), not those only truncated.
  const std::vector<EvalRow> eval = {Eval(1000, 100), Eval(3000, 500), Eval(4000, 500)};
  const std::vector<EpisodeRow> episodes = {Ended(500, true, false),  Ended(1200, false, true),
                                            Ended(2000, true, true),  Ended(3000, true, false),
                                            Ended(3500, true, false), Ended(3900, false, true)};
  const RunMetrics m = ComputeRunMetrics(eval, episodes, 4000, 475);
  EXPECT_EQ(m.falls_to_threshold, 3);  // 500, 2000, and 3000 (the step of the evaluation)
  EXPECT_EQ(m.falls, 4);
  // Never reached: the falls to it are as unbounded as the steps; the run's falls are counted.
  const RunMetrics never = ComputeRunMetrics(eval, episodes, 4000, 501);
  EXPECT_EQ(never.falls_to_threshold, kInf);
  EXPECT_EQ(never.falls, 4);
  const RunMetrics none = ComputeRunMetrics(eval, {}, 4000, 475);
  EXPECT_EQ(none.falls_to_threshold, 0);
  EXPECT_EQ(none.falls, 0);
}

TEST(Statistics, ANonFiniteReturnNeverReachesAThreshold) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const RunMetrics m =
      ComputeRunMetrics({Eval(1000, inf), Eval(2000, nan), Eval(3000, 500)}, {}, 4000, 475);
  ASSERT_TRUE(m.steps_to_threshold.has_value());
  EXPECT_EQ(*m.steps_to_threshold, 3000);
  EXPECT_FALSE(ComputeRunMetrics({Eval(1000, inf)}, {}, 4000, 475).steps_to_threshold);
  EXPECT_FALSE(ComputeRunMetrics({Eval(1000, inf)}, {}, 4000, inf).steps_to_threshold);
}

TEST(Statistics, ARatioWhoseBaselineIsNotReachedIsUndefinedNotZero) {
  // Baseline seeds 2000 and never: a resample's median is 2000 only when both draws are the
  // 2000 seed (p 1/4), so about 75% of the resamples have no ratio. They sort below every
  // number: the low bound is undefined, the high bound is 1000/2000.
  const Estimate r = BootstrapRatio({1000, 1000, 1000}, {2000, kInf}, 5);
  EXPECT_TRUE(std::isnan(r.value));  // the baseline's median is not reached
  EXPECT_TRUE(std::isnan(r.low));
  EXPECT_EQ(r.high, 0.5);
  EXPECT_NEAR(r.undefined, 0.75, 0.02);
  // A few undefined resamples (under 2.5%) leave both bounds numbers; their share is kept.
  std::vector<double> base(9, 2000.0);
  base.push_back(kInf);  // the median is not reached only if 5 of 10 draws are this seed
  const Estimate few = BootstrapRatio({1000, 1000, 1000}, base, 6);
  EXPECT_EQ(few.value, 0.5);
  EXPECT_EQ(few.low, 0.5);
  EXPECT_EQ(few.high, 0.5);
  EXPECT_GT(few.undefined, 0);
  EXPECT_LT(few.undefined, 0.025);
}

}  // namespace
