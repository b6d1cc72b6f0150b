#pragma once

#include "cart_envs.h"
#include "spotter/params.h"

namespace spotter::envs {

/// Gymnasium's InvertedPendulum-v5 on ODE: a 10.47 kg capsule cart on a slider along x
/// (range +-1 m, damping 1) and a 5.02 kg capsule pole on a hinge about y at the cart's centre
/// (range +-90 deg, damping 1), the pole tilted 1 mm in x as in the XML. Action Box([-3], [3])
/// float32, times gear 100 as a force on the cart; observation float64 [x, theta, x_dot,
/// theta_dot] (theta > 0 leans the pole toward +x); 0.04 s per step; reward 1 while
/// |theta| <= 0.2, 0 on the terminating step; terminated when |theta| > 0.2 rad or an entry is
/// not finite; truncated at max_episode_steps (1000).
///
/// Signals "pole_angle", "cart_position", "cart_velocity", "pole_angular_velocity"; generalized
/// state qpos = [slider, hinge]. Not copyable; one thread at a time.
class InvertedPendulum final : public planar::InvertedPendulumEnv {
 public:
  static ParamSchema Schema();
  explicit InvertedPendulum(const ParamValues& values);
};

}  // namespace spotter::envs
