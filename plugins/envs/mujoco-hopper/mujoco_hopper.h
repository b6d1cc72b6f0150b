#pragma once

#include "locomotion_env.h"
#include "spotter/params.h"

namespace spotter::envs {

/// Gymnasium's Hopper-v5 on MuJoCo: the `hopper` env's robot, rules, signals and
/// parameters (less the ODE port's own) on the MuJoCo backend, the model generated from the same
/// description (plugins/envs/planar/robots.h), timestep and frame skip Gymnasium's.
class MujocoHopper final : public planar::LocomotionEnv {
 public:
  static ParamSchema Schema();
  explicit MujocoHopper(const ParamValues& values);
};

}  // namespace spotter::envs
