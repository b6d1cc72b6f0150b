// The acting step a2c and trpo share (ppo has its own batched path): normalize the observations,
// run the actor, choose one action per column; when training, also update the observation
// statistics and store the normalized observations and chosen actions in the rollout.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "net.h"
#include "policy.h"
#include "rollout.h"
#include "running_stats.h"
#include "spotter/rng.h"

namespace spotter::agents::common {

/// What acting needs of an agent: its network, normalization and rollout (references into it),
/// and the scratch it keeps between calls.
struct Acting {
  const NetLayout* layout = nullptr;
  const PolicySpace* space = nullptr;
  bool norm_obs = false;
  double clip_obs = 10;
  RunningMeanStd* obs_rms = nullptr;
  Rollout* rollout = nullptr;
  // Scratch. `packed` holds PackWeights() of the actor; clear `packed_valid` once the weights
  // change.
  Eigen::MatrixXf x;
  MlpTrace trace;
  std::vector<float> packed;
  bool packed_valid = false;
  Eigen::VectorXf stored;

  /// Observation normalization with the current statistics (VecNormalize: (x - mean) /
  /// sqrt(var + 1e-8) clipped to +-clip_obs), or a plain cast without it.
  void Normalize(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                 Eigen::Ref<Eigen::MatrixXf> out) const;
  /// Agent::Act() after the caller's checks of the observations' size; `num_envs` columns when
  /// training.
  void Act(const char* who, const float* params, int num_envs, Rng& rng,
           const Eigen::MatrixXd& observations, bool deterministic, Eigen::MatrixXd& actions);
};

}  // namespace spotter::agents::common
