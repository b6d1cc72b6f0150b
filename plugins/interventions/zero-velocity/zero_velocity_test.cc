#include <gtest/gtest.h>

#include "spotter/registry.h"

namespace spotter {
namespace {

TEST(ZeroVelocity, StopsEveryGeneralizedVelocityAndKeepsPositions) {
  Registry registry;
  registry.AddDefaultLocations();
  registry.AddFile(SPOTTER_PLUGIN_FILE);
  auto env = registry.Create<PluginKind::kEnv>("cartpole");
  Eigen::VectorXd obs, qpos, qvel;
  env->Reset(1, obs);
  auto stop = registry.Create<PluginKind::kIntervention>("zero-velocity");
  stop->Bind({*env, "env 'cartpole'", "boundary 'ring-angle'", 0});
  env->generalized_state()->SetState(Eigen::Vector2d(0.4, 0.1), Eigen::Vector2d(1.5, -2.0));
  Eigen::VectorXd action = Eigen::VectorXd::Constant(1, 1);
  stop->Apply(Contact{0, 0.1, 0.1, -1, -1}, *env, action);
  env->generalized_state()->GetState(qpos, qvel);
  EXPECT_EQ(qvel, Eigen::Vector2d(0, 0));
  EXPECT_NEAR(qpos[0], 0.4, 1e-12);
  EXPECT_NEAR(qpos[1], 0.1, 1e-12);
  EXPECT_EQ(action[0], 1);
  env->Observe(obs);
  EXPECT_EQ(obs[1], 0.0);
  EXPECT_EQ(obs[3], 0.0);
  EXPECT_EQ(stop->effects(), kStopsMotion);
}

}  // namespace
}  // namespace spotter
