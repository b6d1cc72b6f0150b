// spotter rollout --env NAME [--agent NAME] [--set PREFIX.KEY=VALUE]... [--seed S] [--episodes N]
//                 [--csv FILE|-] [--deterministic]
//
// Runs episodes of an agent in an env without training, guarded by a boundary when one is given.
// The CSV has one row per step, with the observation the action was chosen from and the action
// executed; with a boundary also the agent's proposed action, the contact and the penalty. The
// env's first reset uses the seed and later ones continue its stream (Gymnasium's
// reset(seed=None)); the agent draws from a seed derived from the same seed, so the same seed gives
// a byte-identical CSV.
#include <iostream>
#include <memory>
#include <optional>

#include "cli.h"
#include "spotter/format.h"
#include "spotter/guard_factory.h"
#include "spotter/io.h"
#include "spotter/run_config.h"
#include "spotter/run_episode.h"

namespace spotter::cli {
namespace {

/// Appends a value of `space` in its element type: integers for Discrete, float text for
/// float32 boxes.
void AppendValue(std::string& row, const Space& space, double value) {
  if (std::holds_alternative<Discrete>(space)) {
    row += std::to_string(static_cast<std::int64_t>(value));
  } else if (std::get<Box>(space).dtype == Dtype::kFloat32) {
    AppendFloat(row, static_cast<float>(value));
  } else {
    AppendDouble(row, value);
  }
}

struct RolloutOptions {
  CommonOptions common;
  std::string env, agent = "random", csv, boundary, interventions;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  std::int64_t episodes = 1;
  bool deterministic = false;
};

std::string CsvHeader(Eigen::Index n_obs, Eigen::Index n_act, bool guarded) {
  std::string row = "episode,step";
  for (Eigen::Index i = 0; i < n_obs; ++i) row += ",obs_" + std::to_string(i);
  for (Eigen::Index i = 0; i < n_act; ++i) row += ",action_" + std::to_string(i);
  if (guarded) {
    for (Eigen::Index i = 0; i < n_act; ++i) row += ",proposed_action_" + std::to_string(i);
    row += ",contact,penalty";
  }
  return row + ",reward,terminated,truncated\n";
}

/// One CSV row of a step.
void AppendStep(std::string& row, std::int64_t episode, const EpisodeStep& s, bool guarded,
                const Space& obs_space, const Space& act_space) {
  row.clear();
  row += std::to_string(episode);
  row += ',';
  row += std::to_string(s.t);
  for (Eigen::Index i = 0; i < s.observation.size(); ++i) {
    row += ',';
    AppendValue(row, obs_space, s.observation[i]);
  }
  for (Eigen::Index i = 0; i < s.action.size(); ++i) {
    row += ',';
    AppendValue(row, act_space, s.action[i]);
  }
  if (guarded) {
    for (Eigen::Index i = 0; i < s.record->proposed.size(); ++i) {
      row += ',';
      AppendValue(row, act_space, s.record->proposed[i]);
    }
    row += s.record->contact ? ",1," : ",0,";
    AppendDouble(row, s.record->penalty);
  }
  row += ',';
  AppendDouble(row, s.result.reward);
  row += s.result.terminated ? ",1" : ",0";
  row += s.result.truncated ? ",1\n" : ",0\n";
}

void PrintEpisode(std::ostream& out, std::int64_t episode, const EpisodeTotals& t, bool guarded) {
  out << "episode " << episode << ": return " << FormatDouble(t.task_return) << ", length "
      << t.length << (t.terminated ? ", terminated" : ", truncated");
  if (guarded) {
    out << ", contacts " << t.contacts << ", training return " << FormatDouble(t.training_return);
  }
  out << '\n';
}

po::options_description RolloutDescription(RolloutOptions& o) {
  po::options_description desc("options");
  desc.add_options()("env", po::value(&o.env)->required(), "env plugin to run")(
      "agent", po::value(&o.agent)->default_value("random"), "agent plugin that acts")(
      "boundary", po::value(&o.boundary), "boundary plugin guarding the env")(
      "intervention", po::value(&o.interventions),
      "interventions on contact, in order (I[,I...]); default: the boundary's own")(
      "set", po::value(&o.sets)->composing(),
      "PREFIX.KEY=VALUE with PREFIX env, agent, boundary or intervention[.NAME] (repeatable)")(
      "seed", po::value(&o.seed)->default_value(0), "seed of the env's first reset and the agent")(
      "episodes", po::value(&o.episodes)->default_value(1), "episodes to run (>= 1)")(
      "csv", po::value(&o.csv), "write every step as CSV to FILE, or to stdout with '-'")(
      "deterministic", po::bool_switch(&o.deterministic),
      "act with the mode of the agent's policy");
  AddCommonOptions(desc, o.common);
  return desc;
}

}  // namespace

int RunRollout(const std::vector<std::string>& args) {
  RolloutOptions o;
  const po::options_description desc = RolloutDescription(o);
  po::variables_map vm;
  if (Parse(args, desc,
            "usage: spotter rollout --env NAME [--agent NAME] [--boundary NAME "
            "[--intervention I[,I...]]] [--set PREFIX.KEY=VALUE]... [--seed S] [--episodes N] "
            "[--csv FILE|-]",
            vm)) {
    return 0;
  }
  constexpr std::int64_t kMaxEpisodes = 1'000'000;
  if (o.episodes < 1) {
    throw UsageError("--episodes " + std::to_string(o.episodes) + " must be at least 1");
  }
  if (o.episodes > kMaxEpisodes) {
    throw UsageError("--episodes " + std::to_string(o.episodes) + " is too many; allowed: 1 to " +
                     std::to_string(kMaxEpisodes));
  }
  const auto settings = SplitSettings(o.sets, SettingPrefixes());
  if (o.boundary.empty() && !settings.boundary.empty()) {
    throw UsageError("--set boundary." + settings.boundary[0].first + " needs --boundary NAME");
  }
  // Resolve every plugin and parameter, and check the pairing, before the first step.
  auto registry = LoadRegistry(o.common, std::cerr);
  auto env = registry->Create<PluginKind::kEnv>(o.env, settings.env);
  auto agent = registry->Create<PluginKind::kAgent>(o.agent, settings.agent);
  std::optional<PluginChoice> boundary;
  if (!o.boundary.empty()) boundary = PluginChoice{o.boundary, settings.boundary};
  GuardFactory guards(*registry, boundary, SplitList(o.interventions), settings.intervention);
  Guard& guard = guards.Make(*env, Who(PluginKind::kEnv, o.env));
  for (const auto& w : guard.warnings()) std::cerr << "spotter rollout: warning: " << w << '\n';
  const Space& obs_space = env->observation_space();
  const Space& act_space = env->action_space();
  agent->Initialize({obs_space, act_space, DeriveSeed(o.seed, kAgentSeedStream)});

  std::unique_ptr<AtomicFile> file;
  std::ostream* out = o.csv == "-" ? &std::cout : nullptr;
  if (!o.csv.empty() && o.csv != "-") {
    try {
      file = std::make_unique<AtomicFile>(o.csv);
    } catch (const Error& e) {
      throw UsageError(std::string("--csv: ") + e.what());
    }
    out = &file->stream();
  }
  std::ostream& summary = o.csv == "-" ? std::cerr : std::cout;
  if (out != nullptr)
    *out << CsvHeader(FlatSize(obs_space), FlatSize(act_space), guard.has_boundary());
  const Actor act = AgentActor(*agent, o.deterministic);
  std::string row;
  for (std::int64_t episode = 0; episode < o.episodes; ++episode) {
    const auto seed = episode == 0 ? std::optional<std::uint64_t>(o.seed) : std::nullopt;
    const EpisodeTotals t = RunEpisode(*env, &guard, seed, act, [&](const EpisodeStep& s) {
      if (out == nullptr) return;
      AppendStep(row, episode, s, guard.has_boundary(), obs_space, act_space);
      *out << row;
    });
    PrintEpisode(summary, episode, t, guard.has_boundary());
  }
  if (file) file->Commit();
  if (out == &std::cout) std::cout.flush();
  return 0;
}

}  // namespace spotter::cli
