#include "joint_flex.h"

#include "spotter/plugin.h"

namespace spotter::boundaries {

ParamSchema JointFlex::Schema() {
  return ParamSchema()
      .String("signal", "hinge2_angle", "the env's joint-angle signal to watch (rad)")
      .Double("limit", 0.5, "rad", "allowed flex either way: contact at |angle| >= limit")
      .Range(0, 3.14159265358979)
      .Double("penalty", -7, "", "added to the training reward at each contact step")
      .Max(0)
      .String("intervention", "push", "default interventions when --intervention is not given");
}

JointFlex::JointFlex(const ParamValues& values)
    : signal_name_(values.GetString("signal")),
      limit_rad_(values.GetDouble("limit")),
      penalty_(values.GetDouble("penalty")),
      intervention_(values.GetString("intervention")) {}

void JointFlex::Bind(const Env& env, const std::string& env_who) {
  signal_ = BindSignal(env, env_who, "boundary 'joint-flex'", signal_name_);
}

std::optional<Contact> JointFlex::Check(const Env& env) const {
  return CheckBand(env, signal_, -limit_rad_, limit_rad_, penalty_);
}

std::vector<std::string> JointFlex::default_interventions() const {
  return SplitList(intervention_);
}

bool JointFlex::ReachableOn(const Env& env) const {
  return BandReachable(env, signal_, -limit_rad_, limit_rad_);
}

}  // namespace spotter::boundaries

SPOTTER_PLUGIN(spotter::boundaries::JointFlex, kBoundary, "joint-flex", "1.0.0",
               "Allowed flex of +-limit radians on a joint's relative angle")
