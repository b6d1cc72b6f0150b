#include <gtest/gtest.h>

#include <filesystem>

#include "spotter/registry.h"

namespace spotter {
namespace {

class RandomAgentTest : public ::testing::Test {
 protected:
  void SetUp() override { registry_.AddFile(SPOTTER_PLUGIN_FILE); }
  PluginPtr<Agent> Make(const Space& action_space, std::uint64_t seed, Settings settings = {}) {
    auto agent = registry_.Create<PluginKind::kAgent>("random", settings);
    agent->Initialize(
        {Box(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)), action_space, seed});
    return agent;
  }
  Registry registry_;
};

/// Every action of `steps` calls of Act(), flattened into one row.
Eigen::MatrixXd Actions(Agent& agent, int steps, int envs) {
  Eigen::MatrixXd obs = Eigen::MatrixXd::Zero(2, envs), actions;
  std::vector<double> flat;
  for (int t = 0; t < steps; ++t) {
    agent.Act(obs, false, actions);
    for (Eigen::Index i = 0; i < actions.size(); ++i) flat.push_back(actions.data()[i]);
  }
  return Eigen::Map<Eigen::MatrixXd>(flat.data(), 1, static_cast<Eigen::Index>(flat.size()));
}

TEST_F(RandomAgentTest, ActionsStayInsideDiscreteAndBoxSpaces) {
  const Space discrete = Discrete(3, -1);
  const Space box = Box(Eigen::Vector2d(-2, 0), Eigen::Vector2d(2, 0.5), Dtype::kFloat32);
  for (const Space& space : {discrete, box}) {
    auto agent = Make(space, 1, {{"num_envs", "4"}});
    EXPECT_EQ(agent->num_envs(), 4);
    Eigen::MatrixXd obs = Eigen::MatrixXd::Zero(2, 4), actions;
    for (int t = 0; t < 200; ++t) {
      agent->Act(obs, false, actions);
      ASSERT_EQ(actions.cols(), 4);
      for (Eigen::Index i = 0; i < 4; ++i) {
        ASSERT_TRUE(Contains(space, actions.col(i))) << Describe(space);
      }
    }
  }
}

TEST_F(RandomAgentTest, SameSeedSameActionsOtherSeedOtherActions) {
  auto a = Make(Discrete(2), 7), b = Make(Discrete(2), 7), c = Make(Discrete(2), 8);
  const auto xa = Actions(*a, 64, 1), xb = Actions(*b, 64, 1), xc = Actions(*c, 64, 1);
  EXPECT_EQ(xa, xb);
  EXPECT_NE(xa, xc);
}

TEST_F(RandomAgentTest, SaveThenLoadContinuesTheSameStream) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "random_agent_ckpt";
  std::filesystem::create_directories(dir);
  auto a = Make(Discrete(5), 3);
  Actions(*a, 10, 1);
  a->Save(dir);
  const auto expected = Actions(*a, 20, 1);
  auto b = Make(Discrete(5), 99);
  b->Load(dir);
  EXPECT_EQ(Actions(*b, 20, 1), expected);
}

TEST_F(RandomAgentTest, LoadFromEmptyFolderNamesTheFile) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "random_agent_empty";
  std::filesystem::create_directories(dir);
  auto a = Make(Discrete(2), 1);
  try {
    a->Load(dir);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("random_agent.txt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spotter
