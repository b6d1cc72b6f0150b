// Sweeps: a grid of run configurations crossed with seeds, named by stable hashes, sliced into
// shards. No processes and no plugins here (`spotter sweep` does that), so the tests can check
// the logic alone.
//
// The sweep file is a train config (env, agent, boundary, intervention, set, steps, ...) with a
// `sweep:` section:
//
//   sweep:
//     seeds: 10                  # seeds 1..10, or a list such as [1, 2, 7]
//     threshold: 475             # optional: the report's threshold for this file's runs
//     max_runs: 200000           # optional: the most runs the grid may have (kDefaultMaxRuns)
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

#include "spotter/export.h"
#include "spotter/run_config.h"

namespace spotter::sweep {

/// A run configuration in the sweep's terms: the train grammar's keys, values as normalized
/// text. `boundary` absent means no boundary.
using ResolvedConfig = TrainSpec;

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

/// The most runs (settings x seeds) a grid may have unless its file's sweep.max_runs or the
/// command line's --max-runs says otherwise; a larger grid is refused before any setting is
/// made, naming its size.
inline constexpr std::size_t kDefaultMaxRuns = 100000;

struct SweepFile {
  std::filesystem::path path;
  ResolvedConfig base;
  std::vector<std::uint64_t> seeds;
  std::optional<double> threshold;
  std::size_t max_runs = kDefaultMaxRuns;  ///< --max-runs, else sweep.max_runs, else the default.
  bool max_runs_from_command_line = false;
  std::vector<Setting> settings;

  /// The runs, enumerated on demand: run i has seed seeds[i / settings] and setting
  /// i mod settings.
  std::size_t run_count() const { return seeds.size() * settings.size(); }
  SPOTTER_API Run RunAt(std::size_t index) const;
};
/// Every run, in order (materialized: for small grids and tests).
SPOTTER_API std::vector<Run> AllRuns(const SweepFile& s);

/// Reads and enumerates a sweep file; `max_runs` (the command line's) replaces the file's
/// sweep.max_runs. Every key at most once, at every level. @throws ParamError naming the file,
/// the key and what is allowed, and a grid of more than max_runs runs, naming its size.
SPOTTER_API SweepFile LoadSweepFile(const std::filesystem::path& file,
                                    std::optional<std::size_t> max_runs = std::nullopt);
/// The same, from YAML text (`name` is used in messages).
SPOTTER_API SweepFile ParseSweepText(const std::string& text, const std::string& name,
                                     std::optional<std::size_t> max_runs = std::nullopt);
/// Replaces the file's seeds with `text` (`spotter sweep --seeds`: a count N for seeds 1..N or a
/// comma list such as "11,12,13") and enumerates the runs again. A run keeps its id whatever the
/// seed list, so seeds added to a finished sweep run alone. @throws ParamError, also when the
/// grid then has more than max_runs runs.
SPOTTER_API void SetSeeds(SweepFile& s, const std::string& text, const std::string& who = "seeds");

/// The canonical serialization that is hashed: JSON with sorted keys, every value a string.
SPOTTER_API std::string CanonicalText(const ResolvedConfig& config,
                                      std::optional<std::uint64_t> seed);
/// 16 lowercase hex digits of Fnv1a64(CanonicalText(...)).
SPOTTER_API std::string ConfigId(const ResolvedConfig& config, std::optional<std::uint64_t> seed);

/// The train spec of one run: its setting's configuration with its seed and folder.
SPOTTER_API TrainSpec RunSpec(const ResolvedConfig& config, std::uint64_t seed,
                              const std::filesystem::path& out);

/// A slice of the runs: run i belongs to shard (i mod count).
struct Shard {
  int index = 0;
  int count = 1;
  bool Contains(std::size_t run_index) const {
    return static_cast<int>(run_index % static_cast<std::size_t>(count)) == index;
  }
};
/// "I/N" with 0 <= I < N. @throws ParamError.
SPOTTER_API Shard ParseShard(const std::string& text, const std::string& who = "shard");
/// The Slurm array slice: SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT,
/// read through `getenv`. Nothing when not in an array job. @throws ParamError when the
/// variables are inconsistent.
SPOTTER_API std::optional<Shard> SlurmShard(const std::function<const char*(const char*)>& getenv);

}  // namespace spotter::sweep
