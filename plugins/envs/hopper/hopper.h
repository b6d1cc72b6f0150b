#pragma once

#include "locomotion_env.h"
#include "spotter/params.h"

namespace spotter::envs {

/// Gymnasium's Hopper-v5 on ODE: a one-legged planar hopper (torso, thigh, leg, foot capsules of
/// Gymnasium's hopper.xml, 15.82 kg) free in the x-z plane (Plane2D on the torso), three hinges
/// with damping 1, armature 1 and ranges [-150, 0], [-150, 0], [-45, 45] deg, three motors of
/// gear 200 (action Box([-1]*3, [1]*3) float32), contacts with the floor (foot friction 2.0, the
/// rest 1.0) and between non-adjacent links. 0.008 s per step; observation float64 of 11
/// entries [qpos[1:6], clip(qvel, -10, 10)]; reward forward velocity + 1 while healthy - 1e-3
/// sum(a^2); terminated when the torso's z <= 0.7, |angle| >= 0.2 or a state entry leaves
/// (-100, 100); truncated at 1000 steps.
///
/// Signals "torso_height", "torso_angle", "thigh_angle", "leg_angle", "foot_angle";
/// generalized state qpos = [rootx, rootz, rooty, thigh_joint, leg_joint, foot_joint].
class Hopper final : public planar::LocomotionEnv {
 public:
  static ParamSchema Schema();
  explicit Hopper(const ParamValues& values);
};

}  // namespace spotter::envs
