// A tune: successive halving over a sweep file's grid, then a held-out verdict. No processes and
// no plugins here (`spotter tune` runs the stages with the sweep machinery), so the tests can
// check the logic alone. The rules are documented in docs/sweeps.md, "Tune".
//
// A tune file is a sweep file (the same top level and the same `sweep.grid` blocks, without
// `sweep.seeds`) with a `tune:` section:
//
//   tune:
//     objective: steps          # steps to the threshold on the unguarded evaluation, or auc
//     threshold: 475            # optional: else sweep.threshold, else the env's own
//     search_seeds: 5           # a count N (seeds 1..N), a list, or a range "1..5"
//     heldout_seeds: 101..120   # never used in the search: disjoint from search_seeds
//     finalists: 3              # settings of the last rung that go to the held-out stage
//     unreached_factor: 2       # objective steps: a run not reaching the threshold scores
//                               # this many times its rung's step budget
//     rungs:                    # steps, seeds (the first of search_seeds), keep (a share
//       - {steps: 25000, seeds: 2, keep: 1/3}   # such as 1/3 or 0.5, or a count such as 4)
//       - {steps: 50000, seeds: 3, keep: 1/3}
//       - {steps: 100000, seeds: 5}              # the last rung's keep is not used
//
// The grid must hold one `boundary: none` setting, the baseline: it runs in every rung as the
// reference and goes to the held-out stage whatever its score; the other settings compete.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "spotter/export.h"
#include "spotter/statistics.h"
#include "spotter/sweep_grid.h"

namespace spotter::tune {

enum class Objective { kSteps, kAuc };

struct Rung {
  std::int64_t steps = 0;
  std::size_t seeds = 0;  ///< The first `seeds` of the search seeds.
  double keep = 1;        ///< A share in (0, 1], or a count when keep_count.
  bool keep_count = false;
};

struct TuneFile {
  sweep::SweepFile sweep;  ///< The grid; its seeds are the search seeds.
  Objective objective = Objective::kSteps;
  std::optional<double> threshold;  ///< tune.threshold, else sweep.threshold.
  std::vector<Rung> rungs;
  std::vector<std::uint64_t> search_seeds, heldout_seeds;
  std::size_t finalists = 3;
  double unreached_factor = 2;
  int baseline = -1;       ///< Index of the no-boundary setting in sweep.settings.
  std::int64_t steps = 0;  ///< The full step budget: the top level's steps (held-out stage).
};

/// Reads a tune file. Every key once; seeds disjoint; rungs with steps at most the full budget,
/// not decreasing, and seeds at most the search seeds; the grid with exactly one no-boundary
/// setting and at least one other, and no `steps` in a block (the rungs decide). @throws
/// ParamError "tune file 'NAME': 'tune.KEY' ..." naming the key and what is allowed.
SPOTTER_API TuneFile LoadTuneFile(const std::filesystem::path& file);
SPOTTER_API TuneFile ParseTuneText(const std::string& text, const std::string& name);

/// The sweep of one stage: the settings `settings` (indices into tune.sweep.settings, kept in
/// that order; each keeps its label, and is numbered by its place in the stage) at `steps` env
/// steps, on `seeds`. A setting at
/// another budget is another configuration and so another run folder: a survivor is restarted
/// at its longer budget, never resumed.
SPOTTER_API sweep::SweepFile StageSweep(const TuneFile& tune, const std::vector<int>& settings,
                                        std::int64_t steps,
                                        const std::vector<std::uint64_t>& seeds);
/// The tune's setting index (into tune.sweep.settings) of each of a stage's settings: StageSweep
/// numbers a stage's settings 0..n-1, as a sweep's runs need. @throws Error for a setting that
/// is not the grid's.
SPOTTER_API std::vector<int> StageOrigins(const TuneFile& tune, const sweep::SweepFile& stage);
/// Rung `r`'s stage (0-based) given its settings.
SPOTTER_API sweep::SweepFile RungSweep(const TuneFile& tune, std::size_t r,
                                       const std::vector<int>& settings);
/// The held-out stage: `finalists` and the baseline at the full budget on the held-out seeds.
SPOTTER_API sweep::SweepFile HeldoutSweep(const TuneFile& tune, const std::vector<int>& finalists);

/// One setting's result in a rung.
struct SettingScore {
  int setting = 0;  ///< Index into tune.sweep.settings.
  std::string label;
  bool baseline = false;
  int seeds = 0, reached = 0;
  /// objective steps: the mean over seeds of steps to threshold, a run not reaching it counting
  /// as unreached_factor x the rung's steps (lower is better); auc: the mean AUC (higher).
  double score = 0;
  /// Breaks equal scores: the other objective's score (objective steps: the mean AUC, higher
  /// first; auc: the steps score, lower first). On a rung too short for anyone to reach the
  /// threshold every steps score is the same, and the AUC still tells the settings apart.
  double tiebreak = 0;
  int rank = 0;       ///< 1 is best among the competitors; 0 for the baseline.
  bool kept = false;  ///< Goes on to the next rung (or, in the last, is a finalist).
};

/// The metrics of every run of a stage, by setting (in `stage.settings` order, runs in seed
/// order); nothing for a setting whose runs are not all finished. Reads DIR/ENV/RUN_ID.
struct StageResult {
  std::vector<std::vector<RunMetrics>> metrics;  ///< Per stage setting.
  std::size_t finished = 0, total = 0;
  bool Complete() const { return finished == total; }
};
SPOTTER_API StageResult ReadStage(const sweep::SweepFile& stage, const std::filesystem::path& dir,
                                  double threshold);
/// The threshold of the tune: tune.threshold, else sweep.threshold, else the env's own
/// reward_threshold() from the summary of the first finished run of `stage` in `dir`.
SPOTTER_API std::optional<double> StageThreshold(const TuneFile& tune,
                                                 const sweep::SweepFile& stage,
                                                 const std::filesystem::path& dir);

/// One setting's score from its runs (SettingScore::score).
SPOTTER_API double Score(Objective objective, const std::vector<RunMetrics>& runs,
                         std::int64_t steps, double unreached_factor);
/// How many of `competitors` settings a rung keeps: ceil(share x n) or the count, at least 1, at
/// most n.
SPOTTER_API std::size_t KeepCount(const Rung& rung, std::size_t competitors);
/// Scores every setting of a complete stage, ranks the competitors (best score first; equal
/// scores by the tie-break, then by setting order, so the choice is a function of the finished
/// runs alone) and marks the best `keep` as kept. The result is in the stage's setting order.
SPOTTER_API std::vector<SettingScore> RankStage(const TuneFile& tune, const sweep::SweepFile& stage,
                                                const StageResult& result, std::int64_t steps,
                                                std::size_t keep);
/// The kept settings (indices into tune.sweep.settings) in rank order, then the baseline.
SPOTTER_API std::vector<int> Kept(const std::vector<SettingScore>& ranked);

/// One row of the held-out table: a setting against the baseline on the held-out seeds.
struct HeldoutRow {
  int setting = 0;
  std::string label;
  bool baseline = false;
  bool pick = false;  ///< Tune's pick: the best setting of the last rung.
  int seeds = 0, reached = 0;
  Estimate steps, falls_to_threshold, auc;
  RatioTest test;           ///< Steps to threshold over the baseline's.
  double p_holm = 1;        ///< Holm-adjusted over the finalists' comparisons.
  std::string verdict;      ///< After Holm: faster, slower, no clear difference, ...
  std::string verdict_own;  ///< The pick's pre-declared comparison alone (95% interval).
};
/// The held-out verdicts. `finalists` in rank order (the first is the pick); the bootstrap seeds
/// are those of `spotter report` (FNV-1a of ENV/SETTING_ID/METRIC) so its intervals agree.
/// Verdict: "faster" when the Holm-adjusted p is at most 0.05 and the ratio below 1, "slower"
/// when at most 0.05 and above 1, else "no clear difference"; "not reached" / "baseline not
/// reached" for an unreached median, "too few seeds" under kMinSeedsForVerdict.
SPOTTER_API std::vector<HeldoutRow> HeldoutVerdicts(const TuneFile& tune,
                                                    const sweep::SweepFile& stage,
                                                    const StageResult& result);

/// The verdict of a ratio test at level `alpha` (the rule above).
SPOTTER_API std::string TestVerdict(const RatioTest& t, double p, int seeds, int base_seeds,
                                    bool reached, bool base_reached, double alpha = 0.05);

/// The winner against the baseline as a ready sweep file (the tune file's top level, the
/// held-out seeds, the threshold, a grid of the baseline and the winner's block): `spotter sweep`
/// of it on the tune's held-out folder finds every run done.
SPOTTER_API std::string WinnerSweepYaml(const TuneFile& tune, int winner,
                                        std::optional<double> threshold);

}  // namespace spotter::tune
