#pragma once

#include "cart_envs.h"
#include "spotter/params.h"

namespace spotter::envs {

/// Gymnasium's InvertedDoublePendulum-v5 on ODE: a 10.47 kg capsule cart on a slider along x
/// (stops at +-0.99 m: the range +-1 less the 0.01 margin; damping 0.05) carrying two 4.20 kg,
/// 0.6 m capsule poles on unlimited hinges about y (damping 0.05), gravity (1e-5, 0, -9.81).
/// Action Box([-1], [1]) float32, times gear 500 as a force on the cart; 0.05 s per step;
/// observation float64 [x, sin q1, sin q2, cos q1, cos q2, clip(qvel, -10, 10),
/// clip(slider limit force, -10, 10)]; reward 10 while the tip is above z = 1, minus
/// 0.01 x_tip^2 + (z_tip - 2)^2 and 1e-3 q1dot^2 + 5e-3 q2dot^2; terminated when z_tip <= 1;
/// truncated at max_episode_steps (1000).
///
/// Signals "hinge_angle", "hinge2_angle" (the flex between the poles), "tip_height",
/// "cart_position"; generalized state qpos = [slider, hinge, hinge2].
class InvertedDoublePendulum final : public planar::InvertedDoublePendulumEnv {
 public:
  static ParamSchema Schema();
  explicit InvertedDoublePendulum(const ParamValues& values);
};

}  // namespace spotter::envs
