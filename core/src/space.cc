#include "spotter/space.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "spotter/error.h"
#include "spotter/format.h"

namespace spotter {
namespace {

std::int64_t Product(const std::vector<std::int64_t>& shape) {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

void CheckBounds(const Eigen::VectorXd& low, const Eigen::VectorXd& high) {
  SPOTTER_THROW_UNLESS(low.size() == high.size(), Error,
                       "Box: low has " + std::to_string(low.size()) + " entries but high has " +
                           std::to_string(high.size()));
  for (Eigen::Index i = 0; i < low.size(); ++i) {
    SPOTTER_THROW_UNLESS(!std::isnan(low[i]) && !std::isnan(high[i]) && low[i] <= high[i], Error,
                         "Box: entry " + std::to_string(i) + " has low " + FormatDouble(low[i]) +
                             " above high " + FormatDouble(high[i]));
  }
}

double Draw(double low, double high, Rng& rng) {
  const bool lo = std::isfinite(low), hi = std::isfinite(high);
  if (lo && hi) return low == high ? low : rng.Uniform(low, high);
  // Exponential(1) via inversion; 1 - u lies in (0, 1].
  if (lo) return low - std::log(1.0 - rng.Uniform01());
  if (hi) return high + std::log(1.0 - rng.Uniform01());
  return rng.Normal();
}

}  // namespace

Box::Box(Eigen::VectorXd low_in, Eigen::VectorXd high_in, Dtype dtype_in)
    : low(std::move(low_in)), high(std::move(high_in)), shape{low.size()}, dtype(dtype_in) {
  CheckBounds(low, high);
}

Box::Box(Eigen::VectorXd low_in, Eigen::VectorXd high_in, std::vector<std::int64_t> shape_in,
         Dtype dtype_in)
    : low(std::move(low_in)),
      high(std::move(high_in)),
      shape(std::move(shape_in)),
      dtype(dtype_in) {
  CheckBounds(low, high);
  SPOTTER_THROW_UNLESS(Product(shape) == low.size(), Error,
                       "Box: shape holds " + std::to_string(Product(shape)) +
                           " entries but the bounds have " + std::to_string(low.size()));
}

Discrete::Discrete(std::int64_t n_in, std::int64_t start_in) : n(n_in), start(start_in) {
  SPOTTER_THROW_UNLESS(n > 0, Error,
                       "Discrete: n must be positive (got " + std::to_string(n) + ")");
}

Eigen::Index FlatSize(const Space& space) {
  if (const auto* box = std::get_if<Box>(&space)) return box->size();
  return 1;
}

bool Contains(const Space& space, const Eigen::VectorXd& value) {
  if (const auto* box = std::get_if<Box>(&space)) {
    if (value.size() != box->size()) return false;
    for (Eigen::Index i = 0; i < value.size(); ++i) {
      const double v = value[i];
      if (std::isnan(v) || v < box->low[i] || v > box->high[i]) return false;
      if (std::isinf(v)) return false;
    }
    return true;
  }
  const auto& d = std::get<Discrete>(space);
  if (value.size() != 1) return false;
  const double v = value[0];
  if (!std::isfinite(v) || v != std::floor(v)) return false;
  return v >= static_cast<double>(d.start) && v < static_cast<double>(d.start + d.n);
}

void SampleInto(const Space& space, Rng& rng, Eigen::VectorXd& out) {
  if (const auto* box = std::get_if<Box>(&space)) {
    out.resize(box->size());
    for (Eigen::Index i = 0; i < box->size(); ++i) {
      double v = Draw(box->low[i], box->high[i], rng);
      if (box->dtype == Dtype::kFloat32) {
        v = static_cast<float>(v);
        // Rounding to float may step outside a bound that is not itself a float.
        v = std::min(std::max(v, box->low[i]), box->high[i]);
      }
      out[i] = v;
    }
    return;
  }
  const auto& d = std::get<Discrete>(space);
  out.resize(1);
  out[0] = static_cast<double>(
      d.start + static_cast<std::int64_t>(rng.UniformInt(static_cast<std::uint64_t>(d.n))));
}

Eigen::VectorXd Sample(const Space& space, Rng& rng) {
  Eigen::VectorXd out;
  SampleInto(space, rng, out);
  return out;
}

void Clip(const Space& space, Eigen::VectorXd& value) {
  if (const auto* box = std::get_if<Box>(&space)) {
    value = value.cwiseMax(box->low).cwiseMin(box->high);
  }
}

std::string Describe(const Space& space) {
  std::ostringstream out;
  if (const auto* box = std::get_if<Box>(&space)) {
    const bool f32 = box->dtype == Dtype::kFloat32;
    auto list = [&](const Eigen::VectorXd& v) {
      out << '[';
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        out << (i ? ", " : "")
            << (f32 ? FormatFloat(static_cast<float>(v[i])) : FormatDouble(v[i]));
      }
      out << ']';
    };
    out << "Box(low=";
    list(box->low);
    out << ", high=";
    list(box->high);
    out << ", shape=(";
    for (std::size_t i = 0; i < box->shape.size(); ++i) out << (i ? ", " : "") << box->shape[i];
    if (box->shape.size() == 1) out << ',';
    out << "), " << (box->dtype == Dtype::kFloat32 ? "float32" : "float64") << ')';
    return out.str();
  }
  const auto& d = std::get<Discrete>(space);
  out << "Discrete(" << d.n;
  if (d.start != 0) out << ", start=" << d.start;
  out << ')';
  return out.str();
}

}  // namespace spotter
