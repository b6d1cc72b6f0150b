#include "walker2d.h"

#include "ode_support.h"
#include "planar_model.h"
#include "robots.h"
#include "spotter/plugin.h"

namespace spotter::envs {
namespace {

planar::LocomotionSpec Spec(const ParamValues& v) {
  planar::LocomotionSpec s = planar::Walker2dSpec(v);
  s.who = "env 'walker2d'";
  s.tag = "walker2d/3";  // 2: MuJoCo-matched limits; 3: and MuJoCo's contact impedance
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  return s;
}

}  // namespace

ParamSchema Walker2d::Schema() {
  return planar::Walker2dSchema()
      .Int("substeps", 2, "",
           "ODE dWorldStep calls per 0.008 s step (MuJoCo takes 4 RK4 steps of 2 ms; "
           "tests/fidelity holds at the default)")
      .Range(1, 1000);
}

Walker2d::Walker2d(const ParamValues& values)
    : LocomotionEnv(Spec(values), ode_support::MakeOdePhysics) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::Walker2d, kEnv, "walker2d", "3.0.0",
               "Gymnasium Walker2d-v5 (walk forward on two legs without falling) simulated on ODE")
