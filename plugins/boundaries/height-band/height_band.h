#pragma once

#include "spotter/band_boundary.h"
#include "spotter/params.h"

namespace spotter::boundaries {

/// Keeps a coordinate signal inside [low, high], either side open (the paper's Hopper and
/// Walker2d boundary): touching a side is a contact that points back inside.
class HeightBand final : public BandBoundary {
 public:
  static ParamSchema Schema();
  explicit HeightBand(const ParamValues& values);
};

}  // namespace spotter::boundaries
