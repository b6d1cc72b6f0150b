#include "mujoco_inverted_pendulum.h"

#include "mujoco_model.h"
#include "robots.h"
#include "spotter/plugin.h"

namespace spotter::envs {

ParamSchema MujocoInvertedPendulum::Schema() { return planar::InvertedPendulumEnv::Schema(); }

MujocoInvertedPendulum::MujocoInvertedPendulum(const ParamValues& values)
    : InvertedPendulumEnv("env 'mujoco-inverted-pendulum'", "mujoco-inverted-pendulum/1",
                          mujoco_support::MakeMujocoPhysics,
                          planar::InvertedPendulumModel().mujoco.frame_skip, values) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(
    spotter::envs::MujocoInvertedPendulum, kEnv, "mujoco-inverted-pendulum", "1.0.0",
    "Gymnasium InvertedPendulum-v5 (balance a pole on a forced cart) simulated on MuJoCo")
