// The two cart-and-pole tasks of Gymnasium's MuJoCo set on a planar robot (either backend):
// their reset noise, observation, reward, termination, signals and restoring actions.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "planar_env.h"
#include "spotter/params.h"

namespace spotter::planar {

/// Gymnasium's InvertedPendulum-v5: a 10.47 kg capsule cart on a slider along x
/// (range +-1 m, damping 1) and a 5.02 kg capsule pole on a hinge about y at the cart's centre
/// (range +-90 deg, damping 1), the pole tilted 1 mm in x as in the XML. Action Box([-3], [3])
/// float32, times gear 100 as a force on the cart; observation float64 [x, theta, x_dot,
/// theta_dot] (theta > 0 leans the pole toward +x); 0.04 s per step; reward 1 while
/// |theta| <= 0.2, 0 on the terminating step; terminated when |theta| > 0.2 rad or an entry is
/// not finite; truncated at max_episode_steps (1000).
///
/// Signals "pole_angle", "cart_position", "cart_velocity", "pole_angular_velocity"; generalized
/// state qpos = [slider, hinge]. Not copyable; one thread at a time.
class InvertedPendulumEnv : public PlanarEnv {
 public:
  static ParamSchema Schema();
  /// `who` and `tag` name the plugin and its saved states; `substeps` simulation steps of
  /// `physics` make one control period.
  InvertedPendulumEnv(std::string who, std::string tag, PhysicsFactory physics, int substeps,
                      const ParamValues& values);

  void Reset(std::optional<std::uint64_t> seed, Eigen::VectorXd& observation) override;
  void Step(const Eigen::VectorXd& action, StepResult& result) override;
  void Observe(Eigen::VectorXd& observation) const override;
  double reward_threshold() const override { return 950.0; }
  double ReadSignal(std::size_t index) const override;
  void RestoringAction(std::size_t index, int direction, Eigen::VectorXd& action) const override;

 private:
  const double reset_noise_scale_;
};

/// Gymnasium's InvertedDoublePendulum-v5: a 10.47 kg capsule cart on a slider along x
/// (stops at +-0.99 m: the range +-1 less the 0.01 margin; damping 0.05) carrying two 4.20 kg,
/// 0.6 m capsule poles on unlimited hinges about y (damping 0.05), gravity (1e-5, 0, -9.81).
/// Action Box([-1], [1]) float32, times gear 500 as a force on the cart; 0.05 s per step;
/// observation float64 [x, sin q1, sin q2, cos q1, cos q2, clip(qvel, -10, 10),
/// clip(slider limit force, -10, 10)]; reward 10 while the tip is above z = 1, minus
/// 0.01 x_tip^2 + (z_tip - 2)^2 and 1e-3 q1dot^2 + 5e-3 q2dot^2; terminated when z_tip <= 1;
/// truncated at max_episode_steps (1000).
///
/// Signals "hinge_angle", "hinge2_angle" (the flex between the poles), "tip_height",
/// "cart_position"; generalized state qpos = [slider, hinge, hinge2].
class InvertedDoublePendulumEnv : public PlanarEnv {
 public:
  static ParamSchema Schema();
  /// `who` and `tag` name the plugin and its saved states; `substeps` simulation steps of
  /// `physics` make one control period.
  InvertedDoublePendulumEnv(std::string who, std::string tag, PhysicsFactory physics, int substeps,
                            const ParamValues& values);

  void Reset(std::optional<std::uint64_t> seed, Eigen::VectorXd& observation) override;
  void Step(const Eigen::VectorXd& action, StepResult& result) override;
  void Observe(Eigen::VectorXd& observation) const override;
  double reward_threshold() const override { return 9100.0; }
  double ReadSignal(std::size_t index) const override;
  void RestoringAction(std::size_t index, int direction, Eigen::VectorXd& action) const override;

 protected:
  void OnStateWritten() override { aux_[0] = 0; }

 private:
  const double healthy_reward_;
  const double reset_noise_scale_;
};

}  // namespace spotter::planar
