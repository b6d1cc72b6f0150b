// The TRPO agent (plugin "trpo"). Torch-free: the network, its passes (the forward-mode one
// too), Adam, GAE, the running statistics, the rollout buffer and the state file are
// plugins/agents/common's (shared with a2c and ppo); this header holds what is TRPO's own.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "acting.h"
#include "adam.h"
#include "net.h"
#include "policy.h"
#include "rollout.h"
#include "running_stats.h"
#include "spotter/agent.h"
#include "spotter/params.h"
#include "spotter/rng.h"

namespace spotter::agents {
namespace trpo {

/// Conjugate gradient (Hestenes & Stiefel 1952) for A x = b with A symmetric positive definite,
/// given only x -> A x, as sb3-contrib's conjugate_gradient_solver: from x = 0, at most
/// `max_iter` iterations, stopping early once the squared residual is below `residual_tol`.
Eigen::VectorXd ConjugateGradient(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& a,
                                  const Eigen::VectorXd& b, int max_iter,
                                  double residual_tol = 1e-10);

/// The policy step's settings, with sb3-contrib's names.
struct StepConfig {
  int cg_max_steps = 15;
  double cg_damping = 0.1;
  double line_search_shrinking_factor = 0.8;
  int line_search_max_iter = 10;
  double target_kl = 0.01;
};

/// The samples the policy step sees; column (or entry) j is sample j.
struct PolicyBatch {
  Eigen::MatrixXf obs;         ///< Normalized observations, (features x M).
  Eigen::MatrixXf actions;     ///< Action indices from 0 (1 x M, Discrete) or unclipped samples.
  Eigen::VectorXf advantages;  ///< As the surrogate uses them (normalized already, if at all).
};

/// What the policy step did.
struct StepResult {
  double objective_before = 0.0;  ///< mean(A), the surrogate at the old policy (ratio 1).
  double objective = 0.0;         ///< The surrogate of the kept parameters.
  double kl = 0.0;                ///< mean KL(new || old) of the kept parameters (0: no step).
  double full_step_kl = 0.0;      ///< mean KL of the first (largest) step tried.
  double step_size = 0.0;         ///< sqrt(2 target_kl / s^T (F + damping) s).
  int tries = 0;                  ///< Line-search steps evaluated.
  bool accepted = false;          ///< A step was kept; else the parameters are unchanged.
};

/// The actor's side of one TRPO update on a fixed batch, at the parameters `params` (the actor's
/// layers and the log-std: [0, layout.critic's first offset) of the flat buffer):
///
/// - the surrogate L(theta) = mean(A exp(log pi_theta(a|s) - log pi_old(a|s))) and its gradient
///   g = mean(A grad log pi) at theta_old, by the hand-written backward pass;
/// - Fisher-vector products F v + damping v, where F is the Hessian of the mean
///   KL(pi_theta || pi_old) at theta_old, computed exactly as J^T M J v: the forward-mode pass
///   (J v, net.h MlpJvp), the Fisher of the distribution on the actor's outputs (Categorical
///   logits: diag(p) - p p^T; Gaussian mean: 1 / sigma^2; log-std: 2), the backward pass (J^T);
/// - the search direction s = (F + damping)^-1 g by conjugate gradient, the largest step
///   beta = sqrt(2 target_kl / s^T (F + damping) s), and a backtracking line search over
///   theta_old + beta c^k s (c the shrinking factor) that keeps the first step whose surrogate
///   is above L(theta_old) and whose mean KL is at most target_kl, else restores theta_old.
class PolicyStep {
 public:
  PolicyStep(const common::NetLayout& layout, const PolicyBatch& batch);

  /// Number of parameters the step moves.
  std::int64_t size() const { return actor_size_; }
  /// g, at the parameters given to Reset().
  const Eigen::VectorXd& gradient() const { return gradient_; }
  /// F v + damping v at the parameters given to Reset().
  Eigen::VectorXd FisherVector(const Eigen::VectorXd& v, double damping);
  /// The surrogate and the mean KL(pi_params || pi_old) at `params`.
  void Evaluate(const float* params, double& objective, double& kl);

  /// Makes `params` the old policy: its outputs, log-probabilities and the gradient g.
  void Reset(const float* params);
  /// The whole step: writes the kept parameters into `params` (those of Reset()).
  StepResult Run(float* params, const StepConfig& config);

 private:
  const common::NetLayout& layout_;
  const PolicyBatch& batch_;
  std::int64_t actor_size_ = 0;
  std::vector<float> old_params_;
  Eigen::MatrixXd old_out_;      ///< Old logits or means, (A x M).
  Eigen::VectorXd old_log_std_;  ///< Box only.
  Eigen::VectorXd old_logp_;     ///< log pi_old(a_j|s_j).
  Eigen::MatrixXd old_logsm_;    ///< Discrete: log-softmax of the old logits.
  Eigen::MatrixXd old_p_;        ///< Discrete: softmax of the old logits.
  Eigen::VectorXd gradient_;
  common::MlpTrace trace_, eval_trace_;
  Eigen::MatrixXf d_out_;
  std::vector<float> tangent_, back_;
  std::vector<Eigen::MatrixXf> scratch_, jvp_scratch_;
};

}  // namespace trpo

/// Trust Region Policy Optimization (Schulman et al. 2015, "Trust Region Policy Optimization",
/// the practical algorithm of its section 6 with the single-path estimator) as sb3-contrib's
/// TRPO implements it: separate actor and critic MLPs (SB3's MlpPolicy, orthogonal init), a
/// Categorical policy for Discrete actions and a diagonal Gaussian with a state-independent
/// log-std for Box actions, rollouts of n_steps steps of num_envs env instances, GAE with
/// time-limit bootstrapping, one natural-gradient step of the actor per rollout (trpo::PolicyStep)
/// and n_critic_updates epochs of Adam on minibatches of the critic's squared error, and
/// optional VecNormalize-like observation normalization and reward scaling. Every random draw
/// comes from one spotter::Rng seeded by Initialize().
class Trpo final : public Agent {
 public:
  static ParamSchema Schema();
  /// @throws ParamError for a bad hidden_sizes or too large a rollout.
  explicit Trpo(const ParamValues& values);

  // Agent.
  void Initialize(const AgentSetup& setup) override;
  int num_envs() const override { return num_envs_; }
  void Act(const Eigen::MatrixXd& observations, bool deterministic,
           Eigen::MatrixXd& actions) override;
  bool Observe(const TransitionBatch& batch) override;
  std::vector<Metric> Update() override;
  void Save(const std::filesystem::path& dir) const override;
  void Load(const std::filesystem::path& dir) override;

 private:
  void RequireInitialized(const char* call) const;
  /// n_critic_updates epochs of Adam on minibatches of mean((V - R)^2); returns its mean.
  double FitCritic(const Eigen::VectorXf& returns);
  /// Load()'s part: the shape the state was saved with must be this agent's.
  void CheckShape(common::Reader& rd) const;

  // Parameters.
  const int num_envs_;
  const int n_steps_;
  const int batch_size_;
  const double learning_rate_;
  const double gamma_;
  const double gae_lambda_;
  const trpo::StepConfig step_;
  const int n_critic_updates_;
  const bool normalize_advantage_;
  const int sub_sampling_factor_;
  const double adam_eps_;
  const bool norm_obs_;
  const bool norm_reward_;
  const double clip_obs_;
  const double clip_reward_;
  const std::vector<int> hidden_;
  const common::Activation activation_;
  const double init_log_std_;
  const common::Init init_;

  // Set by Initialize().
  bool initialized_ = false;
  int obs_size_ = 0;
  common::PolicySpace space_;
  common::NetLayout layout_;
  std::int64_t critic_offset_ = 0;  ///< The critic's first parameter; the actor's come before.
  Eigen::VectorXf params_, grads_;
  common::Adam critic_adam_;  ///< Over the critic's parameters only.
  Rng rng_;
  common::RunningMeanStd obs_rms_;
  common::RewardScaler reward_scaler_;
  std::int64_t update_ = 0;  ///< Updates done.
  common::Rollout rollout_;

  // Work space.
  common::MlpTrace value_trace_;
  common::Acting acting_;  ///< The acting step and its scratch (agents/common/acting.h).
  Eigen::MatrixXf x_, d_critic_;
  Eigen::VectorXf values_, next_values_;
  std::vector<Eigen::MatrixXf> scratch_;
  trpo::PolicyBatch policy_batch_;
};

}  // namespace spotter::agents
