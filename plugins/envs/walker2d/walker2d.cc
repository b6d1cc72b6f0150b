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
  s.tag = "walker2d/1";
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  s.model.contacts.ode_cfm = v.GetDouble("contact_cfm");
  return s;
}

}  // namespace

ParamSchema Walker2d::Schema() {
  return planar::Walker2dSchema()
      .Int("substeps", 4, "", "ODE dWorldStep calls per 0.008 s step (MuJoCo: 4 RK4 steps)")
      .Range(1, 1000)
      .Double("contact_cfm", planar::Walker2dModel().contacts.ode_cfm, "",
              "ODE soft CFM of each contact point (ERP 0.2); 4e-4 sinks a standing walker ~0.4 mm")
      .Range(1e-7, 1);
}

Walker2d::Walker2d(const ParamValues& values)
    : LocomotionEnv(Spec(values), ode_support::MakeOdePhysics) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::Walker2d, kEnv, "walker2d", "1.0.0",
               "Gymnasium Walker2d-v5 (walk forward on two legs without falling) simulated on ODE")
