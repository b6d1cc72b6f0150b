#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spotter/agent.h"
#include "spotter/params.h"

namespace spotter::agents {

/// Acts one fixed action, learns nothing: physical checks (a passive body under zero torque)
/// and baselines. The action is the `action` parameter, checked against the action space at
/// Initialize(); by default the middle of each Box bound, or index 0 of a Discrete space.
class ConstantAgent final : public Agent {
 public:
  static ParamSchema Schema();
  explicit ConstantAgent(const ParamValues& values);

  void Initialize(const AgentSetup& setup) override;
  int num_envs() const override { return num_envs_; }
  void Act(const Eigen::MatrixXd& observations, bool deterministic,
           Eigen::MatrixXd& actions) override;
  bool Observe(const TransitionBatch& batch) override;
  std::vector<Metric> Update() override;
  void Save(const std::filesystem::path& dir) const override;
  void Load(const std::filesystem::path& dir) override;

 private:
  int num_envs_;
  std::string text_;            ///< The `action` parameter as given.
  std::vector<double> values_;  ///< Its numbers, parsed by the constructor.
  std::optional<Eigen::VectorXd> action_;
};

}  // namespace spotter::agents
