#include "observe_only.h"

#include "spotter/plugin.h"

namespace spotter::interventions {

ParamSchema ObserveOnly::Schema() { return ParamSchema(); }

ObserveOnly::ObserveOnly(const ParamValues& /*values*/) {}

void ObserveOnly::Bind(const BindContext& /*ctx*/) {}

void ObserveOnly::Apply(const Contact& /*contact*/, Env& /*env*/, Eigen::VectorXd& /*action*/) {}

}  // namespace spotter::interventions

SPOTTER_PLUGIN(spotter::interventions::ObserveOnly, kIntervention, "observe-only", "1.0.0",
               "Counts contacts and changes nothing (for ablations)")
