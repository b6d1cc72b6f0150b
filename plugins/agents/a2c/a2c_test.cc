#include "a2c.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cli_util.h"
#include "gae.h"
#include "net.h"
#include "rmsprop.h"
#include "spotter/registry.h"
#include "spotter/rng.h"
#include "state_file.h"

namespace spotter {
namespace {

namespace fs = std::filesystem;
using agents::common::Activation;
using agents::common::ComputeGae;
using agents::common::NetLayout;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- advantages and returns, against numbers computed by hand ----------------------------------

struct Returns {
  std::vector<double> advantages, returns;
};
Returns RunReturns(int steps, int envs, double gamma, double lambda, std::vector<double> rewards,
                   std::vector<double> values, std::vector<double> next_values,
                   std::vector<std::uint8_t> terminated, std::vector<std::uint8_t> truncated) {
  Returns out{std::vector<double>(rewards.size()), std::vector<double>(rewards.size())};
  ComputeGae(steps, envs, gamma, lambda, rewards.data(), values.data(), next_values.data(),
             terminated.data(), truncated.data(), out.advantages.data(), out.returns.data());
  return out;
}

void ExpectNear(const std::vector<double>& actual, const std::vector<double>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) EXPECT_NEAR(actual[i], expected[i], 1e-12) << i;
}

TEST(A2cReturns, LambdaOneGivesNStepReturns) {
  // gamma 0.9, r = [1, 2, 3], V = [0.5, 1, 1.5], the rollout cut after step 2 with V(s_3) = 2:
  //   R_2 = 3 + 0.9 * 2 = 4.8;  R_1 = 2 + 0.9 * 4.8 = 6.32;  R_0 = 1 + 0.9 * 6.32 = 6.688
  //   A = R - V = [6.188, 5.32, 3.3]
  const auto g =
      RunReturns(3, 1, 0.9, 1.0, {1, 2, 3}, {0.5, 1, 1.5}, {1, 1.5, 2}, {0, 0, 0}, {0, 0, 0});
  ExpectNear(g.returns, {6.688, 6.32, 4.8});
  ExpectNear(g.advantages, {6.188, 5.32, 3.3});
}

TEST(A2cReturns, NStepReturnsStopAtATerminationAndBootstrapATruncation) {
  // As above, terminated at t = 1: R_1 = 2, R_0 = 1 + 0.9 * 2 = 2.8, R_2 = 4.8.
  const auto t =
      RunReturns(3, 1, 0.9, 1.0, {1, 2, 3}, {0.5, 1, 1.5}, {1, 7, 2}, {0, 1, 0}, {0, 0, 0});
  ExpectNear(t.returns, {2.8, 2.0, 4.8});
  ExpectNear(t.advantages, {2.3, 1.0, 3.3});
  // Truncated at t = 1 with V(final observation) = 7: R_1 = 2 + 0.9 * 7 = 8.3,
  // R_0 = 1 + 0.9 * 8.3 = 8.47.
  const auto c =
      RunReturns(3, 1, 0.9, 1.0, {1, 2, 3}, {0.5, 1, 1.5}, {1, 7, 2}, {0, 0, 0}, {0, 1, 0});
  ExpectNear(c.returns, {8.47, 8.3, 4.8});
}

TEST(A2cReturns, GaeLambdaHalf) {
  // The first rollout with lambda 0.5: deltas [1.4, 2.35, 3.3];
  //   A_2 = 3.3;  A_1 = 2.35 + 0.45 * 3.3 = 3.835;  A_0 = 1.4 + 0.45 * 3.835 = 3.12575
  const auto g =
      RunReturns(3, 1, 0.9, 0.5, {1, 2, 3}, {0.5, 1, 1.5}, {1, 1.5, 2}, {0, 0, 0}, {0, 0, 0});
  ExpectNear(g.advantages, {3.12575, 3.835, 3.3});
  ExpectNear(g.returns, {3.62575, 4.835, 4.8});
}

// ---- the loss gradient, against central differences of a double-precision loss -----------------

/// The MLP forward pass in double (torch layout: row-major weights, then the bias).
Eigen::MatrixXd Forward(const agents::common::Mlp& mlp, const std::vector<double>& p,
                        const Eigen::MatrixXd& x) {
  Eigen::MatrixXd h = x;
  for (std::size_t i = 0; i < mlp.layers.size(); ++i) {
    const auto& l = mlp.layers[i];
    Eigen::MatrixXd w(l.out, l.in);
    for (int r = 0; r < l.out; ++r)
      for (int c = 0; c < l.in; ++c) w(r, c) = p[l.weight + r * l.in + c];
    const Eigen::Map<const Eigen::VectorXd> b(p.data() + l.bias, l.out);
    Eigen::MatrixXd z = (w * h).colwise() + b;
    if (i + 1 < mlp.layers.size()) z = z.array().tanh().matrix();
    h = z;
  }
  return h;
}

/// SB3's A2C loss in double, written out plainly.
double ReferenceLoss(const NetLayout& layout, const std::vector<double>& p,
                     const agents::a2c::Batch& b, const agents::a2c::LossConfig& config) {
  const Eigen::MatrixXd x = b.obs.cast<double>();
  const Eigen::MatrixXd out = Forward(layout.actor, p, x), v = Forward(layout.critic, p, x);
  const double m = double(x.cols());
  double loss = 0.0;
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    double logp = 0.0, entropy = 0.0;
    if (layout.discrete) {
      const Eigen::ArrayXd z = out.col(j).array();
      const Eigen::ArrayXd lp = z - std::log(z.exp().sum());
      logp = lp[static_cast<Eigen::Index>(b.actions(0, j))];
      entropy = -(lp.exp() * lp).sum();
    } else {
      for (Eigen::Index d = 0; d < out.rows(); ++d) {
        const double log_std = p[layout.log_std + d], sigma = std::exp(log_std);
        const double z = (b.actions(d, j) - out(d, j)) / sigma;
        logp += -0.5 * z * z - log_std - 0.5 * std::log(2 * M_PI);
        entropy += 0.5 + 0.5 * std::log(2 * M_PI) + log_std;
      }
    }
    const double diff = v(0, j) - b.returns[j];
    loss +=
        (-b.advantages[j] * logp + config.vf_coef * diff * diff - config.ent_coef * entropy) / m;
  }
  return loss;
}

TEST(A2cLoss, GradientMatchesCentralDifferences) {
  for (const bool discrete : {true, false}) {
    const NetLayout layout = agents::common::MakeNetLayout(3, 2, discrete, {4}, Activation::kTanh);
    Rng rng(11);
    std::vector<float> params(layout.size);
    agents::common::InitializeNet(layout, -0.3, rng, params.data());
    for (float& w : params) w += static_cast<float>(rng.Normal(0, 0.3));  // biases, heads too
    agents::a2c::Batch b;
    const int m = 6;
    b.obs.resize(3, m);
    b.actions.resize(discrete ? 1 : 2, m);
    b.advantages.resize(m);
    b.returns.resize(m);
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < 3; ++i) b.obs(i, j) = static_cast<float>(rng.Normal());
      for (Eigen::Index i = 0; i < b.actions.rows(); ++i)
        b.actions(i, j) = discrete ? float(j % 2) : static_cast<float>(rng.Normal());
      b.advantages[j] = static_cast<float>(rng.Normal(0, 2));
      b.returns[j] = static_cast<float>(rng.Normal(1, 1));
    }
    const agents::a2c::LossConfig config{0.1, 0.5, false};
    std::vector<float> grads(layout.size, 123.0f);
    agents::a2c::Work work;
    const auto stats = agents::a2c::Gradient(layout, params.data(), b, config, grads.data(), work);
    std::vector<double> p(params.begin(), params.end());
    EXPECT_NEAR(stats.policy_loss + 0.5 * stats.value_loss - 0.1 * stats.entropy,
                ReferenceLoss(layout, p, b, config), 1e-5);
    for (std::int64_t k = 0; k < layout.size; ++k) {
      const double h = 1e-5, keep = p[k];
      p[k] = keep + h;
      const double up = ReferenceLoss(layout, p, b, config);
      p[k] = keep - h;
      const double down = ReferenceLoss(layout, p, b, config);
      p[k] = keep;
      const double numeric = (up - down) / (2 * h);
      EXPECT_NEAR(grads[k], numeric, 2e-5 + 1e-4 * std::abs(numeric))
          << "parameter " << k << (discrete ? " discrete" : " box");
    }
  }
}

TEST(A2cLoss, RmsPropStepsAsTorch) {
  // alpha 0.99, eps 1e-5, lr 0.1, p = [1, -2], g = [0.5, -0.1]:
  //   v = 0.01 g^2 = [0.0025, 1e-4], sqrt(v) = [0.05, 0.01]
  //   p = [1 - 0.05 / 0.05001, -2 + 0.01 / 0.01001] = [1.99960008e-4, -1.000999001]
  //   a second step with the same g: v = 0.99 v + 0.01 g^2 = 0.0199 g^2
  agents::common::RmsProp opt;
  opt.Reset(2);
  float p[2] = {1.0f, -2.0f};
  const float g[2] = {0.5f, -0.1f};
  opt.Step(p, g, 0.1);
  EXPECT_NEAR(p[0], 1.99960008e-4, 1e-6);
  EXPECT_NEAR(p[1], -1.000999001, 1e-6);
  opt.Step(p, g, 0.1);
  EXPECT_NEAR(p[0], 1.99960008e-4 - 0.05 / (0.5 * std::sqrt(0.0199) + 1e-5), 1e-5);
  EXPECT_NEAR(opt.square_avg[1], 0.0199 * 0.01, 1e-9);
}

// ---- the plugin -------------------------------------------------------------------------------

std::string Slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

fs::path TempDir(const std::string& name) {
  const auto dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

class A2cAgent : public ::testing::Test {
 protected:
  void SetUp() override { registry_.AddFile(SPOTTER_PLUGIN_FILE); }
  PluginPtr<Agent> Make(const Space& action_space, std::uint64_t seed, Settings settings = {}) {
    auto agent = registry_.Create<PluginKind::kAgent>("a2c", settings);
    agent->Initialize({Box(Eigen::VectorXd::Constant(3, -kInf), Eigen::VectorXd::Constant(3, kInf)),
                       action_space, seed, 2000, 1});
    return agent;
  }
  Registry registry_;
};

const Settings kSmall = {{"num_envs", "2"},       {"n_steps", "5"},          {"norm_obs", "true"},
                         {"norm_reward", "true"}, {"lr_schedule", "linear"}, {"gae_lambda", "0.9"}};

/// A synthetic env loop: observations, rewards and episode ends drawn from Rng(seed + step), so
/// two agents fed from the same step on see the same inputs. Records every action and metric.
struct Loop {
  explicit Loop(std::uint64_t s) : seed(s) {}
  std::uint64_t seed;
  int step = 0;
  std::vector<double> record;
  Eigen::MatrixXd obs;

  void Run(Agent& agent, int steps) {
    const int envs = agent.num_envs();
    Eigen::MatrixXd actions, next, eval;
    for (int k = 0; k < steps; ++k, ++step) {
      Rng rng(seed + std::uint64_t(step));
      if (obs.size() == 0) obs = Eigen::MatrixXd::Constant(3, envs, 0.5);
      agent.Act(obs, false, actions);
      record.insert(record.end(), actions.data(), actions.data() + actions.size());
      next.resize(3, envs);
      for (int i = 0; i < next.size(); ++i) next.data()[i] = rng.Normal(0, 2);
      Eigen::VectorXd rewards(envs);
      std::vector<bool> terminated(envs), truncated(envs);
      for (int e = 0; e < envs; ++e) {
        rewards[e] = rng.Normal(1, 3) + actions(0, e);
        terminated[e] = rng.Uniform01() < 0.1;
        truncated[e] = rng.Uniform01() < 0.1;
      }
      if (agent.Observe({obs, actions, rewards, next, terminated, truncated})) {
        for (const auto& m : agent.Update()) record.push_back(m.value);
      }
      agent.Act(next.leftCols(1), true, eval);  // evaluation calls in between change nothing
      record.insert(record.end(), eval.data(), eval.data() + eval.size());
      obs = next;
    }
  }
};

TEST_F(A2cAgent, SaveThenLoadGivesTheSameNextActionsAndUpdates) {
  const Space discrete = Discrete(3);
  const Space box = Box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  for (const Space& space : {discrete, box}) {
    for (const char* optimizer : {"true", "false"}) {
      Settings settings = kSmall;
      settings.emplace_back("use_rms_prop", optimizer);
      auto a = Make(space, 7, settings);
      Loop loop(100);
      loop.Run(*a, 5 * 3 + 2);  // three updates, then 2 steps into the next rollout
      const auto dir = TempDir("a2c_ckpt");
      a->Save(dir);
      Loop original = loop, resumed = loop;
      original.record.clear();
      resumed.record.clear();
      original.Run(*a, 13);
      auto b = Make(space, 999, settings);
      b->Load(dir);
      const auto again = TempDir("a2c_ckpt_again");
      b->Save(again);
      EXPECT_EQ(Slurp(again / "a2c_state.bin"), Slurp(dir / "a2c_state.bin"));
      resumed.Run(*b, 13);
      EXPECT_EQ(original.record, resumed.record) << Describe(space) << " rmsprop " << optimizer;
      EXPECT_GT(original.record.size(), 13u * 2 * 2);
    }
  }
}

TEST_F(A2cAgent, SaveWithAStepPendingResumesTheSame) {
  auto a = Make(Discrete(2), 3, kSmall);
  Loop loop(5);
  loop.Run(*a, 7);
  Eigen::MatrixXd actions;
  a->Act(loop.obs, false, actions);  // saved between Act() and Observe()
  const auto dir = TempDir("a2c_pending");
  a->Save(dir);
  auto b = Make(Discrete(2), 4, kSmall);
  b->Load(dir);
  const Eigen::VectorXd rewards = Eigen::VectorXd::Ones(2);
  const std::vector<bool> no(2, false);
  for (Agent* agent : {a.get(), b.get()})
    EXPECT_FALSE(agent->Observe({loop.obs, actions, rewards, loop.obs, no, no}));
  Loop la = loop, lb = loop;
  la.record.clear();
  lb.record.clear();
  la.Run(*a, 12);
  lb.Run(*b, 12);
  EXPECT_EQ(la.record, lb.record);
}

/// The state file's fields up to the rollout (a2c.cc, Save()), as the test reads them.
struct State {
  Eigen::VectorXf params;
  Eigen::VectorXf square_avg;
  Eigen::MatrixXf obs, actions;
  Eigen::VectorXf rewards;
  Eigen::MatrixXf bootstrap_obs;
};

State ReadState(const fs::path& file, Eigen::Index size, Eigen::Index actions_rows, int n) {
  const agents::common::StateFormat format{"agent 'a2c'", "A2C state", "spotter-a2c-state\n", 1};
  const std::string payload = agents::common::UnframeState(Slurp(file), file.string(), format);
  agents::common::Reader rd(payload, file.string(), format);
  for (int i = 0; i < 5; ++i) rd.Get<int>();  // obs_size, discrete, outputs, num_envs, n_steps
  std::vector<int> hidden(rd.Peek<std::uint64_t>());
  rd.GetArray(hidden.data(), hidden.size());
  rd.Get<std::int32_t>();
  rd.Get<std::int64_t>();
  State s;
  rd.GetMatrix(s.params, size, 1);
  rd.Get<std::int64_t>();
  rd.GetMatrix(s.square_avg, size, 1);
  Eigen::VectorXf skip;
  rd.Get<std::int64_t>();
  rd.GetMatrix(skip, size, 1);
  rd.GetMatrix(skip, size, 1);
  Eigen::VectorXd d;
  for (int k = 0; k < 2; ++k) {  // raw statistics: off here, so mean 0 and var 1
    rd.GetMatrix(d, k == 0 ? 3 : 1, 1);
    rd.GetMatrix(d, k == 0 ? 3 : 1, 1);
    rd.Get<double>();
  }
  rd.GetMatrix(d, 1, 1);
  for (int k = 0; k < 4; ++k) rd.Get<std::uint64_t>();
  rd.Get<double>();
  rd.Get<bool>();
  rd.Get<std::int64_t>();
  rd.Get<int>();
  rd.Get<bool>();
  rd.GetMatrix(s.obs, 3, n);
  rd.GetMatrix(s.actions, actions_rows, n);
  rd.GetMatrix(s.rewards, n, 1);
  rd.GetMatrix(s.bootstrap_obs, 3, n);
  return s;
}

TEST_F(A2cAgent, OneUpdateIsTheHandComputedRmsPropStep) {
  // One env instance, 3 steps, no termination: V of the rollout and of the last observation,
  // n-step returns (gamma 0.9), the gradient of a2c::Gradient (checked above), no clipping, and
  // one RMSprop step p -= lr g / (sqrt(0.01 g^2) + eps), worked out here from the saved state.
  const Settings settings = {{"n_steps", "3"},      {"gamma", "0.9"},
                             {"hidden_sizes", "5"}, {"max_grad_norm", "0"},
                             {"ent_coef", "0.01"},  {"learning_rate", "0.001"}};
  auto agent = Make(Discrete(2), 5, settings);
  Eigen::MatrixXd obs = Eigen::MatrixXd::Constant(3, 1, 0.2), actions;
  const std::vector<bool> no(1, false);
  for (int t = 0; t < 3; ++t) {
    agent->Act(obs, false, actions);
    Eigen::MatrixXd next = obs.array() + 0.3 * (t + 1);
    const Eigen::VectorXd reward = Eigen::VectorXd::Constant(1, 1.0 + t);
    EXPECT_EQ(agent->Observe({obs, actions, reward, next, no, no}), t == 2);
    obs = next;
  }
  const auto before = TempDir("a2c_before"), after = TempDir("a2c_after");
  agent->Save(before);
  agent->Update();
  agent->Save(after);
  const NetLayout layout = agents::common::MakeNetLayout(3, 2, true, {5}, Activation::kTanh);
  const State s0 = ReadState(before / "a2c_state.bin", layout.size, 1, 3);
  const State s1 = ReadState(after / "a2c_state.bin", layout.size, 1, 3);
  // The returns: V by the double forward pass, V(s_3) from the bootstrap observation of step 2.
  std::vector<double> p(s0.params.data(), s0.params.data() + layout.size);
  const Eigen::MatrixXd v = Forward(layout.critic, p, s0.obs.cast<double>());
  const double v3 = Forward(layout.critic, p, s0.bootstrap_obs.col(2).cast<double>())(0, 0);
  double ret = v3;
  agents::a2c::Batch b{s0.obs, s0.actions, Eigen::VectorXf(3), Eigen::VectorXf(3)};
  for (int t = 2; t >= 0; --t) {
    ret = s0.rewards[t] + 0.9 * ret;
    b.returns[t] = float(ret);
    b.advantages[t] = float(ret - v(0, t));
  }
  std::vector<float> grads(layout.size);
  agents::a2c::Work work;
  agents::a2c::Gradient(layout, s0.params.data(), b, {0.01, 0.5, false}, grads.data(), work);
  for (std::int64_t k = 0; k < layout.size; ++k) {
    const double g = grads[k], avg = std::sqrt(0.01 * g * g);
    EXPECT_NEAR(s1.square_avg[k], 0.01 * g * g, 1e-12 + 1e-4 * 0.01 * g * g) << k;
    EXPECT_NEAR(s1.params[k], p[k] - 0.001 * g / (avg + 1e-5), 2e-6) << k;
  }
}

TEST_F(A2cAgent, ActionsStayInsideTheSpace) {
  const Space box = Box(Eigen::Vector2d(-2, 0), Eigen::Vector2d(2, 0.5), Dtype::kFloat32);
  for (const Space& space : {Space(Discrete(3, -1)), box}) {
    auto agent = Make(space, 1, {{"init_log_std", "1.5"}, {"num_envs", "4"}});
    Rng rng(2);
    Eigen::MatrixXd actions;
    for (int t = 0; t < 50; ++t) {
      Eigen::MatrixXd obs(3, 4);
      for (int i = 0; i < obs.size(); ++i) obs.data()[i] = rng.Normal(0, 5);
      agent->Act(obs, t % 2 == 0, actions);
      for (Eigen::Index i = 0; i < 4; ++i) ASSERT_TRUE(Contains(space, actions.col(i)));
    }
  }
}

TEST_F(A2cAgent, LoadOfADamagedOrOtherShapedStateIsAnErrorNamingTheFile) {
  auto agent = Make(Discrete(2), 1);
  const auto dir = TempDir("a2c_load");
  EXPECT_THROW(agent->Load(dir), Error);
  agent->Save(dir);
  const std::string bytes = Slurp(dir / "a2c_state.bin");
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  std::ofstream(dir / "a2c_state.bin", std::ios::binary) << flipped;
  try {
    agent->Load(dir);
    ADD_FAILURE() << "loaded a flipped byte";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a2c_state.bin"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "a2c_state.bin", std::ios::binary) << bytes;
  EXPECT_THROW(Make(Discrete(2), 1, {{"hidden_sizes", "32"}})->Load(dir), Error);
  EXPECT_NO_THROW(agent->Load(dir));
}

// ---- bad hyperparameters through the CLI: one line naming plugin, key and value, exit 2 ---------

TEST(A2cCli, BadHyperparametersAreOneLineAndExitTwo) {
  const fs::path out = testing::Scratch() / "a2c-bad";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"agent.n_steps=0", "n_steps"},
      {"agent.gae_lambda=1.5", "gae_lambda"},
      {"agent.lr_schedule=cosine", "lr_schedule"},
      {"agent.hidden_sizes=64,,64", "hidden_sizes"},
      {"agent.n_steps=1000000 --set agent.num_envs=4096", "n_steps * num_envs"},
  };
  for (const auto& [set, key] : cases) {
    const auto o = testing::Spotter("train --env cartpole --agent a2c --set " + set +
                                    " --steps 10 --out '" + out.string() + "'");
    EXPECT_EQ(o.code, 2) << set << ": " << o.err;
    EXPECT_EQ(testing::Lines(o.err), 1) << set << ": " << o.err;
    EXPECT_NE(o.err.find("a2c"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(key), std::string::npos) << o.err;
  }
}

}  // namespace
}  // namespace spotter
