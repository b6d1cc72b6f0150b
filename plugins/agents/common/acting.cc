#include "acting.h"

namespace spotter::agents::common {

void Acting::Normalize(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                       Eigen::Ref<Eigen::MatrixXf> out) const {
  if (!norm_obs) {
    out = observations.cast<float>();
    return;
  }
  NormalizeObservations(observations, *obs_rms, clip_obs, out);
}

void Acting::Act(const char* who, const float* params, int num_envs, Rng& rng,
                 const Eigen::MatrixXd& observations, bool deterministic,
                 Eigen::MatrixXd& actions) {
  const Eigen::Index cols = observations.cols();
  if (!deterministic) rollout->CheckTrainingAct(who, cols);
  // Training: update the observation statistics with this step's observations, then normalize
  // them into the rollout slot of this step. Evaluation: frozen statistics, nothing stored.
  if (!deterministic && norm_obs) obs_rms->Update(observations);
  const Eigen::Index first = rollout->first();
  x.resize(observations.rows(), cols);
  Normalize(observations, x);
  if (!deterministic) rollout->obs.middleCols(first, num_envs) = x;
  if (!packed_valid) {
    PackWeights(layout->actor, params, packed);
    packed_valid = true;
  }
  MlpForward(layout->actor, params, x, trace, packed.data());
  const Eigen::Index action_rows = space->discrete ? 1 : layout->actor.outputs();
  actions.resize(action_rows, cols);
  stored.resize(action_rows);
  const float* log_std = space->discrete ? nullptr : params + layout->log_std;
  for (Eigen::Index j = 0; j < cols; ++j) {
    auto slot = deterministic ? Eigen::Ref<Eigen::VectorXf>(stored)
                              : Eigen::Ref<Eigen::VectorXf>(rollout->actions.col(first + j));
    ChooseAction(trace.output.col(j), log_std, *space, deterministic, rng, slot, actions.col(j));
  }
  if (!deterministic) rollout->Proposed(actions);
}

}  // namespace spotter::agents::common
