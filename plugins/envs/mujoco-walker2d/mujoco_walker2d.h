#pragma once

#include "locomotion_env.h"
#include "spotter/params.h"

namespace spotter::envs {

/// Gymnasium's Walker2d-v5 on MuJoCo: the `walker2d` env's robot, rules, signals and
/// parameters (less the ODE port's own) on the MuJoCo backend, the model generated from the same
/// description (plugins/envs/planar/robots.h), timestep and frame skip Gymnasium's.
class MujocoWalker2d final : public planar::LocomotionEnv {
 public:
  static ParamSchema Schema();
  explicit MujocoWalker2d(const ParamValues& values);
};

}  // namespace spotter::envs
