#include "zero_velocity.h"

#include "spotter/error.h"
#include "spotter/plugin.h"

namespace spotter::interventions {

ParamSchema ZeroVelocity::Schema() { return ParamSchema(); }

ZeroVelocity::ZeroVelocity(const ParamValues& /*values*/) {}

void ZeroVelocity::Bind(const BindContext& ctx) {
  if (ctx.env.generalized_state() == nullptr) {
    throw CompatibilityError("intervention 'zero-velocity' needs an env with generalized state; " +
                             ctx.env_who + " does not provide it");
  }
}

void ZeroVelocity::Apply(const Contact& /*contact*/, Env& env, Eigen::VectorXd& /*action*/) {
  GeneralizedState& gs = *env.generalized_state();
  gs.GetState(qpos_, qvel_);
  qvel_.setZero();
  gs.SetState(qpos_, qvel_);
}

}  // namespace spotter::interventions

SPOTTER_PLUGIN(spotter::interventions::ZeroVelocity, kIntervention, "zero-velocity", "1.0.0",
               "Sets every generalized velocity to zero")
