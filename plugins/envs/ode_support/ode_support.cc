#include "ode_support.h"

#include <dlfcn.h>

#include "spotter/error.h"
#include "spotter/format.h"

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

void CheckSignalIndex(const std::string& who, std::size_t index, std::size_t count) {
  SPOTTER_THROW_UNLESS(index < count, ContractError,
                       who + ": signal index " + std::to_string(index) +
                           " is out of range; it has " + std::to_string(count) + " signals");
}

void CheckDirection(const std::string& who, int direction) {
  SPOTTER_THROW_UNLESS(
      direction == 1 || direction == -1, ContractError,
      who + ": restoring direction " + std::to_string(direction) + " is not allowed; use +1 or -1");
}

void CheckBoxAction(const std::string& who, const Eigen::VectorXd& action, const Box& box) {
  if (action.size() == box.size() && action.allFinite()) return;
  throw ContractError(
      who + ": action " + FormatVector(action) + " is not " + std::to_string(box.size()) +
      " finite values; allowed: " + Describe(Space(box)) + " (values outside are clamped into it)");
}

void CheckGeneralizedState(const std::string& who, const std::vector<std::string>& names,
                           const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) {
  const auto n = static_cast<Eigen::Index>(names.size());
  if (qpos.size() != n || qvel.size() != n) {
    std::string list;
    for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
    throw Error(who + ": SetState() needs qpos and qvel of " + std::to_string(n) +
                " entries each (" + list + "); got " + std::to_string(qpos.size()) + " and " +
                std::to_string(qvel.size()));
  }
  SPOTTER_THROW_UNLESS(qpos.allFinite() && qvel.allFinite(), Error,
                       who + ": SetState() needs finite values; got qpos " + FormatVector(qpos) +
                           ", qvel " + FormatVector(qvel));
}

}  // namespace spotter::ode_support
