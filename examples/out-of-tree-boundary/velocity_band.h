#pragma once

#include <spotter/boundary.h>
#include <spotter/params.h>

namespace example {

/// Keeps a velocity signal (default: cartpole's cart_velocity) inside ±limit: touching the band
/// is a contact pointing back toward standstill. Built outside Spotter, against its installed
/// SDK, as docs/writing-a-boundary.md describes.
class VelocityBand final : public spotter::Boundary {
 public:
  static spotter::ParamSchema Schema();
  explicit VelocityBand(const spotter::ParamValues& values);

  void Bind(const spotter::Env& env, const std::string& env_who) override;
  std::size_t signal() const override { return signal_; }
  std::optional<spotter::Contact> Check(const spotter::Env& env) const override;
  std::vector<std::string> default_interventions() const override { return {"push"}; }
  bool ReachableOn(const spotter::Env& env) const override;

 private:
  std::string signal_name_;
  double limit_;
  double penalty_;
  std::size_t signal_ = 0;
};

}  // namespace example
