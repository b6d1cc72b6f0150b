#include <gtest/gtest.h>

#include <cmath>

#include "spotter/registry.h"

namespace spotter {
namespace {

class PushTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.AddDefaultLocations();  // cartpole and ring-angle
    registry_.AddFile(SPOTTER_PLUGIN_FILE);
    env_ = registry_.Create<PluginKind::kEnv>("cartpole");
    Eigen::VectorXd obs;
    env_->Reset(1, obs);
    ring_ = registry_.Create<PluginKind::kBoundary>("ring-angle", {{"limit", "6"}});
    ring_->Bind(*env_, "env 'cartpole'");
    push_ = registry_.Create<PluginKind::kIntervention>("push");
    push_->Bind({*env_, "env 'cartpole'", "boundary 'ring-angle'", ring_->signal()});
  }
  Registry registry_;
  PluginPtr<Env> env_;
  PluginPtr<Boundary> ring_;
  PluginPtr<Intervention> push_;
};

TEST_F(PushTest, PushesTowardTheSideThePoleLeans) {
  auto* gs = env_->generalized_state();
  for (double theta : {0.12, -0.12}) {
    gs->SetState(Eigen::Vector2d(0, theta), Eigen::Vector2d(0, 0));
    const auto contact = ring_->Check(*env_);
    ASSERT_TRUE(contact);
    Eigen::VectorXd action = Eigen::VectorXd::Constant(1, theta > 0 ? 0 : 1);  // the wrong push
    push_->Apply(*contact, *env_, action);
    EXPECT_EQ(action[0], theta > 0 ? 1 : 0) << theta;
    // And the push does turn the pole back.
    StepResult r;
    env_->Step(action, r);
    EXPECT_LT(std::abs(env_->ReadSignal(0)), std::abs(theta) + 1e-9);
    Eigen::VectorXd obs;
    env_->Reset(2, obs);
  }
  EXPECT_EQ(push_->effects(), kSetsAction);
}

}  // namespace
}  // namespace spotter
