// The environment interface, with Gymnasium's semantics, plus what boundaries need: named
// signals with restoring actions, and an optional generalized state.
//
// Contract:
// - Reset(seed) starts an episode. With a seed, the env's random stream restarts from it; without
//   one, the stream continues (Gymnasium's reset(seed=None)). Same seed and same actions give a
//   bit-identical trajectory.
// - Step(action) advances one control period. `action` must lie in action_space(). It fills the
//   observation after the step, the env's own reward, `terminated` (failure or success: the
//   episode has ended inside the MDP) and `truncated` (the time limit: the episode was cut).
//   Both may be true on the same step. Calling Step() after either, without Reset(), throws
//   ContractError.
// - Observations are values: the env never keeps a reference to what it wrote.
// - Step() before the first Reset() throws ContractError. An env never seeded draws its first
//   reset from seed 0.
// - Signals are read on the current state, between steps. A signal index outside signals() or a
//   direction other than -1/+1 is a ContractError. Generalized-state writes move the physics
//   only; they leave the episode's step count and end flag alone. Hinge coordinates may read
//   back wrapped to (-pi, pi]. Observe() rewrites the observation
//   from the current state (needed after a generalized-state write).
// - An Env is used by one thread at a time.
// - SaveState()/LoadState() are optional; an env that has them can be checkpointed mid-episode.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "spotter/export.h"
#include "spotter/space.h"

namespace spotter {

/// What Step() produces.
struct StepResult {
  Eigen::VectorXd observation;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
};

/// A named scalar of the env's state that a boundary can watch.
struct SignalInfo {
  std::string name;  ///< snake_case, for example "pole_angle".
  std::string unit;  ///< "rad", "m", ...
  std::string doc;   ///< One line.
  /// Index into the generalized position (qpos) that moves this signal one to one, or -1.
  int coordinate = -1;
  /// The episode terminates once the signal goes below `fail_below` or above `fail_above`
  /// (infinite where the signal alone never ends it). A boundary beyond these is never touched.
  double fail_below = -std::numeric_limits<double>::infinity();
  double fail_above = std::numeric_limits<double>::infinity();
};

/// Optional capability: the env's generalized coordinates, read and written through its
/// physics state (forward kinematics), in Gymnasium's qpos/qvel order. A write leaves every
/// joint constraint satisfied.
class SPOTTER_API GeneralizedState {
 public:
  virtual ~GeneralizedState();
  /// Names of the qpos entries ("slider", "hinge", ...).
  virtual const std::vector<std::string>& position_names() const = 0;
  /// Names of the qvel entries.
  virtual const std::vector<std::string>& velocity_names() const = 0;
  /// Reads qpos and qvel (resized as needed).
  virtual void GetState(Eigen::VectorXd& qpos, Eigen::VectorXd& qvel) const = 0;
  /// Writes qpos and qvel. @throws Error if the sizes are wrong.
  virtual void SetState(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) = 0;
};

class SPOTTER_API Env {
 public:
  virtual ~Env();

  virtual const Space& observation_space() const = 0;
  virtual const Space& action_space() const = 0;

  /// Starts an episode and writes the first observation.
  virtual void Reset(std::optional<std::uint64_t> seed, Eigen::VectorXd& observation) = 0;
  /// Advances one control period. @throws ContractError after the end of an episode.
  virtual void Step(const Eigen::VectorXd& action, StepResult& result) = 0;
  /// Writes the observation of the current state.
  virtual void Observe(Eigen::VectorXd& observation) const = 0;

  /// Steps after which the episode is truncated (Gymnasium's max_episode_steps).
  virtual int max_episode_steps() const = 0;
  /// Mean task return at which the env counts as solved (Gymnasium's reward_threshold).
  virtual double reward_threshold() const = 0;

  /// The signals this env exposes, in a fixed order.
  virtual const std::vector<SignalInfo>& signals() const = 0;
  /// Current value of signal `index` (into signals()).
  virtual double ReadSignal(std::size_t index) const = 0;
  /// Writes the action that moves signal `index` in `direction` (+1: increase it, -1: decrease
  /// it) with the env's full actuation, on the current state. The result lies in action_space().
  virtual void RestoringAction(std::size_t index, int direction, Eigen::VectorXd& action) const = 0;

  /// The generalized state, or nullptr if the env has none.
  virtual GeneralizedState* generalized_state() { return nullptr; }
  const GeneralizedState* generalized_state() const {
    return const_cast<Env*>(this)->generalized_state();
  }

  /// Writes everything that decides the env's future (physics state bit for bit, step count,
  /// random stream) so that LoadState() on an instance with the same parameters continues
  /// identically; this is what makes an interrupted training resume exactly. Returns false if
  /// the env cannot do it (the default).
  virtual bool SaveState(std::string& out) const { return (void)out, false; }
  /// Restores what SaveState() wrote. @throws Error if `in` is not such a state.
  virtual void LoadState(const std::string& in);

  /// Index of the signal named `name` in signals(), or -1.
  int FindSignal(const std::string& name) const;
};

}  // namespace spotter
