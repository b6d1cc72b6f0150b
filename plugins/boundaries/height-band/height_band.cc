#include "height_band.h"

#include <limits>

#include "spotter/error.h"
#include "spotter/format.h"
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
    : signal_name_(values.GetString("signal")),
      low_(values.GetDouble("low")),
      high_(values.GetDouble("high")),
      penalty_(values.GetDouble("penalty")),
      intervention_(values.GetString("intervention")) {
  // The one rule across parameters: the band is not empty.
  SPOTTER_THROW_UNLESS(low_ < high_, ParamError,
                       "boundary 'height-band': 'low' must be below 'high' (got " +
                           FormatDouble(low_) + " and " + FormatDouble(high_) + ")");
}

void HeightBand::Bind(const Env& env, const std::string& env_who) {
  signal_ = BindSignal(env, env_who, "boundary 'height-band'", signal_name_);
}

std::optional<Contact> HeightBand::Check(const Env& env) const {
  return CheckBand(env, signal_, low_, high_, penalty_);
}

std::vector<std::string> HeightBand::default_interventions() const {
  return SplitList(intervention_);
}

bool HeightBand::ReachableOn(const Env& env) const {
  return BandReachable(env, signal_, low_, high_);
}

}  // namespace spotter::boundaries

SPOTTER_PLUGIN(spotter::boundaries::HeightBand, kBoundary, "height-band", "1.0.0",
               "Keeps a coordinate signal inside [low, high], either side open")
