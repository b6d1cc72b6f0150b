// The fidelity suite: the same initial states and action sequences through the ODE port and the
// MuJoCo backend of Hopper and Walker2d (both loaded as the real plugins), compared on what
// decides whether a policy trained on one works on the other: joint-limit overshoot in flight,
// resting penetration, the rebound of a drop, how far a sliding foot goes, and episode lengths
// under zero and random actions. Each check prints both engines' numbers; the tolerances are
// the matched ODE physics' (docs/envs.md, "The MuJoCo backend and matched ODE").
// SPOTTER_FIDELITY_HOPPER and SPOTTER_FIDELITY_WALKER2D name other ODE plugin files to check
// instead of the built ones (an earlier build's, which these checks fail).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "robots.h"
#include "spotter/env.h"
#include "spotter/registry.h"
#include "spotter/rng.h"

namespace {

using spotter::Env;
using spotter::PluginKind;
using spotter::PluginPtr;
using spotter::Settings;
using spotter::StepResult;
using spotter::planar::ModelSpec;
using spotter::planar::Vec2;

/// A plugin file: the built one, or the one the environment variable `name` names (to hold
/// another build's ODE ports against MuJoCo, an earlier commit's say).
std::string File(const char* name, const char* built) {
  const char* chosen = std::getenv(name);
  return chosen != nullptr ? chosen : built;
}

const spotter::Registry& Plugins() {
  static const auto* registry = [] {
    auto* r = new spotter::Registry();  // lives for the process: the envs point into it
    r->AddFile(File("SPOTTER_FIDELITY_HOPPER", SPOTTER_ODE_HOPPER));
    r->AddFile(File("SPOTTER_FIDELITY_WALKER2D", SPOTTER_ODE_WALKER2D));
    r->AddFile(SPOTTER_MUJOCO_HOPPER);
    r->AddFile(SPOTTER_MUJOCO_WALKER2D);
    return r;
  }();
  return *registry;
}

struct Robot {
  std::string ode, mujoco;
  ModelSpec model;
  int actuators;
};

Robot Hopper() { return {"hopper", "mujoco-hopper", spotter::planar::HopperModel(), 3}; }
Robot Walker() { return {"walker2d", "mujoco-walker2d", spotter::planar::Walker2dModel(), 6}; }

PluginPtr<Env> Make(const std::string& name, Settings settings = {}) {
  settings.emplace_back("terminate_when_unhealthy", "false");
  settings.emplace_back("reset_noise_scale", "0");
  return Plugins().Create<PluginKind::kEnv>(name, settings);
}

struct State {
  Eigen::VectorXd pos, vel;
};
State Get(const Env& env) {
  State s;
  env.generalized_state()->GetState(s.pos, s.vel);
  return s;
}
void Set(Env& env, const State& s) { env.generalized_state()->SetState(s.pos, s.vel); }

/// The lowest point (MuJoCo x, z; m) of every capsule's surface from qpos, by forward kinematics
/// on the robot's table (the same FK both backends place their bodies by).
Vec2 LowestPoint(const ModelSpec& m, const Eigen::VectorXd& q) {
  const std::size_t n = m.links.size();
  std::vector<Vec2> origin(n);
  std::vector<double> pitch(n);
  const Vec2 c0 = spotter::planar::Centre(m.links[0]);
  origin[0] = {c0.x + q[0], c0.z + q[1] - m.root_z_ref};
  pitch[0] = q[2];
  Vec2 lowest{0, 1e9};
  for (std::size_t i = 0; i < n; ++i) {
    const auto& l = m.links[i];
    const Vec2 ref = i == 0 ? c0 : l.anchor;
    if (i > 0) {
      const int p = l.parent;
      const Vec2 pref = p == 0 ? c0 : m.links[p].anchor;
      pitch[i] = pitch[p] + l.axis * q[2 + static_cast<int>(i)];
      origin[i] = spotter::planar::Add(
          origin[p], spotter::planar::Rotate(pitch[p], spotter::planar::Sub(l.anchor, pref)));
    }
    for (Vec2 end : {l.from, l.to}) {
      const Vec2 at = spotter::planar::Add(
          origin[i], spotter::planar::Rotate(pitch[i], spotter::planar::Sub(end, ref)));
      if (at.z - l.radius < lowest.z) lowest = {at.x, at.z - l.radius};
    }
  }
  return lowest;
}

/// A robot at rest in the air (torso centre at z), every velocity 0.
State Airborne(const Robot& r, double z) {
  State s{Eigen::VectorXd::Zero(r.actuators + 3), Eigen::VectorXd::Zero(r.actuators + 3)};
  s.pos[1] = z;
  return s;
}

/// Joint-limit overshoot (rad) in flight: every motor at +1 for 12 steps, then -1 for 12, three
/// times, from rest 20 m up; the worst overshoot past any stop.
double FlightOvershoot(const Robot& r, const std::string& name) {
  auto env = Make(name, {{"healthy_z_high", "1000"}});
  Eigen::VectorXd obs;
  StepResult res;
  env->Reset(0, obs);
  Set(*env, Airborne(r, 20));
  double worst = 0;
  for (int t = 0; t < 72; ++t) {
    const double a = (t / 12) % 2 == 0 ? 1.0 : -1.0;
    env->Step(Eigen::VectorXd::Constant(r.actuators, a), res);
    const State s = Get(*env);
    for (int j = 0; j < r.actuators; ++j) {
      const auto& l = r.model.links[1 + j];
      worst = std::max({worst, s.pos[3 + j] - l.upper, l.lower - s.pos[3 + j]});
    }
  }
  return worst;
}

/// Dropped from qpos0 (the feet 4 cm up) with zero actions: the lowest point after 40 steps
/// (m, below 0 = into the floor).
double Resting(const Robot& r, const std::string& name) {
  auto env = Make(name);
  Eigen::VectorXd obs;
  StepResult res;
  env->Reset(0, obs);
  for (int t = 0; t < 40; ++t) env->Step(Eigen::VectorXd::Zero(r.actuators), res);
  return LowestPoint(r.model, Get(*env).pos).z;
}

/// Dropped straight from 0.3 m above the floor: the torso's upward speed after the impact over
/// its downward speed at it.
double Rebound(const Robot& r, const std::string& name) {
  auto env = Make(name);
  Eigen::VectorXd obs;
  StepResult res;
  env->Reset(0, obs);
  Set(*env, Airborne(r, 1.25 - 0.04 + 0.3));
  double impact = 0, rebound = 0;
  for (int t = 0; t < 60; ++t) {
    env->Step(Eigen::VectorXd::Zero(r.actuators), res);
    const double vz = Get(*env).vel[1];
    impact = std::min(impact, vz);
    if (impact < -1) rebound = std::max(rebound, vz);
  }
  return rebound / -impact;
}

/// Settled, then the whole robot given 1 m/s forward: how far (m) its lowest point (the foot on
/// the floor) slides in the next 10 steps.
double Slide(const Robot& r, const std::string& name) {
  auto env = Make(name);
  Eigen::VectorXd obs;
  StepResult res;
  env->Reset(0, obs);
  for (int t = 0; t < 40; ++t) env->Step(Eigen::VectorXd::Zero(r.actuators), res);
  State s = Get(*env);
  s.vel.setZero();
  s.vel[0] = 1.0;
  Set(*env, s);
  const double x0 = LowestPoint(r.model, Get(*env).pos).x;
  for (int t = 0; t < 10; ++t) env->Step(Eigen::VectorXd::Zero(r.actuators), res);
  return LowestPoint(r.model, Get(*env).pos).x - x0;
}

/// Mean episode length (steps) of 20 episodes under zero or uniform random actions.
double EpisodeLength(const Robot& r, const std::string& name, bool random) {
  auto env = Plugins().Create<PluginKind::kEnv>(name, {});
  Eigen::VectorXd obs, action = Eigen::VectorXd::Zero(r.actuators);
  StepResult res;
  spotter::Rng rng(5);
  long steps = 0;
  for (int e = 0; e < 20; ++e) {
    env->Reset(100 + e, obs);
    do {
      if (random) spotter::SampleInto(env->action_space(), rng, action);
      env->Step(action, res);
      ++steps;
    } while (!res.terminated && !res.truncated);
  }
  return steps / 20.0;
}

/// `samples` single steps from the states and actions `draw` makes (seeded the same for both
/// engines): the two engines' velocity changes differ by this share of MuJoCo's (summed over the
/// DOFs).
double OneStepError(const Robot& r, int samples,
                    const std::function<State(spotter::Rng&, Eigen::VectorXd&)>& draw) {
  auto ode = Make(r.ode, {{"healthy_z_high", "1000"}});
  auto mujoco = Make(r.mujoco, {{"healthy_z_high", "1000"}});
  Eigen::VectorXd obs, action(r.actuators);
  StepResult res;
  ode->Reset(0, obs);
  mujoco->Reset(0, obs);
  spotter::Rng rng(3);
  const int n = r.actuators + 3;
  Eigen::VectorXd diff = Eigen::VectorXd::Zero(n), change = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < samples; ++k) {
    const State s = draw(rng, action);
    Set(*ode, s);
    Set(*mujoco, s);
    ode->Step(action, res);
    mujoco->Step(action, res);
    diff += (Get(*ode).vel - Get(*mujoco).vel).cwiseAbs();
    change += (Get(*mujoco).vel - s.vel).cwiseAbs();
  }
  return diff.sum() / change.sum();
}

/// One step from 500 random states in the air (joint angles inside their ranges, joint speeds up
/// to 3 rad/s) with random actions.
double FlightStepError(const Robot& r) {
  return OneStepError(r, 500, [&r](spotter::Rng& rng, Eigen::VectorXd& action) {
    State s = Airborne(r, 5);
    for (int j = 0; j < r.actuators; ++j) {
      const auto& l = r.model.links[1 + j];
      s.pos[3 + j] = l.lower + (l.upper - l.lower) * rng.Uniform(0.1, 0.9);
      s.vel[3 + j] = rng.Uniform(-3, 3);
      action[j] = rng.Uniform(-1, 1);
    }
    return s;
  });
}

void Report(const char* what, double ode, double mujoco) {
  std::printf("%-28s ODE %10.5f   MuJoCo %10.5f   ratio %.3f\n", what, ode, mujoco,
              mujoco != 0 ? ode / mujoco : 0.0);
}

/// ODE's figure within `rel` of MuJoCo's (relative), printed either way.
void ExpectClose(const char* what, double ode, double mujoco, double rel) {
  Report(what, ode, mujoco);
  EXPECT_NEAR(ode, mujoco, rel * std::abs(mujoco)) << what;
}

class Fidelity : public ::testing::TestWithParam<int> {
 protected:
  Robot robot() const { return GetParam() == 0 ? Hopper() : Walker(); }
};

TEST_P(Fidelity, LimitOvershootInFlight) {
  const Robot r = robot();
  ExpectClose((r.ode + " overshoot (rad)").c_str(), FlightOvershoot(r, r.ode),
              FlightOvershoot(r, r.mujoco), 0.35);
}

/// One step from 300 perturbed standing states (MuJoCo's pose after landing from qpos0, joint
/// speeds up to 1 rad/s) with random actions.
double StanceStepError(const Robot& r) {
  auto mujoco = Make(r.mujoco, {{"healthy_z_high", "1000"}});
  Eigen::VectorXd obs;
  StepResult res;
  mujoco->Reset(0, obs);
  for (int t = 0; t < 40; ++t) mujoco->Step(Eigen::VectorXd::Zero(r.actuators), res);
  const State standing = Get(*mujoco);
  return OneStepError(r, 300, [&](spotter::Rng& rng, Eigen::VectorXd& action) {
    State s = standing;
    for (int j = 0; j < r.actuators; ++j) {
      s.vel[3 + j] = rng.Uniform(-1, 1);
      action[j] = rng.Uniform(-1, 1);
    }
    return s;
  });
}

// In flight only the bodies, joints, stops, self-contacts and the integrator act. Measured:
// Hopper 4.5% (4 ODE steps of 2 ms; 44% on version 1, whose stops were hard), Walker2d 1.0% (2 of
// 4 ms). With more ODE substeps both shrink toward 0: what is left is ODE's semi-implicit Euler
// against MuJoCo's RK4.
TEST_P(Fidelity, OneStepInFlight) {
  const Robot r = robot();
  const double worst = FlightStepError(r);
  std::printf("%-28s one-step velocity changes differ by %.1f%%\n", (r.ode + " in flight").c_str(),
              100 * worst);
  EXPECT_LT(worst, 0.07);
}

// On the floor the contacts act too. Measured: Hopper 3.8%, Walker2d 11.5% (5.2% at 4 ODE steps
// of 2 ms; the rest is the integrator). Version 1 (hard stops, stiff springs): 36.5% and 30.0%;
// version 2 (MuJoCo's stop impedance through ODE's stops, one calibrated spring per contact
// point): 14.5% and 26.4%. Version 3 writes MuJoCo's contact pyramid and limits as ODE rows
// (plugins/envs/ode_support/planar_model.h).
TEST_P(Fidelity, OneStepInStance) {
  const Robot r = robot();
  const double error = StanceStepError(r);
  std::printf("%-28s one-step velocity changes differ by %.1f%%\n", (r.ode + " in stance").c_str(),
              100 * error);
  EXPECT_LT(error, 0.14);
}

TEST_P(Fidelity, RestingPenetration) {
  const Robot r = robot();
  const double ode = Resting(r, r.ode), mujoco = Resting(r, r.mujoco);
  Report((r.ode + " lowest point (m)").c_str(), ode, mujoco);
  EXPECT_NEAR(ode, mujoco, 1.5e-3);
}

TEST_P(Fidelity, DropRebound) {
  const Robot r = robot();
  const double ode = Rebound(r, r.ode), mujoco = Rebound(r, r.mujoco);
  Report((r.ode + " rebound (up/down speed)").c_str(), ode, mujoco);
  EXPECT_NEAR(ode, mujoco, 0.05);
}

TEST_P(Fidelity, SlideDistance) {
  const Robot r = robot();
  const double ode = Slide(r, r.ode), mujoco = Slide(r, r.mujoco);
  Report((r.ode + " slide (m)").c_str(), ode, mujoco);
  EXPECT_NEAR(ode, mujoco, 0.3 * std::abs(mujoco) + 0.005);
}

TEST_P(Fidelity, EpisodeLengths) {
  const Robot r = robot();
  ExpectClose((r.ode + " zero-action length").c_str(), EpisodeLength(r, r.ode, false),
              EpisodeLength(r, r.mujoco, false), 0.12);
  ExpectClose((r.ode + " random-action length").c_str(), EpisodeLength(r, r.ode, true),
              EpisodeLength(r, r.mujoco, true), 0.12);
}

INSTANTIATE_TEST_SUITE_P(Robots, Fidelity, ::testing::Values(0, 1),
                         [](const auto& info) { return info.param == 0 ? "Hopper" : "Walker2d"; });

}  // namespace
