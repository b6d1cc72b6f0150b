// Hostile envs for scripts/fault-repro.sh, built against any build's SDK (the Env interface is
// the same at a7012b7 and after). A level that drifts by the action, whose step goes wrong by
// HOSTILE_MODE: 1 observes NaN from step 20 on, 2 observes 3 numbers where its space has 1, 3
// never returns from its 300th step (a hung plugin).
#include <unistd.h>

#include <cmath>
#include <limits>
#include <optional>

#include "spotter/error.h"
#include "spotter/plugin.h"

namespace hostile {

class HostileEnv : public spotter::Env {
 public:
  static spotter::ParamSchema Schema() { return spotter::ParamSchema(); }
  explicit HostileEnv(const spotter::ParamValues& /*values*/) {}
  const spotter::Space& observation_space() const override { return obs_space_; }
  const spotter::Space& action_space() const override { return act_space_; }
  void Reset(std::optional<std::uint64_t> seed, Eigen::VectorXd& observation) override {
    if (seed) rng_.Seed(*seed);
    level_ = rng_.Uniform(-0.1, 0.1);
    steps_ = 0;
    Observe(observation);
  }
  void Step(const Eigen::VectorXd& action, spotter::StepResult& result) override {
    level_ += 0.1 * (action[0] == 1 ? 1 : -1);
    ++steps_;
    ++total_steps_;
    while (HOSTILE_MODE == 3 && total_steps_ >= 300) ::pause();
    Observe(result.observation);
    result.reward = 1;
    result.terminated = std::abs(level_) > 1;
    result.truncated = steps_ >= 50;
  }
  void Observe(Eigen::VectorXd& observation) const override {
    observation.resize(HOSTILE_MODE == 2 ? 3 : 1);
    observation.setConstant(level_);
    if (HOSTILE_MODE == 1 && steps_ >= 20) {
      observation[0] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  int max_episode_steps() const override { return 50; }
  double reward_threshold() const override { return 50; }
  const std::vector<spotter::SignalInfo>& signals() const override { return signals_; }
  double ReadSignal(std::size_t) const override { return level_; }
  void RestoringAction(std::size_t, int direction, Eigen::VectorXd& action) const override {
    action.resize(1);
    action[0] = direction > 0 ? 1 : 0;
  }

 private:
  spotter::Space obs_space_ =
      spotter::Box(Eigen::VectorXd::Constant(1, -2), Eigen::VectorXd::Constant(1, 2));
  spotter::Space act_space_ = spotter::Discrete(2);
  std::vector<spotter::SignalInfo> signals_ = {{"level", "m", "the drifting level", -1, -1, 1}};
  spotter::Rng rng_;
  double level_ = 0;
  int steps_ = 0;
  long total_steps_ = 0;
};

}  // namespace hostile

SPOTTER_PLUGIN(hostile::HostileEnv, kEnv, HOSTILE_NAME, "0.0.1", "an env that goes wrong")
