#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spotter/error.h"
#include "spotter/params.h"

namespace spotter {
namespace {

using ::testing::HasSubstr;

ParamSchema RingLike() {
  return ParamSchema()
      .String("signal", "pole_angle", "env signal to watch")
      .Double("limit", 8.4, "deg", "half-width of the ring")
      .Range(0, 90)
      .Double("penalty", -5, "", "reward added at each contact")
      .Max(0)
      .Int("steps", 10, "", "an integer")
      .Min(1)
      .Bool("verbose", false, "a flag")
      .Choice("activation", "tanh", {"tanh", "relu"}, "a choice");
}

std::string ErrorOf(const ParamSchema& schema, const Settings& settings) {
  try {
    schema.Resolve("boundary 'ring-angle'", settings);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Params, DefaultsComeInDeclarationOrder) {
  const auto values = RingLike().Defaults();
  ASSERT_EQ(values.items().size(), 6u);
  EXPECT_EQ(values.items()[0].first, "signal");
  EXPECT_EQ(values.GetString("signal"), "pole_angle");
  EXPECT_DOUBLE_EQ(values.GetDouble("limit"), 8.4);
  EXPECT_EQ(values.GetInt("steps"), 10);
  EXPECT_FALSE(values.GetBool("verbose"));
  EXPECT_EQ(values.GetString("activation"), "tanh");
}

TEST(Params, SettingsOverrideDefaultsAndLaterOnesWin) {
  const auto values = RingLike().Resolve("x", {{"limit", "10.8"},
                                               {"steps", "3"},
                                               {"verbose", "true"},
                                               {"limit", "6"},
                                               {"activation", "relu"},
                                               {"penalty", "-1e1"}});
  EXPECT_DOUBLE_EQ(values.GetDouble("limit"), 6.0);
  EXPECT_EQ(values.GetInt("steps"), 3);
  EXPECT_TRUE(values.GetBool("verbose"));
  EXPECT_EQ(values.GetString("activation"), "relu");
  EXPECT_DOUBLE_EQ(values.GetDouble("penalty"), -10.0);
}

TEST(Params, UnknownKeyListsKnownKeysAndSuggestsTheNearest) {
  const auto msg = ErrorOf(RingLike(), {{"limt", "3"}});
  EXPECT_THAT(msg, HasSubstr("boundary 'ring-angle': unknown parameter 'limt'"));
  EXPECT_THAT(msg, HasSubstr("known: signal, limit, penalty, steps, verbose, activation"));
  EXPECT_THAT(msg, HasSubstr("(did you mean 'limit'?)"));
  EXPECT_THAT(ErrorOf(RingLike(), {{"zzzzzzzz", "3"}}), ::testing::Not(HasSubstr("did you mean")));
}

TEST(Params, OutOfRangeNamesValueRangeAndUnit) {
  EXPECT_THAT(
      ErrorOf(RingLike(), {{"limit", "120"}}),
      HasSubstr("boundary 'ring-angle': parameter 'limit' = '120' is out of range [0, 90] deg"));
  EXPECT_THAT(ErrorOf(RingLike(), {{"penalty", "3"}}),
              HasSubstr("parameter 'penalty' = '3' is out of range <= 0"));
  EXPECT_THAT(ErrorOf(RingLike(), {{"steps", "0"}}),
              HasSubstr("parameter 'steps' = '0' is out of range >= 1"));
}

TEST(Params, WrongTypesAreRejected) {
  EXPECT_THAT(ErrorOf(RingLike(), {{"limit", "abc"}}),
              HasSubstr("parameter 'limit' = 'abc' is not a number"));
  EXPECT_THAT(ErrorOf(RingLike(), {{"limit", "nan"}}), HasSubstr("is not a number"));
  EXPECT_THAT(ErrorOf(RingLike(), {{"limit", "1.5x"}}), HasSubstr("is not a number"));
  EXPECT_THAT(ErrorOf(RingLike(), {{"steps", "2.5"}}),
              HasSubstr("parameter 'steps' = '2.5' is not an integer"));
  EXPECT_THAT(ErrorOf(RingLike(), {{"steps", ""}}), HasSubstr("is not an integer"));
  EXPECT_THAT(ErrorOf(RingLike(), {{"verbose", "maybe"}}),
              HasSubstr("parameter 'verbose' = 'maybe' is not a bool; allowed: true, false"));
  EXPECT_THAT(ErrorOf(RingLike(), {{"activation", "relux"}}),
              HasSubstr("parameter 'activation' = 'relux' is not allowed; choices: tanh, relu"));
}

TEST(Params, SplitSettingNeedsKeyEqualsValue) {
  EXPECT_EQ(SplitSetting("x", "a=b=c"), (std::pair<std::string, std::string>{"a", "b=c"}));
  EXPECT_EQ(SplitSetting("x", "a="), (std::pair<std::string, std::string>{"a", ""}));
  try {
    SplitSetting("env 'cartpole'", "limit");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("env 'cartpole': setting 'limit' is not KEY=VALUE"));
  }
  EXPECT_THROW(SplitSetting("x", "=3"), ParamError);
}

TEST(Params, AllowedTextAndFormatting) {
  const auto schema = RingLike();
  EXPECT_EQ(schema.Find("limit")->AllowedText(), "[0, 90]");
  EXPECT_EQ(schema.Find("penalty")->AllowedText(), "<= 0");
  EXPECT_EQ(schema.Find("steps")->AllowedText(), ">= 1");
  EXPECT_EQ(schema.Find("signal")->AllowedText(), "any");
  EXPECT_EQ(schema.Find("verbose")->AllowedText(), "true|false");
  EXPECT_EQ(schema.Find("activation")->AllowedText(), "tanh|relu");
  EXPECT_EQ(FormatParamValue(0.1), "0.1");
  EXPECT_EQ(FormatParamValue(std::int64_t{-3}), "-3");
  EXPECT_EQ(FormatParamValue(true), "true");
}

TEST(Params, PluginBugsAreContractErrors) {
  EXPECT_THROW(ParamSchema().Double("a", 1, "", "").Double("a", 2, "", ""), ContractError);
  EXPECT_THROW(ParamSchema().Double("a", 5, "", "").Range(0, 1).Defaults(), ContractError);
  const auto values = RingLike().Defaults();
  EXPECT_THROW(values.GetInt("limit"), ContractError);
  EXPECT_THROW(values.GetDouble("missing"), ContractError);
}

}  // namespace
}  // namespace spotter
