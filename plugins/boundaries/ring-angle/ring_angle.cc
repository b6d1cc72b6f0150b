#include "ring_angle.h"

#include <cmath>

#include "spotter/plugin.h"

namespace spotter::boundaries {

ParamSchema RingAngle::Schema() {
  return ParamSchema()
      .String("signal", "pole_angle", "the env's angle signal to watch (rad)")
      .Double("limit", 10.8, "deg", "half-width of the ring: contact at |angle| >= limit")
      .Range(0, 180)
      .Double("penalty", -10, "", "added to the training reward at each contact step")
      .Max(0)
      .String("intervention", "push", "default interventions when --intervention is not given");
}

RingAngle::RingAngle(const ParamValues& values)
    : signal_name_(values.GetString("signal")),
      limit_rad_(values.GetDouble("limit") * M_PI / 180.0),
      penalty_(values.GetDouble("penalty")),
      intervention_(values.GetString("intervention")) {}

void RingAngle::Bind(const Env& env, const std::string& env_who) {
  signal_ = BindSignal(env, env_who, "boundary 'ring-angle'", signal_name_);
}

std::optional<Contact> RingAngle::Check(const Env& env) const {
  return CheckBand(env, signal_, -limit_rad_, limit_rad_, penalty_);
}

std::vector<std::string> RingAngle::default_interventions() const {
  return SplitList(intervention_);
}

bool RingAngle::ReachableOn(const Env& env) const {
  return BandReachable(env, signal_, -limit_rad_, limit_rad_);
}

}  // namespace spotter::boundaries

SPOTTER_PLUGIN(spotter::boundaries::RingAngle, kBoundary, "ring-angle", "1.0.0",
               "Symmetric ring at +-limit degrees around an angle signal")
