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

// The ring is the band [-limit, +limit], in radians.
RingAngle::RingAngle(const ParamValues& values)
    : BandBoundary("boundary 'ring-angle'", values.GetString("signal"),
                   -values.GetDouble("limit") * M_PI / 180.0,
                   values.GetDouble("limit") * M_PI / 180.0, values.GetDouble("penalty"),
                   values.GetString("intervention")) {}

}  // namespace spotter::boundaries

SPOTTER_PLUGIN(spotter::boundaries::RingAngle, kBoundary, "ring-angle", "1.0.0",
               "Symmetric ring at +-limit degrees around an angle signal")
