// Conformance checks for plugins, one list per kind. The ctest suites and `spotter check` run
// this same code, so an out-of-tree author gets exactly the checks the built-in plugins pass.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "spotter/export.h"
#include "spotter/registry.h"

namespace spotter::conformance {

enum class Status { kPass, kFail, kSkip };

/// "pass", "fail", "skip".
SPOTTER_API const char* StatusName(Status status);

struct Result {
  Status status = Status::kPass;
  std::string detail;  ///< Why it failed or was skipped; empty on a pass.
};

/// One check: a kebab-case name, a doc line, and the code. The code builds the plugin with
/// `settings` over its defaults (empty: the defaults, as a user would first meet it).
struct Check {
  std::string name;
  std::string doc;
  /// Throws to fail or skip.
  std::function<void(const Registry&, const PluginEntry&, const Settings& settings)> run;
};

/// Thrown by a check that cannot apply to this plugin; the message says why.
class SPOTTER_API Skipped : public Error {
 public:
  using Error::Error;
  ~Skipped() override;
};

/// Thrown by a check that failed; the message says what was expected and what was seen.
class SPOTTER_API Failed : public Error {
 public:
  using Error::Error;
  ~Failed() override;
};

/// The checks for a plugin of `kind`: those for every plugin, then the kind's own.
SPOTTER_API std::vector<Check> ChecksFor(PluginKind kind);

/// Runs one check on the plugin built with `settings` over its defaults; any exception other
/// than Skipped is a failure with its message.
SPOTTER_API Result Run(const Check& check, const Registry& registry, const PluginEntry& entry,
                       const Settings& settings = {});

/// One pairing for the boundary x intervention suite: a boundary (watching `signal`, by name)
/// and an intervention on an env.
struct Pairing {
  const PluginEntry* boundary = nullptr;
  const PluginEntry* intervention = nullptr;
  const PluginEntry* env = nullptr;
  std::string signal;  ///< Set as the boundary's "signal" parameter when it has one.
  /// The boundary's settings over its defaults (its "signal" is `signal` whatever they say).
  Settings boundary_settings = {};
  /// The intervention's settings over its defaults.
  Settings intervention_settings = {};
};

/// Every pairing of every boundary and intervention with every env of `registry`, on the
/// boundary's default signal where the env has it, else on each of the env's signals. With a
/// `subject` (a boundary or an intervention), only its pairings, with `settings` as its
/// settings; a "signal" among a boundary's settings replaces the default signal, and envs
/// without that signal are left out.
SPOTTER_API std::vector<Pairing> Pairings(const Registry& registry,
                                          const PluginEntry* subject = nullptr,
                                          const Settings& settings = {});

/// A check on a pairing; throws Skipped or Failed like Check::run.
struct PairCheck {
  std::string name;
  std::string doc;
  std::function<void(const Registry&, const Pairing&)> run;
};

/// The boundary x intervention checks.
SPOTTER_API std::vector<PairCheck> PairChecks();

/// Runs one pair check.
SPOTTER_API Result Run(const PairCheck& check, const Registry& registry, const Pairing& pairing);

}  // namespace spotter::conformance
