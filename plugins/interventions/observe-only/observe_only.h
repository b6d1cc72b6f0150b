#pragma once

#include "spotter/intervention.h"
#include "spotter/params.h"

namespace spotter::interventions {

/// Changes nothing: contacts are counted (and penalties charged), the trajectory is that of a
/// run without boundary. For ablations: how much of an effect is the penalty alone?
class ObserveOnly final : public Intervention {
 public:
  static ParamSchema Schema();
  explicit ObserveOnly(const ParamValues& values);

  void Bind(const BindContext& ctx) override;
  void Apply(const Contact& contact, Env& env, Eigen::VectorXd& action) override;
  unsigned effects() const override { return kNoEffect; }
};

}  // namespace spotter::interventions
