#include "mujoco_inverted_double_pendulum.h"

#include "mujoco_model.h"
#include "robots.h"
#include "spotter/plugin.h"

namespace spotter::envs {

ParamSchema MujocoInvertedDoublePendulum::Schema() {
  return planar::InvertedDoublePendulumEnv::Schema();
}

MujocoInvertedDoublePendulum::MujocoInvertedDoublePendulum(const ParamValues& values)
    : InvertedDoublePendulumEnv("env 'mujoco-inverted-double-pendulum'",
                                "mujoco-inverted-double-pendulum/1",
                                mujoco_support::MakeMujocoPhysics,
                                planar::InvertedDoublePendulumModel().mujoco.frame_skip, values) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::MujocoInvertedDoublePendulum, kEnv, "mujoco-inverted-double-pendulum",
               "1.0.0",
               "Gymnasium InvertedDoublePendulum-v5 (balance two stacked poles on a forced cart) "
               "simulated on MuJoCo")
