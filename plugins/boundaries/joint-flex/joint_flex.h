#pragma once

#include "spotter/band_boundary.h"
#include "spotter/params.h"

namespace spotter::boundaries {

/// ±limit radians on a joint's relative angle (the paper's InvertedDoublePendulum boundary on
/// the flex between the two poles): touching it is a contact that points back toward straight.
class JointFlex final : public BandBoundary {
 public:
  static ParamSchema Schema();
  explicit JointFlex(const ParamValues& values);
};

}  // namespace spotter::boundaries
