#include "robots.h"

#include <cmath>
#include <limits>

namespace spotter::planar {
namespace {

constexpr double kDeg = M_PI / 180;

/// The walkers' torso: the root capsule, no joint of its own (rootx, rootz, rooty).
LinkSpec Torso(double friction) {
  LinkSpec torso = LegLink("torso", {0, 1.45}, {0, 1.05}, 0.05, -1, {}, 0, 0, friction, 0, 0);
  torso.lower = -kInf;
  torso.upper = kInf;
  return torso;
}

/// The free planar root of both walkers: the torso centre at (0, 1.25), rootz's ref 1.25.
ModelSpec Walker(const char* name) {
  ModelSpec m;
  m.name = name;
  m.root = RootType::kPlanar;
  m.root_z_ref = 1.25;
  m.gravity = {0, -9.81};
  m.mujoco = {0.002, 4, true};
  m.contacts.floor = true;
  return m;
}

/// A cart of the pendulum tasks: a capsule along x of radius 0.1 and half-length 0.1.
LinkSpec Cart() {
  LinkSpec cart;
  cart.name = "cart";
  cart.from = {-0.1, 0};
  cart.to = {0.1, 0};
  cart.radius = 0.1;
  return cart;
}

/// A pole on a hinge about +y, from `from` to `to`, pivoting at `from`.
LinkSpec Pole(const char* name, const char* joint, Vec2 from, Vec2 to, double radius, int parent,
              double damping) {
  LinkSpec pole;
  pole.name = name;
  pole.joint = joint;
  pole.from = from;
  pole.to = to;
  pole.radius = radius;
  pole.parent = parent;
  pole.anchor = from;
  pole.axis = 1;
  pole.damping = damping;
  return pole;
}

/// The parameters of the health test and the rest of the locomotion rules.
LocomotionRules Rules(const ParamValues& v, bool state_range) {
  LocomotionRules r;
  r.forward_reward_weight = v.GetDouble("forward_reward_weight");
  r.ctrl_cost_weight = v.GetDouble("ctrl_cost_weight");
  r.healthy_reward = v.GetDouble("healthy_reward");
  r.terminate_when_unhealthy = v.GetBool("terminate_when_unhealthy");
  if (state_range) {
    r.healthy_state_low = v.GetDouble("healthy_state_low");
    r.healthy_state_high = v.GetDouble("healthy_state_high");
  }
  r.healthy_z_low = v.GetDouble("healthy_z_low");
  r.healthy_z_high = v.GetDouble("healthy_z_high");
  r.healthy_angle_low = v.GetDouble("healthy_angle_low");
  r.healthy_angle_high = v.GetDouble("healthy_angle_high");
  r.reset_noise_scale = v.GetDouble("reset_noise_scale");
  r.exclude_current_positions_from_observation =
      v.GetBool("exclude_current_positions_from_observation");
  return r;
}

/// The parameters Hopper-v5 and Walker2d-v5 share, before the health ranges.
ParamSchema LocomotionSchema() {
  return ParamSchema()
      .Int("max_episode_steps", 1000, "", "steps after which the episode is truncated")
      .Range(1, 1000000)
      .Double("forward_reward_weight", 1.0, "", "weight of the forward velocity (m/s) reward")
      .Range(0, 1000)
      .Double("ctrl_cost_weight", 1e-3, "", "weight of the control cost sum(action^2)")
      .Range(0, 1000)
      .Double("healthy_reward", 1.0, "", "reward for every step ending healthy")
      .Range(-1000, 1000)
      .Bool("terminate_when_unhealthy", true, "end the episode on the first unhealthy step");
}

}  // namespace

ModelSpec HopperModel() {
  // hopper.xml: damping 1, armature 1 on every hinge; every geom collides with the floor and
  // with the non-adjacent links (condim 1 between links: frictionless), margin 1 mm, contact
  // solref (0.02, 1) and solimp (0.8, 0.8, 0.01).
  ModelSpec m = Walker("hopper");
  auto link = [](const char* name, Vec2 from, Vec2 to, double radius, int parent, Vec2 anchor,
                 double lower, double upper, double friction) {
    return LegLink(name, from, to, radius, parent, anchor, lower, upper, friction, 1, 1);
  };
  m.links = {
      Torso(0.9), link("thigh", {0, 1.05}, {0, 0.6}, 0.05, 0, {0, 1.05}, -150 * kDeg, 0, 0.9),
      link("leg", {0, 0.6}, {0, 0.1}, 0.04, 1, {0, 0.6}, -150 * kDeg, 0, 0.9),
      link("foot", {-0.13, 0.1}, {0.26, 0.1}, 0.06, 2, {0, 0.1}, -45 * kDeg, 45 * kDeg, 2.0)};
  ContactSpec& c = m.contacts;
  c.floor_friction = 1.0;
  c.self_collision = true;
  c.margin = 0.001;
  c.link_condim = 1;
  c.softness.timeconst = 0.02;
  c.softness.dmin = c.softness.dmax = 0.8;
  c.softness.width = 0.01;
  return m;
}

ModelSpec Walker2dModel() {
  // walker2d_v5.xml: damping 0.1, armature 0.01; the bodies touch only the floor (conaffinity
  // 0), floor friction 0.7, feet 1.9, no margin, MuJoCo's default contact softness.
  ModelSpec m = Walker("walker2d");
  auto link = [](const char* name, Vec2 from, Vec2 to, double radius, int parent, Vec2 anchor,
                 double lower, double upper, double friction) {
    return LegLink(name, from, to, radius, parent, anchor, lower, upper, friction, 0.1, 0.01);
  };
  const double knee = -150 * kDeg, ankle = 45 * kDeg;
  m.links = {Torso(0.9),
             link("thigh", {0, 1.05}, {0, 0.6}, 0.05, 0, {0, 1.05}, knee, 0, 0.9),
             link("leg", {0, 0.6}, {0, 0.1}, 0.04, 1, {0, 0.6}, knee, 0, 0.9),
             link("foot", {0, 0.1}, {0.2, 0.1}, 0.06, 2, {0, 0.1}, -ankle, ankle, 1.9),
             link("thigh_left", {0, 1.05}, {0, 0.6}, 0.05, 0, {0, 1.05}, knee, 0, 0.9),
             link("leg_left", {0, 0.6}, {0, 0.1}, 0.04, 4, {0, 0.6}, knee, 0, 0.9),
             link("foot_left", {0, 0.1}, {0.2, 0.1}, 0.06, 5, {0, 0.1}, -ankle, ankle, 1.9)};
  ContactSpec& c = m.contacts;
  c.floor_friction = 0.7;
  c.self_collision = false;
  return m;
}

ModelSpec InvertedPendulumModel() {
  // inverted_pendulum.xml: slider range +-1 m, damping 1 on both joints, hinge range +-90 deg;
  // no contacts. MuJoCo raises the limits' timeconst 0.02 to 2 x timestep = 0.04.
  ModelSpec m;
  m.name = "inverted_pendulum";
  m.root = RootType::kSliderX;
  m.slider_lower = -1;
  m.slider_upper = 1;
  m.slider_damping = 1;
  m.gravity = {0, -9.81};
  m.limits.timeconst = 0.04;
  m.mujoco = {0.02, 2, true};
  LinkSpec pole = Pole("pole", "hinge", {0, 0}, {0.001, 0.6}, 0.049, 0, 1);
  pole.lower = -M_PI / 2;
  pole.upper = M_PI / 2;
  m.links = {Cart(), pole};
  return m;
}

ModelSpec InvertedDoublePendulumModel() {
  // inverted_double_pendulum.xml: slider range +-1 with margin 0.01 (a stop at +-0.99), damping
  // 0.05 everywhere, unlimited hinges, gravity with 1e-5 along x; no contacts.
  ModelSpec m;
  m.name = "inverted_double_pendulum";
  m.root = RootType::kSliderX;
  m.slider_lower = -0.99;
  m.slider_upper = 0.99;
  m.slider_damping = 0.05;
  m.gravity = {1e-5, -9.81};
  m.mujoco = {0.01, 5, true};
  m.links = {Cart(), Pole("pole", "hinge", {0, 0}, {0, 0.6}, 0.045, 0, 0.05),
             Pole("pole2", "hinge2", {0, 0.6}, {0, 1.2}, 0.045, 1, 0.05)};
  return m;
}

ParamSchema HopperSchema() {
  const double inf = std::numeric_limits<double>::infinity();
  return LocomotionSchema()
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
            "leave the torso's x out of the observation (11 entries; false: 12)");
}

ParamSchema Walker2dSchema() {
  return LocomotionSchema()
      .Double("healthy_z_low", 0.8, "m", "healthy_z_range[0]: the torso's z must stay above it")
      .Double("healthy_z_high", 2.0, "m", "healthy_z_range[1]: the torso's z must stay below it")
      .Double("healthy_angle_low", -1.0, "rad", "healthy_angle_range[0]: bound on the torso angle")
      .Double("healthy_angle_high", 1.0, "rad", "healthy_angle_range[1]: bound on the torso angle")
      .Double("reset_noise_scale", 5e-3, "",
              "half-width of the uniform noise added to each qpos and qvel entry at reset")
      .Range(0, 1)
      .Bool("exclude_current_positions_from_observation", true,
            "leave the torso's x out of the observation (17 entries; false: 18)");
}

LocomotionSpec HopperSpec(const ParamValues& values) {
  LocomotionSpec s;
  s.model = HopperModel();
  s.gear = 200;
  s.frame_dt = 0.008;
  s.max_episode_steps = static_cast<int>(values.GetInt("max_episode_steps"));
  s.reward_threshold = 3800;
  s.hip_actuators = {0};
  s.knee_actuators = {1};
  s.rules = Rules(values, true);
  return s;
}

LocomotionSpec Walker2dSpec(const ParamValues& values) {
  LocomotionSpec s;
  s.model = Walker2dModel();
  s.gear = 100;
  s.frame_dt = 0.008;
  s.max_episode_steps = static_cast<int>(values.GetInt("max_episode_steps"));
  s.reward_threshold = 3000;
  s.hip_actuators = {0, 3};
  s.knee_actuators = {1, 4};
  s.rules = Rules(values, false);
  return s;
}

}  // namespace spotter::planar
