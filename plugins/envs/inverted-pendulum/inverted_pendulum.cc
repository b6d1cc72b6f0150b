#include "inverted_pendulum.h"

#include <algorithm>
#include <cmath>

#include "ode_support.h"
#include "spotter/plugin.h"

namespace spotter::envs {
namespace {

constexpr const char* kWho = "env 'inverted-pendulum'";
constexpr double kFrameDt = 0.04;  // timestep 0.02 x frame_skip 2
constexpr double kGear = 100;
constexpr double kCtrl = 3;
constexpr double kAngleLimit = 0.2;

// Gymnasium's inverted_pendulum.xml, MuJoCo world frame at qpos0 (x, z).
ode_support::ModelSpec Model() {
  ode_support::ModelSpec m;
  m.root = ode_support::RootType::kSliderX;
  m.slider_lower = -1;
  m.slider_upper = 1;
  m.slider_damping = 1;
  m.gravity = {0, -9.81};
  // MuJoCo raises the limits' timeconst 0.02 to 2 x timestep = 0.04.
  m.limits = {0.04, 0.95};
  ode_support::LinkSpec cart;
  cart.name = "cart";
  cart.from = {-0.1, 0};
  cart.to = {0.1, 0};
  cart.radius = 0.1;
  ode_support::LinkSpec pole;
  pole.name = "pole";
  pole.from = {0, 0};
  pole.to = {0.001, 0.6};
  pole.radius = 0.049;
  pole.parent = 0;
  pole.anchor = {0, 0};
  pole.axis = 1;
  pole.lower = -M_PI / 2;
  pole.upper = M_PI / 2;
  pole.damping = 1;
  m.links = {cart, pole};
  return m;
}

}  // namespace

ParamSchema InvertedPendulum::Schema() {
  return ParamSchema()
      .Int("max_episode_steps", 1000, "", "steps after which the episode is truncated")
      .Range(1, 1000000)
      .Double("reset_noise_scale", 0.01, "",
              "half-width of the uniform noise added to each qpos (m, rad) and qvel entry at reset")
      .Range(0, 1)
      .Int("substeps", 8, "", "ODE dWorldStep calls per 0.04 s step (MuJoCo: 2 RK4 steps)")
      .Range(1, 1000);
}

InvertedPendulum::InvertedPendulum(const ParamValues& values)
    : PlanarEnv(
          kWho, "inverted-pendulum/1", Model(), kFrameDt,
          static_cast<int>(values.GetInt("substeps")),
          static_cast<int>(values.GetInt("max_episode_steps")), {"slider", "hinge"},
          ode_support::UnboundedBox(4), ode_support::ControlBox(1, -kCtrl, kCtrl),
          {{"pole_angle", "rad", "hinge angle of the pole from upright, > 0 leaning toward +x", 1,
            -kAngleLimit, kAngleLimit},
           {"cart_position", "m", "slider position of the cart (the joint stops it at +-1)", 0},
           {"cart_velocity", "m/s", "slider velocity of the cart"},
           {"pole_angular_velocity", "rad/s", "hinge angular velocity, > 0 toward +x"}}),
      reset_noise_scale_(values.GetDouble("reset_noise_scale")) {}

void InvertedPendulum::Reset(std::optional<std::uint64_t> seed, Eigen::VectorXd& observation) {
  if (seed) rng_.Seed(*seed);
  // Gymnasium's order: the 2 qpos entries, then the 2 qvel entries, each U(-s, s) around qpos0.
  const double s = reset_noise_scale_;
  for (int i = 0; i < 2; ++i) qpos_[i] = rng_.Uniform(-s, s);
  for (int i = 0; i < 2; ++i) qvel_[i] = rng_.Uniform(-s, s);
  SetState(qpos_, qvel_);
  episode_.Start();
  Observe(observation);
}

void InvertedPendulum::Step(const Eigen::VectorXd& action, StepResult& result) {
  episode_.RequireRunning(kWho);
  ode_support::CheckBoxAction(kWho, action, std::get<Box>(action_space()));
  // MuJoCo clamps the control to ctrlrange and applies gear x ctrl on the slider.
  force_[0] = kGear * std::clamp(action[0], -kCtrl, kCtrl);
  force_[1] = 0;
  Simulate(force_.data());
  Observe(result.observation);
  result.terminated =
      !result.observation.allFinite() || std::abs(result.observation[1]) > kAngleLimit;
  result.reward = result.terminated ? 0.0 : 1.0;
  result.truncated = episode_.Tick(result.terminated);
}

void InvertedPendulum::Observe(Eigen::VectorXd& observation) const {
  // [qpos[0], qpos[1], qvel[0], qvel[1]], unclipped.
  Read();
  if (observation.size() != 4) observation.resize(4);
  observation << qpos_[0], qpos_[1], qvel_[0], qvel_[1];
}

double InvertedPendulum::ReadSignal(std::size_t index) const {
  ode_support::CheckSignalIndex(kWho, index, signals().size());
  Read();
  switch (index) {
    case 0:
      return qpos_[1];
    case 1:
      return qpos_[0];
    case 2:
      return qvel_[0];
    default:
      return qvel_[1];
  }
}

void InvertedPendulum::RestoringAction(std::size_t index, int direction,
                                       Eigen::VectorXd& action) const {
  // Pushing the cart +x drives the cart's position and velocity up and the pole's angle and
  // angular velocity down (the pole lags behind the cart); -x the reverse.
  ode_support::CheckSignalIndex(kWho, index, signals().size());
  ode_support::CheckDirection(kWho, direction);
  const bool angular = index == 0 || index == 3;
  const bool push_right = angular ? direction < 0 : direction > 0;
  if (action.size() != 1) action.resize(1);
  action[0] = push_right ? kCtrl : -kCtrl;
}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::InvertedPendulum, kEnv, "inverted-pendulum", "1.0.0",
               "Gymnasium InvertedPendulum-v5 (balance a pole on a forced cart) simulated on ODE")
