// Acting with the actor's outputs: a Categorical policy over logits (Discrete actions) or a
// diagonal Gaussian with a state-independent log-std (Box actions), as CleanRL's and
// Stable-Baselines3's actor-critics act. Torch-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "spotter/rng.h"

namespace spotter::agents::common {

/// The action space as the policy sees it.
struct PolicySpace {
  bool discrete = true;
  std::int64_t discrete_start = 0;  ///< Discrete: the first action's value.
  Eigen::VectorXd low, high;        ///< Box: the bounds the returned action is clipped to.
};

/// The action for actor output `out` (logits, or the Gaussian mean with `log_std`, one entry per
/// action entry): the mode when `deterministic`, else a draw from `rng` (Categorical: an
/// inverse-CDF draw from softmax(logits); Gaussian: mu + sigma N(0, 1)). Writes the action into
/// `action` (the Gaussian sample clipped to the Box), the sample into `stored` (index from 0, or
/// the unclipped value) and returns its log-probability (0 when deterministic).
double ChooseAction(const Eigen::Ref<const Eigen::VectorXf>& out, const float* log_std,
                    const PolicySpace& space, bool deterministic, Rng& rng,
                    Eigen::Ref<Eigen::VectorXf> stored, Eigen::Ref<Eigen::VectorXd> action);

}  // namespace spotter::agents::common
