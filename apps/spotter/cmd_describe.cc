// spotter describe NAME [--kind KIND] [--json | --markdown]
//
// The parameter table comes from the plugin's schema; for an env, describe also creates one
// instance with the default parameters to show its spaces, signals and generalized state.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.h"
#include "spotter/format.h"

namespace spotter::cli {
namespace {

struct Row {
  std::string key, type, default_value, unit, allowed, doc;
};

std::vector<Row> Rows(const ParamSchema& schema) {
  std::vector<Row> rows;
  for (const auto& s : schema.specs()) {
    rows.push_back({s.key, ParamTypeName(s.type), FormatParamValue(s.default_value), s.unit,
                    s.AllowedText(), s.doc});
  }
  return rows;
}

std::string EscapeMarkdown(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

void PrintMarkdown(const std::vector<Row>& rows) {
  std::cout << "| key | type | default | unit | allowed | doc |\n";
  std::cout << "|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    std::cout << "| `" << r.key << "` | " << r.type << " | " << EscapeMarkdown(r.default_value)
              << " | " << (r.unit.empty() ? "–" : r.unit) << " | " << EscapeMarkdown(r.allowed)
              << " | " << EscapeMarkdown(r.doc) << " |\n";
  }
}

void PrintTable(const std::vector<Row>& rows) {
  if (rows.empty()) {
    std::cout << "  (no parameters)\n";
    return;
  }
  std::vector<std::size_t> w = {3, 4, 7, 4, 7};
  for (const auto& r : rows) {
    w[0] = std::max(w[0], r.key.size());
    w[1] = std::max(w[1], r.type.size());
    w[2] = std::max(w[2], r.default_value.size());
    w[3] = std::max(w[3], r.unit.size());
    w[4] = std::max(w[4], r.allowed.size());
  }
  auto line = [&](const Row& r) {
    std::cout << "  " << std::left;
    const std::string* cells[] = {&r.key, &r.type, &r.default_value, &r.unit, &r.allowed};
    for (int i = 0; i < 5; ++i) std::cout << std::setw(static_cast<int>(w[i]) + 2) << *cells[i];
    std::cout << r.doc << '\n';
  };
  line({"key", "type", "default", "unit", "allowed", "doc"});
  for (const auto& r : rows) line(r);
}

/// Spaces, signals and generalized state of an env made with its defaults.
nlohmann::json EnvFacts(const Registry& registry, const PluginEntry& entry) {
  auto env = Registry::CreateFrom<PluginKind::kEnv>(entry, registry.Resolve(entry, {}));
  nlohmann::json facts;
  facts["observation_space"] = Describe(env->observation_space());
  facts["action_space"] = Describe(env->action_space());
  facts["max_episode_steps"] = env->max_episode_steps();
  facts["reward_threshold"] = env->reward_threshold();
  nlohmann::json signals = nlohmann::json::array();
  for (const auto& s : env->signals()) {
    signals.push_back(
        {{"name", s.name}, {"unit", s.unit}, {"doc", s.doc}, {"coordinate", s.coordinate}});
  }
  facts["signals"] = signals;
  if (const auto* gs = env->generalized_state()) {
    facts["generalized_state"] = {{"qpos", gs->position_names()}, {"qvel", gs->velocity_names()}};
  } else {
    facts["generalized_state"] = nullptr;
  }
  return facts;
}

/// The plugins named `name`: of --kind when given, else of every kind.
std::vector<const PluginEntry*> FindMatches(const Registry& registry, const std::string& name,
                                            const std::string& kind_name) {
  if (!kind_name.empty()) {
    const auto kind = ParsePluginKind(kind_name);
    if (!kind) {
      throw UsageError("--kind '" + kind_name +
                       "' is not a plugin kind; allowed: env, agent, boundary, intervention");
    }
    return {&registry.Find(*kind, name)};
  }
  auto matches = registry.FindAnyKind(name);
  if (matches.empty()) {
    std::string available;
    for (const auto* e : registry.List()) available += (available.empty() ? "" : ", ") + e->name;
    throw PluginError("no plugin named '" + name +
                      "'; available: " + (available.empty() ? "(none)" : available));
  }
  for (auto& m : matches) m = &registry.Load(*m);  // only the plugins described are loaded
  return matches;
}

nlohmann::json ParametersJson(const ParamSchema& schema) {
  nlohmann::json params = nlohmann::json::array();
  for (const auto& s : schema.specs()) {
    nlohmann::json p = {{"key", s.key},
                        {"type", ParamTypeName(s.type)},
                        {"default", FormatParamValue(s.default_value)},
                        {"unit", s.unit},
                        {"allowed", s.AllowedText()},
                        {"doc", s.doc}};
    if (s.min) p["min"] = *s.min;
    if (s.max) p["max"] = *s.max;
    if (!s.choices.empty()) p["choices"] = s.choices;
    params.push_back(p);
  }
  return params;
}

void PrintJson(const Registry& registry, const std::vector<const PluginEntry*>& matches) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto* e : matches) {
    nlohmann::json item = {{"name", e->name},
                           {"kind", PluginKindName(e->kind)},
                           {"version", e->version},
                           {"summary", e->summary},
                           {"file", e->file.string()},
                           {"sdk_version", e->sdk_version},
                           {"parameters", ParametersJson(e->schema)}};
    if (e->kind == PluginKind::kEnv) item["env"] = EnvFacts(registry, *e);
    out.push_back(item);
  }
  std::cout << (matches.size() == 1 ? out[0] : out).dump(2) << '\n';
}

void PrintEnvFacts(const nlohmann::json& facts) {
  std::cout << "  observation  " << facts["observation_space"].get<std::string>() << '\n';
  std::cout << "  action       " << facts["action_space"].get<std::string>() << '\n';
  std::cout << "  episode      truncated at " << facts["max_episode_steps"].get<int>()
            << " steps; solved at a mean return of "
            << FormatDouble(facts["reward_threshold"].get<double>()) << '\n';
  std::cout << "  signals     ";
  for (const auto& s : facts["signals"]) {
    std::cout << ' ' << s["name"].get<std::string>() << " (" << s["unit"].get<std::string>() << ")";
  }
  std::cout << '\n';
  if (facts["generalized_state"].is_null()) {
    std::cout << "  generalized state  none\n";
    return;
  }
  std::cout << "  generalized state  qpos:";
  for (const auto& n : facts["generalized_state"]["qpos"]) std::cout << ' ' << n.get<std::string>();
  std::cout << "  qvel:";
  for (const auto& n : facts["generalized_state"]["qvel"]) std::cout << ' ' << n.get<std::string>();
  std::cout << '\n';
}

void PrintText(const Registry& registry, const std::vector<const PluginEntry*>& matches) {
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const auto* e = matches[i];
    if (i) std::cout << '\n';
    std::cout << e->name << ' ' << e->version << "  (" << PluginKindName(e->kind) << ")  "
              << e->summary << '\n';
    std::cout << "  library  " << e->file.string() << "   SDK " << e->sdk_version << '\n';
    if (e->kind == PluginKind::kEnv) PrintEnvFacts(EnvFacts(registry, *e));
    std::cout << '\n';
    PrintTable(Rows(e->schema));
  }
}

}  // namespace

int RunDescribe(const std::vector<std::string>& args) {
  CommonOptions common;
  std::string name, kind_name;
  po::options_description desc("options");
  desc.add_options()("name", po::value(&name)->required(), "plugin name (positional)")(
      "kind", po::value(&kind_name), "the kind, when several kinds share the name")(
      "json", "print JSON")("markdown", "print only the parameter table, as Markdown");
  AddCommonOptions(desc, common);
  po::positional_options_description positional;
  positional.add("name", 1);
  po::variables_map vm;
  if (Parse(args, desc, "usage: spotter describe NAME [--kind KIND] [--json | --markdown]", vm,
            &positional)) {
    return 0;
  }
  auto registry = LoadRegistry(common, std::cerr);
  const auto matches = FindMatches(*registry, name, kind_name);
  if (vm.count("json")) {
    PrintJson(*registry, matches);
  } else if (vm.count("markdown")) {
    for (const auto* e : matches) PrintMarkdown(Rows(e->schema));
  } else {
    PrintText(*registry, matches);
  }
  return 0;
}

}  // namespace spotter::cli
