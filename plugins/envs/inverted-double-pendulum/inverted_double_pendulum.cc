#include "inverted_double_pendulum.h"

#include "planar_model.h"
#include "spotter/plugin.h"

namespace spotter::envs {

ParamSchema InvertedDoublePendulum::Schema() {
  return planar::InvertedDoublePendulumEnv::Schema()
      .Int("substeps", 10, "", "ODE dWorldStep calls per 0.05 s step (MuJoCo: 5 RK4 steps)")
      .Range(1, 1000);
}

InvertedDoublePendulum::InvertedDoublePendulum(const ParamValues& values)
    : InvertedDoublePendulumEnv("env 'inverted-double-pendulum'", "inverted-double-pendulum/3",
                                ode_support::MakeOdePhysics,
                                static_cast<int>(values.GetInt("substeps")), values) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::InvertedDoublePendulum, kEnv, "inverted-double-pendulum", "3.0.0",
               "Gymnasium InvertedDoublePendulum-v5 (balance two stacked poles on a forced cart) "
               "simulated on ODE")
