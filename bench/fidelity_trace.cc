// fidelity_trace: where two envs of one task (the ODE port and the MuJoCo backend, say) differ
// along the states a trained policy visits.
//
//     fidelity_trace RUN_DIR OTHER_ENV [--episodes N] [--every K] [--closed-loop N]
//                    [--set KEY=VALUE]...
//
// Runs RUN_DIR's final policy deterministically on the run's env (the run's evaluation seeds).
// Before every step it writes the same generalized state into OTHER_ENV, steps both with the
// same action and compares what comes out: the one-step difference of each coordinate (qpos and
// qvel), which says which part of the physics a policy meets differently on the other engine
// (contacts, stops, ...). Prints, per coordinate, the mean and largest one-step difference, and
// every K-th step of the first episode. Also prints the episode lengths of the policy run
// closed-loop on each env, and with --closed-loop N the first N steps of those two runs side by
// side (qpos and action per step). Asserts nothing.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "spotter/agent.h"
#include "spotter/env.h"
#include "spotter/error.h"
#include "spotter/registry.h"
#include "spotter/rng.h"
#include "spotter/run_config.h"
#include "spotter/run_episode.h"
#include "spotter/run_folder.h"
#include "spotter/trainer.h"

namespace {

using spotter::Env;
using spotter::PluginKind;

struct Options {
  std::filesystem::path run;
  std::string other;
  int episodes = 3;
  int every = 10;
  int closed_loop = 0;  // print the first this many steps of both closed-loop runs
  spotter::Settings other_settings;
};

/// One episode of `agent` on `env` (seed `seed`), `other` stepped from the same states alongside.
void TraceEpisode(Env& env, Env& other, spotter::Agent& agent, std::uint64_t seed, bool print,
                  int every, Eigen::VectorXd& sum, Eigen::VectorXd& worst, long& steps) {
  auto* gs = env.generalized_state();
  auto* go = other.generalized_state();
  Eigen::VectorXd obs, obs_other, qpos, qvel, qpos_other, qvel_other;
  Eigen::MatrixXd actions;
  spotter::StepResult result, result_other;
  env.Reset(seed, obs);
  other.Reset(seed, obs_other);
  for (int t = 0;; ++t) {
    agent.Act(obs, true, actions);
    const Eigen::VectorXd action = actions.col(0);
    gs->GetState(qpos, qvel);
    go->SetState(qpos, qvel);
    env.Step(action, result);
    other.Step(action, result_other);
    gs->GetState(qpos, qvel);
    go->GetState(qpos_other, qvel_other);
    Eigen::VectorXd diff(qpos.size() + qvel.size());
    diff << (qpos_other - qpos).cwiseAbs(), (qvel_other - qvel).cwiseAbs();
    if (sum.size() == 0) sum = worst = Eigen::VectorXd::Zero(diff.size());
    sum += diff;
    worst = worst.cwiseMax(diff);
    ++steps;
    if (print && t % every == 0) {
      std::printf("t %4d  z %.3f pitch %+.3f |", t, qpos[1], qpos[2]);
      for (int i = 0; i < diff.size(); ++i) std::printf(" %.1e", diff[i]);
      std::printf("\n");
    }
    obs = result.observation;
    if (result.terminated || result.truncated) break;
  }
}

/// The first `steps` states (qpos) and actions of the policy run closed-loop on each env from
/// the same seed, a line per step and env: where the two runs part.
void PrintClosedLoop(Env& env, Env& other, spotter::Agent& agent, std::uint64_t seed, int steps) {
  Eigen::VectorXd obs[2], qpos, qvel;
  Env* envs[2] = {&env, &other};
  bool done[2] = {false, false};
  for (int k = 0; k < 2; ++k) envs[k]->Reset(seed, obs[k]);
  Eigen::MatrixXd actions;
  spotter::StepResult result;
  for (int t = 0; t < steps && !(done[0] && done[1]); ++t) {
    for (int k = 0; k < 2; ++k) {
      if (done[k]) continue;
      agent.Act(obs[k], true, actions);
      envs[k]->Step(actions.col(0), result);
      envs[k]->generalized_state()->GetState(qpos, qvel);
      std::printf("%4d %s qpos", t, k == 0 ? "run  " : "other");
      for (int i = 0; i < qpos.size(); ++i) std::printf(" %+.3f", qpos[i]);
      std::printf(" | action");
      for (int i = 0; i < actions.rows(); ++i) std::printf(" %+.2f", actions(i, 0));
      std::printf("\n");
      obs[k] = result.observation;
      done[k] = result.terminated || result.truncated;
    }
  }
}

int Run(const Options& o) {
  spotter::Registry registry;
  registry.AddDefaultLocations();
  spotter::LoadRecordedPlugins(registry, o.run);
  const spotter::RunFolder folder(o.run);
  const spotter::RunConfig config = folder.ReadConfig().ToRunConfig();
  auto env = registry.Create<PluginKind::kEnv>(config.env.name, config.env.settings);
  auto other = registry.Create<PluginKind::kEnv>(o.other, o.other_settings);
  auto agent = registry.Create<PluginKind::kAgent>(config.agent.name, config.agent.settings);
  agent->Initialize({env->observation_space(), env->action_space(),
                     spotter::DeriveSeed(config.seed, spotter::kAgentSeedStream), config.steps,
                     config.threads});
  agent->Load(spotter::RunFolder::AgentDir(*folder.NewestCheckpoint()));
  const auto& names = env->generalized_state()->position_names();
  std::printf("fidelity_trace: %s on %s, one-step differences on %s (qpos then qvel: ",
              o.run.c_str(), config.env.name.c_str(), o.other.c_str());
  for (const auto& n : names) std::printf("%s ", n.c_str());
  std::printf("twice)\n");
  Eigen::VectorXd sum, worst;
  long steps = 0;
  const std::uint64_t seed = spotter::DeriveSeed(config.seed, spotter::kEvalSeedStream);
  for (int e = 0; e < o.episodes; ++e)
    TraceEpisode(*env, *other, *agent, seed + e, e == 0, o.every, sum, worst, steps);
  std::printf("mean |diff|:");
  for (int i = 0; i < sum.size(); ++i) std::printf(" %.2e", sum[i] / steps);
  std::printf("\nmax  |diff|:");
  for (int i = 0; i < worst.size(); ++i) std::printf(" %.2e", worst[i]);
  std::printf("\n");
  if (o.closed_loop > 0) PrintClosedLoop(*env, *other, *agent, seed, o.closed_loop);
  for (Env* target : {env.get(), other.get()}) {
    const auto totals =
        spotter::RunEpisode(*target, nullptr, seed, spotter::AgentActor(*agent, true));
    std::printf("closed loop on %s: %lld steps, return %.1f\n",
                target == env.get() ? config.env.name.c_str() : o.other.c_str(),
                static_cast<long long>(totals.length), totals.task_return);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: fidelity_trace RUN_DIR OTHER_ENV [--episodes N] [--every K] "
                 "[--closed-loop N] [--set KEY=VALUE]...\n");
    return 2;
  }
  Options o;
  o.run = argv[1];
  o.other = argv[2];
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--episodes")
      o.episodes = std::stoi(argv[i + 1]);
    else if (key == "--every")
      o.every = std::stoi(argv[i + 1]);
    else if (key == "--closed-loop")
      o.closed_loop = std::stoi(argv[i + 1]);
    else if (key == "--set")
      o.other_settings.push_back(spotter::SplitSetting("--set", argv[i + 1]));
  }
  try {
    return Run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fidelity_trace: %s\n", e.what());
    return 1;
  }
}
