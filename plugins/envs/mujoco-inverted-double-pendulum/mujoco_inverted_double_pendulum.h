#pragma once

#include "cart_envs.h"
#include "spotter/params.h"

namespace spotter::envs {

/// Gymnasium's InvertedDoublePendulum-v5 on MuJoCo: the `inverted-double-pendulum` env's robot,
/// rules, signals and parameters (less the ODE port's substeps) on the MuJoCo backend, the model
/// generated from the same description (plugins/envs/planar/robots.h), timestep and frame skip
/// Gymnasium's.
class MujocoInvertedDoublePendulum final : public planar::InvertedDoublePendulumEnv {
 public:
  static ParamSchema Schema();
  explicit MujocoInvertedDoublePendulum(const ParamValues& values);
};

}  // namespace spotter::envs
