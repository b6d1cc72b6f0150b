// The agent interface.
//
// Contract:
// - Initialize() is called once, before anything else, with the env's spaces, a seed and the
//   planned length of the training.
// - The trainer runs num_envs() env instances side by side. Act() takes their observations as
//   the columns of a matrix and writes one action per column, each inside the action space.
// - Observe() hands back what followed: the action the agent *proposed* (not what a boundary
//   executed), the training reward (task reward plus any boundary penalty), the next
//   observations and the terminated/truncated flags. On a truncated step `next_observations`
//   holds the last observation of the episode, not the first of the next one, so the agent can
//   bootstrap from it.
// - When Observe() returns true the agent wants Update() to be called now.
// - Save() and Load() round-trip everything that decides future actions and updates.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spotter/export.h"
#include "spotter/space.h"

namespace spotter {

/// What an agent learns about its task before the first step.
struct AgentSetup {
  Space observation_space;
  Space action_space;
  std::uint64_t seed = 0;        ///< Seeds every random choice of the agent.
  std::int64_t total_steps = 0;  ///< Planned env steps of the training, for schedules; 0: unknown.
  int threads = 1;               ///< CPU threads the agent may use.
};

/// A named scalar reported by Update() ("losses/policy_loss", ...).
struct Metric {
  std::string name;
  double value = 0.0;
};

/// One step of all env instances; column i belongs to env instance i.
struct TransitionBatch {
  const Eigen::MatrixXd& observations;
  const Eigen::MatrixXd& actions;  ///< As proposed by Act().
  const Eigen::VectorXd& rewards;  ///< Training rewards.
  const Eigen::MatrixXd& next_observations;
  const std::vector<bool>& terminated;
  const std::vector<bool>& truncated;
};

class SPOTTER_API Agent {
 public:
  virtual ~Agent();

  virtual void Initialize(const AgentSetup& setup) = 0;
  /// Env instances this agent wants stepped in parallel.
  virtual int num_envs() const { return 1; }
  /// Chooses actions; `deterministic` acts with the mode of the policy (evaluation).
  virtual void Act(const Eigen::MatrixXd& observations, bool deterministic,
                   Eigen::MatrixXd& actions) = 0;
  /// Records one step. Returns true when an Update() is due.
  virtual bool Observe(const TransitionBatch& batch) = 0;
  /// Learns from what was observed and returns metrics.
  virtual std::vector<Metric> Update() = 0;
  /// Writes everything needed to continue into folder `dir` (created by the caller).
  virtual void Save(const std::filesystem::path& dir) const = 0;
  /// Restores what Save() wrote. @throws Error naming the file if it is missing or corrupt.
  virtual void Load(const std::filesystem::path& dir) = 0;
};

}  // namespace spotter
