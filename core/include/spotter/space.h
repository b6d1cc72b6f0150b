// Observation and action spaces, after Gymnasium's Box and Discrete.
//
// Values travel as flat Eigen::VectorXd: a Box of shape (2, 3) is a vector of 6 entries in
// row-major order; a Discrete action is a vector of one entry holding an integer value.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "spotter/export.h"
#include "spotter/rng.h"

namespace spotter {

/// Element type a Box reports its values in. Values are stored as double either way; a float32
/// Box holds values that are exactly representable as float.
enum class Dtype { kFloat32, kFloat64 };

/// A box [low, high] in R^n; either bound may be infinite.
struct SPOTTER_API Box {
  Eigen::VectorXd low;
  Eigen::VectorXd high;
  std::vector<std::int64_t> shape;  ///< Product equals low.size().
  Dtype dtype = Dtype::kFloat64;

  /// A flat box of low.size() entries. @throws Error if sizes differ or low > high somewhere.
  Box(Eigen::VectorXd low, Eigen::VectorXd high, Dtype dtype = Dtype::kFloat64);
  /// A box with an explicit shape. @throws Error if the shape does not match the bounds.
  Box(Eigen::VectorXd low, Eigen::VectorXd high, std::vector<std::int64_t> shape, Dtype dtype);

  /// Number of entries of a value of this space.
  Eigen::Index size() const { return low.size(); }
};

/// The integers {start, ..., start + n - 1}.
struct SPOTTER_API Discrete {
  std::int64_t n;
  std::int64_t start = 0;

  /// @throws Error unless n > 0.
  explicit Discrete(std::int64_t n, std::int64_t start = 0);
};

using Space = std::variant<Box, Discrete>;

/// Entries in a flat value of `space` (1 for Discrete).
SPOTTER_API Eigen::Index FlatSize(const Space& space);

/// Whether `value` belongs to `space`: right size, finite, inside the bounds (inclusive), and
/// for Discrete an integer in range.
SPOTTER_API bool Contains(const Space& space, const Eigen::VectorXd& value);

/// Draws a value of `space` from `rng`. Bounded Box entries are uniform; unbounded ones are
/// standard normal, half-bounded ones the bound plus or minus an exponential (as Gymnasium).
/// Float32 boxes give float-representable values.
SPOTTER_API Eigen::VectorXd Sample(const Space& space, Rng& rng);

/// Writes a sample into `out` (resized if needed): the allocation-free form of Sample().
SPOTTER_API void SampleInto(const Space& space, Rng& rng, Eigen::VectorXd& out);

/// Clips `value` into the bounds of a Box (no-op for Discrete).
SPOTTER_API void Clip(const Space& space, Eigen::VectorXd& value);

/// "Box(low=[...], high=[...], shape=(4,), float32)" or "Discrete(2)".
SPOTTER_API std::string Describe(const Space& space);

}  // namespace spotter
