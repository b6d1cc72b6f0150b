// The run folder: the one place that knows its files, their names, their CSV columns and JSON
// fields, the checkpoints, the sweep's marker and lock, and how each is written (atomically).
//
//   config.json      RunRecord: the resolved configuration, with provenance and a format number
//   episodes.csv     EpisodeRow per finished training episode
//   eval.csv         EvalRow per evaluation (deterministic episodes without the boundary)
//   updates.csv      UpdateRow per metric of each agent update
//   schedule.csv     ScheduleRow per change of a scheduled value (runs with schedules only)
//   summary.json     RunSummary, written when the training completes
//   checkpoints/latest, checkpoints/final   CheckpointState (trainer.json), the agent's folder
//                    and one state blob per env instance
//   settings.json    SweepRunInfo, for runs that belong to a sweep
//   run.yaml         the sweep's resolved train configuration for this run
//   DONE, .lock, train.log, attempts.log    the sweep's marker, lock and logs
//
// Everything else asks this type; nothing else in core/ or apps/ spells these names.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "spotter/export.h"
#include "spotter/params.h"
#include "spotter/run_config.h"
#include "spotter/run_episode.h"

namespace spotter {

/// The newest run folder format this build reads and writes. 1: folders written before the
/// format was recorded (read the same way); 2: adds the format number and the provenance; 3:
/// adds schedules and the boundary's off condition. A run without either is written as format 2,
/// which older builds read to the same numbers; one with them as 3, which they refuse instead
/// of training without its schedules.
inline constexpr int kRunFormat = 3;
inline constexpr int kRunFormatWithoutSchedules = 2;

/// One finished training episode.
struct EpisodeRow {
  std::int64_t step = 0;  ///< Env steps (all instances) when it ended.
  std::int64_t episode = 0;
  EpisodeTotals totals;
};
/// One evaluation.
struct EvalRow {
  std::int64_t step = 0;
  double mean_return = 0, std_return = 0;
  int episodes = 0;
  double mean_length = 0;
};
/// The row of an evaluation whose episodes had these task returns, in episode order, and lengths
/// summing to `length_sum`: the mean and the (population) standard deviation, summed in
/// episode order, as eval.csv holds them. `step` is left 0.
SPOTTER_API EvalRow EvalRowOf(const std::vector<double>& returns, double length_sum);
/// One change of a scheduled value: `key` ("boundary.limit", or "boundary" with the text "off"
/// when the off condition took the boundary off) took `value` from env step `step` on.
struct ScheduleRow {
  std::int64_t step = 0;
  std::string key, value;
};
/// One metric of one agent update.
struct UpdateRow {
  std::int64_t step = 0, update = 0;
  std::string name;
  double value = 0;
};

/// A plugin as a run recorded it.
struct PluginRecord {
  std::string name, version, file;
  std::string file_hash;  ///< LibraryHash of the library (older runs: FileHash); empty in format 1.
  std::vector<std::pair<std::string, ParamValue>> params;
  PluginChoice Choice() const;  ///< Name and every value as a setting.
};

/// Where and with what a run was made.
struct Provenance {
  std::string commit;   ///< The source commit of this spotter build ("unknown" outside git).
  std::string cpu;      ///< The CPU's model name.
  std::string cpu_isa;  ///< Widest vector set the CPU has: avx512, avx2 or generic.
};

/// config.json.
struct RunRecord {
  int format = kRunFormat;
  std::string spotter_version;
  PluginRecord env, agent;
  std::optional<PluginRecord> boundary;
  std::vector<PluginRecord> interventions;
  std::int64_t steps = 0;
  std::uint64_t seed = 0;
  std::int64_t eval_every = 0;
  std::int64_t eval_every_solved = 0;
  int eval_episodes = 0, threads = 1;
  std::int64_t checkpoint_every = 0;
  int num_envs = 1;
  /// Format 3: key -> schedule text, and the off condition's text.
  std::vector<std::pair<std::string, std::string>> schedules;
  std::optional<std::string> boundary_off_when;
  std::vector<std::string> plugin_files;  ///< Files loaded besides the default locations.
  Provenance provenance;

  /// The configuration to run again (resume, eval).
  SPOTTER_API RunConfig ToRunConfig() const;
  /// Everything that decides the numbers, flat and as text, without the seed, the thread count,
  /// files and provenance: "env" -> "cartpole", "env:version" -> "1.0.0", "env.gravity" ->
  /// "9.8", "boundary" -> "none" or a name, "interventions" -> "push,nudge",
  /// "intervention.push.magnitude", "steps", "eval_every", ... A schedule is "KEY@schedule" ->
  /// its text ("boundary.limit@schedule" -> "6@0,12@50000") and the off condition
  /// "boundary:off_when" -> "eval>=400", both only when given, so they are boundary keys. Runs
  /// with equal settings are one setting of an experiment.
  std::map<std::string, std::string> Setting() const;
};

/// summary.json.
struct RunSummary {
  std::int64_t steps = 0;
  double wall_seconds = 0, steps_per_second = 0, train_seconds = 0, train_steps_per_second = 0;
  double eval_seconds = 0, checkpoint_seconds = 0;
  std::optional<double> final_eval_return;
  double threshold = 0;  ///< The env's reward_threshold().
  std::optional<std::int64_t> steps_to_threshold;
  std::int64_t episodes = 0, updates = 0, evaluations = 0;
  std::uint64_t seed = 0;
  std::string env, agent;
  std::optional<std::string> boundary;
  bool exact_resume = true;
  std::string spotter_version;
};

/// checkpoints/NAME/trainer.json: the training loop's own state.
struct CheckpointState {
  std::int64_t step = 0, episodes = 0, updates = 0, next_eval = 0, next_checkpoint = 0;
  std::int64_t episode_rows = 0, eval_rows = 0, update_rows = 0;
  std::optional<double> last_eval_mean;
  std::int64_t last_eval_step = -1;
  std::optional<std::int64_t> steps_to_threshold;
  std::vector<EpisodeTotals> running;             ///< Per env instance.
  std::vector<std::vector<double>> observations;  ///< Per env instance; empty when not exact.
  double wall_seconds = 0, eval_seconds = 0, checkpoint_seconds = 0;
  bool exact = true;                          ///< Every env saved its state.
  std::vector<std::string> env_state_hashes;  ///< Per env state file; empty in old checkpoints.
  bool eval_pending = false;         ///< Stopped during an evaluation: it goes on first on resume.
  std::vector<double> eval_returns;  ///< The returns of its episodes done before the stop.
  double eval_length_sum = 0;        ///< Their lengths, summed.
  // Schedules (absent in checkpoints of runs without them).
  std::int64_t schedule_rows = 0;
  std::vector<std::pair<std::string, double>> scheduled;  ///< The values the guards now have.
  bool boundary_off = false;  ///< The off condition was met: no boundary from then on.
  /// Per env instance, the scheduled env values it was built with (it takes new ones when its
  /// episode ends); empty without env schedules.
  std::vector<std::vector<std::pair<std::string, double>>> env_scheduled;
};

/// settings.json: a sweep run's place in its sweep.
struct SweepRunInfo {
  std::string sweep_file, env, setting, panel, setting_id, run_id, shard;
  int setting_index = 0, block = 0;
  bool baseline = false;
  std::uint64_t seed = 0;
  std::size_t run_index = 0, runs_in_sweep = 0;
  std::optional<double> threshold;  ///< The sweep file's sweep.threshold.
  std::vector<std::pair<std::string, std::string>> assignments;
  std::string config_text;  ///< The canonical text of the run's spec (what its id hashes).
};

/// The first eval step whose mean return reaches `threshold`.
SPOTTER_API std::optional<std::int64_t> StepsToThreshold(const std::vector<EvalRow>& eval,
                                                         double threshold);

class SPOTTER_API RunFolder {
 public:
  /// The two checkpoints: the newest (resume) and the end of training (eval, rollout).
  static constexpr const char* kLatest = "latest";
  static constexpr const char* kFinal = "final";

  explicit RunFolder(std::filesystem::path dir);
  const std::filesystem::path& dir() const { return dir_; }

  // ---- What is there.
  bool HasConfig() const;
  /// @throws ParamError "'DIR' is not a run folder (no config.json)" unless HasConfig().
  void RequireRun() const;
  bool HasSummary() const;
  bool IsDone() const;      ///< The sweep's DONE marker.
  bool IsFinished() const;  ///< summary.json and the final checkpoint.
  /// checkpoints/NAME, or the copy a checkpoint swap left when it was interrupted.
  std::optional<std::filesystem::path> FindCheckpoint(const std::string& name) const;
  /// The final checkpoint, else the latest.
  std::optional<std::filesystem::path> NewestCheckpoint() const;
  /// Where checkpoint `name` is (whether or not it is there yet), for messages.
  std::filesystem::path CheckpointPath(const std::string& name) const;

  // ---- Whole files.
  void WriteConfig(const RunRecord& record) const;
  RunRecord ReadConfig() const;  ///< @throws Error naming the file.
  void WriteSummary(const RunSummary& summary) const;
  RunSummary ReadSummary() const;
  std::vector<EpisodeRow> ReadEpisodes() const;
  std::vector<EvalRow> ReadEval() const;
  std::vector<ScheduleRow> ReadSchedule() const;        ///< Empty when there is no schedule.csv.
  void WriteSweepInfo(const SweepRunInfo& info) const;  ///< Once: kept if already there.
  bool HasSweepInfo() const;
  SweepRunInfo ReadSweepInfo() const;
  /// The sweep run folders below `root` (each with a settings.json; checkpoints are not
  /// searched), sorted. @throws ParamError when `root` is no folder or holds none.
  static std::vector<std::filesystem::path> FindSweepRuns(const std::filesystem::path& root);
  void WriteRunSpec(const std::string& yaml) const;
  std::filesystem::path RunSpecFile() const;

  // ---- Tables as the trainer keeps them: rows of text, written whole with each checkpoint.
  static std::string Format(const EpisodeRow& row);
  static std::string Format(const EvalRow& row);
  static std::string Format(const UpdateRow& row);
  static std::string Format(const ScheduleRow& row);
  struct Tables {
    std::vector<std::string> episodes, eval, updates;
    std::vector<std::string> schedule;
    bool has_schedule = false;  ///< schedule.csv is written (a run with schedules).
  };
  void WriteTables(const Tables& tables) const;
  /// The first rows of each table, as many as `state` recorded. @throws Error naming the file
  /// when one holds fewer.
  Tables ReadTables(const CheckpointState& state, bool has_schedule = false) const;

  // ---- Checkpoints: written into a staging folder, then swapped in whole.
  std::filesystem::path BeginCheckpoint(const std::string& name) const;  ///< The staging folder.
  static std::filesystem::path AgentDir(const std::filesystem::path& checkpoint);
  static std::filesystem::path EnvStateFile(const std::filesystem::path& checkpoint, int i);
  /// trainer.json and its checksum.
  static void WriteState(const std::filesystem::path& checkpoint, const CheckpointState& state);
  /// @throws Error naming the file if it is damaged: its checksum, or a field out of range.
  static CheckpointState ReadState(const std::filesystem::path& checkpoint);
  /// Env instance i's state blob, checked against the hash `state` recorded.
  static std::string ReadEnvState(const std::filesystem::path& checkpoint,
                                  const CheckpointState& state, int i);
  /// The checkpoint swap. Tables are written before it (WriteTables), so at every instant the
  /// tables hold at least the rows every checkpoint on disk recorded; resume reads only those.
  void CommitCheckpoint(const std::string& name) const;
  /// The checkpoint to resume from: the newer of latest and final (by step).
  std::optional<std::filesystem::path> ResumePoint() const;
  /// A test hook at each write of a checkpoint: SPOTTER_FAULT_KILL_AT_WRITE=N sends SIGKILL to
  /// this process at the Nth one.
  static void FaultPoint();

  // ---- The sweep's files.
  void MarkDone(const std::string& host, const std::string& shard) const;
  std::filesystem::path LogFile() const;
  void AppendAttempt(const std::string& line) const;
  /// Takes the folder's lock (fcntl, released by the kernel when the process ends). False when
  /// another process holds it. @throws Error when the file system has no locks.
  bool TryLock(const std::string& holder) const;
  /// The pid of a live process holding the lock, if any.
  std::optional<pid_t> LockHolder() const;
  /// Removes what a run killed before its first checkpoint left (a fresh start).
  void RemoveRunFiles() const;

 private:
  std::filesystem::path dir_;
};

/// Hex FNV-1a 64 of a file's bytes ("" if it cannot be read).
SPOTTER_API std::string FileHash(const std::filesystem::path& file);
/// The fingerprint of a plugin library that config.json records (PluginRecord::file_hash):
/// "w:" and the hex FNV-1a 64 of the file's little-endian 8-byte words (its last bytes, fewer
/// than 8, one by one), five times faster than FileHash on a 21 MB library (5 ms against 26),
/// "" if unreadable.
SPOTTER_API std::string LibraryHash(const std::filesystem::path& file);
/// Whether `file` is the library a record fingerprinted: `recorded` in LibraryHash's form, or
/// FileHash's, which runs written before LibraryHash recorded.
SPOTTER_API bool SameLibrary(const std::filesystem::path& file, const std::string& recorded);
/// This build's provenance and this machine's CPU.
SPOTTER_API Provenance CurrentProvenance();

}  // namespace spotter
