#include "spotter/run_episode.h"

#include <memory>

namespace spotter {

void EpisodeTotals::Add(const StepResult& result, const GuardRecord* record) {
  task_return += result.reward;
  training_return += result.reward + (record != nullptr ? record->penalty : 0.0);
  length += 1;
  if (record != nullptr) {
    contacts += record->contact ? 1 : 0;
    interventions += record->interventions;
  }
  terminated = result.terminated;
  truncated = result.truncated;
}

EpisodeTotals RunEpisode(Env& env, Guard* guard, std::optional<std::uint64_t> seed,
                         const Actor& act, const StepCallback& on_step, std::int64_t max_steps) {
  EpisodeTotals totals;
  Eigen::VectorXd obs, action;
  StepResult result;
  env.Reset(seed, obs);
  for (std::int64_t t = 0; !totals.ended() && (max_steps <= 0 || t < max_steps); ++t) {
    act(obs, action);
    const GuardRecord* record = nullptr;
    if (guard != nullptr) {
      guard->Step(action, result);
      record = &guard->record();
    } else {
      env.Step(action, result);
    }
    totals.Add(result, record);
    if (on_step) {
      const Eigen::VectorXd& executed = record != nullptr ? record->executed : action;
      on_step(EpisodeStep{t, obs, executed, record, result});
    }
    obs = result.observation;
  }
  return totals;
}

Actor AgentActor(Agent& agent, bool deterministic) {
  // The matrices live with the actor, so a long episode allocates nothing per step.
  auto obs = std::make_shared<Eigen::MatrixXd>();
  auto actions = std::make_shared<Eigen::MatrixXd>();
  return [&agent, deterministic, obs, actions](const Eigen::VectorXd& o, Eigen::VectorXd& a) {
    *obs = o;
    agent.Act(*obs, deterministic, *actions);
    a = actions->col(0);
  };
}

}  // namespace spotter
