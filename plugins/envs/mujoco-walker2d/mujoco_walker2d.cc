#include "mujoco_walker2d.h"

#include "mujoco_model.h"
#include "robots.h"
#include "spotter/plugin.h"

namespace spotter::envs {
namespace {

planar::LocomotionSpec Spec(const ParamValues& v) {
  planar::LocomotionSpec s = planar::Walker2dSpec(v);
  s.who = "env 'mujoco-walker2d'";
  s.tag = "mujoco-walker2d/1";
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  return s;
}

}  // namespace

ParamSchema MujocoWalker2d::Schema() {
  return planar::Walker2dSchema()
      .Int("substeps", planar::Walker2dModel().mujoco.frame_skip, "",
           "MuJoCo RK4 steps per 0.008 s step (Gymnasium's frame_skip: 4 of 2 ms); more give a "
           "finer reference")
      .Range(1, 1000);
}

MujocoWalker2d::MujocoWalker2d(const ParamValues& values)
    : LocomotionEnv(Spec(values), mujoco_support::MakeMujocoPhysics) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(
    spotter::envs::MujocoWalker2d, kEnv, "mujoco-walker2d", "1.0.0",
    "Gymnasium Walker2d-v5 (walk forward on two legs without falling) simulated on MuJoCo")
