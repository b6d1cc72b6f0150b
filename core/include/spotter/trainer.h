// The trainer: turns a run configuration into a run folder.
//
// It steps the agent's num_envs() env instances side by side, each behind a Guard (boundary and
// interventions, when configured), resets each one automatically at the end of its episodes,
// hands every step to the agent and calls Update() when the agent asks. Every `eval_every` env
// steps it runs `eval_episodes` deterministic episodes on a separate env instance that has no
// boundary. Episode and evaluation rows, the resolved configuration, checkpoints and a summary
// go to the run folder, every file written atomically:
//
//   config.json     the resolved configuration (plugins with name, version, file, every value)
//   episodes.csv    step,episode,task_return,training_return,length,contacts,interventions,
//                   terminated,truncated
//   eval.csv        step,mean_return,std_return,episodes,mean_length
//   updates.csv     step,update,name,value (the agent's metrics)
//   summary.json    steps, wall_seconds, steps_per_second, final_eval_return, threshold,
//                   steps_to_threshold, ...
//   checkpoints/latest, checkpoints/final
//
// A stop request (SIGINT/SIGTERM in the CLI) ends the loop after the current step with a
// checkpoint; Resume() continues from the latest checkpoint and, for envs that can save their
// state, writes the same numbers as the uninterrupted run.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spotter/export.h"
#include "spotter/guard.h"
#include "spotter/params.h"
#include "spotter/registry.h"

namespace spotter {

/// Everything that decides a run's numbers.
struct RunConfig {
  PluginChoice env;
  PluginChoice agent;
  std::optional<PluginChoice> boundary;
  /// Interventions by name, in the order they apply; empty with a boundary: its defaults.
  std::vector<std::string> interventions;
  /// Settings for the interventions: "KEY=VALUE" goes to every intervention that declares KEY,
  /// "NAME.KEY=VALUE" to intervention NAME only. A setting that reaches none is an error.
  Settings intervention_settings;
  std::int64_t steps = 0;  ///< Env steps of training (all instances together).
  std::uint64_t seed = 0;
  std::int64_t eval_every = 5000;  ///< Env steps between evaluations.
  int eval_episodes = 10;
  int threads = 1;
  std::int64_t checkpoint_every = 0;  ///< Env steps between checkpoints; 0: at each evaluation.
};

/// How a training ended.
struct TrainResult {
  bool completed = false;  ///< False when stopped early by a stop request.
  std::int64_t steps = 0;
  double final_eval_return = 0.0;
  std::optional<std::int64_t> steps_to_threshold;
  std::filesystem::path out;
};

class SPOTTER_API Trainer {
 public:
  /// Resolves every plugin and parameter and checks the pairing before anything is written.
  /// @throws ParamError, PluginError or CompatibilityError naming what is wrong.
  Trainer(const Registry& registry, RunConfig config, std::filesystem::path out);
  /// Reopens `out` to continue from its latest checkpoint (its config.json decides everything).
  /// `steps`, if given, replaces the planned number of steps. @throws Error naming the file.
  static std::unique_ptr<Trainer> Resume(const Registry& registry, std::filesystem::path out,
                                         std::optional<std::int64_t> steps = std::nullopt);
  ~Trainer();

  /// Trains until `steps` or until `*stop` becomes non-zero (or, if `stop_at_step` > 0, the
  /// step count reaches it: the same stop, at a chosen step, for testing resume). Progress goes
  /// to `progress` (redrawn in place when `progress_is_terminal`).
  TrainResult Run(const std::atomic<int>* stop, std::ostream* progress, bool progress_is_terminal,
                  std::int64_t stop_at_step = 0);

  const RunConfig& config() const;
  /// What the configuration may not do as the user expects (for example a boundary that can
  /// never be touched). The run goes ahead.
  std::vector<std::string> warnings() const;

 private:
  Trainer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Mean and standard deviation of the task return of `episodes` deterministic episodes of the
/// final (else the latest) checkpoint of run `out`, on an env without boundary, seeded like the
/// run's evaluations.
struct EvalSummary {
  double mean_return = 0.0;
  double std_return = 0.0;
  double mean_length = 0.0;
  int episodes = 0;
  std::filesystem::path checkpoint;
};
SPOTTER_API EvalSummary EvaluateRun(const Registry& registry, const std::filesystem::path& out,
                                    int episodes);

}  // namespace spotter
