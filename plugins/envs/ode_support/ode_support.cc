#include "ode_support.h"

#include <dlfcn.h>

#include "spotter/error.h"

namespace spotter::ode_support {

void InitOde(const std::string& who) {
  static const bool initialized = [] {
    // ODE is never closed, so its library stays loaded for the life of the process: unloaded
    // with the last env plugin, it would orphan the memory of its global initialization (what
    // LeakSanitizer reported in scripts/sanitize.sh), and a later env plugin would initialize a
    // fresh copy. RTLD_NOLOAD: only the library already loaded, found from one of its functions.
    Dl_info info;
    if (dladdr(reinterpret_cast<void*>(&dInitODE2), &info) != 0 && info.dli_fname != nullptr) {
      dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    }
    return dInitODE2(0) != 0;
  }();
  SPOTTER_THROW_UNLESS(initialized, Error, who + ": dInitODE2 failed");
}

void WriteBody(StateWriter& w, dBodyID body) {
  w.PutArray(dBodyGetPosition(body), 3);
  w.PutArray(dBodyGetQuaternion(body), 4);
  w.PutArray(dBodyGetLinearVel(body), 3);
  w.PutArray(dBodyGetAngularVel(body), 3);
}

BodyState ReadBody(StateReader& r) {
  BodyState s;
  r.GetArray(s.position, 3);
  r.GetArray(s.quaternion, 4);
  r.GetArray(s.linear_velocity, 3);
  r.GetArray(s.angular_velocity, 3);
  return s;
}

void RestoreBody(dBodyID body, const BodyState& s) {
  dBodySetPosition(body, s.position[0], s.position[1], s.position[2]);
  dBodySetQuaternion(body, s.quaternion);
  dReal* q = const_cast<dReal*>(dBodyGetQuaternion(body));
  for (int k = 0; k < 4; ++k) q[k] = s.quaternion[k];
  dQtoR(q, const_cast<dReal*>(dBodyGetRotation(body)));
  dBodySetLinearVel(body, s.linear_velocity[0], s.linear_velocity[1], s.linear_velocity[2]);
  dBodySetAngularVel(body, s.angular_velocity[0], s.angular_velocity[1], s.angular_velocity[2]);
  dBodySetForce(body, 0, 0, 0);
  dBodySetTorque(body, 0, 0, 0);
}

}  // namespace spotter::ode_support
