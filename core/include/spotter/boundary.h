// Protective boundaries: the contract (the plugins come with the boundaries issue).
//
// A boundary watches one env signal and owns its geometry. Before every training step the guard
// calls Check() on the current state; a contact names the signal, the side that was crossed and
// the penalty to add to the training reward. Interventions (intervention.h) then decide what
// happens. A boundary never changes the env itself.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spotter/env.h"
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
  /// Resolves the watched signal on `env`. @throws CompatibilityError listing the env's signals
  /// if it does not provide the signal.
  virtual void Bind(const Env& env) = 0;
  /// The contact on the current state of `env`, if any.
  virtual std::optional<Contact> Check(const Env& env) const = 0;
  /// Interventions used when the user names none, in order ("push", "nudge", ...).
  virtual std::vector<std::string> default_interventions() const = 0;
  /// Whether the boundary lies strictly inside the env's failure region; false means it can
  /// never be touched before the episode ends (the host warns).
  virtual bool ReachableOn(const Env& env) const { return (void)env, true; }
};

}  // namespace spotter
