#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "spotter/registry.h"

namespace spotter {
namespace {

using ::testing::HasSubstr;

class NudgeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.AddDefaultLocations();
    registry_.AddFile(SPOTTER_PLUGIN_FILE);
    env_ = registry_.Create<PluginKind::kEnv>("cartpole");
    Eigen::VectorXd obs;
    env_->Reset(1, obs);
    ring_ = registry_.Create<PluginKind::kBoundary>("ring-angle", {{"limit", "6"}});
    ring_->Bind(*env_, "env 'cartpole'");
  }
  Registry registry_;
  PluginPtr<Env> env_;
  PluginPtr<Boundary> ring_;
};

TEST_F(NudgeTest, PutsTheSignalStepInsideTheTouchedSide) {
  auto nudge = registry_.Create<PluginKind::kIntervention>("nudge", {{"step", "0.02"}});
  nudge->Bind({*env_, "env 'cartpole'", "boundary 'ring-angle'", ring_->signal()});
  const double limit = 6 * M_PI / 180;
  env_->generalized_state()->SetState(Eigen::Vector2d(0.3, -0.15), Eigen::Vector2d(0.5, -1.0));
  const auto contact = ring_->Check(*env_);
  ASSERT_TRUE(contact);
  Eigen::VectorXd action = Eigen::VectorXd::Zero(1);
  nudge->Apply(*contact, *env_, action);
  EXPECT_NEAR(env_->ReadSignal(0), -limit + 0.02, 1e-9);
  EXPECT_FALSE(ring_->Check(*env_));
  // Only the signal's coordinate moved; velocities and the action are untouched.
  Eigen::VectorXd qpos, qvel;
  env_->generalized_state()->GetState(qpos, qvel);
  EXPECT_NEAR(qpos[0], 0.3, 1e-12);
  EXPECT_NEAR(qvel[0], 0.5, 1e-12);
  EXPECT_NEAR(qvel[1], -1.0, 1e-12);
  EXPECT_EQ(action[0], 0);
}

TEST_F(NudgeTest, NeedsAGeneralizedCoordinateForTheSignal) {
  auto nudge = registry_.Create<PluginKind::kIntervention>("nudge");
  EXPECT_NO_THROW(nudge->Bind({*env_, "env 'cartpole'", "boundary 'ring-angle'", 0}));
  EXPECT_EQ(nudge->effects(), kMovesInside);
}

}  // namespace
}  // namespace spotter
