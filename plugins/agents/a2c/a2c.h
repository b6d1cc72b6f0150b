// The A2C agent (plugin "a2c"). Torch-free: the network, its passes, the optimizers, GAE, the
// running statistics and the state file are plugins/agents/common's (shared with ppo).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "acting.h"
#include "adam.h"
#include "net.h"
#include "policy.h"
#include "rmsprop.h"
#include "rollout.h"
#include "running_stats.h"
#include "spotter/agent.h"
#include "spotter/params.h"
#include "spotter/rng.h"
#include "state_file.h"

namespace spotter::agents {
namespace a2c {

/// The loss coefficients, with Stable-Baselines3's names.
struct LossConfig {
  double ent_coef = 0.0;
  double vf_coef = 0.5;
  bool normalize_advantage = false;
};

/// The rollout as the loss sees it; column (or entry) j is sample j.
struct Batch {
  Eigen::MatrixXf obs;         ///< Normalized observations, (features x N).
  Eigen::MatrixXf actions;     ///< Action indices from 0 (1 x N, Discrete) or unclipped samples.
  Eigen::VectorXf advantages;  ///< Advantages (GAE, or n-step with gae_lambda 1).
  Eigen::VectorXf returns;     ///< Advantages plus values.
};

/// What SB3 logs of an update.
struct LossStats {
  double policy_loss = 0.0;
  double value_loss = 0.0;
  double entropy = 0.0;
};

/// The A2C loss of Stable-Baselines3's A2C.train(),
///
///     L = -mean(A log pi(a|s)) + vf_coef mean((R - V(s))^2) - ent_coef mean(H(pi(.|s)))
///
/// (A normalized first when normalize_advantage), and its gradient by a hand-written backward
/// pass, written into `grads` (layout.size entries, overwritten). Keeps work matrices in `work`.
struct Work {
  common::MlpTrace actor, critic;
  Eigen::MatrixXf d_actor, d_critic;
  std::vector<Eigen::MatrixXf> scratch;
};
LossStats Gradient(const common::NetLayout& layout, const float* params, const Batch& batch,
                   const LossConfig& config, float* grads, Work& work);

}  // namespace a2c

/// Synchronous advantage actor-critic (Mnih et al. 2016, "Asynchronous Methods for Deep
/// Reinforcement Learning", its synchronous variant) as Stable-Baselines3's A2C implements it:
/// separate actor and critic MLPs (SB3's default MlpPolicy, orthogonal init), a Categorical
/// policy for Discrete actions and a diagonal Gaussian with a state-independent log-std for Box
/// actions, rollouts of n_steps steps of num_envs env instances, n-step returns or GAE with
/// time-limit bootstrapping, one gradient step per rollout on the whole rollout (policy
/// gradient, value regression, entropy bonus), global gradient clipping, RMSprop or Adam with a
/// constant or linearly decaying learning rate, and optional VecNormalize-like running
/// observation normalization and reward scaling. Every random draw comes from one spotter::Rng
/// seeded by Initialize().
class A2c final : public Agent {
 public:
  static ParamSchema Schema();
  /// @throws ParamError for a bad hidden_sizes or too large a rollout.
  explicit A2c(const ParamValues& values);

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
  /// The learning rate of the update about to be made.
  double LearningRate() const;
  /// Load()'s part: the shape the state was saved with must be this agent's.
  void CheckShape(common::Reader& rd) const;

  // Parameters.
  const int num_envs_;
  const int n_steps_;
  const double learning_rate_;
  const bool linear_lr_;
  const double gamma_;
  const double gae_lambda_;
  const a2c::LossConfig loss_;
  const double max_grad_norm_;
  const bool rms_prop_;
  const double rms_prop_alpha_;
  const double rms_prop_eps_;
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
  std::int64_t total_steps_ = 0;  ///< For the linear schedule; 0 when unknown.
  common::NetLayout layout_;
  Eigen::VectorXf params_, grads_;
  common::RmsProp rms_prop_state_;
  common::Adam adam_;
  Rng rng_;
  common::RunningMeanStd obs_rms_;
  common::RewardScaler reward_scaler_;
  std::int64_t update_ = 0;  ///< Updates done.
  common::Rollout rollout_;

  // Work space.
  a2c::Work work_;
  common::MlpTrace value_trace_;
  common::Acting acting_;  ///< The acting step and its scratch (agents/common/acting.h).
  Eigen::MatrixXf x_;
  Eigen::VectorXf values_, next_values_;
  a2c::Batch batch_;
};

}  // namespace spotter::agents
