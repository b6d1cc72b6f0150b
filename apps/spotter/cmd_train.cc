// spotter train --env E --agent A [--boundary B] [--intervention I[,I...]] [--set P.K=V]...
//               [--config FILE.yaml] --steps N [--seed S] [--out DIR] [--eval-every N]
//               [--eval-episodes N] [--threads N] [--checkpoint-every N] [--resume DIR]
// spotter eval --run DIR [--episodes N]
//
// A YAML config holds the same keys as the command line (env, agent, boundary, intervention,
// set, steps, seed, out, eval-every, eval-episodes, threads, checkpoint-every); the command line
// wins over it, and its --set values come after the file's.
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <csignal>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "cli.h"
#include "spotter/format.h"
#include "spotter/trainer.h"

namespace spotter::cli {
namespace {

std::atomic<int> g_stop{0};

void OnSignal(int signal) { g_stop.store(signal); }

/// The keys a train config file may hold, normalized to the command line's spelling.
struct FileConfig {
  std::map<std::string, std::string> scalars;  // env, agent, boundary, steps, ...
  std::vector<std::string> interventions;
  std::vector<std::string> sets;
};

std::string ScalarText(const YAML::Node& node, const std::string& who) {
  if (!node.IsScalar()) throw UsageError(who + " must be a single value");
  return node.Scalar();
}

FileConfig ReadConfigFile(const std::string& file) {
  static const std::set<std::string> kScalars = {
      "env", "agent",      "boundary",      "steps",   "seed",
      "out", "eval-every", "eval-episodes", "threads", "checkpoint-every"};
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw UsageError("config '" + file + "': cannot read the file");
  } catch (const YAML::Exception& e) {
    throw UsageError("config '" + file + "': line " + std::to_string(e.mark.line + 1) + ": " +
                     e.msg);
  }
  FileConfig out;
  if (root.IsNull()) return out;
  if (!root.IsMap()) throw UsageError("config '" + file + "': the top level must be a mapping");
  for (const auto& item : root) {
    std::string key = item.first.as<std::string>();
    for (char& c : key) c = c == '_' ? '-' : c;
    const std::string who = "config '" + file + "': '" + key + "'";
    if (key == "description" || key == "sweep") continue;  // notes, and the sweeps' own keys
    if (kScalars.count(key)) {
      out.scalars[key] = ScalarText(item.second, who);
    } else if (key == "intervention" || key == "interventions") {
      if (item.second.IsSequence()) {
        for (const auto& n : item.second) out.interventions.push_back(ScalarText(n, who));
      } else {
        out.interventions = SplitList(ScalarText(item.second, who));
      }
    } else if (key == "set") {
      if (item.second.IsMap()) {
        for (const auto& kv : item.second) {
          out.sets.push_back(kv.first.as<std::string>() + "=" + ScalarText(kv.second, who));
        }
      } else if (item.second.IsSequence()) {
        for (const auto& n : item.second) out.sets.push_back(ScalarText(n, who));
      } else {
        throw UsageError(who + " must map PREFIX.KEY to values");
      }
    } else {
      throw UsageError("config '" + file + "': unknown key '" + item.first.as<std::string>() +
                       "'; allowed: env, agent, boundary, intervention, set, steps, seed, out, "
                       "eval-every, eval-episodes, threads, checkpoint-every, description");
    }
  }
  return out;
}

template <class T>
T ParseNumber(const std::string& text, const std::string& who) {
  T value{};
  std::istringstream in(text);
  in >> value;
  if (!in || !in.eof()) throw UsageError(who + " = '" + text + "' is not a whole number");
  return value;
}

}  // namespace

int RunTrain(const std::vector<std::string>& args) {
  CommonOptions common;
  std::string env, agent, boundary, intervention, config_file, out, resume;
  std::vector<std::string> sets;
  std::int64_t steps = 0, eval_every = 5000, checkpoint_every = 0, stop_at_step = 0;
  std::uint64_t seed = 0;
  int eval_episodes = 10, threads = 1;
  po::options_description desc("options");
  desc.add_options()("env", po::value(&env), "env plugin")("agent", po::value(&agent),
                                                           "agent plugin")(
      "boundary", po::value(&boundary), "boundary plugin (training only, never evaluation)")(
      "intervention", po::value(&intervention),
      "interventions on contact, in order (I[,I...]); default: the boundary's own")(
      "set", po::value(&sets)->composing(),
      "PREFIX.KEY=VALUE with PREFIX env, agent, boundary or intervention[.NAME] (repeatable)")(
      "config", po::value(&config_file), "YAML file with the same keys; the command line wins")(
      "steps", po::value(&steps), "env steps of training")(
      "seed", po::value(&seed)->default_value(0), "seed of everything random in the run")(
      "out", po::value(&out), "run folder (default runs/ENV-AGENT[-BOUNDARY]-sSEED)")(
      "eval-every", po::value(&eval_every)->default_value(5000),
      "env steps between evaluations (deterministic, without boundary)")(
      "eval-episodes", po::value(&eval_episodes)->default_value(10), "episodes per evaluation")(
      "threads", po::value(&threads)->default_value(1), "CPU threads for the agent")(
      "checkpoint-every", po::value(&checkpoint_every)->default_value(0),
      "env steps between checkpoints (0: at each evaluation)")(
      "resume", po::value(&resume), "continue the run in this folder from its latest checkpoint")(
      "stop-at-step", po::value(&stop_at_step)->default_value(0),
      "stop as an interrupt would, once this many steps are done (for testing --resume)");
  AddCommonOptions(desc, common);
  po::variables_map vm;
  if (Parse(args, desc,
            "usage: spotter train --env E --agent A [--boundary B] [--intervention I[,I...]] "
            "[--set PREFIX.KEY=VALUE]... [--config FILE.yaml] --steps N [--seed S] [--out DIR]\n"
            "       spotter train --resume DIR [--steps N]",
            vm)) {
    return 0;
  }
  auto registry = LoadRegistry(common, std::cerr);
  std::unique_ptr<Trainer> trainer;

  if (!resume.empty()) {
    // Resuming: the run folder's config.json decides; only --steps may extend the plan.
    for (const char* key : {"env", "agent", "boundary", "intervention", "set", "config", "out"}) {
      if (vm.count(key)) {
        throw UsageError(std::string("--resume takes its configuration from the run folder; --") +
                         key + " is not allowed with it (only --steps, to change the plan)");
      }
    }
    std::optional<std::int64_t> new_steps;
    if (vm.count("steps")) new_steps = steps;
    trainer = Trainer::Resume(*registry, resume, new_steps);
    out = resume;
  } else {
    // The file first, then the command line over it.
    FileConfig file;
    if (!config_file.empty()) file = ReadConfigFile(config_file);
    auto pick = [&](const char* key, std::string& value) {
      if (!vm.count(key) || vm[key].defaulted()) {
        auto it = file.scalars.find(key);
        if (it != file.scalars.end()) value = it->second;
      }
    };
    std::string steps_text = vm.count("steps") ? std::to_string(steps) : "";
    std::string seed_text = std::to_string(seed), eval_every_text = std::to_string(eval_every),
                eval_episodes_text = std::to_string(eval_episodes),
                threads_text = std::to_string(threads),
                checkpoint_text = std::to_string(checkpoint_every);
    pick("env", env);
    pick("agent", agent);
    pick("boundary", boundary);
    pick("out", out);
    pick("steps", steps_text);
    pick("seed", seed_text);
    pick("eval-every", eval_every_text);
    pick("eval-episodes", eval_episodes_text);
    pick("threads", threads_text);
    pick("checkpoint-every", checkpoint_text);
    if (env.empty()) throw UsageError("the option '--env' is required (or 'env' in --config)");
    if (agent.empty())
      throw UsageError("the option '--agent' is required (or 'agent' in --config)");
    if (steps_text.empty()) {
      throw UsageError("the option '--steps' is required (or 'steps' in --config)");
    }

    RunConfig config;
    config.steps = ParseNumber<std::int64_t>(steps_text, "--steps");
    config.seed = ParseNumber<std::uint64_t>(seed_text, "--seed");
    config.eval_every = ParseNumber<std::int64_t>(eval_every_text, "--eval-every");
    config.eval_episodes = ParseNumber<int>(eval_episodes_text, "--eval-episodes");
    config.threads = ParseNumber<int>(threads_text, "--threads");
    config.checkpoint_every = ParseNumber<std::int64_t>(checkpoint_text, "--checkpoint-every");
    std::vector<std::string> all_sets = file.sets;
    all_sets.insert(all_sets.end(), sets.begin(), sets.end());
    const auto split = SplitSettings(all_sets, {"env", "agent", "boundary", "intervention"});
    config.env = {env, split.env};
    config.agent = {agent, split.agent};
    if (!boundary.empty())
      config.boundary = PluginChoice{boundary, split.boundary};
    else if (!split.boundary.empty()) {
      throw UsageError("--set boundary." + split.boundary[0].first + " needs --boundary NAME");
    }
    config.interventions = vm.count("intervention") ? SplitList(intervention) : file.interventions;
    config.intervention_settings = split.intervention;
    if (out.empty()) {
      out = "runs/" + env + "-" + agent + (boundary.empty() ? "" : "-" + boundary) + "-s" +
            std::to_string(config.seed);
    }
    trainer = std::make_unique<Trainer>(*registry, config, out);
  }

  for (const auto& w : trainer->warnings()) std::cerr << "spotter train: warning: " << w << '\n';
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const TrainResult result =
      trainer->Run(&g_stop, &std::cerr, ::isatty(STDERR_FILENO) != 0, stop_at_step);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!result.completed) {
    std::cerr << "spotter train: stopped at step " << result.steps << "; checkpoint in '" << out
              << "/checkpoints/latest'; continue with: spotter train --resume " << out << '\n';
    return g_stop.load() != 0 ? 128 + g_stop.load() : 3;
  }
  std::cout << "run " << out << ": " << result.steps << " steps, final evaluation return "
            << FormatDouble(result.final_eval_return) << ", steps to threshold "
            << (result.steps_to_threshold ? std::to_string(*result.steps_to_threshold)
                                          : std::string("not reached"))
            << '\n';
  return 0;
}

int RunEval(const std::vector<std::string>& args) {
  CommonOptions common;
  std::string run;
  int episodes = 100;
  po::options_description desc("options");
  desc.add_options()("run", po::value(&run)->required(), "run folder")(
      "episodes", po::value(&episodes)->default_value(100), "deterministic episodes to run");
  AddCommonOptions(desc, common);
  po::variables_map vm;
  if (Parse(args, desc, "usage: spotter eval --run DIR [--episodes N]", vm)) return 0;
  if (!std::filesystem::exists(std::filesystem::path(run) / "config.json")) {
    throw UsageError("--run '" + run + "' is not a run folder (no config.json)");
  }
  auto registry = LoadRegistry(common, std::cerr);
  const EvalSummary s = EvaluateRun(*registry, run, episodes);
  std::cout << "eval " << run << " (" << s.checkpoint.filename().string() << "): mean return "
            << FormatDouble(std::round(s.mean_return * 1000) / 1000) << " ± "
            << FormatDouble(std::round(s.std_return * 1000) / 1000) << " over " << s.episodes
            << " episodes, mean length " << FormatDouble(std::round(s.mean_length * 10) / 10)
            << '\n';
  return 0;
}

}  // namespace spotter::cli
