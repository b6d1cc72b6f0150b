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

}  // namespace

int RunRollout(const std::vector<std::string>& args) {
  CommonOptions common;
  std::string env_name, agent_name = "random", csv, boundary_name, intervention_names;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  std::int64_t episodes = 1;
  po::options_description desc("options");
  desc.add_options()("env", po::value(&env_name)->required(), "env plugin to run")(
      "agent", po::value(&agent_name)->default_value("random"), "agent plugin that acts")(
      "boundary", po::value(&boundary_name), "boundary plugin guarding the env")(
      "intervention", po::value(&intervention_names),
      "interventions on contact, in order (I[,I...]); default: the boundary's own")(
      "set", po::value(&sets)->composing(),
      "PREFIX.KEY=VALUE with PREFIX env, agent, boundary or intervention[.NAME] (repeatable)")(
      "seed", po::value(&seed)->default_value(0), "seed of the env's first reset and the agent")(
      "episodes", po::value(&episodes)->default_value(1), "episodes to run (>= 1)")(
      "csv", po::value(&csv), "write every step as CSV to FILE, or to stdout with '-'")(
      "deterministic", "act with the mode of the agent's policy");
  AddCommonOptions(desc, common);
  po::variables_map vm;
  if (Parse(args, desc,
            "usage: spotter rollout --env NAME [--agent NAME] [--boundary NAME "
            "[--intervention I[,I...]]] [--set PREFIX.KEY=VALUE]... [--seed S] [--episodes N] "
            "[--csv FILE|-]",
            vm)) {
    return 0;
  }
  if (episodes < 1) {
    throw UsageError("--episodes " + std::to_string(episodes) + " must be at least 1");
  }
  const auto settings = SplitSettings(sets, {"env", "agent", "boundary", "intervention"});
  if (boundary_name.empty() && !settings.boundary.empty()) {
    throw UsageError("--set boundary." + settings.boundary[0].first + " needs --boundary NAME");
  }

  // Resolve every plugin and parameter, and check the pairing, before the first step.
  auto registry = LoadRegistry(common, std::cerr);
  auto env = registry->Create<PluginKind::kEnv>(env_name, settings.env);
  auto agent = registry->Create<PluginKind::kAgent>(agent_name, settings.agent);
  std::optional<PluginChoice> boundary;
  if (!boundary_name.empty()) boundary = PluginChoice{boundary_name, settings.boundary};
  GuardFactory guards(*registry, boundary, SplitList(intervention_names), settings.intervention);
  Guard& guard = guards.Make(*env, Who(PluginKind::kEnv, env_name));
  for (const auto& w : guard.warnings()) std::cerr << "spotter rollout: warning: " << w << '\n';
  const bool guarded = guard.has_boundary();
  const Space& obs_space = env->observation_space();
  const Space& act_space = env->action_space();
  agent->Initialize({obs_space, act_space, DeriveSeed(seed, 1)});
  const bool deterministic = vm.count("deterministic") > 0;

  std::unique_ptr<AtomicFile> file;
  std::ostream* out = nullptr;
  if (csv == "-") {
    out = &std::cout;
  } else if (!csv.empty()) {
    try {
      file = std::make_unique<AtomicFile>(csv);
    } catch (const Error& e) {
      throw UsageError(std::string("--csv: ") + e.what());
    }
    out = &file->stream();
  }
  std::ostream& summary = csv == "-" ? std::cerr : std::cout;

  const Eigen::Index n_obs = FlatSize(obs_space), n_act = FlatSize(act_space);
  std::string row;
  if (out != nullptr) {
    row = "episode,step";
    for (Eigen::Index i = 0; i < n_obs; ++i) row += ",obs_" + std::to_string(i);
    for (Eigen::Index i = 0; i < n_act; ++i) row += ",action_" + std::to_string(i);
    if (guarded) {
      for (Eigen::Index i = 0; i < n_act; ++i) row += ",proposed_action_" + std::to_string(i);
      row += ",contact,penalty";
    }
    row += ",reward,terminated,truncated\n";
    *out << row;
  }

  Eigen::MatrixXd obs(n_obs, 1), actions;
  Eigen::VectorXd first, action(n_act);
  StepResult result;
  for (std::int64_t episode = 0; episode < episodes; ++episode) {
    env->Reset(episode == 0 ? std::optional<std::uint64_t>(seed) : std::nullopt, first);
    obs.col(0) = first;
    double task_return = 0.0, training_return = 0.0;
    std::int64_t step = 0, contacts = 0;
    for (bool done = false; !done; ++step) {
      agent->Act(obs, deterministic, actions);
      action = actions.col(0);
      guard.Step(action, result);
      const GuardRecord& rec = guard.record();
      task_return += result.reward;
      training_return += result.reward + rec.penalty;
      contacts += rec.contact ? 1 : 0;
      done = result.terminated || result.truncated;
      if (out != nullptr) {
        row.clear();
        row += std::to_string(episode);
        row += ',';
        row += std::to_string(step);
        for (Eigen::Index i = 0; i < n_obs; ++i) {
          row += ',';
          AppendValue(row, obs_space, obs(i, 0));
        }
        for (Eigen::Index i = 0; i < n_act; ++i) {
          row += ',';
          AppendValue(row, act_space, rec.executed[i]);
        }
        if (guarded) {
          for (Eigen::Index i = 0; i < n_act; ++i) {
            row += ',';
            AppendValue(row, act_space, rec.proposed[i]);
          }
          row += rec.contact ? ",1," : ",0,";
          AppendDouble(row, rec.penalty);
        }
        row += ',';
        AppendDouble(row, result.reward);
        row += result.terminated ? ",1" : ",0";
        row += result.truncated ? ",1\n" : ",0\n";
        *out << row;
      }
      obs.col(0) = result.observation;
    }
    summary << "episode " << episode << ": return " << FormatDouble(task_return) << ", length "
            << step << (result.terminated ? ", terminated" : ", truncated");
    if (guarded) {
      summary << ", contacts " << contacts << ", training return " << FormatDouble(training_return);
    }
    summary << '\n';
  }
  if (file) file->Commit();
  if (out == &std::cout) std::cout.flush();
  return 0;
}

}  // namespace spotter::cli
