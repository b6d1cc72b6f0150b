#include "mujoco_hopper.h"

#include "mujoco_model.h"
#include "robots.h"
#include "spotter/plugin.h"

namespace spotter::envs {
namespace {

planar::LocomotionSpec Spec(const ParamValues& v) {
  planar::LocomotionSpec s = planar::HopperSpec(v);
  s.who = "env 'mujoco-hopper'";
  s.tag = "mujoco-hopper/1";
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  return s;
}

}  // namespace

ParamSchema MujocoHopper::Schema() {
  return planar::HopperSchema()
      .Int("substeps", planar::HopperModel().mujoco.frame_skip, "",
           "MuJoCo RK4 steps per 0.008 s step (Gymnasium's frame_skip: 4 of 2 ms); more give a "
           "finer reference")
      .Range(1, 1000);
}

MujocoHopper::MujocoHopper(const ParamValues& values)
    : LocomotionEnv(Spec(values), mujoco_support::MakeMujocoPhysics) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::MujocoHopper, kEnv, "mujoco-hopper", "1.0.0",
               "Gymnasium Hopper-v5 (hop forward on one leg without falling) simulated on MuJoCo")
