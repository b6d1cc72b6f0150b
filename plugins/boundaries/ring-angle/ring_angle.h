#pragma once

#include "spotter/boundary.h"
#include "spotter/params.h"

namespace spotter::boundaries {

/// A symmetric ring at ±limit degrees around an angle signal (the paper's CartPole and
/// InvertedPendulum boundary): touching it is a contact that points back toward upright.
class RingAngle final : public Boundary {
 public:
  static ParamSchema Schema();
  explicit RingAngle(const ParamValues& values);

  void Bind(const Env& env, const std::string& env_who) override;
  std::size_t signal() const override { return signal_; }
  std::optional<Contact> Check(const Env& env) const override;
  std::vector<std::string> default_interventions() const override;
  bool ReachableOn(const Env& env) const override;

 private:
  std::string signal_name_;
  double limit_rad_;
  double penalty_;
  std::string intervention_;
  std::size_t signal_ = 0;
};

}  // namespace spotter::boundaries
