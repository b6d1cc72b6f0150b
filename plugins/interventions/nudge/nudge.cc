#include "nudge.h"

#include "spotter/error.h"
#include "spotter/plugin.h"

namespace spotter::interventions {

ParamSchema Nudge::Schema() {
  return ParamSchema()
      .Double("step", 0.01, "",
              "how far inside the touched side the signal is put, in the signal's unit")
      .Min(0);
}

Nudge::Nudge(const ParamValues& values) : step_(values.GetDouble("step")) {}

void Nudge::Bind(const BindContext& ctx) {
  // The signal must have a coordinate, and the env a generalized state to write it through.
  if (ctx.env.generalized_state() == nullptr) {
    throw CompatibilityError("intervention 'nudge' needs an env with generalized state; " +
                             ctx.env_who + " does not provide it");
  }
  const SignalInfo& s = ctx.env.signals().at(ctx.signal);
  if (s.coordinate < 0) {
    throw CompatibilityError("intervention 'nudge': signal '" + s.name + "' of " + ctx.env_who +
                             " (watched by " + ctx.boundary_who +
                             ") has no generalized coordinate to move");
  }
}

void Nudge::Apply(const Contact& contact, Env& env, Eigen::VectorXd& /*action*/) {
  // Signal and coordinate move one to one, so the coordinate moves by the signal's distance to
  // its target just inside the boundary.
  GeneralizedState& gs = *env.generalized_state();
  const int c = env.signals()[contact.signal].coordinate;
  gs.GetState(qpos_, qvel_);
  const double target = contact.limit + contact.direction * step_;
  qpos_[c] += target - contact.value;
  gs.SetState(qpos_, qvel_);
}

}  // namespace spotter::interventions

SPOTTER_PLUGIN(spotter::interventions::Nudge, kIntervention, "nudge", "1.0.0",
               "Moves the watched signal back inside the boundary by a small step")
