#include "inverted_pendulum.h"

#include "planar_model.h"
#include "spotter/plugin.h"

namespace spotter::envs {

ParamSchema InvertedPendulum::Schema() {
  return planar::InvertedPendulumEnv::Schema()
      .Int("substeps", 8, "", "ODE dWorldStep calls per 0.04 s step (MuJoCo: 2 RK4 steps)")
      .Range(1, 1000);
}

InvertedPendulum::InvertedPendulum(const ParamValues& values)
    : InvertedPendulumEnv("env 'inverted-pendulum'", "inverted-pendulum/3",
                          ode_support::MakeOdePhysics, static_cast<int>(values.GetInt("substeps")),
                          values) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::InvertedPendulum, kEnv, "inverted-pendulum", "3.0.0",
               "Gymnasium InvertedPendulum-v5 (balance a pole on a forced cart) simulated on ODE")
