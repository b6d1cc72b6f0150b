// Schedules of boundary and intervention parameters and the boundary's off condition
// (core/include/spotter/schedule.h): parsing, interpolation, the text a run records, and the
// one-line messages for bad input; without plugins.
#include "spotter/schedule.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spotter/error.h"
#include "spotter/run_config.h"

namespace {

using namespace spotter;
using ::testing::HasSubstr;

std::string ErrorOf(const std::string& key, const std::string& text) {
  try {
    ParseSchedule(key, text, "--schedule");
  } catch (const ParamError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Schedule, LinearBetweenThePointsConstantOutside) {
  const Schedule s = ParseSchedule("boundary.limit", "6@0,12@50000", "--schedule");
  EXPECT_EQ(s.key, "boundary.limit");
  EXPECT_FALSE(s.step_form);
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.ValueAt(0), 6);
  EXPECT_EQ(s.ValueAt(25000), 9);
  EXPECT_EQ(s.ValueAt(12500), 7.5);
  EXPECT_EQ(s.ValueAt(50000), 12);
  EXPECT_EQ(s.ValueAt(1000000), 12);  // constant after the last point
  // Before the first point: its value.
  const Schedule late = ParseSchedule("boundary.limit", "6@1000,12@2000", "--schedule");
  EXPECT_EQ(late.ValueAt(0), 6);
  EXPECT_EQ(late.ValueAt(1500), 9);
  // Three points: two segments.
  const Schedule three = ParseSchedule("boundary.penalty", "-10@0,-5@100,-5@200", "--schedule");
  EXPECT_EQ(three.ValueAt(50), -7.5);
  EXPECT_EQ(three.ValueAt(150), -5);
}

TEST(Schedule, TheStepFormHoldsEachValueUntilTheNextPoint) {
  const Schedule s = ParseSchedule("boundary.penalty", "step:-10@0,-5@20000", "--schedule");
  EXPECT_TRUE(s.step_form);
  EXPECT_EQ(s.ValueAt(0), -10);
  EXPECT_EQ(s.ValueAt(19999), -10);
  EXPECT_EQ(s.ValueAt(20000), -5);
  EXPECT_EQ(s.ValueAt(90000), -5);
}

TEST(Schedule, TheRecordedTextIsNormalized) {
  EXPECT_EQ(ParseSchedule("boundary.limit", " 6.0@0, 12.50@50000 ", "x").Text(), "6@0,12.5@50000");
  // Whole numbers as digits, as an int parameter reads them; not "1e+05".
  EXPECT_EQ(ParseSchedule("boundary.limit", "1e5@0,2.5e-4@10", "x").Text(), "100000@0,0.00025@10");
  EXPECT_EQ(ParseOffCondition("eval>=1e5", "x").Text(), "eval>=100000");
  EXPECT_EQ(ScheduleValueText(-3), "-3");
}

TEST(Schedule, NormalizedTextReadsBackToTheSameSchedule) {
  const Schedule s = ParseSchedule("intervention.push.magnitude", "step:+0.5@0,1@3000", "x");
  EXPECT_EQ(s.Text(), "step:0.5@0,1@3000");
  const Schedule t = ParseSchedule(s.key, s.Text(), "x");
  EXPECT_EQ(t.points, s.points);
  EXPECT_EQ(t.step_form, s.step_form);
}

TEST(Schedule, BadInputNamesTheFlagTheKeyAndWhatIsAllowed) {
  // Unsorted (or repeated) steps.
  EXPECT_THAT(ErrorOf("boundary.limit", "6@100,12@50"),
              HasSubstr("--schedule boundary.limit: the steps must increase, but 50 comes after "
                        "100; allowed: [step:]VALUE@STEP"));
  EXPECT_THAT(ErrorOf("boundary.limit", "6@100,12@100"), HasSubstr("must increase"));
  // Not numbers, no '@', a negative or fractional step, nothing at all.
  for (const char* bad : {"six@0", "6", "6@-5", "6@1.5", "6@x", "nan@0"}) {
    EXPECT_THAT(ErrorOf("boundary.limit", bad), HasSubstr("--schedule boundary.limit: '" +
                                                          std::string(bad) + "' is not VALUE@STEP"))
        << bad;
  }
  EXPECT_THAT(ErrorOf("boundary.limit", ""), HasSubstr("no points; allowed:"));
  EXPECT_THAT(ErrorOf("boundary.limit", "step:"), HasSubstr("no points; allowed:"));
  // Keys that are not the host's to schedule.
  EXPECT_THAT(ErrorOf("agent.learning_rate", "1@0"),
              HasSubstr("(an agent keeps its own schedules)"));
  EXPECT_THAT(ErrorOf("limit", "6@0"),
              HasSubstr("'limit' cannot be scheduled; allowed: boundary.KEY, intervention.KEY, "
                        "intervention.NAME.KEY, env.KEY"));
  EXPECT_THAT(ErrorOf("env.", "6@0"), HasSubstr("no parameter named"));
  EXPECT_EQ(ErrorOf("env.force_mag", "10@0,1@100"), "(no error)");
  EXPECT_THAT(ErrorOf("boundary.", "6@0"), HasSubstr("no parameter named"));
}

TEST(Schedule, ValuesMoveEveryScheduleEverySteps) {
  RunConfig c;
  c.schedules.push_back(ParseSchedule("boundary.limit", "6@0,12@10000", "x"));
  c.schedules.push_back(ParseSchedule("boundary.penalty", "step:-10@0,-5@2500", "x"));
  using Values = std::vector<std::pair<std::string, double>>;
  EXPECT_EQ(ScheduledValues(c, 0), (Values{{"boundary.limit", 6}, {"boundary.penalty", -10}}));
  // Step 1999 is read at 1000 (kScheduleEvery), 2999 at 2000: the step change at 2500 waits
  // for 3000.
  EXPECT_EQ(kScheduleEvery, 1000);
  EXPECT_DOUBLE_EQ(ScheduledValues(c, 1999)[0].second, 6.6);
  EXPECT_EQ(ScheduledValues(c, 2999)[1].second, -10);
  EXPECT_EQ(ScheduledValues(c, 3000)[1].second, -5);
  EXPECT_EQ(ScheduledValues(c, 99999)[0].second, 12);
}

TEST(Schedule, ValuesGoToTheBoundaryAndInterventionSettingsAndOffTakesTheBoundaryAway) {
  RunConfig c;
  c.boundary = PluginChoice{"ring-angle", {{"limit", "10.8"}}};
  c.interventions = {"push"};
  c.intervention_settings = {{"magnitude", "1"}};
  const RunConfig on =
      WithSchedule(c, {{"boundary.limit", 7.5}, {"intervention.push.magnitude", 0.5}}, false);
  // Later settings win: the scheduled value comes after the --set.
  EXPECT_EQ(on.boundary->settings.back(), (std::pair<std::string, std::string>{"limit", "7.5"}));
  EXPECT_EQ(on.intervention_settings.back(),
            (std::pair<std::string, std::string>{"push.magnitude", "0.5"}));
  // An env value goes to the env's settings, with or without the boundary.
  const RunConfig off = WithSchedule(c, {{"boundary.limit", 7.5}, {"env.force_mag", 2}}, true);
  EXPECT_EQ(off.env.settings.back(), (std::pair<std::string, std::string>{"force_mag", "2"}));
  EXPECT_FALSE(off.boundary.has_value());
  EXPECT_TRUE(off.interventions.empty());
  EXPECT_TRUE(off.intervention_settings.empty());
}

TEST(Schedule, TheOffCondition) {
  const OffCondition at_least = ParseOffCondition("eval>=400", "--boundary-off-when");
  EXPECT_TRUE(at_least.Met(400));
  EXPECT_FALSE(at_least.Met(399.9));
  EXPECT_EQ(at_least.Text(), "eval>=400");
  const OffCondition above = ParseOffCondition(" eval>4.5e2 ", "--boundary-off-when");
  EXPECT_FALSE(above.Met(450));
  EXPECT_TRUE(above.Met(450.5));
  EXPECT_EQ(above.Text(), "eval>450");
  for (const char* bad :
       {"eval>=", "eval=400", "return>=400", "eval>=four", "eval<400", "400", "eval>=inf"}) {
    try {
      ParseOffCondition(bad, "--boundary-off-when");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ParamError& e) {
      EXPECT_THAT(e.what(), HasSubstr("--boundary-off-when '" + std::string(bad) +
                                      "' is not a condition; allowed: eval>=VALUE or "
                                      "eval>VALUE"));
    }
  }
}

TEST(Schedule, ATrainFileHoldsSchedulesAndTheOffCondition) {
  const TrainSpec spec = ParseTrainSpec(R"(
env: cartpole
agent: random
steps: 1000
boundary: ring-angle
schedule:
  boundary.limit: 6@0, 12.0@500
  boundary.penalty: step:-10@0,-5@600
boundary_off_when: eval >= 400
)",
                                        "config 'x.yaml'");
  EXPECT_EQ(spec.schedules.at("boundary.limit"), "6@0,12@500");
  EXPECT_EQ(spec.schedules.at("boundary.penalty"), "step:-10@0,-5@600");
  const RunConfig c = ToRunConfig(spec, "config 'x.yaml'");
  ASSERT_EQ(c.schedules.size(), 2u);
  ASSERT_TRUE(c.boundary_off_when.has_value());
  EXPECT_EQ(c.boundary_off_when->value, 400);
  // The text a run folder's run.yaml holds reads back to the same spec.
  const TrainSpec again = ParseTrainSpec(TrainSpecYaml(spec), "again");
  EXPECT_EQ(again.schedules, spec.schedules);
  EXPECT_EQ(again.scalars, spec.scalars);
  // `boundary: none` takes the boundary's schedules and the condition with it; an env's stay.
  TrainSpec none = spec;
  none.schedules["env.force_mag"] = "10@0,5@500";
  ApplyToSpec(none, "boundary", "none");
  EXPECT_EQ(none.schedules, (std::map<std::string, std::string>{{"env.force_mag", "10@0,5@500"}}));
  EXPECT_EQ(none.scalars.count("boundary-off-when"), 0u);
}

TEST(Schedule, BadScheduleInATrainFileNamesTheFileAndKey) {
  try {
    ParseTrainSpec("env: cartpole\nschedule:\n  boundary.limit: 6@10,7@5\n", "config 'x.yaml'");
    ADD_FAILURE() << "accepted";
  } catch (const ParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("config 'x.yaml': 'schedule' boundary.limit: the steps must "
                                    "increase"));
  }
  try {
    ParseTrainSpec("env: cartpole\nboundary-off-when: eval<3\n", "config 'x.yaml'");
    ADD_FAILURE() << "accepted";
  } catch (const ParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("config 'x.yaml': 'boundary-off-when' 'eval<3' is not a "
                                    "condition"));
  }
}

}  // namespace
