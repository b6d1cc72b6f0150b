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
  s.tag = "hopper/1";
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  s.model.contacts.ode_cfm = v.GetDouble("contact_cfm");
  return s;
}

}  // namespace

ParamSchema Hopper::Schema() {
  return planar::HopperSchema()
      .Int("substeps", 4, "", "ODE dWorldStep calls per 0.008 s step (MuJoCo: 4 RK4 steps)")
      .Range(1, 1000)
      .Double("contact_cfm", planar::HopperModel().contacts.ode_cfm, "",
              "ODE soft CFM of each contact point (ERP 0.2); 1e-3 sinks a standing hopper ~0.8 mm")
      .Range(1e-7, 1);
}

Hopper::Hopper(const ParamValues& values)
    : LocomotionEnv(Spec(values), ode_support::MakeOdePhysics) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::Hopper, kEnv, "hopper", "1.0.0",
               "Gymnasium Hopper-v5 (hop forward on one leg without falling) simulated on ODE")
