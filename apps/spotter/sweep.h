// Sweeps: a grid of run configurations crossed with seeds, named by stable hashes, sliced into
// shards; and the statistics of `spotter report`. No processes and no plugins here (the commands
// in cmd_sweep.cc and cmd_report.cc do that), so the tests can check the logic alone.
//
// The sweep file is a train config (env, agent, boundary, intervention, set, steps, ...) with a
// `sweep:` section:
//
//   sweep:
//     seeds: 10                  # seeds 1..10, or a list such as [1, 2, 7]
//     threshold: 475             # optional: the report's threshold for this file's runs
//     grid:                      # optional: without it, the base configuration alone
//       - boundary: none         # a block; `boundary: none` is the baseline without boundary
//       - boundary: ring-angle   # scalar values are fixed within the block,
//         boundary.limit: [6, 8.4, 10.8]      # lists are crossed,
//         boundary.penalty: [0, -5, -10]      # the last list varying fastest
//
// Order (fixed, documented in docs/sweeps.md): seeds in the file's order, outermost; within a
// seed, blocks in file order; within a block, the lists crossed in file order, the last one
// varying fastest. Run i belongs to shard i mod N.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace spotter::sweep {

/// A run configuration in the sweep's terms: the train command's keys, values as normalized
/// text. `boundary` absent means no boundary.
struct ResolvedConfig {
  std::map<std::string, std::string> scalars;  ///< env, agent, boundary, steps, eval-every, ...
  std::vector<std::string> interventions;      ///< In the order they apply.
  std::map<std::string, std::string> sets;     ///< "PREFIX.KEY" -> value.
};

/// One point of the grid (without the seed).
struct Setting {
  int index = 0;  ///< Position in the enumeration of settings.
  int block = 0;  ///< The grid block it comes from.
  std::vector<std::pair<std::string, std::string>> assignments;  ///< Block keys, file order.
  std::string last_axis;  ///< The block's fastest-varying list key ("" if it has no list).
  ResolvedConfig config;
  std::string label;      ///< "ring-angle limit=6 penalty=-5", "no boundary".
  std::string panel;      ///< The label without the last axis: settings drawn in one panel.
  std::string id;         ///< Hash of the configuration without the seed.
  bool baseline = false;  ///< No boundary.
  std::string env() const { return config.scalars.at("env"); }
};

/// One (setting, seed): one run folder.
struct Run {
  std::size_t index = 0;  ///< Position in the enumeration of runs.
  int setting = 0;        ///< Index into SweepFile::settings.
  std::uint64_t seed = 0;
  std::string id;  ///< Hash of the configuration with the seed: the folder name.
};

struct SweepFile {
  std::filesystem::path path;
  ResolvedConfig base;
  std::vector<std::uint64_t> seeds;
  std::optional<double> threshold;
  std::vector<Setting> settings;
  std::vector<Run> runs;
};

/// Reads and enumerates a sweep file. @throws cli::UsageError naming the file, the key and what
/// is allowed.
SweepFile LoadSweepFile(const std::filesystem::path& file);
/// The same, from YAML text (`name` is used in messages).
SweepFile ParseSweepText(const std::string& text, const std::string& name);
/// Replaces the file's seeds with `text` (`spotter sweep --seeds`: a count N for seeds 1..N or a
/// comma list such as "11,12,13") and enumerates the runs again. A run keeps its id whatever the
/// seed list, so seeds added to a finished sweep run alone. @throws cli::UsageError.
void SetSeeds(SweepFile& s, const std::string& text);

/// Normalized text of a YAML scalar: integers as plain digits, other numbers as the shortest
/// round-trip text ("2.5e-4" -> "0.00025"), anything else unchanged.
std::string NormalizeValue(const std::string& text);

/// The canonical serialization that is hashed: JSON with sorted keys, every value a string.
std::string CanonicalText(const ResolvedConfig& config, std::optional<std::uint64_t> seed);
/// 64-bit FNV-1a.
std::uint64_t Fnv1a64(std::string_view bytes);
/// 16 lowercase hex digits of Fnv1a64(CanonicalText(...)).
std::string ConfigId(const ResolvedConfig& config, std::optional<std::uint64_t> seed);

/// The words after `spotter` that start this run from scratch into `out`.
std::vector<std::string> TrainArgs(const ResolvedConfig& config, std::uint64_t seed,
                                   const std::filesystem::path& out);

/// A slice of the runs: run i belongs to shard (i mod count).
struct Shard {
  int index = 0;
  int count = 1;
  bool Contains(std::size_t run_index) const {
    return static_cast<int>(run_index % static_cast<std::size_t>(count)) == index;
  }
};
/// "I/N" with 0 <= I < N. @throws cli::UsageError.
Shard ParseShard(const std::string& text);
/// The Slurm array slice: SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT,
/// read through `getenv`. Nothing when not in an array job. @throws cli::UsageError when the
/// variables are inconsistent.
std::optional<Shard> SlurmShard(const std::function<const char*(const char*)>& getenv);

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
