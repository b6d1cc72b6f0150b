// The on-policy rollout buffer of the actor-critic agents (a2c, ppo, trpo): what a training Act()
// stores, what Observe() checks and stores (the scaled reward, the episode ends, the observation
// to bootstrap from), V(s_t) and V(s'_t) for GAE, and the buffer's part of the state file.
// Torch-free.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "net.h"
#include "running_stats.h"
#include "spotter/agent.h"
#include "spotter/error.h"
#include "spotter/rng.h"
#include "state_file.h"

namespace spotter::agents::common {

/// VecNormalize's (and Gymnasium NormalizeReward's) reward scaling: G = gamma G + r per env
/// instance, the running variance of G over all of them, r / sqrt(var + 1e-8) clipped to
/// [-clip, clip]; G restarts after each episode's last step. Off: rewards pass unchanged.
struct RewardScaler {
  bool enabled = false;
  double gamma = 0.99;
  double clip = 10.0;
  RunningMeanStd rms;          ///< Of the discounted return.
  Eigen::VectorXd discounted;  ///< G per env instance.

  void Reset(int num_envs) {
    rms.Reset(1);
    discounted = Eigen::VectorXd::Zero(num_envs);
  }
  /// Merges one step's rewards into the statistics; returns the scale of this step.
  double Observe(const Eigen::VectorXd& rewards) {
    if (!enabled) return 1.0;
    discounted = discounted * gamma + rewards;
    rms.Update(discounted.transpose());
    return 1.0 / std::sqrt(rms.var[0] + 1e-8);
  }
  double Scale(double reward, double scale) const {
    return enabled ? std::clamp(reward * scale, -clip, clip) : reward;
  }
};

/// The rollout of `num_steps` steps of `num_envs` env instances; entry (t, e) sits at column or
/// index t * num_envs + e.
struct Rollout {
  Eigen::MatrixXf obs;            ///< Normalized observations acted on, (features x N).
  Eigen::MatrixXf actions;        ///< Action indices (1 x N) or *unclipped* Gaussian samples.
  Eigen::VectorXf rewards;        ///< Training rewards, scaled when the scaler is on.
  Eigen::MatrixXf bootstrap_obs;  ///< Normalized s' where V(s') comes from outside the rollout.
  std::vector<std::uint8_t> terminated, truncated;
  int step = 0;              ///< Steps stored, 0..num_steps.
  bool pending = false;      ///< A training Act() filled slot `step`, awaiting Observe().
  Eigen::MatrixXd proposed;  ///< What that Act() returned, to check Observe() against.
  int num_steps = 0;
  int num_envs = 0;

  /// An empty rollout of this shape.
  void Reset(Eigen::Index obs_size, Eigen::Index action_rows, int steps, int envs) {
    num_steps = steps;
    num_envs = envs;
    const Eigen::Index n = size();
    obs = Eigen::MatrixXf::Zero(obs_size, n);
    actions = Eigen::MatrixXf::Zero(action_rows, n);
    rewards = Eigen::VectorXf::Zero(n);
    bootstrap_obs = Eigen::MatrixXf::Zero(obs_size, n);
    terminated.assign(n, 0);
    truncated.assign(n, 0);
    step = 0;
    pending = false;
    proposed = Eigen::MatrixXd::Zero(action_rows, envs);
  }
  Eigen::Index size() const { return Eigen::Index{num_steps} * num_envs; }
  bool full() const { return step == num_steps; }
  /// The first column of the current step's slot.
  Eigen::Index first() const { return Eigen::Index{step} * num_envs; }

  /// @throws ContractError unless a training Act() of `cols` columns may fill the next slot.
  void CheckTrainingAct(const std::string& who, Eigen::Index cols) const {
    if (cols != num_envs) {
      throw ContractError(who + ": a training Act() needs one column per env instance (" +
                          std::to_string(num_envs) + "), got " + std::to_string(cols));
    }
    if (full()) throw ContractError(who + ": Act() on a full rollout; call Update() first");
  }
  /// After a training Act() stored its slot: what it returned, for Observe() to check.
  void Proposed(const Eigen::MatrixXd& actions_returned) {
    proposed = actions_returned;
    pending = true;
  }

  /// Observe(): checks `batch` against the pending Act(), stores the rewards (scaled by
  /// `scaler`) and the episode ends, and, on a truncated step and for every unfinished episode
  /// at the rollout's last step, the observation to bootstrap from, normalized by
  /// `normalize(column, out)` with this step's statistics. Returns whether the rollout is full.
  template <class Normalize>
  bool Observe(const std::string& who, const TransitionBatch& batch, RewardScaler& scaler,
               Normalize&& normalize) {
    const Eigen::Index e_count = num_envs;
    if (batch.next_observations.cols() != e_count || batch.rewards.size() != e_count ||
        batch.terminated.size() != std::size_t(e_count) ||
        batch.truncated.size() != std::size_t(e_count) ||
        batch.next_observations.rows() != obs.rows()) {
      throw ContractError(who + ": Observe() needs one column per env instance (" +
                          std::to_string(num_envs) + ") of the observation size");
    }
    if (!pending) throw ContractError(who + ": Observe() without a training Act() before it");
    if (batch.actions != proposed) {
      throw ContractError(who +
                          ": Observe() got other actions than the last training Act() proposed");
    }
    const Eigen::Index start = first();
    const double scale = scaler.Observe(batch.rewards);
    for (Eigen::Index e = 0; e < e_count; ++e) {
      const Eigen::Index i = start + e;
      const bool term = batch.terminated[e], trunc = batch.truncated[e];
      rewards[i] = static_cast<float>(scaler.Scale(batch.rewards[e], scale));
      terminated[i] = term;
      truncated[i] = trunc;
      if (term || trunc) scaler.discounted[e] = 0.0;
      // A truncated episode bootstraps from its final observation (SB3 adds gamma V(final) to
      // the reward); at the rollout's last step every unfinished episode bootstraps from the
      // observation it continues from.
      if (!term && (trunc || step == num_steps - 1))
        normalize(batch.next_observations.col(e), bootstrap_obs.col(i));
    }
    pending = false;
    ++step;
    return full();
  }

  /// V(s_t) of the rollout into `values` and V(s'_t) into `next_values` (`trace` and `x` are
  /// work space): inside an episode V(s_{t+1}); from the bootstrap observation
  /// for the truncated steps and the last step's unfinished ones; 0 after a termination.
  void Values(const Mlp& critic, const float* params, MlpTrace& trace, Eigen::MatrixXf& x,
              Eigen::VectorXf& values, Eigen::VectorXf& next_values) const {
    const Eigen::Index n = size();
    MlpForward(critic, params, obs, trace);
    values = trace.output.row(0).transpose();
    next_values = Eigen::VectorXf::Zero(n);
    std::vector<Eigen::Index> outside;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (terminated[i]) continue;
      if (!truncated[i] && i + num_envs < n) {
        next_values[i] = values[i + num_envs];
      } else {
        outside.push_back(i);
      }
    }
    if (outside.empty()) return;
    x.resize(obs.rows(), Eigen::Index(outside.size()));
    for (std::size_t k = 0; k < outside.size(); ++k)
      x.col(Eigen::Index(k)) = bootstrap_obs.col(outside[k]);
    MlpForward(critic, params, x, trace);
    for (std::size_t k = 0; k < outside.size(); ++k)
      next_values[outside[k]] = trace.output(0, Eigen::Index(k));
  }

  /// The buffer as it stands, a pending step included.
  void Write(Writer& w) const {
    w.Put(step);
    w.Put(pending);
    w.PutMatrix(obs);
    w.PutMatrix(actions);
    w.PutMatrix(rewards);
    w.PutMatrix(bootstrap_obs);
    w.PutArray(terminated.data(), terminated.size());
    w.PutArray(truncated.data(), truncated.size());
    w.PutMatrix(proposed);
  }
  /// What Write() wrote, for a buffer of this one's shape; @throws Error (through `rd`).
  Rollout Read(Reader& rd) const {
    Rollout r = *this;
    r.step = rd.Get<int>();
    r.pending = rd.Get<bool>();
    if (r.step < 0 || r.step > num_steps) rd.Fail("its rollout step is out of range");
    const Eigen::Index n = size();
    rd.GetMatrix(r.obs, obs.rows(), n);
    rd.GetMatrix(r.actions, actions.rows(), n);
    rd.GetMatrix(r.rewards, n, 1);
    rd.GetMatrix(r.bootstrap_obs, obs.rows(), n);
    rd.GetArray(r.terminated.data(), r.terminated.size());
    rd.GetArray(r.truncated.data(), r.truncated.size());
    rd.GetMatrix(r.proposed, proposed.rows(), num_envs);
    return r;
  }
};

/// The generator's state, field by field (no padding bytes in the file).
inline void PutRng(Writer& w, const Rng& rng) {
  const Rng::State st = rng.state();
  for (std::uint64_t word : st.s) w.Put(word);
  w.Put(st.spare_normal);
  w.Put(st.has_spare_normal);
}
inline Rng::State GetRng(Reader& rd) {
  Rng::State st{};
  for (std::uint64_t& word : st.s) word = rd.Get<std::uint64_t>();
  st.spare_normal = rd.Get<double>();
  st.has_spare_normal = rd.Get<bool>();
  return st;
}

/// Running statistics, as the state files hold them (mean, var, count).
inline void PutStats(Writer& w, const RunningMeanStd& rms) {
  w.PutMatrix(rms.mean);
  w.PutMatrix(rms.var);
  w.Put(rms.count);
}
inline RunningMeanStd GetStats(Reader& rd, Eigen::Index size) {
  RunningMeanStd rms;
  rd.GetMatrix(rms.mean, size, 1);
  rd.GetMatrix(rms.var, size, 1);
  rms.count = rd.Get<double>();
  return rms;
}

/// Explained variance of `values` as predictors of `returns`: 1 - Var(R - V) / Var(R), 0 when
/// Var(R) = 0.
inline double ExplainedVariance(const Eigen::VectorXf& returns, const Eigen::VectorXf& values) {
  const Eigen::ArrayXd ret = returns.cast<double>().array(), val = values.cast<double>().array();
  const double var_y = (ret - ret.mean()).square().mean();
  const Eigen::ArrayXd diff = ret - val;
  return var_y > 0 ? 1.0 - (diff - diff.mean()).square().mean() / var_y : 0.0;
}

}  // namespace spotter::agents::common
