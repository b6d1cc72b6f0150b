// A small static library shared by the ODE env plugins (not a plugin): ODE's process-wide
// initialization, and a body's raw state saved and restored bit for bit for
// Env::SaveState()/LoadState().
#pragma once

#include <ode/ode.h>

#include <string>
#include <vector>

#include "spotter/state_io.h"

namespace spotter::ode_support {

/// dInitODE2 once per process; ODE is never closed, since other instances may live until exit.
/// @throws Error naming `who` if ODE cannot be initialized.
void InitOde(const std::string& who);

/// A body's raw ODE state: position, quaternion, linear and angular velocity.
struct BodyState {
  dReal position[3];
  dReal quaternion[4];
  dReal linear_velocity[3];
  dReal angular_velocity[3];
};

/// Appends `body`'s raw state to a state blob.
void WriteBody(StateWriter& w, dBodyID body);
/// Reads what WriteBody() wrote (nothing is applied yet: a truncated blob changes no body).
BodyState ReadBody(StateReader& r);
/// Puts `state` into `body` exactly, and clears its accumulated force and torque.
/// dBodySetQuaternion normalizes again, which can change the last bit of a quaternion the
/// integrator already normalized; the saved one is written back as it was and the rotation
/// matrix rebuilt from it, as the integrator does.
void RestoreBody(dBodyID body, const BodyState& state);

}  // namespace spotter::ode_support
