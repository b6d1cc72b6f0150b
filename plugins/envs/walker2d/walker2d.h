#pragma once

#include "locomotion_env.h"
#include "spotter/params.h"

namespace spotter::envs {

/// Gymnasium's Walker2d-v5 on ODE: a planar biped (torso and two legs of thigh, leg and foot
/// capsules from Gymnasium's walker2d_v5.xml, 23.68 kg) free in the x-z plane (Plane2D on the
/// torso), six hinges with damping 0.1, armature 0.01 and ranges [-150, 0], [-150, 0],
/// [-45, 45] deg, six motors of gear 100 (action Box([-1]*6, [1]*6) float32), contacts with the
/// floor only (feet friction 1.9, the rest 0.9; the legs pass through each other). 0.008 s per
/// step; observation float64 of 17 entries [qpos[1:9], clip(qvel, -10, 10)]; reward forward
/// velocity + 1 while healthy - 1e-3 sum(a^2); terminated unless 0.8 < z < 2 and
/// -1 < angle < 1; truncated at 1000 steps.
///
/// Signals "torso_height", "torso_angle" and one "<joint>_angle" per hinge; generalized state
/// qpos = [rootx, rootz, rooty, thigh_joint, leg_joint, foot_joint, thigh_left_joint,
/// leg_left_joint, foot_left_joint].
class Walker2d final : public planar::LocomotionEnv {
 public:
  static ParamSchema Schema();
  explicit Walker2d(const ParamValues& values);
};

}  // namespace spotter::envs
