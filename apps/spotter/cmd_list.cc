// spotter list [--kind KIND] [--json]
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.h"

namespace spotter::cli {

int RunList(const std::vector<std::string>& args) {
  CommonOptions common;
  std::string kind_name;
  po::options_description desc("options");
  desc.add_options()("kind", po::value(&kind_name),
                     "only plugins of this kind: env, agent, boundary, intervention")(
      "json", "print a JSON array instead of a table");
  AddCommonOptions(desc, common);
  po::variables_map vm;
  if (Parse(args, desc, "usage: spotter list [--kind KIND] [--json] [--plugin-path DIR]...", vm)) {
    return 0;
  }
  std::optional<PluginKind> kind;
  if (!kind_name.empty()) {
    kind = ParsePluginKind(kind_name);
    if (!kind) {
      throw UsageError("--kind '" + kind_name +
                       "' is not a plugin kind; allowed: env, agent, boundary, intervention");
    }
  }
  auto registry = LoadRegistry(common, std::cerr);
  const auto entries = registry->List(kind);

  if (vm.count("json")) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto* e : entries) {
      out.push_back({{"name", e->name},
                     {"kind", PluginKindName(e->kind)},
                     {"version", e->version},
                     {"sdk_version", e->sdk_version},
                     {"summary", e->summary},
                     {"file", e->file.string()}});
    }
    std::cout << out.dump(2) << '\n';
    return 0;
  }
  std::size_t name_width = 4, version_width = 7;
  for (const auto* e : entries) {
    name_width = std::max(name_width, e->name.size());
    version_width = std::max(version_width, e->version.size());
  }
  std::cout << std::left << std::setw(static_cast<int>(name_width) + 2) << "NAME" << std::setw(14)
            << "KIND" << std::setw(static_cast<int>(version_width) + 2) << "VERSION"
            << "FILE\n";
  for (const auto* e : entries) {
    std::cout << std::left << std::setw(static_cast<int>(name_width) + 2) << e->name
              << std::setw(14) << PluginKindName(e->kind)
              << std::setw(static_cast<int>(version_width) + 2) << e->version << e->file.string()
              << '\n';
  }
  if (entries.empty()) std::cerr << "spotter list: no plugins found\n";
  return 0;
}

}  // namespace spotter::cli
