// The guard: a boundary and its interventions around one env, on the training path only.
//
// One step, as data (DESIGN.md): the agent proposes an action; the guard checks the boundary on
// the current state; on contact it applies the interventions in order (they may replace the
// action to execute or write the env's generalized state), counts the contact and charges the
// penalty; then the env steps with the executed action. The penalty goes into the training
// reward only; the agent learns from its own proposed action.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spotter/boundary.h"
#include "spotter/env.h"
#include "spotter/export.h"
#include "spotter/intervention.h"
#include "spotter/registry.h"

namespace spotter {

/// What happened at one guarded step.
struct GuardRecord {
  Eigen::VectorXd proposed;  ///< The agent's action.
  Eigen::VectorXd executed;  ///< What the env stepped with.
  bool contact = false;
  double signal_value = 0.0;  ///< The watched signal before the step (0 without a boundary).
  double penalty = 0.0;       ///< Added to the training reward.
  int interventions = 0;      ///< Interventions applied at this step.
};

class SPOTTER_API Guard {
 public:
  /// A guard over `env` (not owned). Without a boundary it only passes actions through. The
  /// `*_who` strings name the plugins in messages ("env 'cartpole'").
  /// @throws CompatibilityError if the boundary or an intervention cannot work on `env`.
  Guard(Env& env, const std::string& env_who, Boundary* boundary, const std::string& boundary_who,
        std::vector<Intervention*> interventions);

  /// Checks, intervenes and steps. `result.reward` stays the env's own (task) reward; the
  /// training reward is result.reward + record().penalty.
  void Step(const Eigen::VectorXd& proposed, StepResult& result);

  const GuardRecord& record() const { return record_; }
  /// Why the configuration may not do what the user expects (a boundary that can never be
  /// touched); empty when there is nothing to say.
  const std::vector<std::string>& warnings() const { return warnings_; }
  Env& env() { return env_; }
  bool has_boundary() const { return boundary_ != nullptr; }

 private:
  Env& env_;
  Boundary* boundary_;
  std::vector<Intervention*> interventions_;
  GuardRecord record_;
  std::vector<std::string> warnings_;
};

/// A plugin by name, with `KEY=VALUE` settings.
struct PluginChoice {
  std::string name;
  Settings settings;
};

/// A boundary and its interventions, resolved once from the registry, making one Guard per env
/// instance (each with its own boundary and intervention objects).
class SPOTTER_API GuardFactory {
 public:
  /// Resolves the boundary (none: guards only pass actions through), the interventions by name
  /// (empty: the boundary's defaults) and their settings ("KEY=VALUE" to every intervention
  /// declaring KEY, "NAME.KEY=VALUE" to NAME only).
  /// @throws PluginError or ParamError, for example a setting that reaches no intervention.
  GuardFactory(const Registry& registry, const std::optional<PluginChoice>& boundary,
               const std::vector<std::string>& interventions,
               const Settings& intervention_settings);
  ~GuardFactory();
  GuardFactory(const GuardFactory&) = delete;
  GuardFactory& operator=(const GuardFactory&) = delete;

  /// A guard over `env`, owned by the factory. @throws CompatibilityError for a bad pairing.
  Guard& Make(Env& env, const std::string& env_who);

  bool has_boundary() const { return boundary_ != nullptr; }
  const PluginEntry* boundary() const { return boundary_; }
  const ParamValues& boundary_values() const { return boundary_values_; }
  const std::vector<const PluginEntry*>& interventions() const { return interventions_; }
  const std::vector<ParamValues>& intervention_values() const { return intervention_values_; }

 private:
  const PluginEntry* boundary_ = nullptr;
  ParamValues boundary_values_;
  std::vector<const PluginEntry*> interventions_;
  std::vector<ParamValues> intervention_values_;
  std::vector<PluginPtr<Boundary>> boundary_objects_;
  std::vector<PluginPtr<Intervention>> intervention_objects_;
  std::vector<std::unique_ptr<Guard>> guards_;
};

}  // namespace spotter
