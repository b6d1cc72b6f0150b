// The four robots of the MuJoCo tasks, each described once (Gymnasium's published models, in
// planar_spec.h's terms) for both physics backends, with the parameters Gymnasium gives their
// envs. The plugins add only what their backend has of its own (the ODE ports' substeps and
// contact softness).
#pragma once

#include "locomotion_env.h"
#include "planar_spec.h"
#include "spotter/params.h"

namespace spotter::planar {

/// Gymnasium's hopper.xml: torso, thigh, leg, foot; damping 1 and armature 1 on the hinges.
ModelSpec HopperModel();
/// Gymnasium's walker2d_v5.xml: torso and two legs of thigh, leg, foot; damping 0.1, armature
/// 0.01; only body-floor contacts.
ModelSpec Walker2dModel();
/// Gymnasium's inverted_pendulum.xml: a capsule cart on a slider and a pole tilted 1 mm in x.
ModelSpec InvertedPendulumModel();
/// Gymnasium's inverted_double_pendulum.xml: a cart and two stacked poles, no limits on them.
ModelSpec InvertedDoublePendulumModel();

/// Hopper-v5's and Walker2d-v5's env parameters (reward weights, health ranges, reset noise,
/// observation), as Gymnasium names them.
ParamSchema HopperSchema();
ParamSchema Walker2dSchema();
/// The env description from those parameters; `who`, `tag` and `substeps` are the plugin's.
LocomotionSpec HopperSpec(const ParamValues& values);
LocomotionSpec Walker2dSpec(const ParamValues& values);

}  // namespace spotter::planar
