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
  s.tag = "hopper/2";  // 2: MuJoCo-matched limits and contacts
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  s.model.contacts.ode_stiffness = v.GetDouble("contact_stiffness");
  s.model.contacts.ode_damping = v.GetDouble("contact_damping");
  s.model.contacts.ode_friction_damping = v.GetDouble("contact_friction_damping");
  return s;
}

}  // namespace

ParamSchema Hopper::Schema() {
  return planar::HopperSchema()
      .Int("substeps", 2, "",
           "ODE dWorldStep calls per 0.008 s step (MuJoCo: 4 RK4 steps of 2 ms; 2 steps of 4 ms "
           "match it in the fidelity suite at 3x its speed)")
      .Range(1, 1000)
      .Double("contact_stiffness", planar::HopperModel().contacts.ode_stiffness, "N/m",
              "stiffness of each ODE contact point's normal spring (MuJoCo-matched)")
      .Range(1, 1e9)
      .Double("contact_damping", planar::HopperModel().contacts.ode_damping, "N s/m",
              "damping of each ODE contact point's normal spring (MuJoCo-matched)")
      .Range(0, 1e9)
      .Double("contact_friction_damping", planar::HopperModel().contacts.ode_friction_damping,
              "N s/m",
              "friction softness: below the friction limit a contact slides at force / this "
              "(0: friction holds)")
      .Range(0, 1e9);
}

Hopper::Hopper(const ParamValues& values)
    : LocomotionEnv(Spec(values), ode_support::MakeOdePhysics) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::Hopper, kEnv, "hopper", "2.0.0",
               "Gymnasium Hopper-v5 (hop forward on one leg without falling) simulated on ODE")
