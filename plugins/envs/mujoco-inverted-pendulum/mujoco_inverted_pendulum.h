#pragma once

#include "cart_envs.h"
#include "spotter/params.h"

namespace spotter::envs {

/// Gymnasium's InvertedPendulum-v5 on MuJoCo: the `inverted-pendulum` env's robot, rules, signals
/// and parameters (less the ODE port's substeps) on the MuJoCo backend, the model generated from
/// the same description (plugins/envs/planar/robots.h), timestep and frame skip Gymnasium's.
class MujocoInvertedPendulum final : public planar::InvertedPendulumEnv {
 public:
  static ParamSchema Schema();
  explicit MujocoInvertedPendulum(const ParamValues& values);
};

}  // namespace spotter::envs
