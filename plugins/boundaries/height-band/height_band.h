#pragma once

#include "spotter/boundary.h"
#include "spotter/params.h"

namespace spotter::boundaries {

/// Keeps a coordinate signal inside [low, high], either side open (the paper's Hopper and
/// Walker2d boundary): touching a side is a contact that points back inside.
class HeightBand final : public Boundary {
 public:
  static ParamSchema Schema();
  explicit HeightBand(const ParamValues& values);

  void Bind(const Env& env, const std::string& env_who) override;
  std::size_t signal() const override { return signal_; }
  std::optional<Contact> Check(const Env& env) const override;
  std::vector<std::string> default_interventions() const override;
  bool ReachableOn(const Env& env) const override;

 private:
  std::string signal_name_;
  double low_;
  double high_;
  double penalty_;
  std::string intervention_;
  std::size_t signal_ = 0;
};

}  // namespace spotter::boundaries
