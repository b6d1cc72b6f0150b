// The rules Gymnasium's Hopper-v5 and Walker2d-v5 share, on a planar robot with a free planar
// root (rootx, rootz, rooty) and one motor per hinge: the observation (qpos[1:] or qpos, then
// clip(qvel, -10, 10)), the reward forward_reward_weight * dx/dt + healthy_reward * healthy -
// ctrl_cost_weight * sum(action^2), the health test (strict inequalities on torso z, torso
// angle and, for Hopper, qpos[2:] and the unclipped qvel), the uniform reset noise, and the
// signals torso_height, torso_angle and one per joint angle.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "planar_env.h"

namespace spotter::planar {

struct LocomotionRules {
  double forward_reward_weight = 1;
  double ctrl_cost_weight = 1e-3;
  double healthy_reward = 1;
  bool terminate_when_unhealthy = true;
  double healthy_z_low = 0.7, healthy_z_high = kInf;
  double healthy_angle_low = -0.2, healthy_angle_high = 0.2;
  /// Bounds on qpos[2:] and qvel (Hopper's healthy_state_range; Walker2d has none: +-inf).
  double healthy_state_low = -kInf, healthy_state_high = kInf;
  double reset_noise_scale = 5e-3;
  bool exclude_current_positions_from_observation = true;
};

struct LocomotionSpec {
  std::string who;    ///< "env 'hopper'".
  std::string tag;    ///< Saved-state tag, "hopper/1".
  ModelSpec model;    ///< links[0] the torso; one hinge per further link, each with a motor.
  double gear = 100;  ///< Every motor's gear; ctrlrange [-1, 1].
  double frame_dt = 0.008;
  int substeps = 4;  ///< Simulation steps per control period (MuJoCo: the frame skip).
  int max_episode_steps = 1000;
  double reward_threshold = 0;
  /// Actuators that raise the torso's pitch (the hips) and its height (the knees) with +1.
  std::vector<int> hip_actuators, knee_actuators;
  LocomotionRules rules;
};

class LocomotionEnv : public PlanarEnv {
 public:
  void Reset(std::optional<std::uint64_t> seed, Eigen::VectorXd& observation) override;
  void Step(const Eigen::VectorXd& action, StepResult& result) override;
  void Observe(Eigen::VectorXd& observation) const override;
  double reward_threshold() const override { return reward_threshold_; }
  double ReadSignal(std::size_t index) const override;
  void RestoringAction(std::size_t index, int direction, Eigen::VectorXd& action) const override;

 protected:
  LocomotionEnv(const LocomotionSpec& spec, PhysicsFactory physics);

 private:
  bool Healthy() const;  ///< On qpos_/qvel_ as last read.

  LocomotionRules rules_;
  double gear_;
  double frame_dt_;
  double reward_threshold_;
  int actuators_;
  std::vector<int> hips_, knees_;
};

}  // namespace spotter::planar
