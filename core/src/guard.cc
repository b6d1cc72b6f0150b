#include "spotter/guard.h"

#include "spotter/format.h"

namespace spotter {

Guard::Guard(Env& env, const std::string& env_who, Boundary* boundary,
             const std::string& boundary_who, std::vector<Intervention*> interventions)
    : env_(env), boundary_(boundary), interventions_(std::move(interventions)) {
  if (boundary_ == nullptr) return;
  // Every pairing is checked before the first step.
  boundary_->Bind(env_, env_who);
  const BindContext ctx{env_, env_who, boundary_who, boundary_->signal()};
  for (auto* intervention : interventions_) intervention->Bind(ctx);
  if (!boundary_->ReachableOn(env_)) {
    const SignalInfo& s = env_.signals().at(boundary_->signal());
    warnings_.push_back(boundary_who + " lies outside the failure region of signal '" + s.name +
                        "' of " + env_who + " (episodes end beyond " + FormatDouble(s.fail_below) +
                        " and " + FormatDouble(s.fail_above) + " " + s.unit +
                        "): it can never be touched");
  }
}

void Guard::Step(const Eigen::VectorXd& proposed, StepResult& result) {
  record_.proposed = proposed;
  record_.executed = proposed;
  record_.contact = false;
  record_.penalty = 0.0;
  record_.interventions = 0;
  record_.signal_value = 0.0;
  // 1. The boundary looks at the current state, before the step.
  if (boundary_ != nullptr) {
    if (const auto contact = boundary_->Check(env_)) {
      record_.contact = true;
      record_.signal_value = contact->value;
      record_.penalty = contact->penalty;
      // 2. Interventions in the order given; each sees the action the previous one left.
      for (auto* intervention : interventions_) {
        intervention->Apply(*contact, env_, record_.executed);
        ++record_.interventions;
      }
    }
  }
  // 3. The env steps with what is executed; its reward stays the task reward.
  env_.Step(record_.executed, result);
}

}  // namespace spotter
