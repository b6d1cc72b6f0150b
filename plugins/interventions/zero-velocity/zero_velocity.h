#pragma once

#include "spotter/intervention.h"
#include "spotter/params.h"

namespace spotter::interventions {

/// Stops the motion: every generalized velocity is set to zero (the paper's Hopper: "the
/// velocities terms are all set to zero in this step").
class ZeroVelocity final : public Intervention {
 public:
  static ParamSchema Schema();
  explicit ZeroVelocity(const ParamValues& values);

  void Bind(const BindContext& ctx) override;
  void Apply(const Contact& contact, Env& env, Eigen::VectorXd& action) override;
  unsigned effects() const override { return kStopsMotion; }

 private:
  Eigen::VectorXd qpos_, qvel_;
};

}  // namespace spotter::interventions
