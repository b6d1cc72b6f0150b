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

// The flex limit is the band [-limit, +limit].
JointFlex::JointFlex(const ParamValues& values)
    : BandBoundary("boundary 'joint-flex'", values.GetString("signal"), -values.GetDouble("limit"),
                   values.GetDouble("limit"), values.GetDouble("penalty"),
                   values.GetString("intervention")) {}

}  // namespace spotter::boundaries

SPOTTER_PLUGIN(spotter::boundaries::JointFlex, kBoundary, "joint-flex", "1.0.0",
               "Allowed flex of +-limit radians on a joint's relative angle")
