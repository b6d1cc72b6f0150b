// Host-side schedules: numeric boundary, intervention and env parameters that change with the
// env steps of training, and a condition on the unguarded evaluation that takes the boundary off.
//
//   --schedule boundary.limit=6@0,12@50000          piecewise linear in env steps, constant
//                                                   before the first and after the last point
//   --schedule boundary.penalty=step:-10@0,-5@20000 each value holds until the next point
//   --boundary-off-when eval>=400                   the boundary (and its interventions) comes
//                                                   off after the first evaluation whose mean
//                                                   return reaches 400, for the rest of the run
//
// A plugin never sees a schedule: the trainer rebuilds the boundary and its interventions from
// their parameters whenever a scheduled value changes (docs/writing-a-boundary.md, "Schedules"),
// at most once every kScheduleEvery env steps. A training env instance takes a new env value
// when its episode ends (it is rebuilt with the value and reset then: an env is never rebuilt in
// the middle of an episode); the evaluation env keeps the configured values (the task). Agents
// keep their own schedules (a learning rate) and cannot be scheduled.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "spotter/export.h"

namespace spotter {

class Registry;
struct RunConfig;

/// The env steps between two evaluations of the schedules: a linear schedule's value moves in
/// steps of this many env steps (the value at step s is the schedule's at s rounded down to a
/// multiple of it).
inline constexpr std::int64_t kScheduleEvery = 1000;

/// A scheduled value as text: a whole number as its digits ("100000", which an int parameter
/// reads), any other as its shortest round-trip text ("7.5").
SPOTTER_API std::string ScheduleValueText(double value);

/// One scheduled parameter.
struct SPOTTER_API Schedule {
  /// "boundary.KEY", "intervention.KEY" (every intervention that declares KEY),
  /// "intervention.NAME.KEY" or "env.KEY".
  std::string key;
  bool step_form = false;  ///< Each value holds until the next point (else linear).
  std::vector<std::pair<std::int64_t, double>> points;  ///< (env step, value), steps increasing.
  /// The normalized text ("6@0,12@50000", "step:-10@0,-5@20000"): what config.json records.
  std::string Text() const;
  /// The value at env step `step` (before any rounding to kScheduleEvery).
  double ValueAt(std::int64_t step) const;
};

/// Parses "[step:]VALUE@STEP,VALUE@STEP,..." for `key`; `who` names the source in messages
/// ("--schedule", "config 'x.yaml': schedule"). @throws ParamError naming who, the key and what
/// is allowed: a key outside boundary.KEY / intervention.KEY / env.KEY, a value or step that is
/// not a number, steps that do not increase.
SPOTTER_API Schedule ParseSchedule(const std::string& key, const std::string& text,
                                   const std::string& who);

/// "eval>=VALUE" or "eval>VALUE": met by an evaluation's mean return.
struct SPOTTER_API OffCondition {
  double value = 0;
  bool strict = false;  ///< ">" rather than ">=".
  std::string Text() const;
  bool Met(double mean_return) const { return strict ? mean_return > value : mean_return >= value; }
};
/// @throws ParamError naming `who` and the allowed form.
SPOTTER_API OffCondition ParseOffCondition(const std::string& text, const std::string& who);

/// Every schedule against the plugins of `config`: the key is a numeric parameter of the env, the
/// boundary or an intervention in use (an int one only in the step form), and every point's
/// value is allowed by the parameter's range; a boundary or intervention schedule and an off
/// condition need a boundary.
/// @throws ParamError naming the key and what is allowed.
SPOTTER_API void CheckSchedules(const Registry& registry, const RunConfig& config);

/// The value of each schedule at `step` (rounded down to a multiple of kScheduleEvery), in the
/// order of config.schedules.
SPOTTER_API std::vector<std::pair<std::string, double>> ScheduledValues(const RunConfig& config,
                                                                        std::int64_t step);

/// `config` with `values` (ScheduledValues) applied to its env, boundary and intervention
/// settings, and without boundary and interventions (the env values still applied) when
/// `boundary_off`.
SPOTTER_API RunConfig WithSchedule(const RunConfig& config,
                                   const std::vector<std::pair<std::string, double>>& values,
                                   bool boundary_off);

}  // namespace spotter
