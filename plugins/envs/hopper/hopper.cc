#include "hopper.h"

#include "ode_support.h"
#include "planar_model.h"
#include "robots.h"
#include "spotter/plugin.h"

namespace spotter::envs {
namespace {

planar::LocomotionSpec Spec(const ParamValues& v) {
  planar::LocomotionSpec s = planar::HopperSpec(v);
  s.who = "env 'hopper'";
  s.tag = "hopper/3";  // 2: MuJoCo-matched limits; 3: and MuJoCo's contact impedance
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  return s;
}

}  // namespace

ParamSchema Hopper::Schema() {
  return planar::HopperSchema()
      .Int("substeps", 4, "",
           "ODE dWorldStep calls per 0.008 s step (MuJoCo takes 4 RK4 steps of 2 ms; "
           "tests/fidelity holds at the default)")
      .Range(1, 1000);
}

Hopper::Hopper(const ParamValues& values)
    : LocomotionEnv(Spec(values), ode_support::MakeOdePhysics) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::Hopper, kEnv, "hopper", "3.0.0",
               "Gymnasium Hopper-v5 (hop forward on one leg without falling) simulated on ODE")
