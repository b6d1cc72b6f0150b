#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "spotter/registry.h"

namespace spotter {
namespace {

using ::testing::HasSubstr;

class RingAngleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.AddDefaultLocations();  // for the cartpole env
    registry_.AddFile(SPOTTER_PLUGIN_FILE);
    env_ = registry_.Create<PluginKind::kEnv>("cartpole");
    Eigen::VectorXd obs;
    env_->Reset(1, obs);
  }
  void SetAngle(double theta) {
    env_->generalized_state()->SetState(Eigen::Vector2d(0, theta), Eigen::Vector2d(0, 0));
  }
  PluginPtr<Boundary> Make(const Settings& settings = {}) {
    auto b = registry_.Create<PluginKind::kBoundary>("ring-angle", settings);
    b->Bind(*env_, "env 'cartpole'");
    return b;
  }
  Registry registry_;
  PluginPtr<Env> env_;
};

TEST_F(RingAngleTest, TouchingTheRingIsAContactPointingBackToUpright) {
  auto ring = Make({{"limit", "6"}, {"penalty", "-7"}});
  const double limit = 6 * M_PI / 180;
  SetAngle(limit * 0.99);
  EXPECT_FALSE(ring->Check(*env_));
  SetAngle(-limit * 0.99);
  EXPECT_FALSE(ring->Check(*env_));
  SetAngle(limit * 1.01);
  auto c = ring->Check(*env_);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->direction, -1);
  EXPECT_NEAR(c->limit, limit, 1e-12);
  EXPECT_NEAR(c->value, limit * 1.01, 1e-9);
  EXPECT_EQ(c->penalty, -7);
  EXPECT_EQ(c->signal, 0u);
  SetAngle(-limit * 1.01);
  c = ring->Check(*env_);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->direction, +1);
  EXPECT_NEAR(c->limit, -limit, 1e-12);
}

TEST_F(RingAngleTest, DefaultsArePaperLikeAndThePushIsTheDefaultIntervention) {
  auto ring = Make();
  EXPECT_EQ(ring->default_interventions(), std::vector<std::string>{"push"});
  SetAngle(10.7 * M_PI / 180);
  EXPECT_FALSE(ring->Check(*env_));
  SetAngle(10.9 * M_PI / 180);
  EXPECT_TRUE(ring->Check(*env_));
  EXPECT_TRUE(ring->ReachableOn(*env_));
}

TEST_F(RingAngleTest, ARingOutsideTheFailureRegionIsUnreachable) {
  EXPECT_FALSE(Make({{"limit", "13"}})->ReachableOn(*env_));
}

TEST_F(RingAngleTest, AnotherSignalCanBeWatched) {
  auto ring = Make({{"signal", "cart_position"}});
  EXPECT_EQ(ring->signal(), 1u);
}

TEST_F(RingAngleTest, AMissingSignalListsTheEnvsSignals) {
  auto ring = registry_.Create<PluginKind::kBoundary>("ring-angle", {{"signal", "nope"}});
  try {
    ring->Bind(*env_, "env 'cartpole'");
    FAIL();
  } catch (const CompatibilityError& e) {
    EXPECT_THAT(e.what(), HasSubstr("boundary 'ring-angle': signal 'nope' not provided by env "
                                    "'cartpole'; it provides: pole_angle, cart_position"));
  }
}

TEST_F(RingAngleTest, PenaltyMustNotBePositive) {
  EXPECT_THROW(Make({{"penalty", "1"}}), ParamError);
  EXPECT_THROW(Make({{"limit", "-1"}}), ParamError);
}

}  // namespace
}  // namespace spotter
