#include "cli.h"

#include <filesystem>
#include <iostream>

namespace spotter::cli {

void AddCommonOptions(po::options_description& desc, CommonOptions& common) {
  desc.add_options()("help,h", "show this help")(
      "plugin-path", po::value(&common.plugin_paths)->composing(),
      "load plugins from this folder or .so file too (repeatable)");
}

bool Parse(const std::vector<std::string>& args, const po::options_description& desc,
           const std::string& usage, po::variables_map& vm,
           const po::positional_options_description* positional) {
  try {
    auto parser = po::command_line_parser(args).options(desc);
    if (positional != nullptr) {
      parser.positional(*positional);
    } else {
      parser.positional(po::positional_options_description());
    }
    po::store(parser.run(), vm);
    if (vm.count("help")) {
      std::cout << usage << "\n\n" << desc << '\n';
      return true;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(std::string(e.what()) + "; see --help");
  }
  return false;
}

std::unique_ptr<Registry> LoadRegistry(const CommonOptions& common, std::ostream& err) {
  auto registry = std::make_unique<Registry>();
  registry->AddDefaultLocations();
  for (const auto& path : common.plugin_paths) {
    if (std::filesystem::is_directory(path)) {
      registry->AddFolder(path);
    } else {
      registry->AddFile(path);
    }
  }
  for (const auto& problem : registry->problems()) {
    err << "spotter: warning: " << problem.message << '\n';
  }
  return registry;
}

PrefixedSettings SplitSettings(const std::vector<std::string>& sets,
                               const std::vector<std::string>& allowed) {
  PrefixedSettings out;
  std::string allowed_text;
  for (const auto& a : allowed) allowed_text += (allowed_text.empty() ? "" : ", ") + a + ".KEY";
  for (const auto& text : sets) {
    const auto dot = text.find('.');
    const auto eq = text.find('=');
    if (dot == std::string::npos || eq == std::string::npos || dot > eq || eq == dot + 1) {
      throw UsageError("--set '" + text +
                       "' is not PREFIX.KEY=VALUE; allowed prefixes: " + allowed_text);
    }
    const std::string prefix = text.substr(0, dot);
    const std::string key = text.substr(dot + 1, eq - dot - 1);
    const std::string value = text.substr(eq + 1);
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == prefix;
    if (!ok) {
      throw UsageError("--set '" + text + "': prefix '" + prefix +
                       "' is not used by this command; allowed: " + allowed_text);
    }
    Settings* target = prefix == "env"        ? &out.env
                       : prefix == "agent"    ? &out.agent
                       : prefix == "boundary" ? &out.boundary
                                              : &out.intervention;
    target->emplace_back(key, value);
  }
  return out;
}

}  // namespace spotter::cli
