// Interventions: what happens when a boundary is touched (the plugins come with the boundaries
// issue).
//
// Apply() may replace the action about to be executed (push), or write the env's generalized
// state (nudge, zero-velocity), or do nothing (observe-only). Several interventions compose in
// the order the user gives.
#pragma once

#include <Eigen/Core>

#include "spotter/boundary.h"
#include "spotter/env.h"
#include "spotter/export.h"

namespace spotter {

class SPOTTER_API Intervention {
 public:
  virtual ~Intervention();
  /// Checks that `env` offers what this intervention needs. @throws CompatibilityError naming
  /// both plugins otherwise (for example no generalized state).
  virtual void Bind(const Env& env) = 0;
  /// Acts on a contact. `action` holds the action about to be executed and may be replaced; it
  /// must stay inside env.action_space().
  virtual void Apply(const Contact& contact, Env& env, Eigen::VectorXd& action) = 0;
};

}  // namespace spotter
