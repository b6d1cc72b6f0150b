// The guard factory: a boundary and its interventions resolved once from the registry, making
// one Guard per env instance.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spotter/export.h"
#include "spotter/guard.h"
#include "spotter/params.h"
#include "spotter/registry.h"

namespace spotter {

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
