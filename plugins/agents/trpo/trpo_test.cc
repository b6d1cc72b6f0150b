#include "trpo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"
#include "net.h"
#include "spotter/registry.h"
#include "spotter/rng.h"

namespace spotter {
namespace {

namespace fs = std::filesystem;
using agents::common::Activation;
using agents::common::NetLayout;
using agents::trpo::ConjugateGradient;
using agents::trpo::PolicyBatch;
using agents::trpo::PolicyStep;
using agents::trpo::StepConfig;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- conjugate gradient, against a system solved by hand ----------------------------------------

TEST(TrpoConjugateGradient, SolvesASmallSpdSystem) {
  // A = [[4, 1, 0], [1, 3, 1], [0, 1, 2]], b = [1, 2, 3]: from the last row x2 = (3 - x1) / 2,
  // from the first x0 = (1 - x1) / 4, and the middle one gives 9 x1 = 1: x = [2, 1, 13] / 9.
  Eigen::Matrix3d a;
  a << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  const Eigen::Vector3d b(1, 2, 3);
  int calls = 0;
  const auto apply = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    ++calls;
    return a * v;
  };
  const Eigen::VectorXd x = ConjugateGradient(apply, b, 15);
  EXPECT_NEAR(x[0], 2.0 / 9, 1e-12);
  EXPECT_NEAR(x[1], 1.0 / 9, 1e-12);
  EXPECT_NEAR(x[2], 13.0 / 9, 1e-12);
  EXPECT_LE(calls, 4);  // n = 3 iterations (and a stop on the residual after the third)
  // One iteration is a steepest-descent step from 0: alpha = b.b / b.A b = 14 / 50.
  const Eigen::VectorXd one = ConjugateGradient(apply, b, 1);
  EXPECT_NEAR(one[0], 0.28, 1e-12);
  EXPECT_NEAR(one[1], 0.56, 1e-12);
  EXPECT_NEAR(one[2], 0.84, 1e-12);
  // b = 0 is solved by x = 0 without a product.
  calls = 0;
  EXPECT_EQ(ConjugateGradient(apply, Eigen::Vector3d::Zero(), 15), Eigen::VectorXd::Zero(3));
  EXPECT_EQ(calls, 0);
}

// ---- the policy step against a plain double-precision reference
// ----------------------------------

/// The MLP forward pass in double (torch layout: row-major weights, then the bias), tanh.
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

/// log pi(a_j|s_j) of every sample, and the distribution's parameters (log-softmax or mean).
struct Dist {
  Eigen::MatrixXd params;  ///< log-softmax (A x M) or means (A x M).
  Eigen::VectorXd log_std;
  Eigen::VectorXd logp;
};
Dist Distribution(const NetLayout& layout, const std::vector<double>& p, const PolicyBatch& b) {
  Dist d;
  const Eigen::MatrixXd out = Forward(layout.actor, p, b.obs.cast<double>());
  const Eigen::Index m = out.cols(), a_dim = out.rows();
  d.params = out;
  d.logp.resize(m);
  if (!layout.discrete)
    d.log_std = Eigen::Map<const Eigen::VectorXd>(p.data() + layout.log_std, a_dim);
  for (Eigen::Index j = 0; j < m; ++j) {
    if (layout.discrete) {
      const Eigen::ArrayXd z = out.col(j).array();
      d.params.col(j) = (z - std::log(z.exp().sum())).matrix();
      d.logp[j] = d.params(static_cast<Eigen::Index>(b.actions(0, j)), j);
    } else {
      double lp = 0.0;
      for (Eigen::Index k = 0; k < a_dim; ++k) {
        const double z = (b.actions(k, j) - out(k, j)) / std::exp(d.log_std[k]);
        lp += -0.5 * z * z - d.log_std[k] - 0.5 * std::log(2 * M_PI);
      }
      d.logp[j] = lp;
    }
  }
  return d;
}

/// mean KL(new || old), written out plainly.
double ReferenceKl(const NetLayout& layout, const Dist& q, const Dist& p) {
  const Eigen::Index m = q.params.cols(), a_dim = q.params.rows();
  double kl = 0.0;
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index k = 0; k < a_dim; ++k) {
      if (layout.discrete) {
        kl += std::exp(q.params(k, j)) * (q.params(k, j) - p.params(k, j));
      } else {
        const double sq = std::exp(q.log_std[k]), sp = std::exp(p.log_std[k]);
        const double dmu = q.params(k, j) - p.params(k, j);
        kl += std::log(sp / sq) + (sq * sq + dmu * dmu) / (2 * sp * sp) - 0.5;
      }
    }
  }
  return kl / double(m);
}

/// The surrogate mean(A exp(log pi_new - log pi_old)).
double ReferenceObjective(const Dist& q, const Dist& p, const PolicyBatch& b) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < q.logp.size(); ++j)
    sum += double(b.advantages[j]) * std::exp(q.logp[j] - p.logp[j]);
  return sum / double(q.logp.size());
}

struct Problem {
  NetLayout layout;
  std::vector<float> params;
  PolicyBatch batch;
};
Problem MakeProblem(bool discrete, std::uint64_t seed, int m = 7) {
  Problem pr;
  pr.layout = agents::common::MakeNetLayout(3, 2, discrete, {5, 4}, Activation::kTanh);
  Rng rng(seed);
  pr.params.resize(pr.layout.size);
  agents::common::InitializeNet(pr.layout, -0.3, rng, pr.params.data());
  for (float& w : pr.params) w += static_cast<float>(rng.Normal(0, 0.4));  // heads, biases too
  PolicyBatch& b = pr.batch;
  b.obs.resize(3, m);
  b.actions.resize(discrete ? 1 : 2, m);
  b.advantages.resize(m);
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < 3; ++i) b.obs(i, j) = static_cast<float>(rng.Normal());
    for (Eigen::Index i = 0; i < b.actions.rows(); ++i)
      b.actions(i, j) = discrete ? float(j % 2) : static_cast<float>(rng.Normal());
    b.advantages[j] = static_cast<float>(rng.Normal(0, 1));
  }
  return pr;
}

TEST(TrpoPolicyStep, GradientMatchesCentralDifferencesOfTheSurrogate) {
  for (const bool discrete : {true, false}) {
    Problem pr = MakeProblem(discrete, 3);
    PolicyStep step(pr.layout, pr.batch);
    step.Reset(pr.params.data());
    std::vector<double> p(pr.params.begin(), pr.params.end());
    const Dist old = Distribution(pr.layout, p, pr.batch);
    for (std::int64_t k = 0; k < step.size(); ++k) {
      const double h = 1e-5, keep = p[k];
      p[k] = keep + h;
      const double up = ReferenceObjective(Distribution(pr.layout, p, pr.batch), old, pr.batch);
      p[k] = keep - h;
      const double down = ReferenceObjective(Distribution(pr.layout, p, pr.batch), old, pr.batch);
      p[k] = keep;
      const double numeric = (up - down) / (2 * h);
      EXPECT_NEAR(step.gradient()[k], numeric, 2e-5 + 1e-4 * std::abs(numeric))
          << "parameter " << k << (discrete ? " discrete" : " box");
    }
  }
}

TEST(TrpoPolicyStep, FisherVectorProductIsTheKlHessian) {
  // w^T F w is the second derivative of f(e) = KL(theta + e w || theta) at e = 0, where f(0) = 0
  // and f'(0) = 0: (f(e) + f(-e)) / e^2. u^T F v follows by polarization.
  for (const bool discrete : {true, false}) {
    Problem pr = MakeProblem(discrete, 5);
    PolicyStep step(pr.layout, pr.batch);
    step.Reset(pr.params.data());
    const std::vector<double> p0(pr.params.begin(), pr.params.end());
    const Dist old = Distribution(pr.layout, p0, pr.batch);
    const auto second = [&](const Eigen::VectorXd& w) {
      const double e = 1e-4;
      double f = 0.0;
      for (const double s : {e, -e}) {
        std::vector<double> p = p0;
        for (std::int64_t k = 0; k < step.size(); ++k) p[k] += s * w[k];
        f += ReferenceKl(pr.layout, Distribution(pr.layout, p, pr.batch), old);
      }
      return f / (e * e);
    };
    Rng rng(9);
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::VectorXd u(step.size()), v(step.size());
      for (std::int64_t k = 0; k < step.size(); ++k) {
        u[k] = rng.Normal();
        v[k] = rng.Normal();
      }
      const double numeric = 0.25 * (second(u + v) - second(u - v));
      const Eigen::VectorXd fv = step.FisherVector(v, 0.0), fu = step.FisherVector(u, 0.0);
      EXPECT_NEAR(u.dot(fv), numeric, 1e-3 + 1e-3 * std::abs(numeric))
          << (discrete ? "discrete" : "box");
      EXPECT_NEAR(u.dot(fv), v.dot(fu), 1e-5 * (1 + std::abs(numeric)));  // symmetric
      EXPECT_GE(v.dot(fv), 0.0);                                          // and PSD
      // Damping adds damping * v.
      const Eigen::VectorXd damped = step.FisherVector(v, 0.5);
      EXPECT_LT((damped - fv - 0.5 * v).cwiseAbs().maxCoeff(), 1e-5);
    }
  }
}

TEST(TrpoPolicyStep, LineSearchNeverKeepsAStepAboveTargetKl) {
  // Many problems and trust regions, a small damping (so the quadratic model is often wrong and
  // the first step overshoots): a kept step improves the surrogate and has a mean KL of at most
  // target_kl by the reference; a rejected one leaves the parameters as they were.
  int kept = 0, backtracked = 0, rejected = 0;
  for (const bool discrete : {true, false}) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      for (const double target : {1e-3, 1e-2, 0.1, 1.0}) {
        Problem pr = MakeProblem(discrete, seed, 9);
        StepConfig config;
        config.target_kl = target;
        config.cg_damping = 1e-3;
        PolicyStep step(pr.layout, pr.batch);
        std::vector<float> params = pr.params;
        const auto r = step.Run(params.data(), config);
        const std::vector<double> p0(pr.params.begin(), pr.params.end());
        const std::vector<double> p1(params.begin(), params.end());
        const Dist old = Distribution(pr.layout, p0, pr.batch);
        const Dist now = Distribution(pr.layout, p1, pr.batch);
        if (r.accepted) {
          ++kept;
          EXPECT_LE(ReferenceKl(pr.layout, now, old), target * (1 + 1e-4));
          EXPECT_NEAR(r.kl, ReferenceKl(pr.layout, now, old), 1e-4 * target + 1e-9);
          EXPECT_GT(ReferenceObjective(now, old, pr.batch), r.objective_before);
          if (r.tries > 1 && r.full_step_kl > target) ++backtracked;
        } else {
          ++rejected;
          EXPECT_EQ(params, pr.params);
          EXPECT_EQ(r.kl, 0.0);
        }
        // Only the actor's part moves.
        for (std::int64_t k = step.size(); k < pr.layout.size; ++k)
          ASSERT_EQ(params[k], pr.params[k]);
      }
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(backtracked, 0) << "no case overshot the trust region at the full step";
  std::cout << "kept " << kept << " (backtracked " << backtracked << "), rejected " << rejected
            << "\n";
}

TEST(TrpoPolicyStep, AStepAboveTargetKlWithNoRoomToBacktrackIsRejected) {
  // One try only and a full step that overshoots: nothing is kept.
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Problem pr = MakeProblem(true, seed, 9);
    StepConfig config;
    config.target_kl = 1.0;
    config.cg_damping = 1e-3;
    config.line_search_max_iter = 1;
    std::vector<float> params = pr.params;
    PolicyStep step(pr.layout, pr.batch);
    const auto r = step.Run(params.data(), config);
    if (r.full_step_kl <= config.target_kl) continue;
    EXPECT_FALSE(r.accepted);
    EXPECT_EQ(params, pr.params);
    return;
  }
  GTEST_SKIP() << "no seed overshot";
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

class TrpoAgent : public ::testing::Test {
 protected:
  void SetUp() override { registry_.AddFile(SPOTTER_PLUGIN_FILE); }
  PluginPtr<Agent> Make(const Space& action_space, std::uint64_t seed, Settings settings = {}) {
    auto agent = registry_.Create<PluginKind::kAgent>("trpo", settings);
    agent->Initialize({Box(Eigen::VectorXd::Constant(3, -kInf), Eigen::VectorXd::Constant(3, kInf)),
                       action_space, seed, 2000, 1});
    return agent;
  }
  Registry registry_;
};

const Settings kSmall = {{"num_envs", "2"},       {"n_steps", "8"},    {"norm_obs", "true"},
                         {"norm_reward", "true"}, {"batch_size", "5"}, {"n_critic_updates", "3"},
                         {"gae_lambda", "0.9"}};

/// A synthetic env loop: observations, rewards and episode ends drawn from Rng(seed + step), so
/// two agents fed from the same step on see the same inputs. Records every action and metric.
struct Loop {
  explicit Loop(std::uint64_t s) : seed(s) {}
  std::uint64_t seed;
  int step = 0;
  std::vector<double> record;
  std::vector<std::vector<Metric>> updates;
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
        // A reward that depends on the action and the state: something to learn.
        rewards[e] = rng.Normal(0, 0.3) + (actions(0, e) > 0.5 ? 1.0 : -1.0) * obs(0, e);
        terminated[e] = rng.Uniform01() < 0.1;
        truncated[e] = rng.Uniform01() < 0.05;
      }
      if (agent.Observe({obs, actions, rewards, next, terminated, truncated})) {
        updates.push_back(agent.Update());
        for (const auto& m : updates.back()) record.push_back(m.value);
      }
      agent.Act(next.leftCols(1), true, eval);  // evaluation calls in between change nothing
      record.insert(record.end(), eval.data(), eval.data() + eval.size());
      obs = next;
    }
  }
};

double MetricValue(const std::vector<Metric>& metrics, const std::string& name) {
  for (const auto& m : metrics)
    if (m.name == name) return m.value;
  ADD_FAILURE() << "no metric " << name;
  return 0.0;
}

const Space kDiscrete = Discrete(3);
const Space kBox = Box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));

TEST_F(TrpoAgent, SameSeedSameNumbersOtherSeedOtherNumbers) {
  for (const Space& space : {kDiscrete, kBox}) {
    auto a = Make(space, 7, kSmall), b = Make(space, 7, kSmall), c = Make(space, 8, kSmall);
    Loop la(100), lb(100), lc(100);
    la.Run(*a, 8 * 4);
    lb.Run(*b, 8 * 4);
    lc.Run(*c, 8 * 4);
    EXPECT_EQ(la.record, lb.record) << Describe(space);
    EXPECT_NE(la.record, lc.record) << Describe(space);
    EXPECT_EQ(la.updates.size(), 4u);
  }
}

TEST_F(TrpoAgent, SaveThenLoadGivesTheSameNextActionsAndUpdates) {
  for (const Space& space : {kDiscrete, kBox}) {
    for (const char* sub : {"1", "3"}) {
      Settings settings = kSmall;
      settings.emplace_back("sub_sampling_factor", sub);
      auto a = Make(space, 7, settings);
      Loop loop(100);
      loop.Run(*a, 8 * 3 + 2);  // three updates, then 2 steps into the next rollout
      const auto dir = TempDir("trpo_ckpt");
      a->Save(dir);
      Loop original = loop, resumed = loop;
      original.record.clear();
      resumed.record.clear();
      original.Run(*a, 21);
      auto b = Make(space, 999, settings);
      b->Load(dir);
      const auto again = TempDir("trpo_ckpt_again");
      b->Save(again);
      EXPECT_EQ(Slurp(again / "trpo_state.bin"), Slurp(dir / "trpo_state.bin"));
      resumed.Run(*b, 21);
      EXPECT_EQ(original.record, resumed.record) << Describe(space) << " sub " << sub;
      EXPECT_GT(original.record.size(), 21u * 3 + 8);  // actions, evaluations, two updates
    }
  }
}

TEST_F(TrpoAgent, SaveWithAStepPendingResumesTheSame) {
  auto a = Make(Discrete(2), 3, kSmall);
  Loop loop(5);
  loop.Run(*a, 11);
  Eigen::MatrixXd actions;
  a->Act(loop.obs, false, actions);  // saved between Act() and Observe()
  const auto dir = TempDir("trpo_pending");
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
  la.Run(*a, 20);
  lb.Run(*b, 20);
  EXPECT_EQ(la.record, lb.record);
}

TEST_F(TrpoAgent, EveryKeptUpdateIsInsideTheTrustRegion) {
  for (const Space& space : {kDiscrete, kBox}) {
    for (const char* target : {"0.01", "0.001"}) {
      Settings settings = {{"num_envs", "2"}, {"n_steps", "64"}, {"target_kl", target}};
      auto agent = Make(space, 11, settings);
      Loop loop(3);
      loop.Run(*agent, 64 * 6);
      ASSERT_EQ(loop.updates.size(), 6u);
      int kept = 0;
      for (const auto& u : loop.updates) {
        const double kl = MetricValue(u, "losses/kl_divergence");
        EXPECT_LE(kl, std::stod(target)) << Describe(space);
        if (MetricValue(u, "losses/line_search_success") == 1.0) {
          ++kept;
          EXPECT_GT(kl, 0.0);
          EXPECT_GT(MetricValue(u, "losses/policy_objective"),
                    0.0);  // mean(A) is 0 when normalized
        }
      }
      EXPECT_GT(kept, 0) << Describe(space);
    }
  }
}

TEST_F(TrpoAgent, ActionsStayInsideTheSpace) {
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

TEST_F(TrpoAgent, LoadOfADamagedOrOtherShapedStateIsAnErrorNamingTheFile) {
  auto agent = Make(Discrete(2), 1, {{"n_steps", "16"}});
  const auto dir = TempDir("trpo_load");
  EXPECT_THROW(agent->Load(dir), Error);
  agent->Save(dir);
  const std::string bytes = Slurp(dir / "trpo_state.bin");
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  std::ofstream(dir / "trpo_state.bin", std::ios::binary) << flipped;
  try {
    agent->Load(dir);
    ADD_FAILURE() << "loaded a flipped byte";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("trpo_state.bin"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "trpo_state.bin", std::ios::binary) << bytes;
  EXPECT_THROW(Make(Discrete(2), 1, {{"n_steps", "16"}, {"hidden_sizes", "32"}})->Load(dir), Error);
  EXPECT_NO_THROW(agent->Load(dir));
}

// ---- through the command line: a real CartPole update, and bad hyperparameters ------------------

TEST(TrpoCli, CartPoleUpdatesKeepTheirKlInsideTheTrustRegion) {
  const fs::path out = testing::Scratch() / "trpo-cartpole";
  const auto o = testing::Spotter(
      "train --env cartpole --agent trpo --set agent.n_steps=512 --set agent.num_envs=2 "
      "--steps 8192 --seed 3 --eval-every 8192 --eval-episodes 1 --out '" +
      out.string() + "'");
  ASSERT_EQ(o.code, 0) << o.err;
  std::ifstream in(out / "updates.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "step,update,name,value");
  int updates = 0, kept = 0;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string step, update, name, value;
    std::getline(row, step, ',');
    std::getline(row, update, ',');
    std::getline(row, name, ',');
    std::getline(row, value, ',');
    if (name == "losses/kl_divergence") {
      ++updates;
      EXPECT_LE(std::stod(value), 0.01) << line;
      if (std::stod(value) > 0) ++kept;
    }
  }
  EXPECT_EQ(updates, 8);
  EXPECT_GT(kept, 0);
}

TEST(TrpoCli, SameSeedSameRunAndAStoppedRunResumesToTheSameNumbers) {
  // Through the trainer's checkpoint path: a run stopped mid-rollout (step 2500 of rollouts of
  // 2 x 512) and resumed writes the same CSVs as a run that never stopped, and as a second
  // uninterrupted run with the same seed; another seed differs.
  const std::string args =
      "train --env cartpole --agent trpo --set agent.n_steps=512 --set agent.num_envs=2 "
      "--set agent.norm_obs=true --steps 6144 --eval-every 2048 --eval-episodes 2 --seed 5 ";
  const fs::path whole = testing::Scratch() / "trpo-whole",
                 again = testing::Scratch() / "trpo-again",
                 parts = testing::Scratch() / "trpo-parts",
                 other = testing::Scratch() / "trpo-other";
  for (const auto& dir : {whole, again, parts, other}) fs::remove_all(dir);
  ASSERT_EQ(testing::Spotter(args + "--out '" + whole.string() + "'").code, 0);
  ASSERT_EQ(testing::Spotter(args + "--out '" + again.string() + "'").code, 0);
  ASSERT_EQ(testing::Spotter(args + "--out '" + parts.string() + "' --stop-at-step 2500").code, 3);
  const auto resumed = testing::Spotter("train --resume '" + parts.string() + "'");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  const auto o = testing::Spotter(
      "train --env cartpole --agent trpo --set agent.n_steps=512 --set agent.num_envs=2 "
      "--set agent.norm_obs=true --steps 6144 --eval-every 2048 --eval-episodes 2 --seed 6 "
      "--out '" +
      other.string() + "'");
  ASSERT_EQ(o.code, 0) << o.err;
  for (const char* csv : {"episodes.csv", "eval.csv", "updates.csv"}) {
    const std::string expected = testing::Slurp(whole / csv);
    EXPECT_GT(expected.size(), 60u) << csv;
    EXPECT_EQ(testing::Slurp(again / csv), expected) << csv;
    EXPECT_EQ(testing::Slurp(parts / csv), expected) << csv;
    if (std::string(csv) != "eval.csv") {
      EXPECT_NE(testing::Slurp(other / csv), expected) << csv;
    }
  }
}

TEST(TrpoCli, BadHyperparametersAreOneLineAndExitTwo) {
  const fs::path out = testing::Scratch() / "trpo-bad";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"agent.n_steps=0", "n_steps"},
      {"agent.target_kl=0", "target_kl"},
      {"agent.cg_damping=-1", "cg_damping"},
      {"agent.line_search_shrinking_factor=1", "line_search_shrinking_factor"},
      {"agent.cg_max_steps=0", "cg_max_steps"},
      {"agent.hidden_sizes=64,,64", "hidden_sizes"},
      {"agent.n_steps=1000000 --set agent.num_envs=4096", "n_steps * num_envs"},
  };
  for (const auto& [set, key] : cases) {
    const auto o = testing::Spotter("train --env cartpole --agent trpo --set " + set +
                                    " --steps 10 --out '" + out.string() + "'");
    EXPECT_EQ(o.code, 2) << set << ": " << o.err;
    EXPECT_EQ(testing::Lines(o.err), 1) << set << ": " << o.err;
    EXPECT_NE(o.err.find("trpo"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(key), std::string::npos) << o.err;
  }
}

}  // namespace
}  // namespace spotter
