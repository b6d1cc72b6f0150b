#include <gtest/gtest.h>

#include "spotter/registry.h"

namespace spotter {
namespace {

TEST(ObserveOnly, ChangesNeitherTheActionNorTheState) {
  Registry registry;
  registry.AddDefaultLocations();
  registry.AddFile(SPOTTER_PLUGIN_FILE);
  auto env = registry.Create<PluginKind::kEnv>("cartpole");
  Eigen::VectorXd obs, before, after;
  env->Reset(1, obs);
  auto watch = registry.Create<PluginKind::kIntervention>("observe-only");
  watch->Bind({*env, "env 'cartpole'", "boundary 'ring-angle'", 0});
  env->Observe(before);
  Eigen::VectorXd action = Eigen::VectorXd::Constant(1, 0);
  watch->Apply(Contact{0, 0.2, 0.1, -1, -5}, *env, action);
  env->Observe(after);
  EXPECT_EQ(before, after);
  EXPECT_EQ(action[0], 0);
  EXPECT_EQ(watch->effects(), kNoEffect);
}

}  // namespace
}  // namespace spotter
