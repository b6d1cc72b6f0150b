// The MJCF model of a planar robot (plugins/envs/planar/planar_spec.h), for MuJoCo to compile:
// the same description the ODE backend builds its bodies from, so the two engines simulate one
// robot. What each ModelSpec field becomes is written beside the generator (mjcf.cc) and in
// this folder's README.
#pragma once

#include <string>

#include "planar_spec.h"

namespace spotter::mujoco_support {

/// The MJCF text of `spec`, with spec.h as the timestep. Deterministic: the same spec gives the
/// same text, every number printed with 17 significant digits.
std::string Mjcf(const planar::ModelSpec& spec);

}  // namespace spotter::mujoco_support
