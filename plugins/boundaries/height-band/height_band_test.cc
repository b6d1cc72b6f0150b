#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spotter/registry.h"

namespace spotter {
namespace {

using ::testing::HasSubstr;

class HeightBandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.AddDefaultLocations();
    registry_.AddFile(SPOTTER_PLUGIN_FILE);
    env_ = registry_.Create<PluginKind::kEnv>("cartpole");
    Eigen::VectorXd obs;
    env_->Reset(1, obs);
  }
  void SetX(double x) {
    env_->generalized_state()->SetState(Eigen::Vector2d(x, 0), Eigen::Vector2d(0, 0));
  }
  PluginPtr<Boundary> Make(const Settings& settings) {
    Settings all = {{"signal", "cart_position"}};
    all.insert(all.end(), settings.begin(), settings.end());
    auto b = registry_.Create<PluginKind::kBoundary>("height-band", all);
    b->Bind(*env_, "env 'cartpole'");
    return b;
  }
  Registry registry_;
  PluginPtr<Env> env_;
};

TEST_F(HeightBandTest, BothSidesPointBackInside) {
  auto band = Make({{"low", "-1"}, {"high", "0.5"}});
  SetX(0);
  EXPECT_FALSE(band->Check(*env_));
  SetX(0.6);
  auto c = band->Check(*env_);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->direction, -1);
  EXPECT_DOUBLE_EQ(c->limit, 0.5);
  SetX(-1.2);
  c = band->Check(*env_);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->direction, +1);
  EXPECT_DOUBLE_EQ(c->limit, -1);
}

TEST_F(HeightBandTest, EitherSideMayBeOpen) {
  auto band = Make({{"low", "-inf"}, {"high", "1"}});
  SetX(-2.3);
  EXPECT_FALSE(band->Check(*env_));
  SetX(1.5);
  EXPECT_TRUE(band->Check(*env_));
  EXPECT_TRUE(band->ReachableOn(*env_));
  EXPECT_FALSE(Make({{"low", "-3"}, {"high", "inf"}})->ReachableOn(*env_));
}

TEST_F(HeightBandTest, DefaultInterventionsAreThePapersHopperOnes) {
  EXPECT_EQ(Make({{"low", "-1"}})->default_interventions(),
            (std::vector<std::string>{"nudge", "zero-velocity"}));
}

TEST_F(HeightBandTest, AnInvertedBandIsAnError) {
  try {
    registry_.Create<PluginKind::kBoundary>("height-band", {{"low", "2"}, {"high", "1"}});
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("boundary 'height-band': 'low' must not be above 'high' "
                                    "(got 2 and 1)"));
  }
}

}  // namespace
}  // namespace spotter
