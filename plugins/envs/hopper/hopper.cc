#include "hopper.h"

#include <cmath>
#include <limits>

#include "spotter/plugin.h"

namespace spotter::envs {
namespace {

constexpr double kDeg = M_PI / 180;

// Gymnasium's hopper.xml (coordinate="global"), MuJoCo world frame at qpos0 (x, z).
// A link with this robot's joint damping (1) and armature (1), from hopper.xml's defaults.
ode_support::LinkSpec Link(const char* name, ode_support::Vec2 from, ode_support::Vec2 to,
                           double radius, int parent, ode_support::Vec2 anchor, double lower,
                           double upper, double friction) {
  return ode_support::LegLink(name, from, to, radius, parent, anchor, lower, upper, friction, 1, 1);
}

ode_support::LocomotionSpec Spec(const ParamValues& v) {
  ode_support::LocomotionSpec s;
  s.who = "env 'hopper'";
  s.tag = "hopper/1";
  ode_support::ModelSpec& m = s.model;
  m.root = ode_support::RootType::kPlanar;
  m.root_z_ref = 1.25;
  m.gravity = {0, -9.81};
  m.limits = {0.02, 0.95};
  ode_support::LinkSpec torso = Link("torso", {0, 1.45}, {0, 1.05}, 0.05, -1, {}, 0, 0, 0.9);
  torso.damping = torso.armature = 0;
  m.links = {
      torso, Link("thigh", {0, 1.05}, {0, 0.6}, 0.05, 0, {0, 1.05}, -150 * kDeg, 0, 0.9),
      Link("leg", {0, 0.6}, {0, 0.1}, 0.04, 1, {0, 0.6}, -150 * kDeg, 0, 0.9),
      Link("foot", {-0.13, 0.1}, {0.26, 0.1}, 0.06, 2, {0, 0.1}, -45 * kDeg, 45 * kDeg, 2.0)};
  // The floor (friction 1) 1 mm higher: MuJoCo's contact margin of 1 mm holds the hopper that
  // much higher. Contacts between non-adjacent links too (every geom collides).
  m.contacts.floor = true;
  m.contacts.floor_height = 0.001;
  m.contacts.floor_friction = 1.0;
  m.contacts.self_collision = true;
  m.contacts.erp = 0.2;
  m.contacts.cfm = v.GetDouble("contact_cfm");
  s.joint_names = {"thigh_joint", "leg_joint", "foot_joint"};
  s.gear = 200;
  s.frame_dt = 0.008;
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  s.max_episode_steps = static_cast<int>(v.GetInt("max_episode_steps"));
  s.reward_threshold = 3800;
  s.hip_actuators = {0};
  s.knee_actuators = {1};
  ode_support::LocomotionRules& r = s.rules;
  r.forward_reward_weight = v.GetDouble("forward_reward_weight");
  r.ctrl_cost_weight = v.GetDouble("ctrl_cost_weight");
  r.healthy_reward = v.GetDouble("healthy_reward");
  r.terminate_when_unhealthy = v.GetBool("terminate_when_unhealthy");
  r.healthy_state_low = v.GetDouble("healthy_state_low");
  r.healthy_state_high = v.GetDouble("healthy_state_high");
  r.healthy_z_low = v.GetDouble("healthy_z_low");
  r.healthy_z_high = v.GetDouble("healthy_z_high");
  r.healthy_angle_low = v.GetDouble("healthy_angle_low");
  r.healthy_angle_high = v.GetDouble("healthy_angle_high");
  r.reset_noise_scale = v.GetDouble("reset_noise_scale");
  r.exclude_current_positions_from_observation =
      v.GetBool("exclude_current_positions_from_observation");
  return s;
}

}  // namespace

ParamSchema Hopper::Schema() {
  const double inf = std::numeric_limits<double>::infinity();
  return ParamSchema()
      .Int("max_episode_steps", 1000, "", "steps after which the episode is truncated")
      .Range(1, 1000000)
      .Double("forward_reward_weight", 1.0, "", "weight of the forward velocity (m/s) reward")
      .Range(0, 1000)
      .Double("ctrl_cost_weight", 1e-3, "", "weight of the control cost sum(action^2)")
      .Range(0, 1000)
      .Double("healthy_reward", 1.0, "", "reward for every step ending healthy")
      .Range(-1000, 1000)
      .Bool("terminate_when_unhealthy", true, "end the episode on the first unhealthy step")
      .Double("healthy_state_low", -100, "", "healthy_state_range[0]: bound on qpos[2:] and qvel")
      .Double("healthy_state_high", 100, "", "healthy_state_range[1]: bound on qpos[2:] and qvel")
      .Double("healthy_z_low", 0.7, "m", "healthy_z_range[0]: the torso's z must stay above it")
      .Double("healthy_z_high", inf, "m", "healthy_z_range[1]: the torso's z must stay below it")
      .Double("healthy_angle_low", -0.2, "rad", "healthy_angle_range[0]: bound on the torso angle")
      .Double("healthy_angle_high", 0.2, "rad", "healthy_angle_range[1]: bound on the torso angle")
      .Double("reset_noise_scale", 5e-3, "",
              "half-width of the uniform noise added to each qpos and qvel entry at reset")
      .Range(0, 1)
      .Bool("exclude_current_positions_from_observation", true,
            "leave the torso's x out of the observation (11 entries; false: 12)")
      .Int("substeps", 4, "", "ODE dWorldStep calls per 0.008 s step (MuJoCo: 4 RK4 steps)")
      .Range(1, 1000)
      .Double("contact_cfm", 1e-3, "",
              "ODE soft CFM of each contact point (ERP 0.2); 1e-3 sinks a standing hopper ~0.8 mm")
      .Range(1e-7, 1);
}

Hopper::Hopper(const ParamValues& values) : LocomotionEnv(Spec(values)) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::Hopper, kEnv, "hopper", "1.0.0",
               "Gymnasium Hopper-v5 (hop forward on one leg without falling) simulated on ODE")
