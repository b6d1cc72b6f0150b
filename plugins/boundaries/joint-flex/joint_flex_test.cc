#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spotter/registry.h"

namespace spotter {
namespace {

using ::testing::HasSubstr;

class JointFlexTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.AddDefaultLocations();
    registry_.AddFile(SPOTTER_PLUGIN_FILE);
    env_ = registry_.Create<PluginKind::kEnv>("cartpole");
    Eigen::VectorXd obs;
    env_->Reset(1, obs);
  }
  Registry registry_;
  PluginPtr<Env> env_;
};

TEST_F(JointFlexTest, WatchesTheDoublePendulumsJointByDefault) {
  // cartpole has no second joint: the message says what it has.
  auto flex = registry_.Create<PluginKind::kBoundary>("joint-flex");
  try {
    flex->Bind(*env_, "env 'cartpole'");
    FAIL();
  } catch (const CompatibilityError& e) {
    EXPECT_THAT(e.what(), HasSubstr("signal 'hinge2_angle' not provided by env 'cartpole'; it "
                                    "provides: pole_angle, cart_position"));
  }
  EXPECT_EQ(flex->default_interventions(), std::vector<std::string>{"push"});
}

TEST_F(JointFlexTest, LimitIsInRadians) {
  auto flex = registry_.Create<PluginKind::kBoundary>(
      "joint-flex", {{"signal", "pole_angle"}, {"limit", "0.1"}, {"penalty", "-3"}});
  flex->Bind(*env_, "env 'cartpole'");
  auto* gs = env_->generalized_state();
  gs->SetState(Eigen::Vector2d(0, 0.099), Eigen::Vector2d(0, 0));
  EXPECT_FALSE(flex->Check(*env_));
  gs->SetState(Eigen::Vector2d(0, -0.101), Eigen::Vector2d(0, 0));
  const auto c = flex->Check(*env_);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->direction, +1);
  EXPECT_DOUBLE_EQ(c->limit, -0.1);
  EXPECT_EQ(c->penalty, -3);
  EXPECT_TRUE(flex->ReachableOn(*env_));
}

}  // namespace
}  // namespace spotter
