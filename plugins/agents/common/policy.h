// Acting with the actor's outputs: a Categorical policy over logits (Discrete actions) or a
// diagonal Gaussian with a state-independent log-std (Box actions), as CleanRL's and
// Stable-Baselines3's actor-critics act. Torch-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "spotter/agent.h"
#include "spotter/rng.h"

namespace spotter::agents::common {

/// The action space as the policy sees it.
struct PolicySpace {
  bool discrete = true;
  std::int64_t discrete_start = 0;  ///< Discrete: the first action's value.
  Eigen::VectorXd low, high;        ///< Box: the bounds the returned action is clipped to.
};

/// What an actor-critic takes from an agent's spaces: `space`, the Box observation's size and the
/// actor's outputs (Discrete: one logit per action; Box: one mean per entry).
struct SpaceSizes {
  PolicySpace space;
  int observation = 0, outputs = 0;
};
/// @throws CompatibilityError naming `who` for an observation space that is not a Box, or an
/// empty observation or action space.
SpaceSizes ReadSpaces(const std::string& who, const AgentSetup& setup);

/// The action for actor output `out` (logits, or the Gaussian mean with `log_std`, one entry per
/// action entry): the mode when `deterministic`, else a draw from `rng` (Categorical: an
/// inverse-CDF draw from softmax(logits); Gaussian: mu + sigma N(0, 1)). Writes the action into
/// `action` (the Gaussian sample clipped to the Box), the sample into `stored` (index from 0, or
/// the unclipped value) and returns its log-probability (0 when deterministic).
double ChooseAction(const Eigen::Ref<const Eigen::VectorXf>& out, const float* log_std,
                    const PolicySpace& space, bool deterministic, Rng& rng,
                    Eigen::Ref<Eigen::VectorXf> stored, Eigen::Ref<Eigen::VectorXd> action);

}  // namespace spotter::agents::common
