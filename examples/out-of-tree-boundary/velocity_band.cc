#include "velocity_band.h"

#include <spotter/plugin.h>

namespace example {

spotter::ParamSchema VelocityBand::Schema() {
  return spotter::ParamSchema()
      .String("signal", "cart_velocity", "the env's velocity signal to watch")
      .Double("limit", 1.5, "m/s", "allowed speed either way: contact at |velocity| >= limit")
      .Min(0)
      .Double("penalty", -1, "", "added to the training reward at each contact step")
      .Max(0);
}

VelocityBand::VelocityBand(const spotter::ParamValues& values)
    : signal_name_(values.GetString("signal")),
      limit_(values.GetDouble("limit")),
      penalty_(values.GetDouble("penalty")) {}

void VelocityBand::Bind(const spotter::Env& env, const std::string& env_who) {
  signal_ = spotter::BindSignal(env, env_who, "boundary 'velocity-band'", signal_name_);
}

std::optional<spotter::Contact> VelocityBand::Check(const spotter::Env& env) const {
  return spotter::CheckBand(env, signal_, -limit_, limit_, penalty_);
}

bool VelocityBand::ReachableOn(const spotter::Env& env) const {
  return spotter::BandReachable(env, signal_, -limit_, limit_);
}

}  // namespace example

SPOTTER_PLUGIN(example::VelocityBand, kBoundary, "velocity-band", "0.1.0",
               "Keeps a velocity signal inside +-limit (an out-of-tree example)")
