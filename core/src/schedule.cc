// Host-side schedules of boundary and intervention parameters (see schedule.h).
#include "spotter/schedule.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "spotter/error.h"
#include "spotter/format.h"
#include "spotter/guard_factory.h"
#include "spotter/registry.h"
#include "spotter/run_config.h"

namespace spotter {
namespace {

constexpr const char* kStepPrefix = "step:";
constexpr const char* kKeys = "boundary.KEY, intervention.KEY, intervention.NAME.KEY, env.KEY";
constexpr const char* kForm =
    "[step:]VALUE@STEP,VALUE@STEP,... with numbers, the env steps increasing from 0 or more "
    "(e.g. 6@0,12@50000)";

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

template <class T>
bool ParseNumber(const std::string& text, T& value) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto r = std::from_chars(begin, end, value);
  return begin != end && r.ec == std::errc() && r.ptr == end;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// One "VALUE@STEP" of a schedule.
std::pair<std::int64_t, double> ParsePoint(const std::string& item, const std::string& who) {
  const auto at = item.find('@');
  double value = 0;
  std::int64_t step = 0;
  if (at == std::string::npos || !ParseNumber(Trim(item.substr(0, at)), value) ||
      !std::isfinite(value) || !ParseNumber(Trim(item.substr(at + 1)), step) || step < 0) {
    throw ParamError(who + ": '" + item + "' is not VALUE@STEP (a finite number, then a whole " +
                     "number of env steps, 0 or more); allowed: " + kForm);
  }
  return {step, value};
}

/// The scheduled key's parameter in the plugins `factory` resolved: its spec, and who owns it.
const ParamSpec* FindTarget(const Schedule& s, const GuardFactory& factory, std::string& owner) {
  if (StartsWith(s.key, "boundary.")) {
    owner = Who(PluginKind::kBoundary, factory.boundary()->name);
    return factory.boundary()->schema.Find(s.key.substr(9));
  }
  const std::string rest = s.key.substr(13);  // after "intervention."
  const auto dot = rest.find('.');
  for (const PluginEntry* e : factory.interventions()) {
    if (dot != std::string::npos && e->name != rest.substr(0, dot)) continue;
    const std::string key = dot == std::string::npos ? rest : rest.substr(dot + 1);
    owner = Who(PluginKind::kIntervention, e->name);
    if (const ParamSpec* spec = e->schema.Find(key)) return spec;
  }
  if (owner.empty()) owner = "the interventions in use";
  return nullptr;
}

/// The numeric keys of the boundary, for messages.
std::string NumericKeys(const GuardFactory& factory) {
  std::string keys;
  for (const auto& spec : factory.boundary()->schema.specs()) {
    if (spec.type != ParamType::kDouble && spec.type != ParamType::kInt) continue;
    keys += (keys.empty() ? "" : ", ") + std::string("boundary.") + spec.key;
  }
  return keys.empty() ? "none" : keys;
}

/// Numeric (an int only in the step form).
void CheckType(const Schedule& s, const ParamSpec& spec, const std::string& owner,
               const std::string& who) {
  if (spec.type != ParamType::kDouble && spec.type != ParamType::kInt) {
    throw ParamError(who + ": " + owner + "'s '" + spec.key + "' is a " + ParamTypeName(spec.type) +
                     " parameter; only numeric (double, int) parameters can be scheduled");
  }
  if (spec.type == ParamType::kInt && !s.step_form) {
    throw ParamError(who + ": " + owner + "'s '" + spec.key +
                     "' is an int parameter; a linear schedule would give it fractions: use the "
                     "step form (step:VALUE@STEP,...) with whole values");
  }
}

void CheckTarget(const Schedule& s, const GuardFactory& factory, const std::string& who) {
  std::string owner;
  const ParamSpec* spec = FindTarget(s, factory, owner);
  if (spec == nullptr) {
    throw ParamError(who + ": " + owner + " has no parameter '" + s.key +
                     "'; allowed: a numeric parameter of the boundary (" + NumericKeys(factory) +
                     ") or of an intervention in use (intervention.KEY, intervention.NAME.KEY)");
  }
  CheckType(s, *spec, owner, who);
}

/// An env schedule: a numeric parameter of the env, every point's value allowed.
void CheckEnvSchedule(const Registry& registry, const RunConfig& config, const Schedule& s) {
  const std::string who = "--schedule " + s.key;
  const PluginEntry& env = registry.Find(PluginKind::kEnv, config.env.name);
  const std::string owner = Who(PluginKind::kEnv, env.name);
  const ParamSpec* spec = env.schema.Find(s.key.substr(4));
  if (spec == nullptr) {
    std::string keys;
    for (const auto& p : env.schema.specs()) {
      if (p.type == ParamType::kDouble || p.type == ParamType::kInt) {
        keys += (keys.empty() ? "" : ", ") + std::string("env.") + p.key;
      }
    }
    throw ParamError(who + ": " + owner + " has no parameter '" + s.key +
                     "'; allowed: a numeric parameter of the env (" +
                     (keys.empty() ? std::string("none") : keys) + ")");
  }
  CheckType(s, *spec, owner, who);
  for (const auto& [step, value] : s.points) {
    try {
      registry.Resolve(env, WithSchedule(config, {{s.key, value}}, false).env.settings);
    } catch (const ParamError& e) {
      throw ParamError(who + " at step " + std::to_string(step) + ": " + e.what());
    }
  }
}

}  // namespace

std::string ScheduleValueText(double value) {
  if (std::nearbyint(value) == value && std::fabs(value) < 9.0e15) {
    return std::to_string(static_cast<std::int64_t>(value));
  }
  return FormatDouble(value);
}

std::string Schedule::Text() const {
  std::string text = step_form ? kStepPrefix : "";
  for (std::size_t k = 0; k < points.size(); ++k) {
    text += (k ? "," : "") + ScheduleValueText(points[k].second) + "@" +
            std::to_string(points[k].first);
  }
  return text;
}

double Schedule::ValueAt(std::int64_t step) const {
  if (step <= points.front().first) return points.front().second;
  for (std::size_t k = 1; k < points.size(); ++k) {
    const auto& [s1, v1] = points[k];
    if (step >= s1) continue;
    const auto& [s0, v0] = points[k - 1];
    if (step_form) return v0;
    return v0 + (v1 - v0) * static_cast<double>(step - s0) / static_cast<double>(s1 - s0);
  }
  return points.back().second;
}

Schedule ParseSchedule(const std::string& key, const std::string& text, const std::string& who) {
  const std::string named = who + " " + key;
  const char* prefix = StartsWith(key, "boundary.")       ? "boundary."
                       : StartsWith(key, "intervention.") ? "intervention."
                       : StartsWith(key, "env.")          ? "env."
                                                          : nullptr;
  if (prefix == nullptr) {
    const std::string why = StartsWith(key, "agent.") ? " (an agent keeps its own schedules)" : "";
    throw ParamError(named + ": '" + key + "' cannot be scheduled" + why + "; allowed: " + kKeys);
  }
  if (key.size() <= std::string(prefix).size()) {
    throw ParamError(named + ": no parameter named; allowed: " + kKeys);
  }
  Schedule s;
  s.key = key;
  std::string body = Trim(text);
  if (StartsWith(body, kStepPrefix)) {
    s.step_form = true;
    body = body.substr(std::string(kStepPrefix).size());
  }
  for (const auto& item : SplitList(body)) s.points.push_back(ParsePoint(item, named));
  if (s.points.empty()) throw ParamError(named + ": no points; allowed: " + kForm);
  for (std::size_t k = 1; k < s.points.size(); ++k) {
    if (s.points[k].first <= s.points[k - 1].first) {
      throw ParamError(named + ": the steps must increase, but " +
                       std::to_string(s.points[k].first) + " comes after " +
                       std::to_string(s.points[k - 1].first) + "; allowed: " + kForm);
    }
  }
  return s;
}

std::string OffCondition::Text() const {
  return std::string("eval") + (strict ? ">" : ">=") + ScheduleValueText(value);
}

OffCondition ParseOffCondition(const std::string& text, const std::string& who) {
  std::string t;  // blanks are allowed anywhere: "eval >= 400"
  for (char ch : text) {
    if (ch != ' ' && ch != '\t') t += ch;
  }
  OffCondition c;
  std::string rest;
  if (StartsWith(t, "eval>=")) {
    rest = t.substr(6);
  } else if (StartsWith(t, "eval>")) {
    c.strict = true;
    rest = t.substr(5);
  }
  if (rest.empty() || !ParseNumber(rest, c.value) || !std::isfinite(c.value)) {
    throw ParamError(who + " '" + text +
                     "' is not a condition; allowed: eval>=VALUE or eval>VALUE with a finite "
                     "number (the mean return of an evaluation without boundary), e.g. "
                     "eval>=400");
  }
  return c;
}

void CheckSchedules(const Registry& registry, const RunConfig& config) {
  bool guard_schedules = false;
  for (const Schedule& s : config.schedules) {
    if (StartsWith(s.key, "env.")) {
      CheckEnvSchedule(registry, config, s);
    } else {
      guard_schedules = true;
    }
  }
  if (!config.boundary) {
    for (const Schedule& s : config.schedules) {
      if (StartsWith(s.key, "env.")) continue;
      throw ParamError("--schedule " + s.key +
                       ": a schedule of the boundary or its interventions needs a boundary; name "
                       "one (--boundary NAME)");
    }
    if (config.boundary_off_when) {
      throw ParamError("--boundary-off-when needs a boundary to take off; name one");
    }
    return;
  }
  if (!guard_schedules) return;
  const GuardFactory factory(registry, config.boundary, config.interventions,
                             config.intervention_settings);
  for (const Schedule& s : config.schedules) {
    if (StartsWith(s.key, "env.")) continue;
    const std::string who = "--schedule " + s.key;
    CheckTarget(s, factory, who);
    for (const auto& [step, value] : s.points) {
      try {
        const RunConfig at = WithSchedule(config, {{s.key, value}}, false);
        GuardFactory(registry, at.boundary, at.interventions, at.intervention_settings);
      } catch (const ParamError& e) {
        throw ParamError(who + " at step " + std::to_string(step) + ": " + e.what());
      }
    }
  }
}

std::vector<std::pair<std::string, double>> ScheduledValues(const RunConfig& config,
                                                            std::int64_t step) {
  const std::int64_t at = step / kScheduleEvery * kScheduleEvery;
  std::vector<std::pair<std::string, double>> values;
  for (const Schedule& s : config.schedules) values.emplace_back(s.key, s.ValueAt(at));
  return values;
}

RunConfig WithSchedule(const RunConfig& config,
                       const std::vector<std::pair<std::string, double>>& values,
                       bool boundary_off) {
  RunConfig c = config;
  if (boundary_off) {
    c.boundary.reset();
    c.interventions.clear();
    c.intervention_settings.clear();
  }
  // Settings apply in order, later ones winning: a scheduled value overrides a --set.
  for (const auto& [key, value] : values) {
    if (boundary_off && !StartsWith(key, "env.")) continue;
    if (StartsWith(key, "env.")) {
      c.env.settings.emplace_back(key.substr(4), ScheduleValueText(value));
    } else if (StartsWith(key, "boundary.") && c.boundary) {
      c.boundary->settings.emplace_back(key.substr(9), ScheduleValueText(value));
    } else if (StartsWith(key, "intervention.")) {
      c.intervention_settings.emplace_back(key.substr(13), ScheduleValueText(value));
    }
  }
  return c;
}

}  // namespace spotter
