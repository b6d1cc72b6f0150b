// What makes runs one setting, what a setting shares with its baseline, and which keys differ
// (core/include/spotter/experiment.h), without run folders.
#include "spotter/experiment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

using namespace spotter;
using ::testing::ElementsAre;

const SettingMap kBase = {
    {"env", "cartpole"}, {"agent", "random"}, {"boundary", "none"}, {"steps", "2000"}};

SettingMap Ring(const std::string& signal) {
  SettingMap s = kBase;
  s["boundary"] = "ring-angle";
  s["boundary:version"] = "1.0.0";
  s["boundary.limit"] = "10.8";
  s["boundary.signal"] = signal;
  s["interventions"] = "push";
  s["intervention.push.magnitude"] = "1";
  return s;
}

TEST(Experiment, BoundaryKeysAndTheTrainingPart) {
  EXPECT_TRUE(IsBoundaryKey("boundary"));
  EXPECT_TRUE(IsBoundaryKey("boundary:version"));
  EXPECT_TRUE(IsBoundaryKey("boundary.limit"));
  EXPECT_TRUE(IsBoundaryKey("interventions"));
  EXPECT_TRUE(IsBoundaryKey("intervention.push.magnitude"));
  EXPECT_FALSE(IsBoundaryKey("env.gravity"));
  EXPECT_FALSE(IsBoundaryKey("steps"));
  SettingMap training = kBase;
  training.erase("boundary");
  EXPECT_EQ(TrainingPart(Ring("pole_angle")), training);
  EXPECT_EQ(TrainingPart(kBase), training);
}

TEST(Experiment, DifferingKeysIgnoreTheBoundaryKeysOfTheBaseline) {
  // Two rings differing in their signal only: that key, whatever limit and penalty.
  EXPECT_THAT(DifferingKeys({Ring("pole_angle"), Ring("cart_position")}),
              ElementsAre("boundary.signal"));
  // A ring and the baseline: the boundary, not each parameter the baseline has none of.
  EXPECT_THAT(DifferingKeys({Ring("pole_angle"), kBase}), ElementsAre("boundary"));
  SettingMap longer = kBase;
  longer["steps"] = "3000";
  EXPECT_THAT(DifferingKeys({Ring("pole_angle"), kBase, longer}), ElementsAre("boundary", "steps"));
  EXPECT_TRUE(DifferingKeys({kBase, kBase}).empty());
}

}  // namespace
