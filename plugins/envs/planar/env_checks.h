// The argument checks every env repeats, with the messages they share, and the spaces of the
// MuJoCo tasks.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "spotter/space.h"

namespace spotter::planar {

/// @throws ContractError naming `who` unless index < count.
void CheckSignalIndex(const std::string& who, std::size_t index, std::size_t count);
/// @throws ContractError naming `who` unless direction is +1 or -1.
void CheckDirection(const std::string& who, int direction);
/// @throws ContractError naming `who` unless `action` has the size of `box` and finite entries
/// (values outside the bounds are accepted: the env clamps them, as MuJoCo does).
void CheckBoxAction(const std::string& who, const Eigen::VectorXd& action, const Box& box);
/// @throws Error naming `who` unless qpos and qvel have one finite entry per name.
void CheckGeneralizedState(const std::string& who, const std::vector<std::string>& names,
                           const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel);

/// Gymnasium's MuJoCo observation space: Box(-inf, inf, (n,), float64).
Space UnboundedBox(int n);
/// Box(low, high, (n,), float32), every entry the same bounds (the ctrlrange).
Space ControlBox(int n, double low, double high);

}  // namespace spotter::planar
