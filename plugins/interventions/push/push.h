#pragma once

#include "spotter/intervention.h"
#include "spotter/params.h"

namespace spotter::interventions {

/// Executes the env's restoring action for the watched signal instead of the agent's (the
/// paper's "0 or 1 depending on the sign of the angle", or "-1 or 1" for a Box action).
class Push final : public Intervention {
 public:
  static ParamSchema Schema();
  explicit Push(const ParamValues& values);

  void Bind(const BindContext& ctx) override;
  void Apply(const Contact& contact, Env& env, Eigen::VectorXd& action) override;
  unsigned effects() const override { return kSetsAction; }

 private:
  double magnitude_;
};

}  // namespace spotter::interventions
