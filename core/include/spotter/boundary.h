// Protective boundaries.
//
// A boundary watches one env signal and owns its geometry. Before every training step the guard
// calls Check() on the current state; a contact names the signal, the side that was crossed and
// the penalty to add to the training reward. Interventions (intervention.h) then decide what
// happens. A boundary never changes the env itself, and never sees evaluation episodes.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "spotter/env.h"
#include "spotter/error.h"
#include "spotter/export.h"

namespace spotter {

/// A touch of the boundary on the current state.
struct Contact {
  std::size_t signal = 0;  ///< Index into env.signals().
  double value = 0.0;      ///< The signal's value at contact.
  double limit = 0.0;      ///< The boundary value that was reached.
  int direction = 0;       ///< Where the signal must go to get back inside: +1 up, -1 down.
  double penalty = 0.0;    ///< Added to the training reward (<= 0).
};

class SPOTTER_API Boundary {
 public:
  virtual ~Boundary();
  /// Resolves the watched signal on `env`; `env_who` names the env in messages ("env
  /// 'cartpole'"). @throws CompatibilityError listing the env's signals if it lacks the signal.
  virtual void Bind(const Env& env, const std::string& env_who) = 0;
  /// The watched signal's index in env.signals() (after Bind).
  virtual std::size_t signal() const = 0;
  /// The contact on the current state of `env`, if any.
  virtual std::optional<Contact> Check(const Env& env) const = 0;
  /// Interventions used when the user names none, in order ("push", "nudge", ...).
  virtual std::vector<std::string> default_interventions() const = 0;
  /// Whether a contact can happen before the env's failure ends the episode (after Bind);
  /// the host warns when it cannot.
  virtual bool ReachableOn(const Env& env) const = 0;
};

/// Resolves `name` among env's signals. @throws CompatibilityError naming `who`, the env and
/// every signal it provides.
inline std::size_t BindSignal(const Env& env, const std::string& env_who, const std::string& who,
                              const std::string& name) {
  const int index = env.FindSignal(name);
  if (index >= 0) return static_cast<std::size_t>(index);
  std::string list;
  for (const auto& s : env.signals()) list += (list.empty() ? "" : ", ") + s.name;
  throw CompatibilityError(who + ": signal '" + name + "' not provided by " + env_who +
                           "; it provides: " + (list.empty() ? std::string("(none)") : list));
}

/// The contact of a band [low, high] (either side may be infinite) on `signal`: touching or
/// crossing a side is a contact that points back inside.
inline std::optional<Contact> CheckBand(const Env& env, std::size_t signal, double low, double high,
                                        double penalty) {
  const double v = env.ReadSignal(signal);
  if (v >= high) return Contact{signal, v, high, -1, penalty};
  if (v <= low) return Contact{signal, v, low, +1, penalty};
  return std::nullopt;
}

/// Whether a band [low, high] on `signal` has a side strictly inside the signal's failure
/// region, so that it can be touched before the episode ends.
inline bool BandReachable(const Env& env, std::size_t signal, double low, double high) {
  const SignalInfo& s = env.signals().at(signal);
  return (std::isfinite(high) && high < s.fail_above) || (std::isfinite(low) && low > s.fail_below);
}

}  // namespace spotter
