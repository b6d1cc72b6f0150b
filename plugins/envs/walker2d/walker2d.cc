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
  s.tag = "walker2d/2";  // 2: MuJoCo-matched limits and contacts
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  s.model.contacts.ode_stiffness = v.GetDouble("contact_stiffness");
  s.model.contacts.ode_damping = v.GetDouble("contact_damping");
  s.model.contacts.ode_friction_damping = v.GetDouble("contact_friction_damping");
  return s;
}

}  // namespace

ParamSchema Walker2d::Schema() {
  return planar::Walker2dSchema()
      .Int("substeps", 2, "",
           "ODE dWorldStep calls per 0.008 s step (MuJoCo: 4 RK4 steps of 2 ms; 2 steps of 4 ms "
           "match it in the fidelity suite at 3x its speed)")
      .Range(1, 1000)
      .Double("contact_stiffness", planar::Walker2dModel().contacts.ode_stiffness, "N/m",
              "stiffness of each ODE contact point's normal spring (MuJoCo-matched)")
      .Range(1, 1e9)
      .Double("contact_damping", planar::Walker2dModel().contacts.ode_damping, "N s/m",
              "damping of each ODE contact point's normal spring (MuJoCo-matched)")
      .Range(0, 1e9)
      .Double("contact_friction_damping", planar::Walker2dModel().contacts.ode_friction_damping,
              "N s/m",
              "friction softness: below the friction limit a contact slides at force / this "
              "(0: friction holds)")
      .Range(0, 1e9);
}

Walker2d::Walker2d(const ParamValues& values)
    : LocomotionEnv(Spec(values), ode_support::MakeOdePhysics) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::Walker2d, kEnv, "walker2d", "2.0.0",
               "Gymnasium Walker2d-v5 (walk forward on two legs without falling) simulated on ODE")
