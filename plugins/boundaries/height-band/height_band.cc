#include "height_band.h"

#include <limits>

#include "spotter/plugin.h"

namespace spotter::boundaries {

ParamSchema HeightBand::Schema() {
  const double inf = std::numeric_limits<double>::infinity();
  return ParamSchema()
      .String("signal", "torso_height", "the env's coordinate signal to keep inside the band")
      .Double("low", 0.8, "", "lower side in the signal's unit (-inf: open): contact at <= low")
      .Double("high", inf, "", "upper side in the signal's unit (inf: open): contact at >= high")
      .Double("penalty", -5, "", "added to the training reward at each contact step")
      .Max(0)
      .String("intervention", "nudge,zero-velocity",
              "default interventions when --intervention is not given");
}

HeightBand::HeightBand(const ParamValues& values)
    : BandBoundary("boundary 'height-band'", values.GetString("signal"), values.GetDouble("low"),
                   values.GetDouble("high"), values.GetDouble("penalty"),
                   values.GetString("intervention")) {}

}  // namespace spotter::boundaries

SPOTTER_PLUGIN(spotter::boundaries::HeightBand, kBoundary, "height-band", "1.0.0",
               "Keeps a coordinate signal inside [low, high], either side open")
