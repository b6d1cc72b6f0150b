#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "spotter/registry.h"

namespace spotter {
namespace {

using ::testing::HasSubstr;

const double kInf = std::numeric_limits<double>::infinity();

class ConstantAgentTest : public ::testing::Test {
 protected:
  void SetUp() override { registry_.AddFile(SPOTTER_PLUGIN_FILE); }
  PluginPtr<Agent> Make(const Space& action_space, Settings settings = {}, std::uint64_t seed = 1) {
    auto agent = registry_.Create<PluginKind::kAgent>("constant", settings);
    agent->Initialize(
        {Box(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)), action_space, seed});
    return agent;
  }
  /// The first column of one Act() with `envs` columns, after checking all columns agree.
  static Eigen::VectorXd ActOnce(Agent& agent, int envs = 3) {
    const Eigen::MatrixXd obs = Eigen::MatrixXd::Constant(2, envs, 0.5);
    Eigen::MatrixXd actions;
    agent.Act(obs, false, actions);
    EXPECT_EQ(actions.cols(), envs);
    for (Eigen::Index i = 1; i < actions.cols(); ++i) EXPECT_EQ(actions.col(i), actions.col(0));
    Eigen::MatrixXd deterministic;
    agent.Act(obs, true, deterministic);
    EXPECT_EQ(deterministic, actions);
    return actions.col(0);
  }
  /// The message of the ParamError that creating and initializing with `action` throws.
  std::string ErrorOf(const Space& space, const std::string& action) {
    try {
      Make(space, {{"action", action}});
    } catch (const ParamError& e) {
      return e.what();
    }
    ADD_FAILURE() << "action '" << action << "' was accepted for " << Describe(space);
    return "";
  }
  Registry registry_;
};

TEST_F(ConstantAgentTest, DefaultIsTheMiddleOfEachBoxBound) {
  const Box symmetric(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1), Dtype::kFloat32);
  EXPECT_EQ(ActOnce(*Make(symmetric)), Eigen::Vector3d::Zero());
  const Box shifted(Eigen::Vector2d(0, -3), Eigen::Vector2d(1, 1));
  EXPECT_EQ(ActOnce(*Make(shifted)), Eigen::Vector2d(0.5, -1));
  // Open sides: zero, moved into the bounds.
  const Box open(Eigen::Vector3d(-kInf, 2, -kInf), Eigen::Vector3d(kInf, kInf, -4));
  EXPECT_EQ(ActOnce(*Make(open)), Eigen::Vector3d(0, 2, -4));
}

TEST_F(ConstantAgentTest, DefaultIsIndexZeroOfADiscreteSpace) {
  EXPECT_EQ(ActOnce(*Make(Discrete(2)))[0], 0);
  EXPECT_EQ(ActOnce(*Make(Discrete(3, -1)))[0], -1);
}

TEST_F(ConstantAgentTest, ExplicitValuesAreActedAsGiven) {
  const Box box(Eigen::Vector3d(-1, -2, -3), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(ActOnce(*Make(box, {{"action", "0.5, -2,+3"}})), Eigen::Vector3d(0.5, -2, 3));
  EXPECT_EQ(ActOnce(*Make(Discrete(3, -1), {{"action", "2"}}))[0], 1);
  EXPECT_EQ(ActOnce(*Make(Discrete(4), {{"action", "3"}}))[0], 3);
}

TEST_F(ConstantAgentTest, OneValueIsBroadcastToEveryEntry) {
  const Box box(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(ActOnce(*Make(box, {{"action", "-0.25"}})), Eigen::Vector3d::Constant(-0.25));
}

TEST_F(ConstantAgentTest, Float32BoxesGetFloatValues) {
  const Box box(Eigen::VectorXd::Constant(1, -1), Eigen::VectorXd::Ones(1), Dtype::kFloat32);
  const auto action = ActOnce(*Make(box, {{"action", "0.1"}}));
  EXPECT_EQ(action[0], static_cast<double>(0.1f));
  EXPECT_TRUE(Contains(box, action));
}

TEST_F(ConstantAgentTest, BadValuesNameTheKeyWhatIsWrongAndWhatIsAllowed) {
  const Box box(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
  EXPECT_THAT(ErrorOf(box, "0,0"),
              AllOf(HasSubstr("agent 'constant': action '0,0' has 2 values"),
                    HasSubstr("allowed: 1 value (used for every entry) or 3 comma-separated")));
  EXPECT_THAT(ErrorOf(box, "0,1.5,0"),
              AllOf(HasSubstr("agent 'constant': action '0,1.5,0': entry 1 is 1.5"),
                    HasSubstr("allowed: a finite value in [-1, 1]")));
  EXPECT_THAT(ErrorOf(box, "-2"), HasSubstr("entry 0 is -2; allowed: a finite value in [-1, 1]"));
  EXPECT_THAT(ErrorOf(box, "0,x,0"), AllOf(HasSubstr("agent 'constant': action '0,x,0': 'x' is "
                                                     "not a number"),
                                           HasSubstr("allowed: comma-separated numbers")));
  const Box open(Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, kInf));
  EXPECT_THAT(ErrorOf(open, "inf"), HasSubstr("entry 0 is inf; allowed: a finite value"));
  EXPECT_THAT(ErrorOf(open, "nan"), HasSubstr("entry 0 is nan; allowed: a finite value"));
  EXPECT_THAT(ErrorOf(Discrete(2), "2"),
              AllOf(HasSubstr("agent 'constant': action '2' is out of range"),
                    HasSubstr("allowed: one index in [0, 1] of Discrete(2)")));
  EXPECT_THAT(ErrorOf(Discrete(2), "0.5"), HasSubstr("action '0.5' is not an integer index"));
  EXPECT_THAT(ErrorOf(Discrete(2), "-1"), HasSubstr("action '-1' is out of range"));
  EXPECT_THAT(ErrorOf(Discrete(2), "0,1"), HasSubstr("action '0,1' has 2 values; allowed: one"));
}

TEST_F(ConstantAgentTest, NeverAsksForAnUpdateAndReportsNoMetrics) {
  const Box box(Eigen::VectorXd::Constant(1, -1), Eigen::VectorXd::Ones(1));
  auto agent = Make(box, {{"num_envs", "2"}});
  EXPECT_EQ(agent->num_envs(), 2);
  const Eigen::MatrixXd obs = Eigen::MatrixXd::Zero(2, 2);
  Eigen::MatrixXd actions;
  const Eigen::VectorXd rewards = Eigen::VectorXd::Ones(2);
  const std::vector<bool> flags(2, false);
  for (int t = 0; t < 5000; ++t) {
    agent->Act(obs, false, actions);
    ASSERT_FALSE(agent->Observe({obs, actions, rewards, obs, flags, flags}));
  }
  EXPECT_TRUE(agent->Update().empty());
  EXPECT_EQ(ActOnce(*agent, 2), Eigen::VectorXd::Zero(1));
}

TEST_F(ConstantAgentTest, SaveThenLoadChecksTheAction) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "constant_agent_ckpt";
  std::filesystem::create_directories(dir);
  const Box box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  Make(box, {{"action", "0.5,-0.5"}})->Save(dir);
  auto same = Make(box, {{"action", "0.5,-0.5"}}, 99);
  same->Load(dir);
  EXPECT_EQ(ActOnce(*same), Eigen::Vector2d(0.5, -0.5));
  try {
    Make(box)->Load(dir);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("was saved acting [0.5, -0.5]; this agent acts [0, 0]"));
  }
}

TEST_F(ConstantAgentTest, LoadFromEmptyFolderNamesTheFile) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "constant_agent_empty";
  std::filesystem::create_directories(dir);
  auto agent = Make(Discrete(2));
  try {
    agent->Load(dir);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("constant_agent.txt"));
  }
}

}  // namespace
}  // namespace spotter
