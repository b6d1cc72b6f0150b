#pragma once

#include "spotter/intervention.h"
#include "spotter/params.h"

namespace spotter::interventions {

/// Moves the watched signal's generalized coordinate so that the signal sits `step` inside the
/// side of the boundary it touched (the paper's Hopper: "gently guide it slightly" back).
class Nudge final : public Intervention {
 public:
  static ParamSchema Schema();
  explicit Nudge(const ParamValues& values);

  void Bind(const BindContext& ctx) override;
  void Apply(const Contact& contact, Env& env, Eigen::VectorXd& action) override;
  unsigned effects() const override { return kMovesInside; }

 private:
  double step_;
  Eigen::VectorXd qpos_, qvel_;
};

}  // namespace spotter::interventions
