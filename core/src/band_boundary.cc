#include "spotter/band_boundary.h"

#include "spotter/format.h"
#include "spotter/params.h"

namespace spotter {

BandBoundary::BandBoundary(std::string who, std::string signal, double low, double high,
                           double penalty, const std::string& interventions)
    : who_(std::move(who)),
      signal_name_(std::move(signal)),
      low_(low),
      high_(high),
      penalty_(penalty),
      interventions_(SplitList(interventions)) {
  SPOTTER_THROW_UNLESS(low_ <= high_, ParamError,
                       who_ + ": 'low' must not be above 'high' (got " + FormatDouble(low_) +
                           " and " + FormatDouble(high_) + ")");
}

BandBoundary::~BandBoundary() = default;

void BandBoundary::Bind(const Env& env, const std::string& env_who) {
  signal_ = BindSignal(env, env_who, who_, signal_name_);
}

std::optional<Contact> BandBoundary::Check(const Env& env) const {
  return CheckBand(env, signal_, low_, high_, penalty_);
}

bool BandBoundary::ReachableOn(const Env& env) const {
  return BandReachable(env, signal_, low_, high_);
}

}  // namespace spotter
