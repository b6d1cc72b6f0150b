// Interventions: what happens when a boundary is touched.
//
// Apply() may replace the action about to be executed (push), or write the env's generalized
// state (nudge, zero-velocity), or do nothing (observe-only). Several interventions compose in
// the order the user gives. An intervention declares its effects, and the conformance suite
// holds it to them: each declared effect must hold, and nothing undeclared may change (the action
// without kSetsAction; positions without kMovesInside or kWritesState; velocities without
// kStopsMotion or kWritesState; the saved state without any of the three).
#pragma once

#include <Eigen/Core>
#include <string>

#include "spotter/boundary.h"
#include "spotter/env.h"
#include "spotter/export.h"

namespace spotter {

/// What Bind() gets to check a pairing before the first step.
struct BindContext {
  const Env& env;
  std::string env_who;       ///< "env 'cartpole'".
  std::string boundary_who;  ///< "boundary 'ring-angle'".
  std::size_t signal = 0;    ///< The boundary's signal.
};

/// Effects an intervention declares (bit flags).
enum InterventionEffect : unsigned {
  kNoEffect = 0,  ///< Changes nothing (observe-only): the trajectory is as without it.
  /// Replaces the executed action by the env's restoring action for the contact, scaled by the
  /// intervention's "magnitude" setting (1 without one) and clipped, for Box actions.
  kSetsAction = 1,
  kMovesInside = 2,  ///< Writes positions so that the signal is back inside the boundary.
  kStopsMotion = 4,  ///< Writes every generalized velocity to zero.
  kWritesState = 8,  ///< Writes the env's state in another way (scales velocities, say).
};

/// Every flag defined above; an intervention declaring another bit fails the conformance checks.
inline constexpr unsigned kAllEffects = kSetsAction | kMovesInside | kStopsMotion | kWritesState;

class SPOTTER_API Intervention {
 public:
  virtual ~Intervention();
  /// Checks that the env offers what this intervention needs. @throws CompatibilityError naming
  /// this intervention and ctx.env_who otherwise (for example: no generalized state).
  virtual void Bind(const BindContext& ctx) = 0;
  /// Acts on a contact. `action` holds the action about to be executed and may be replaced; it
  /// must stay inside env.action_space(). After a state write the intervention leaves the env's
  /// observation consistent (the next Step starts from the written state).
  virtual void Apply(const Contact& contact, Env& env, Eigen::VectorXd& action) = 0;
  /// The InterventionEffect flags this intervention promises.
  virtual unsigned effects() const = 0;
};

}  // namespace spotter
