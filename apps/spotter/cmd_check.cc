// spotter check NAME|FILE.so [--kind KIND] [--set PREFIX.KEY=VALUE]... [--failures] : the
// conformance checks of the plugin's kind (the code the ctest suites run), one line per check:
// pass, fail with the reason, or skip with why. Boundaries and interventions also run the
// pairing checks on every env they meet. --set builds the plugin checked with those settings
// over its defaults; --failures prints only the failing checks. Exit status 1 when any check
// fails.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli.h"
#include "spotter/conformance.h"

namespace spotter::cli {
namespace {

constexpr const char* kUsage =
    "usage: spotter check NAME|FILE.so [--kind KIND] [--set PREFIX.KEY=VALUE]... [--failures] "
    "[--plugin-path DIR]...";

struct CheckOptions {
  CommonOptions common;
  std::string target, kind_name;
  std::vector<std::string> sets;
  bool failures_only = false, quiet = false;
};

/// The plugins named by the command line: the one of a file, of --kind, or of every kind.
std::vector<const PluginEntry*> FindEntries(const Registry& registry, const CheckOptions& o,
                                            bool is_file) {
  std::vector<const PluginEntry*> entries;
  if (is_file) {
    const auto file = std::filesystem::weakly_canonical(std::filesystem::absolute(o.target));
    for (const auto* e : registry.List()) {
      if (e->file == file) entries.push_back(e);
    }
  } else if (!o.kind_name.empty()) {
    const auto kind = ParsePluginKind(o.kind_name);
    if (!kind) {
      throw UsageError("--kind '" + o.kind_name +
                       "' is not a plugin kind; allowed: env, agent, boundary, intervention");
    }
    entries.push_back(&registry.Find(*kind, o.target));
  } else {
    entries = registry.FindAnyKind(o.target);
    if (entries.empty()) {
      std::string available;
      for (const auto* e : registry.List()) available += (available.empty() ? "" : ", ") + e->name;
      throw PluginError("no plugin named '" + o.target + "'; available: " + available);
    }
  }
  return entries;
}

/// The --set settings split by prefix; a prefix must be the kind of a plugin checked.
PrefixedSettings SplitCheckSettings(const std::vector<std::string>& sets,
                                    const std::vector<const PluginEntry*>& entries) {
  std::vector<std::string> kinds;
  std::string checked, allowed;
  for (const auto* e : entries) {
    kinds.push_back(PluginKindName(e->kind));
    checked += (checked.empty() ? "" : ", ") + Who(e->kind, e->name);
    allowed += (allowed.empty() ? "" : ", ") + kinds.back() + ".KEY";
  }
  for (const auto& text : sets) {
    const std::string prefix = text.substr(0, text.find('.'));
    const bool is_kind = ParsePluginKind(prefix).has_value();
    if (is_kind && std::find(kinds.begin(), kinds.end(), prefix) == kinds.end()) {
      throw UsageError("--set '" + text + "': prefix '" + prefix +
                       "' is not the kind of the plugin checked (" + checked +
                       "); allowed: " + allowed);
    }
  }
  return SplitSettings(sets, kinds);
}

const Settings& SettingsOfKind(const PrefixedSettings& split, PluginKind kind) {
  switch (kind) {
    case PluginKind::kEnv:
      return split.env;
    case PluginKind::kAgent:
      return split.agent;
    case PluginKind::kBoundary:
      return split.boundary;
    case PluginKind::kIntervention:
      break;
  }
  return split.intervention;
}

/// Prints one line per check (only the failures with --failures) and counts them.
class Report {
 public:
  explicit Report(bool failures_only) : failures_only_(failures_only) {}
  void Add(const std::string& name, const conformance::Result& r) {
    (r.status == conformance::Status::kPass   ? passed_
     : r.status == conformance::Status::kFail ? failed_
                                              : skipped_)++;
    if (failures_only_ && r.status != conformance::Status::kFail) return;
    std::cout << conformance::StatusName(r.status) << "  " << name;
    if (!r.detail.empty()) std::cout << ": " << r.detail;
    std::cout << '\n';
  }
  int Finish() const {
    std::cout << passed_ << " passed, " << failed_ << " failed, " << skipped_ << " skipped\n";
    return failed_ > 0 ? 1 : 0;
  }

 private:
  bool failures_only_;
  int passed_ = 0, failed_ = 0, skipped_ = 0;
};

/// The checks of `entry`'s kind and, for a boundary or intervention, those of its pairings.
void CheckPlugin(const Registry& registry, const PluginEntry& entry, const Settings& settings,
                 Report& report) {
  std::cout << Who(entry.kind, entry.name) << " " << entry.version << " (" << entry.file.string()
            << ")\n";
  for (const auto& check : conformance::ChecksFor(entry.kind)) {
    report.Add(check.name, conformance::Run(check, registry, entry, settings));
  }
  if (entry.kind != PluginKind::kBoundary && entry.kind != PluginKind::kIntervention) return;
  for (const auto& p : conformance::Pairings(registry, &entry, settings)) {
    const std::string label = p.boundary->name + " x " + p.intervention->name + " on " +
                              p.env->name + " (" + p.signal + ")";
    for (const auto& check : conformance::PairChecks()) {
      report.Add(label + ": " + check.name, conformance::Run(check, registry, p));
    }
  }
}

}  // namespace

int RunCheck(const std::vector<std::string>& args) {
  CheckOptions o;
  po::options_description desc("options");
  desc.add_options()("plugin", po::value(&o.target)->required(),
                     "plugin name or .so file (positional)")(
      "kind", po::value(&o.kind_name), "the kind, when several kinds share the name")(
      "set", po::value(&o.sets)->composing(),
      "PREFIX.KEY=VALUE: a setting of the plugin checked, PREFIX its kind (env, agent, boundary "
      "or intervention); repeatable")("failures,q", po::bool_switch(&o.failures_only),
                                      "print only the failing checks (and the summary)")(
      "quiet", po::bool_switch(&o.quiet), "the same as --failures");
  AddCommonOptions(desc, o.common);
  po::positional_options_description positional;
  positional.add("plugin", 1);
  po::variables_map vm;
  if (Parse(args, desc, kUsage, vm, &positional)) return 0;
  // A file is loaded explicitly, so that a file that cannot be loaded fails the check.
  const bool is_file = o.target.size() > 3 && o.target.compare(o.target.size() - 3, 3, ".so") == 0;
  if (is_file) o.common.plugin_paths.push_back(o.target);
  auto registry = LoadRegistry(o.common, std::cerr);
  const auto entries = FindEntries(*registry, o, is_file);
  const PrefixedSettings split = SplitCheckSettings(o.sets, entries);
  // Settings the plugin rejects are the user's mistake, not a failing check.
  for (const auto* entry : entries) registry->Resolve(*entry, SettingsOfKind(split, entry->kind));

  Report report(o.failures_only || o.quiet);
  for (const auto* entry : entries) {
    CheckPlugin(*registry, *entry, SettingsOfKind(split, entry->kind), report);
  }
  return report.Finish();
}

}  // namespace spotter::cli
