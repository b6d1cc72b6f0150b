// The statistics of `spotter report` (moving to core: spotter/statistics.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spotter/sweep_grid.h"

namespace spotter::sweep {

/// The threshold of steps-to-threshold for an env from the documented table (Gymnasium's
/// reward_threshold), if it has one.
std::optional<double> DefaultThreshold(const std::string& env);

// ---- Statistics of the report -------------------------------------------------------------

/// One evaluation row and one episode row, as the report reads them.
struct EvalPoint {
  double step = 0, mean_return = 0;
};
struct EpisodePoint {
  double step = 0, contacts = 0;
};

/// What the report takes from one run.
struct RunMetrics {
  std::optional<double> steps_to_threshold;  ///< First eval step with mean return >= threshold.
  double auc = 0;             ///< Trapezoid area under the eval curve / its step span.
  double final_return = 0;    ///< The last eval row's mean return.
  double contacts_early = 0;  ///< Mean contacts per episode, episodes ending in the first 10%.
  double contacts_late = 0;   ///< The same for episodes ending in the last 10% of the steps.
};
RunMetrics ComputeRunMetrics(const std::vector<EvalPoint>& eval,
                             const std::vector<EpisodePoint>& episodes, double total_steps,
                             double threshold);

/// Median; +inf entries (never reached) sort last, so the median is +inf when at least half
/// (even n) or more than half (odd n) are +inf. NaN for an empty vector.
double Median(std::vector<double> values);

/// A point estimate and a 95% percentile bootstrap interval.
struct Estimate {
  double value = 0, low = 0, high = 0;
};
constexpr int kBootstrapResamples = 10000;
/// Median of `values` with the percentile interval of the medians of `resamples` resamples
/// (with replacement, same size), drawn from mt19937_64 seeded with `seed`.
Estimate BootstrapMedian(const std::vector<double>& values, std::uint64_t seed,
                         int resamples = kBootstrapResamples);
/// median(a) / median(b), with a and b resampled independently; x/inf = 0 for finite x,
/// inf/x = inf for finite x, inf/inf = 1.
Estimate BootstrapRatio(const std::vector<double>& a, const std::vector<double>& b,
                        std::uint64_t seed, int resamples = kBootstrapResamples);
/// The ratio rule above for one pair.
double Ratio(double a, double b);

}  // namespace spotter::sweep
