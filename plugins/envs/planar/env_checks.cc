#include "env_checks.h"

#include <limits>

#include "spotter/error.h"
#include "spotter/format.h"

namespace spotter::planar {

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

Space UnboundedBox(int n) {
  const double inf = std::numeric_limits<double>::infinity();
  return Box(Eigen::VectorXd::Constant(n, -inf), Eigen::VectorXd::Constant(n, inf),
             Dtype::kFloat64);
}

Space ControlBox(int n, double low, double high) {
  return Box(Eigen::VectorXd::Constant(n, static_cast<float>(low)),
             Eigen::VectorXd::Constant(n, static_cast<float>(high)), Dtype::kFloat32);
}

}  // namespace spotter::planar
