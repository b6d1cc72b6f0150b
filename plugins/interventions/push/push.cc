#include "push.h"

#include "spotter/plugin.h"

namespace spotter::interventions {

ParamSchema Push::Schema() {
  return ParamSchema()
      .Double("magnitude", 1.0, "",
              "fraction of the env's full restoring action for Box actions (Discrete: unused)")
      .Range(0, 1);
}

Push::Push(const ParamValues& values) : magnitude_(values.GetDouble("magnitude")) {}

void Push::Bind(const BindContext& ctx) {
  // Every env has restoring actions; asking once proves this signal has them.
  Eigen::VectorXd probe;
  ctx.env.RestoringAction(ctx.signal, +1, probe);
}

void Push::Apply(const Contact& contact, Env& env, Eigen::VectorXd& action) {
  env.RestoringAction(contact.signal, contact.direction, action);
  if (std::holds_alternative<Box>(env.action_space())) {
    action *= magnitude_;
    Clip(env.action_space(), action);
  }
}

}  // namespace spotter::interventions

SPOTTER_PLUGIN(spotter::interventions::Push, kIntervention, "push", "1.0.0",
               "Executes the env's restoring action for the watched signal")
