#include "inverted_double_pendulum.h"

#include <algorithm>
#include <cmath>

#include "ode_support.h"
#include "spotter/plugin.h"

namespace spotter::envs {
namespace {

constexpr const char* kWho = "env 'inverted-double-pendulum'";
constexpr double kFrameDt = 0.05;  // timestep 0.01 x frame_skip 5 (the XML's 2 is unused)
constexpr double kGear = 500;
constexpr double kTipFail = 1.0;
constexpr double kPole = 0.6;  // both poles, pivot to pivot and pivot to the "tip" site

/// The tip site (world x, z) from qpos by forward kinematics, as MuJoCo computes site_xpos:
/// the poles are vertical at qpos0, so the tip is at x + l sin q1 + l sin(q1 + q2).
ode_support::Vec2 Tip(const Eigen::VectorXd& qpos) {
  return {qpos[0] + kPole * std::sin(qpos[1]) + kPole * std::sin(qpos[1] + qpos[2]),
          kPole * std::cos(qpos[1]) + kPole * std::cos(qpos[1] + qpos[2])};
}

// Gymnasium's inverted_double_pendulum.xml, MuJoCo world frame at qpos0 (x, z).
ode_support::ModelSpec Model() {
  ode_support::ModelSpec m;
  m.root = ode_support::RootType::kSliderX;
  m.slider_lower = -0.99;
  m.slider_upper = 0.99;
  m.slider_damping = 0.05;
  m.gravity = {1e-5, -9.81};
  m.limits = {0.02, 0.95};
  ode_support::LinkSpec cart;
  cart.name = "cart";
  cart.from = {-0.1, 0};
  cart.to = {0.1, 0};
  cart.radius = 0.1;
  ode_support::LinkSpec pole;
  pole.name = "pole";
  pole.from = {0, 0};
  pole.to = {0, 0.6};
  pole.radius = 0.045;
  pole.parent = 0;
  pole.anchor = {0, 0};
  pole.axis = 1;
  pole.damping = 0.05;
  ode_support::LinkSpec pole2 = pole;
  pole2.name = "pole2";
  pole2.from = {0, 0.6};
  pole2.to = {0, 1.2};
  pole2.parent = 1;
  pole2.anchor = {0, 0.6};
  m.links = {cart, pole, pole2};
  return m;
}

}  // namespace

ParamSchema InvertedDoublePendulum::Schema() {
  return ParamSchema()
      .Int("max_episode_steps", 1000, "", "steps after which the episode is truncated")
      .Range(1, 1000000)
      .Double("healthy_reward", 10.0, "", "alive bonus for every step that does not terminate")
      .Range(-1000, 1000)
      .Double("reset_noise_scale", 0.1, "",
              "reset noise: qpos + U(-s, s) (m, rad) and qvel + s N(0, 1) (m/s, rad/s)")
      .Range(0, 1)
      .Int("substeps", 10, "", "ODE dWorldStep calls per 0.05 s step (MuJoCo: 5 RK4 steps)")
      .Range(1, 1000);
}

InvertedDoublePendulum::InvertedDoublePendulum(const ParamValues& values)
    : PlanarEnv(
          kWho, "inverted-double-pendulum/1", Model(), kFrameDt,
          static_cast<int>(values.GetInt("substeps")),
          static_cast<int>(values.GetInt("max_episode_steps")), {"slider", "hinge", "hinge2"},
          ode_support::UnboundedBox(9), ode_support::ControlBox(1, -1, 1),
          {{"hinge_angle", "rad", "angle of the lower pole from upright, > 0 leaning toward +x", 1},
           {"hinge2_angle", "rad",
            "flex of the upper pole relative to the lower one, > 0 bending toward +x", 2},
           {"tip_height", "m", "world z of the upper pole's tip (1.2 upright)", -1, kTipFail},
           {"cart_position", "m", "slider position of the cart (stopped at +-0.99)", 0}}),
      healthy_reward_(values.GetDouble("healthy_reward")),
      reset_noise_scale_(values.GetDouble("reset_noise_scale")) {
  aux_ = {0.0};  // the slider limit's force during the last step (obs[8] before the clip)
}

void InvertedDoublePendulum::Reset(std::optional<std::uint64_t> seed,
                                   Eigen::VectorXd& observation) {
  if (seed) rng_.Seed(*seed);
  // Gymnasium's order: the 3 qpos entries U(-s, s), then the 3 qvel entries s N(0, 1).
  const double s = reset_noise_scale_;
  for (int i = 0; i < 3; ++i) qpos_[i] = rng_.Uniform(-s, s);
  for (int i = 0; i < 3; ++i) qvel_[i] = s * rng_.Normal();
  SetState(qpos_, qvel_);
  episode_.Start();
  Observe(observation);
}

void InvertedDoublePendulum::Step(const Eigen::VectorXd& action, StepResult& result) {
  episode_.RequireRunning(kWho);
  ode_support::CheckBoxAction(kWho, action, std::get<Box>(action_space()));
  force_.setZero();
  force_[0] = kGear * std::clamp(action[0], -1.0, 1.0);
  Simulate(force_.data());
  aux_[0] = model().slider_limit_force();
  // The reward on the tip after the step and the unclipped hinge velocities.
  Read();
  const ode_support::Vec2 tip = Tip(qpos_);
  const double dist_penalty = 0.01 * tip.x * tip.x + (tip.z - 2) * (tip.z - 2);
  const double vel_penalty = 1e-3 * qvel_[1] * qvel_[1] + 5e-3 * qvel_[2] * qvel_[2];
  result.terminated = !(tip.z > kTipFail);
  result.reward = (result.terminated ? 0.0 : healthy_reward_) - dist_penalty - vel_penalty;
  result.truncated = episode_.Tick(result.terminated);
  Observe(result.observation);
}

void InvertedDoublePendulum::Observe(Eigen::VectorXd& observation) const {
  Read();
  if (observation.size() != 9) observation.resize(9);
  observation << qpos_[0], std::sin(qpos_[1]), std::sin(qpos_[2]), std::cos(qpos_[1]),
      std::cos(qpos_[2]), std::clamp(qvel_[0], -10.0, 10.0), std::clamp(qvel_[1], -10.0, 10.0),
      std::clamp(qvel_[2], -10.0, 10.0), std::clamp(aux_[0], -10.0, 10.0);
}

double InvertedDoublePendulum::ReadSignal(std::size_t index) const {
  ode_support::CheckSignalIndex(kWho, index, signals().size());
  Read();
  if (index == 2) return Tip(qpos_).z;
  return index == 0 ? qpos_[1] : index == 1 ? qpos_[2] : qpos_[0];
}

void InvertedDoublePendulum::RestoringAction(std::size_t index, int direction,
                                             Eigen::VectorXd& action) const {
  // Pushing the cart +x turns the lower pole toward -x (hinge_angle down) and flexes the upper
  // one toward +x relative to it (hinge2_angle up: linearized about upright, qddot =
  // (-9/7, +12/7) a / l for two equal rods); cart_position follows the push. tip_height rises
  // when the cart is pushed under the tip (toward the side the tip leans to) and falls when it
  // is pushed away.
  ode_support::CheckSignalIndex(kWho, index, signals().size());
  ode_support::CheckDirection(kWho, direction);
  bool push_right = direction > 0;
  if (index == 0) {
    push_right = direction < 0;
  } else if (index == 2) {
    Read();
    const bool tip_right = Tip(qpos_).x >= qpos_[0];
    push_right = direction > 0 ? tip_right : !tip_right;
  }
  if (action.size() != 1) action.resize(1);
  action[0] = push_right ? 1.0 : -1.0;
}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::InvertedDoublePendulum, kEnv, "inverted-double-pendulum", "1.0.0",
               "Gymnasium InvertedDoublePendulum-v5 (balance two stacked poles on a forced cart) "
               "simulated on ODE")
