#pragma once

#include "spotter/band_boundary.h"
#include "spotter/params.h"

namespace spotter::boundaries {

/// A symmetric ring at ±limit degrees around an angle signal (the paper's CartPole and
/// InvertedPendulum boundary): touching it is a contact that points back toward upright.
class RingAngle final : public BandBoundary {
 public:
  static ParamSchema Schema();
  explicit RingAngle(const ParamValues& values);
};

}  // namespace spotter::boundaries
