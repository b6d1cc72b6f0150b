#include "walker2d.h"

#include <cmath>

#include "spotter/plugin.h"

namespace spotter::envs {
namespace {

constexpr double kDeg = M_PI / 180;

// Gymnasium's walker2d_v5.xml (coordinate="global"), MuJoCo world frame at qpos0 (x, z).
// A link with this robot's joint damping (0.1) and armature (0.01), from walker2d_v5.xml's
// defaults.
ode_support::LinkSpec Link(const char* name, ode_support::Vec2 from, ode_support::Vec2 to,
                           double radius, int parent, ode_support::Vec2 anchor, double lower,
                           double upper, double friction) {
  return ode_support::LegLink(name, from, to, radius, parent, anchor, lower, upper, friction, 0.1,
                              0.01);
}

ode_support::LocomotionSpec Spec(const ParamValues& v) {
  ode_support::LocomotionSpec s;
  s.who = "env 'walker2d'";
  s.tag = "walker2d/1";
  ode_support::ModelSpec& m = s.model;
  m.root = ode_support::RootType::kPlanar;
  m.root_z_ref = 1.25;
  m.gravity = {0, -9.81};
  m.limits = {0.02, 0.95};
  ode_support::LinkSpec torso = Link("torso", {0, 1.45}, {0, 1.05}, 0.05, -1, {}, 0, 0, 0.9);
  torso.damping = torso.armature = 0;
  const double knee = -150 * kDeg, ankle = 45 * kDeg;
  m.links = {torso,
             Link("thigh", {0, 1.05}, {0, 0.6}, 0.05, 0, {0, 1.05}, knee, 0, 0.9),
             Link("leg", {0, 0.6}, {0, 0.1}, 0.04, 1, {0, 0.6}, knee, 0, 0.9),
             Link("foot", {0, 0.1}, {0.2, 0.1}, 0.06, 2, {0, 0.1}, -ankle, ankle, 1.9),
             Link("thigh_left", {0, 1.05}, {0, 0.6}, 0.05, 0, {0, 1.05}, knee, 0, 0.9),
             Link("leg_left", {0, 0.6}, {0, 0.1}, 0.04, 4, {0, 0.6}, knee, 0, 0.9),
             Link("foot_left", {0, 0.1}, {0.2, 0.1}, 0.06, 5, {0, 0.1}, -ankle, ankle, 1.9)};
  // Only body-floor contacts (conaffinity 0 on the bodies); the floor's friction is 0.7; no
  // contact margin.
  m.contacts.floor = true;
  m.contacts.floor_height = 0;
  m.contacts.floor_friction = 0.7;
  m.contacts.self_collision = false;
  m.contacts.erp = 0.2;
  m.contacts.cfm = v.GetDouble("contact_cfm");
  s.joint_names = {"thigh_joint",      "leg_joint",      "foot_joint",
                   "thigh_left_joint", "leg_left_joint", "foot_left_joint"};
  s.gear = 100;
  s.frame_dt = 0.008;
  s.substeps = static_cast<int>(v.GetInt("substeps"));
  s.max_episode_steps = static_cast<int>(v.GetInt("max_episode_steps"));
  s.reward_threshold = 3000;
  s.hip_actuators = {0, 3};
  s.knee_actuators = {1, 4};
  ode_support::LocomotionRules& r = s.rules;
  r.forward_reward_weight = v.GetDouble("forward_reward_weight");
  r.ctrl_cost_weight = v.GetDouble("ctrl_cost_weight");
  r.healthy_reward = v.GetDouble("healthy_reward");
  r.terminate_when_unhealthy = v.GetBool("terminate_when_unhealthy");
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

ParamSchema Walker2d::Schema() {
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
      .Double("healthy_z_low", 0.8, "m", "healthy_z_range[0]: the torso's z must stay above it")
      .Double("healthy_z_high", 2.0, "m", "healthy_z_range[1]: the torso's z must stay below it")
      .Double("healthy_angle_low", -1.0, "rad", "healthy_angle_range[0]: bound on the torso angle")
      .Double("healthy_angle_high", 1.0, "rad", "healthy_angle_range[1]: bound on the torso angle")
      .Double("reset_noise_scale", 5e-3, "",
              "half-width of the uniform noise added to each qpos and qvel entry at reset")
      .Range(0, 1)
      .Bool("exclude_current_positions_from_observation", true,
            "leave the torso's x out of the observation (17 entries; false: 18)")
      .Int("substeps", 4, "", "ODE dWorldStep calls per 0.008 s step (MuJoCo: 4 RK4 steps)")
      .Range(1, 1000)
      .Double("contact_cfm", 4e-4, "",
              "ODE soft CFM of each contact point (ERP 0.2); 4e-4 sinks a standing walker ~0.4 mm")
      .Range(1e-7, 1);
}

Walker2d::Walker2d(const ParamValues& values) : LocomotionEnv(Spec(values)) {}

}  // namespace spotter::envs

SPOTTER_PLUGIN(spotter::envs::Walker2d, kEnv, "walker2d", "1.0.0",
               "Gymnasium Walker2d-v5 (walk forward on two legs without falling) simulated on ODE")
