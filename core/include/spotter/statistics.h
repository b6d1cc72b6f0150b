// The statistics of an experiment: what one run's evaluation and episodes say (steps to a
// threshold, area under the curve, final return, contacts early and late), medians over seeds
// with percentile bootstrap intervals, and the ratio of two settings. The definitions are those
// of docs/sweeps.md; `spotter report` and `spotter compare` both use them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spotter/export.h"
#include "spotter/run_folder.h"

namespace spotter {

/// What the statistics take from one run.
struct RunMetrics {
  /// First eval step whose mean return is finite and >= threshold.
  std::optional<double> steps_to_threshold;
  double auc = 0;             ///< Trapezoid area under the eval curve / its step span.
  double final_return = 0;    ///< The last eval row's mean return.
  double contacts_early = 0;  ///< Mean contacts per episode, episodes ending in the first 10%.
  double contacts_late = 0;   ///< The same for episodes ending in the last 10% of the steps.
  /// Falls: training episodes that ended terminated (not those only truncated), up to and
  /// including the step of steps_to_threshold; +inf when the threshold is never reached.
  double falls_to_threshold = 0;
  double falls = 0;  ///< Falls over the whole run.
};
/// The metrics of one run of `total_steps` steps; NaN where a table is empty (falls: 0 for no
/// episode). Contacts: if no episode ends in a window, the first (last) episode's.
SPOTTER_API RunMetrics ComputeRunMetrics(const std::vector<EvalRow>& eval,
                                         const std::vector<EpisodeRow>& episodes,
                                         double total_steps, double threshold);

/// Median; +inf entries (never reached) sort last, so the median is +inf when at least half
/// (even n) or more than half (odd n) are +inf. NaN entries are left out; NaN for none.
SPOTTER_API double Median(std::vector<double> values);

/// A point estimate and a 95% percentile bootstrap interval. A value or bound may be undefined
/// (NaN): a ratio whose baseline did not reach the threshold.
struct Estimate {
  double value = 0, low = 0, high = 0;
  /// The share of resamples whose statistic is undefined. They sort below every number, so the
  /// low bound is undefined once more than 2.5% are, the high bound once 97.5% are.
  double undefined = 0;
};
inline constexpr int kBootstrapResamples = 10000;
/// Median of `values` with the percentile interval of the medians of `resamples` resamples
/// (with replacement, same size), drawn from mt19937_64 seeded with `seed`.
SPOTTER_API Estimate BootstrapMedian(const std::vector<double>& values, std::uint64_t seed,
                                     int resamples = kBootstrapResamples);
/// median(a) / median(b), with a and b resampled independently; inf/x = inf for finite x, and
/// x/inf is undefined (NaN) for any x: a baseline that never reached the threshold gives no
/// ratio (neither 0 nor 1). A resample whose baseline median is not reached counts in
/// Estimate::undefined.
SPOTTER_API Estimate BootstrapRatio(const std::vector<double>& a, const std::vector<double>& b,
                                    std::uint64_t seed, int resamples = kBootstrapResamples);
/// BootstrapRatio with the evidence against a ratio of 1, from the same resamples (the same
/// `seed` gives the same interval): `faster` is the share of resamples whose ratio is not below
/// 1 (an undefined one counts as not below), `slower` the share not above 1, and `p`, a
/// two-sided bootstrap p-value, min(1, 2 min(faster, slower)).
struct RatioTest {
  Estimate ratio;
  double faster = 1, slower = 1, p = 1;
};
SPOTTER_API RatioTest BootstrapRatioTest(const std::vector<double>& a, const std::vector<double>& b,
                                         std::uint64_t seed, int resamples = kBootstrapResamples);
/// Holm's step-down adjustment of `p` (any order): the i-th smallest of m p-values becomes
/// max over j <= i of min(1, (m - j + 1) p_(j)); the results are in the order given.
SPOTTER_API std::vector<double> HolmAdjust(const std::vector<double>& p);
/// The ratio rule above for one pair.
SPOTTER_API double Ratio(double a, double b);

/// FNV-1a's offset basis: the hash of no bytes.
inline constexpr std::uint64_t kFnv1a64Basis = 0xcbf29ce484222325ULL;
/// FNV-1a's 64-bit prime.
inline constexpr std::uint64_t kFnv1a64Prime = 0x100000001b3ULL;
/// 64-bit FNV-1a (the bootstrap seeds, the sweep's names, checkpoint and plugin file checksums);
/// pass the hash of what came before as `h` to hash a stream in pieces.
SPOTTER_API std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t h = kFnv1a64Basis);
/// FNV-1a 64 over the little-endian 8-byte words of `bytes`, its last size % 8 bytes one by one:
/// a multiply per word, not per byte (plugin libraries' fingerprints, spotter/run_folder.h). A
/// stream hashed in pieces gives the whole's hash when every piece but the last is a whole
/// number of words.
SPOTTER_API std::uint64_t Fnv1a64Words(std::string_view bytes, std::uint64_t h = kFnv1a64Basis);
/// 16 lowercase hex digits.
SPOTTER_API std::string Hex64(std::uint64_t value);

}  // namespace spotter
