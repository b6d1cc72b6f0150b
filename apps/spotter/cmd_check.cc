// spotter check NAME|FILE.so [--kind KIND] : the conformance checks of the plugin's kind (the
// code the ctest suites run), one line per check: pass, fail with the reason, or skip with why.
// Boundaries and interventions also run the pairing checks on every env they meet. Exit status
// 1 when any check fails.
#include <filesystem>
#include <iostream>

#include "cli.h"
#include "spotter/conformance.h"

namespace spotter::cli {

int RunCheck(const std::vector<std::string>& args) {
  CommonOptions common;
  std::string target, kind_name;
  po::options_description desc("options");
  desc.add_options()("plugin", po::value(&target)->required(),
                     "plugin name or .so file (positional)")(
      "kind", po::value(&kind_name), "the kind, when several kinds share the name");
  AddCommonOptions(desc, common);
  po::positional_options_description positional;
  positional.add("plugin", 1);
  po::variables_map vm;
  if (Parse(args, desc, "usage: spotter check NAME|FILE.so [--kind KIND] [--plugin-path DIR]...",
            vm, &positional)) {
    return 0;
  }
  // A file is loaded explicitly, so that a file that cannot be loaded fails the check.
  const bool is_file = target.size() > 3 && target.compare(target.size() - 3, 3, ".so") == 0;
  if (is_file) common.plugin_paths.push_back(target);
  auto registry = LoadRegistry(common, std::cerr);

  std::vector<const PluginEntry*> entries;
  if (is_file) {
    const auto file = std::filesystem::weakly_canonical(std::filesystem::absolute(target));
    for (const auto* e : registry->List()) {
      if (e->file == file) entries.push_back(e);
    }
  } else if (!kind_name.empty()) {
    const auto kind = ParsePluginKind(kind_name);
    if (!kind) {
      throw UsageError("--kind '" + kind_name +
                       "' is not a plugin kind; allowed: env, agent, boundary, intervention");
    }
    entries.push_back(&registry->Find(*kind, target));
  } else {
    entries = registry->FindAnyKind(target);
    if (entries.empty()) {
      std::string available;
      for (const auto* e : registry->List()) available += (available.empty() ? "" : ", ") + e->name;
      throw PluginError("no plugin named '" + target + "'; available: " + available);
    }
  }

  int passed = 0, failed = 0, skipped = 0;
  auto print = [&](const std::string& name, const conformance::Result& r) {
    std::cout << conformance::StatusName(r.status) << "  " << name;
    if (!r.detail.empty()) std::cout << ": " << r.detail;
    std::cout << '\n';
    (r.status == conformance::Status::kPass   ? passed
     : r.status == conformance::Status::kFail ? failed
                                              : skipped)++;
  };
  for (const auto* entry : entries) {
    std::cout << Who(entry->kind, entry->name) << " " << entry->version << " ("
              << entry->file.string() << ")\n";
    for (const auto& check : conformance::ChecksFor(entry->kind)) {
      print(check.name, conformance::Run(check, *registry, *entry));
    }
    if (entry->kind == PluginKind::kBoundary || entry->kind == PluginKind::kIntervention) {
      for (const auto& p : conformance::Pairings(*registry)) {
        if (p.boundary != entry && p.intervention != entry) continue;
        const std::string label = p.boundary->name + " x " + p.intervention->name + " on " +
                                  p.env->name + " (" + p.signal + ")";
        for (const auto& check : conformance::PairChecks()) {
          print(label + ": " + check.name, conformance::Run(check, *registry, p));
        }
      }
    }
  }
  std::cout << passed << " passed, " << failed << " failed, " << skipped << " skipped\n";
  return failed > 0 ? 1 : 0;
}

}  // namespace spotter::cli
