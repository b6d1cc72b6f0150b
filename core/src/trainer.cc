// The training loop (see trainer.h). The run folder's files are RunFolder's business.
#include "spotter/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <thread>

#include "spotter/error.h"
#include "spotter/format.h"
#include "spotter/guard_factory.h"
#include "spotter/io.h"
#include "spotter/registry.h"
#include "spotter/run_episode.h"
#include "spotter/run_folder.h"
#include "spotter/schedule.h"

namespace spotter {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// What an env handed back, checked on every step (cheap next to the step itself): the
/// observation's size, and no NaN or infinity in it or in the reward.
void CheckStep(const std::string& who, const char* call, const Eigen::VectorXd& observation,
               double reward, Eigen::Index size) {
  if (observation.size() != size) {
    throw PluginCallError(who, call,
                          "returned an observation of size " + std::to_string(observation.size()) +
                              "; its observation space has " + std::to_string(size));
  }
  if (!observation.allFinite() || !std::isfinite(reward)) {
    throw PluginCallError(who, call, "returned a NaN or infinite observation or reward");
  }
}

/// One action per env instance, each of the action space's size and finite.
void CheckActions(const std::string& who, const Eigen::MatrixXd& actions, Eigen::Index size,
                  int columns) {
  if (actions.rows() != size || actions.cols() != columns) {
    throw PluginCallError(who, "Act",
                          "returned " + std::to_string(actions.rows()) + " x " +
                              std::to_string(actions.cols()) + " actions; expected " +
                              std::to_string(size) + " x " + std::to_string(columns));
  }
  if (!actions.allFinite()) throw PluginCallError(who, "Act", "returned a NaN or infinite action");
}

/// Env instances for an evaluation of `episodes` episodes: at most kEvalLanes. A test hook,
/// SPOTTER_EVAL_LANES=N (1 to kEvalLanes), plays fewer side by side, to show that no number
/// depends on how many.
int EvalLanes(int episodes) {
  static const int lanes = [] {
    const char* v = std::getenv("SPOTTER_EVAL_LANES");
    const long n = v != nullptr ? std::atol(v) : kEvalLanes;
    return static_cast<int>(std::clamp<long>(n, 1, kEvalLanes));
  }();
  return std::min(episodes, lanes);
}

/// One evaluation episode in progress on its lane (env instance).
struct Lane {
  Env* env = nullptr;
  int episode = -1;  ///< -1: idle.
  Eigen::VectorXd obs;
  EpisodeTotals totals;
};

/// Plays episodes [first, end) on the lanes; done[e - first] gets episode e's totals. True when
/// a stop request ended it before every episode started (the started ones all finish, so the
/// finished ones are a prefix).
bool PlayEpisodes(const std::vector<PluginPtr<Env>>& envs, const std::string& env_who, Agent& agent,
                  const std::string& agent_who, std::uint64_t eval_seed, int first, int end,
                  const std::atomic<int>* stop, std::vector<EpisodeTotals>& done) {
  const Eigen::Index obs_size = FlatSize(envs[0]->observation_space());
  const Eigen::Index act_size = FlatSize(envs[0]->action_space());
  // A test hook: SPOTTER_FAULT_STOP_IN_EVAL=K raises SIGTERM before evaluation episode K, as a
  // user's Ctrl-C during a long evaluation would.
  static const long stop_at_episode = [] {
    const char* v = std::getenv("SPOTTER_FAULT_STOP_IN_EVAL");
    return v != nullptr ? std::atol(v) : -1L;
  }();
  std::vector<Lane> lanes(
      std::min<std::size_t>(envs.size(), static_cast<std::size_t>(end - first)));
  int next = first;
  bool stopped = false;
  const auto start = [&](Lane& lane) {
    lane.episode = -1;
    if (next == stop_at_episode && stop != nullptr) std::raise(SIGTERM);
    stopped = stopped || (stop != nullptr && stop->load() != 0);
    if (stopped || next >= end) return;
    lane.episode = next++;
    lane.totals = EpisodeTotals{};
    CallPlugin(env_who, "Reset",
               [&] { lane.env->Reset(DeriveSeed(eval_seed, lane.episode), lane.obs); });
    CheckStep(env_who, "Reset", lane.obs, 0.0, obs_size);
  };
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    lanes[i].env = envs[i].get();
    start(lanes[i]);
  }
  Eigen::MatrixXd obs, actions;
  std::vector<Lane*> running;
  Eigen::VectorXd action;
  StepResult result;
  while (true) {
    running.clear();
    for (Lane& lane : lanes) {
      if (lane.episode >= 0) running.push_back(&lane);
    }
    if (running.empty()) return stopped;
    const auto cols = static_cast<Eigen::Index>(running.size());
    obs.resize(obs_size, cols);
    for (Eigen::Index j = 0; j < cols; ++j) obs.col(j) = running[j]->obs;
    CallPlugin(agent_who, "Act", [&] { agent.Act(obs, true, actions); });
    CheckActions(agent_who, actions, act_size, static_cast<int>(cols));
    for (Eigen::Index j = 0; j < cols; ++j) {
      Lane& lane = *running[j];
      action = actions.col(j);
      CallPlugin(env_who, "Step", [&] { lane.env->Step(action, result); });
      CheckStep(env_who, "Step", result.observation, result.reward, obs_size);
      lane.totals.Add(result, nullptr);
      lane.obs = result.observation;
      if (!lane.totals.ended()) continue;
      done[static_cast<std::size_t>(lane.episode - first)] = lane.totals;
      start(lane);
    }
  }
}

/// `episodes` deterministic episodes of `agent`, episode e reset with seed
/// DeriveSeed(eval_seed, e): every evaluation of a run sees the same starts. The episodes run
/// side by side, one per env instance of `envs` (see kEvalLanes), and one Act() chooses the
/// actions of all running ones: a deterministic Act() treats every column on its own, so each
/// episode is the one it would be alone. When `*stop` turns non-zero no new episode starts; the
/// running ones finish and are kept in `progress`, and the evaluation goes on from the next
/// episode when the run resumes (the agent saved then is the agent those episodes left).
std::optional<EvalRow> EvaluateEpisodes(const std::vector<PluginPtr<Env>>& envs,
                                        const std::string& env_who, Agent& agent,
                                        const std::string& agent_who, std::uint64_t eval_seed,
                                        int episodes, const std::atomic<int>* stop = nullptr,
                                        std::vector<double>* progress = nullptr,
                                        double* progress_length = nullptr) {
  std::vector<double> own_returns;
  double own_length = 0;
  std::vector<double>& returns = progress != nullptr ? *progress : own_returns;
  double& length_sum = progress_length != nullptr ? *progress_length : own_length;
  const int first = static_cast<int>(returns.size());
  std::vector<EpisodeTotals> done(static_cast<std::size_t>(episodes - first));
  const bool stopped =
      PlayEpisodes(envs, env_who, agent, agent_who, eval_seed, first, episodes, stop, done);
  // In episode order, so the sums are the same however the episodes interleaved.
  for (const EpisodeTotals& t : done) {
    if (t.length == 0) break;
    returns.push_back(t.task_return);
    length_sum += static_cast<double>(t.length);
  }
  if (stopped) return std::nullopt;
  const EvalRow row = EvalRowOf(returns, length_sum);
  returns.clear();
  length_sum = 0;
  return row;
}

PluginRecord Record(const PluginEntry& entry, const ParamValues& values) {
  PluginRecord p;
  p.name = entry.name;
  p.version = entry.version;
  p.file = entry.file.string();
  p.file_hash = LibraryHash(entry.file);
  p.params = values.items();
  return p;
}

/// The plugin a record names, as the registry has it now: refused (or warned about) when its
/// file is another build than the one the run began with.
void CheckUnchanged(const Registry& registry, PluginKind kind, const PluginRecord& r, bool allow,
                    std::vector<std::string>& warnings) {
  const PluginEntry& now = registry.Find(kind, r.name);
  if (r.file_hash.empty() || SameLibrary(now.file, r.file_hash)) return;
  const std::string what = Who(kind, r.name) + " changed since the run began (" + r.version +
                           " in '" + r.file + "', now " + now.version + " in '" +
                           now.file.string() + "', another build)";
  if (!allow) {
    throw PluginError(what +
                      "; resuming would mix two builds in one run; pass "
                      "--allow-changed-plugins to go on anyway");
  }
  warnings.push_back(what + "; going on as --allow-changed-plugins asks");
}

/// A run keeps the thread count config.json recorded (neither --resume nor eval may change it):
/// one past this machine's cores is refused as a new run's is, naming the folder, and the way on
/// is the variable that allows it. `doing`: "resume it", "evaluate it".
void CheckRecordedThreads(int threads, const fs::path& out, const std::string& doing) {
  const unsigned cores = std::thread::hardware_concurrency();
  try {
    CheckThreads(threads, cores);
  } catch (const ParamError& e) {
    if (threads > kMaxThreads) throw ParamError("run folder '" + out.string() + "': " + e.what());
    throw ParamError("run folder '" + out.string() + "' was recorded with threads = " +
                     std::to_string(threads) + ", more than this machine's " +
                     std::to_string(cores) + " cores; a run keeps its thread count: set " +
                     kAllowThreadsVariable + "=1 to " + doing + " here");
  }
}

}  // namespace

namespace {

/// The progress line: plain lines every 10% of the run, or one line redrawn in place.
class Progress {
 public:
  Progress(std::ostream* out, bool terminal, std::int64_t step, std::int64_t total)
      : out_(out), terminal_(terminal), start_step_(step), total_(total) {
    next_line_ = step + std::max<std::int64_t>(1, total / 10);
  }
  void Tick(std::int64_t step, const std::optional<double>& eval) {
    const auto now = Clock::now();
    const bool due =
        terminal_ ? now - last_print_ > std::chrono::milliseconds(250) : step >= next_line_;
    if (!due) return;
    Print(step, eval, false);
    last_print_ = now;
    next_line_ = step + std::max<std::int64_t>(1, total_ / 10);
  }
  void Print(std::int64_t step, const std::optional<double>& eval, bool final_line) const {
    if (out_ == nullptr) return;
    const double secs = Since(start_);
    const double rate = secs > 0 ? (step - start_step_) / secs : 0.0;
    std::ostringstream line;
    line << "train " << step << "/" << total_ << " steps  " << std::fixed << std::setprecision(0)
         << rate << " steps/s  eval " << (eval ? FormatDouble(std::round(*eval * 10) / 10) : "-")
         << "  ETA " << ClockText(rate > 0 ? (total_ - step) / rate : NAN);
    if (terminal_) {
      *out_ << '\r' << line.str() << "\x1b[K" << (final_line ? "\n" : "") << std::flush;
    } else {
      *out_ << line.str() << '\n' << std::flush;
    }
  }
  double elapsed() const { return Since(start_); }

 private:
  std::ostream* out_;
  bool terminal_;
  std::int64_t start_step_, total_, next_line_;
  Clock::time_point start_ = Clock::now(), last_print_ = Clock::now();
};

}  // namespace

struct Trainer::Impl {
  const Registry* registry = nullptr;
  RunConfig config;
  RunFolder folder{""};

  // The plugins, resolved.
  const PluginEntry* env_entry = nullptr;
  const PluginEntry* agent_entry = nullptr;
  std::string env_who, agent_who;
  ParamValues env_values, agent_values;
  std::unique_ptr<GuardFactory> guard_factory;  // the configuration's: what config.json records
  // The guards' plugins when a schedule or the off condition changed them (rebuilt, never
  // reconfigured: a plugin's parameters are fixed for its life).
  std::unique_ptr<GuardFactory> scheduled_guards;
  std::int64_t schedule_quantum = -1;  // step / kScheduleEvery when the schedules were last read

  PluginPtr<Agent> agent;
  std::vector<PluginPtr<Env>> envs;
  std::vector<PluginPtr<Env>> eval_envs;  // the evaluation's lanes, never guarded
  std::vector<Guard*> guards;             // owned by guard_factory
  int num_envs = 1;
  Eigen::Index act_dim = 0;
  double threshold = 0.0;
  std::vector<std::string> warnings;

  // The loop's state (all of it goes into a checkpoint).
  CheckpointState state;
  Eigen::MatrixXd obs;
  RunFolder::Tables tables;

  // Per step of Run(), kept here so a step allocates nothing.
  Eigen::MatrixXd actions, next_obs, after;
  Eigen::VectorXd rewards, proposed, first;
  std::vector<bool> terminated, truncated;
  StepResult result;

  void Resolve();
  void Build();
  void ResetEnvs();
  void WriteConfig() const;
  /// False when a stop request cut it short (state.eval_pending then says so).
  bool Evaluate(const std::atomic<int>* stop = nullptr);
  void Checkpoint(const std::string& name, double wall_seconds);
  void LoadCheckpoint(const fs::path& where);
  void WriteSummary(double wall) const;
  void StepAll();
  void RecordEpisode(int i, std::int64_t end_step);
  void MaybeUpdate(bool update_due);
  bool has_schedule() const { return !config.schedules.empty() || config.boundary_off_when; }
  /// The scheduled values at this step: on a change, a schedule.csv row per changed key and
  /// guards rebuilt with them.
  void ApplySchedule();
  /// After an evaluation of mean return `mean`: the boundary off if the condition is met.
  void MaybeTakeBoundaryOff(double mean);
  /// Guards with state.scheduled and state.boundary_off.
  void RebuildGuards();
  bool has_env_schedule() const;
  /// The env part of state.scheduled.
  std::vector<std::pair<std::string, double>> EnvScheduled() const;
  /// Training env instance `i` made again with the scheduled env `values`.
  void RebuildEnv(int i, const std::vector<std::pair<std::string, double>>& values);
  /// Every training env made with the env values at the start.
  void StartEnvSchedule();
  /// At the end of instance i's episode: rebuilt if its env values changed (true then).
  bool TakeEnvSchedule(int i);
  /// Steps until done (false) or stopped (true).
  bool Loop(const std::atomic<int>* stop, std::int64_t stop_at_step,
            const std::function<double()>& wall, Progress& bar);
};

void Trainer::Impl::Resolve() {
  // Every plugin and value, before anything runs.
  CheckNumbers(config);
  CheckSchedules(*registry, config);
  env_entry = &registry->Find(PluginKind::kEnv, config.env.name);
  env_values = registry->Resolve(*env_entry, config.env.settings);
  agent_entry = &registry->Find(PluginKind::kAgent, config.agent.name);
  agent_values = registry->Resolve(*agent_entry, config.agent.settings);
  env_who = Who(PluginKind::kEnv, env_entry->name);
  agent_who = Who(PluginKind::kAgent, agent_entry->name);
  guard_factory = std::make_unique<GuardFactory>(*registry, config.boundary, config.interventions,
                                                 config.intervention_settings);
}

void Trainer::Impl::Build() {
  // The agent decides how many env instances it wants.
  agent = Registry::CreateFrom<PluginKind::kAgent>(*agent_entry, agent_values);
  num_envs = agent->num_envs();
  SPOTTER_THROW_UNLESS(num_envs >= 1, ContractError, agent_who + ": num_envs() < 1");
  for (int i = 0; i < num_envs; ++i) {
    envs.push_back(Registry::CreateFrom<PluginKind::kEnv>(*env_entry, env_values));
  }
  for (int i = 0; i < EvalLanes(config.eval_episodes); ++i) {
    eval_envs.push_back(Registry::CreateFrom<PluginKind::kEnv>(*env_entry, env_values));
  }
  threshold = eval_envs[0]->reward_threshold();

  // A boundary and its interventions per training env; never on the evaluation env.
  for (int i = 0; i < num_envs; ++i) guards.push_back(&guard_factory->Make(*envs[i], env_who));
  tables.has_schedule = has_schedule();
  agent->Initialize({envs[0]->observation_space(), envs[0]->action_space(),
                     DeriveSeed(config.seed, kAgentSeedStream), config.steps, config.threads});
  state.running.assign(num_envs, EpisodeTotals{});
  state.next_eval = config.eval_every;
  state.next_checkpoint = config.checkpoint_every > 0 ? config.checkpoint_every : 0;
  const Eigen::Index n = FlatSize(envs[0]->observation_space());
  act_dim = FlatSize(envs[0]->action_space());
  next_obs.resize(n, num_envs);
  after.resize(n, num_envs);
  rewards.resize(num_envs);
  terminated.assign(num_envs, false);
  truncated.assign(num_envs, false);
}

void Trainer::Impl::ResetEnvs() {
  obs.resize(FlatSize(envs[0]->observation_space()), num_envs);
  for (int i = 0; i < num_envs; ++i) {
    CallPlugin(env_who, "Reset",
               [&] { envs[i]->Reset(DeriveSeed(config.seed, kEnvSeedStream + i), first); });
    CheckStep(env_who, "Reset", first, 0.0, obs.rows());
    obs.col(i) = first;
  }
}

void Trainer::Impl::WriteConfig() const {
  RunRecord r;
  r.spotter_version = kSdkVersion;
  r.env = Record(*env_entry, env_values);
  r.agent = Record(*agent_entry, agent_values);
  const GuardFactory& g = *guard_factory;
  if (g.boundary()) r.boundary = Record(*g.boundary(), g.boundary_values());
  for (std::size_t k = 0; k < g.interventions().size(); ++k) {
    r.interventions.push_back(Record(*g.interventions()[k], g.intervention_values()[k]));
  }
  r.steps = config.steps;
  r.seed = config.seed;
  r.eval_every = config.eval_every;
  r.eval_every_solved = config.eval_every_solved;
  r.eval_episodes = config.eval_episodes;
  r.threads = config.threads;
  r.checkpoint_every = config.checkpoint_every;
  r.num_envs = num_envs;
  for (const auto& sc : config.schedules) r.schedules.emplace_back(sc.key, sc.Text());
  if (config.boundary_off_when) r.boundary_off_when = config.boundary_off_when->Text();
  r.format = has_schedule() ? kRunFormat : kRunFormatWithoutSchedules;
  for (const auto& f : config.plugin_files) r.plugin_files.push_back(f.string());
  r.provenance = CurrentProvenance();
  folder.WriteConfig(r);
}

bool Trainer::Impl::Evaluate(const std::atomic<int>* stop) {
  const auto started = Clock::now();
  // Deterministic episodes without boundary, with the same seeds at every evaluation; a stop
  // keeps the episodes done in the checkpoint, and the resumed run finishes the evaluation.
  std::optional<EvalRow> done = EvaluateEpisodes(
      eval_envs, env_who, *agent, agent_who, DeriveSeed(config.seed, kEvalSeedStream),
      config.eval_episodes, stop, &state.eval_returns, &state.eval_length_sum);
  state.eval_seconds += Since(started);
  state.eval_pending = !done;
  if (!done) return false;
  EvalRow& row = *done;
  row.step = state.step;
  tables.eval.push_back(RunFolder::Format(row));
  state.last_eval_mean = row.mean_return;
  state.last_eval_step = state.step;
  if (!state.steps_to_threshold && row.mean_return >= threshold) {
    state.steps_to_threshold = state.step;
  }
  MaybeTakeBoundaryOff(row.mean_return);
  return true;
}

void Trainer::Impl::ApplySchedule() {
  if (config.schedules.empty()) return;
  // The values move only at multiples of kScheduleEvery: read them once per multiple.
  if (state.step / kScheduleEvery == schedule_quantum) return;
  schedule_quantum = state.step / kScheduleEvery;
  const auto values = ScheduledValues(config, state.step);
  if (values == state.scheduled) return;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k < state.scheduled.size() && state.scheduled[k] == values[k]) continue;
    // Once the boundary is off, only the env's values still act.
    if (state.boundary_off && values[k].first.rfind("env.", 0) != 0) continue;
    tables.schedule.push_back(RunFolder::Format(
        ScheduleRow{state.step, values[k].first, ScheduleValueText(values[k].second)}));
  }
  state.scheduled = values;
  // The guards take the new values at once; an env instance at the end of its episode.
  if (!state.boundary_off) RebuildGuards();
}

void Trainer::Impl::MaybeTakeBoundaryOff(double mean) {
  if (!config.boundary_off_when || state.boundary_off || !config.boundary_off_when->Met(mean)) {
    return;
  }
  state.boundary_off = true;
  tables.schedule.push_back(RunFolder::Format(ScheduleRow{state.step, "boundary", "off"}));
  RebuildGuards();
}

bool Trainer::Impl::has_env_schedule() const {
  return std::any_of(config.schedules.begin(), config.schedules.end(),
                     [](const Schedule& s) { return s.key.rfind("env.", 0) == 0; });
}

std::vector<std::pair<std::string, double>> Trainer::Impl::EnvScheduled() const {
  std::vector<std::pair<std::string, double>> env;
  for (const auto& kv : state.scheduled) {
    if (kv.first.rfind("env.", 0) == 0) env.push_back(kv);
  }
  return env;
}

void Trainer::Impl::RebuildEnv(int i, const std::vector<std::pair<std::string, double>>& values) {
  const Settings settings = WithSchedule(config, values, false).env.settings;
  envs[i] =
      Registry::CreateFrom<PluginKind::kEnv>(*env_entry, registry->Resolve(*env_entry, settings));
  state.env_scheduled.resize(static_cast<std::size_t>(num_envs));
  state.env_scheduled[static_cast<std::size_t>(i)] = values;
}

void Trainer::Impl::StartEnvSchedule() {
  if (!has_env_schedule()) return;
  for (int i = 0; i < num_envs; ++i) RebuildEnv(i, EnvScheduled());
  RebuildGuards();
}

bool Trainer::Impl::TakeEnvSchedule(int i) {
  if (!has_env_schedule()) return false;
  const auto want = EnvScheduled();
  if (want == state.env_scheduled.at(static_cast<std::size_t>(i))) return false;
  RebuildEnv(i, want);
  RebuildGuards();
  return true;
}

void Trainer::Impl::RebuildGuards() {
  const RunConfig c = WithSchedule(config, state.scheduled, state.boundary_off);
  auto made = std::make_unique<GuardFactory>(*registry, c.boundary, c.interventions,
                                             c.intervention_settings);
  for (int i = 0; i < num_envs; ++i) guards[i] = &made->Make(*envs[i], env_who);
  scheduled_guards = std::move(made);
}

void Trainer::Impl::Checkpoint(const std::string& name, double wall_seconds) {
  const auto started = Clock::now();
  // Written beside its final place, then swapped in: a checkpoint is whole or absent.
  const fs::path tmp = folder.BeginCheckpoint(name);
  // Its files reach the disk together, before the swap (one flush, not one per file).
  DeferredSync sync(tmp);
  agent->Save(RunFolder::AgentDir(tmp));
  RunFolder::FaultPoint();
  bool exact = true;
  std::string blob;
  CheckpointState s = state;
  s.env_state_hashes.clear();
  for (int i = 0; i < num_envs; ++i) {
    if (envs[i]->SaveState(blob)) {
      WriteFileAtomic(RunFolder::EnvStateFile(tmp, i), blob);
      s.env_state_hashes.push_back(FileHash(RunFolder::EnvStateFile(tmp, i)));
      RunFolder::FaultPoint();
    } else {
      exact = false;
    }
  }
  s.episode_rows = static_cast<std::int64_t>(tables.episodes.size());
  s.eval_rows = static_cast<std::int64_t>(tables.eval.size());
  s.update_rows = static_cast<std::int64_t>(tables.updates.size());
  s.schedule_rows = static_cast<std::int64_t>(tables.schedule.size());
  s.observations.clear();
  for (Eigen::Index c = 0; c < obs.cols(); ++c) {
    s.observations.emplace_back(obs.col(c).data(), obs.col(c).data() + obs.rows());
  }
  s.wall_seconds = wall_seconds;
  s.exact = exact;
  RunFolder::WriteState(tmp, s);
  // The tables first, then the swap: at every instant the tables hold at least the rows of
  // every checkpoint on disk, and a resume reads only the rows its checkpoint recorded.
  folder.WriteTables(tables);
  sync.Finish();
  folder.CommitCheckpoint(name);
  state.checkpoint_seconds += Since(started);
}

void Trainer::Impl::LoadCheckpoint(const fs::path& where) {
  const CheckpointState s = RunFolder::ReadState(where);
  SPOTTER_THROW_UNLESS(s.running.size() == static_cast<std::size_t>(num_envs), Error,
                       "checkpoint '" + where.string() + "' is for another num_envs");
  agent->Load(RunFolder::AgentDir(where));
  if (has_env_schedule()) {
    SPOTTER_THROW_UNLESS(s.env_scheduled.size() == static_cast<std::size_t>(num_envs), Error,
                         "checkpoint '" + where.string() + "' lacks the env values per env");
    for (int i = 0; i < num_envs; ++i) RebuildEnv(i, s.env_scheduled[static_cast<std::size_t>(i)]);
  }
  if (s.exact) {
    SPOTTER_THROW_UNLESS(s.observations.size() == static_cast<std::size_t>(num_envs), Error,
                         "checkpoint '" + where.string() + "' lacks an observation per env");
    for (int i = 0; i < num_envs; ++i) {
      const std::string blob = RunFolder::ReadEnvState(where, s, i);
      CallPlugin(env_who, "LoadState", [&] { envs[i]->LoadState(blob); });
      const auto& col = s.observations[static_cast<std::size_t>(i)];
      SPOTTER_THROW_UNLESS(static_cast<Eigen::Index>(col.size()) == obs.rows(), Error,
                           "checkpoint '" + where.string() + "': observation " + std::to_string(i) +
                               " has the wrong size");
      obs.col(i) = Eigen::Map<const Eigen::VectorXd>(col.data(), obs.rows());
    }
  }
  // The loop's schedule must lie where the configuration puts it: a damaged next_eval would
  // otherwise spin the loop for ever.
  const std::int64_t gap = std::max(config.eval_every, config.eval_every_solved);
  if (s.next_eval < s.step - gap || s.next_eval > s.step + gap) {
    throw Error("checkpoint '" + where.string() + "' is damaged: next_eval " +
                std::to_string(s.next_eval) + " is not within eval-every of step " +
                std::to_string(s.step));
  }
  if (s.eval_returns.size() >= static_cast<std::size_t>(config.eval_episodes)) {
    throw Error("checkpoint '" + where.string() + "' is damaged: it holds " +
                std::to_string(s.eval_returns.size()) + " evaluation episodes of " +
                std::to_string(config.eval_episodes));
  }
  state = s;
  tables = folder.ReadTables(s, has_schedule());
  if (has_schedule()) RebuildGuards();
}

void Trainer::Impl::WriteSummary(double wall) const {
  RunSummary s;
  s.steps = state.step;
  s.wall_seconds = wall;
  s.steps_per_second = wall > 0 ? state.step / wall : 0.0;
  // The loop itself (acting, stepping, learning), without evaluations and checkpoint writes.
  s.train_seconds = std::max(0.0, wall - state.eval_seconds - state.checkpoint_seconds);
  s.train_steps_per_second = s.train_seconds > 0 ? state.step / s.train_seconds : 0.0;
  s.eval_seconds = state.eval_seconds;
  s.checkpoint_seconds = state.checkpoint_seconds;
  s.final_eval_return = state.last_eval_mean;
  s.threshold = threshold;
  s.steps_to_threshold = state.steps_to_threshold;
  s.episodes = state.episodes;
  s.updates = state.updates;
  s.evaluations = static_cast<std::int64_t>(tables.eval.size());
  s.seed = config.seed;
  s.env = env_entry->name;
  s.agent = agent_entry->name;
  if (guard_factory->boundary()) s.boundary = guard_factory->boundary()->name;
  s.exact_resume = state.exact;
  s.spotter_version = kSdkVersion;
  folder.WriteSummary(s);
}

void Trainer::Impl::RecordEpisode(int i, std::int64_t end_step) {
  EpisodeRow row;
  row.step = end_step;
  row.episode = state.episodes;
  row.totals = state.running[i];
  tables.episodes.push_back(RunFolder::Format(row));
  ++state.episodes;
  state.running[i] = EpisodeTotals{};
}

void Trainer::Impl::StepAll() {
  // 1. The agent proposes one action per env instance.
  CallPlugin(agent_who, "Act", [&] { agent->Act(obs, false, actions); });
  CheckActions(agent_who, actions, act_dim, num_envs);
  // 2. Each guard checks, intervenes and steps; finished episodes are recorded and reset.
  for (int i = 0; i < num_envs; ++i) {
    proposed = actions.col(i);
    Guard& guard = *guards[i];
    guard.Step(proposed, result);
    CheckStep(env_who, "Step", result.observation, result.reward, obs.rows());
    const GuardRecord& rec = guard.record();
    next_obs.col(i) = result.observation;
    rewards[i] = result.reward + rec.penalty;
    terminated[i] = result.terminated;
    truncated[i] = result.truncated;
    state.running[i].Add(result, &rec);
    if (result.terminated || result.truncated) {
      RecordEpisode(i, state.step + i + 1);
      // An instance rebuilt with new env values starts a random stream of its own.
      std::optional<std::uint64_t> seed;
      if (TakeEnvSchedule(i)) {
        seed = DeriveSeed(DeriveSeed(config.seed, kEnvSeedStream + i),
                          static_cast<std::uint64_t>(state.episodes));
      }
      CallPlugin(env_who, "Reset", [&] { envs[i]->Reset(seed, first); });
      CheckStep(env_who, "Reset", first, 0.0, obs.rows());
      after.col(i) = first;
    } else {
      after.col(i) = result.observation;
    }
  }
  state.step += num_envs;
  // 3. The agent sees its own proposed actions and the training rewards.
  const bool update_due = CallPlugin(agent_who, "Observe", [&] {
    return agent->Observe({obs, actions, rewards, next_obs, terminated, truncated});
  });
  obs.swap(after);
  MaybeUpdate(update_due);
}

void Trainer::Impl::MaybeUpdate(bool update_due) {
  if (!update_due) return;
  const auto metrics = CallPlugin(agent_who, "Update", [&] { return agent->Update(); });
  ++state.updates;
  for (const auto& m : metrics) {
    tables.updates.push_back(
        RunFolder::Format(UpdateRow{state.step, state.updates, m.name, m.value}));
  }
}

Trainer::Trainer() : impl_(std::make_unique<Impl>()) {}
Trainer::~Trainer() = default;

Trainer::Trainer(const Registry& registry, RunConfig config, fs::path out) : Trainer() {
  impl_->registry = &registry;
  impl_->config = std::move(config);
  impl_->folder = RunFolder(std::move(out));
  impl_->Resolve();
  if (impl_->folder.HasConfig()) {
    throw ParamError("run folder '" + impl_->folder.dir().string() +
                     "' already holds a run; continue it with --resume, or choose another --out");
  }
  impl_->Build();
  impl_->ApplySchedule();
  impl_->StartEnvSchedule();
  impl_->ResetEnvs();
  impl_->WriteConfig();
}

std::unique_ptr<Trainer> Trainer::Resume(const Registry& registry, fs::path out,
                                         std::optional<std::int64_t> steps,
                                         bool allow_changed_plugins) {
  const RunFolder folder(out);
  const RunRecord record = folder.ReadConfig();
  std::unique_ptr<Trainer> t(new Trainer());
  Impl& s = *t->impl_;
  s.registry = &registry;
  s.config = record.ToRunConfig();
  if (steps) s.config.steps = *steps;
  s.folder = folder;
  CheckRecordedThreads(s.config.threads, out, "resume it");
  CheckUnchanged(registry, PluginKind::kEnv, record.env, allow_changed_plugins, s.warnings);
  CheckUnchanged(registry, PluginKind::kAgent, record.agent, allow_changed_plugins, s.warnings);
  if (record.boundary) {
    CheckUnchanged(registry, PluginKind::kBoundary, *record.boundary, allow_changed_plugins,
                   s.warnings);
  }
  for (const auto& i : record.interventions) {
    CheckUnchanged(registry, PluginKind::kIntervention, i, allow_changed_plugins, s.warnings);
  }
  s.Resolve();
  s.Build();
  s.ResetEnvs();
  if (const auto from = folder.ResumePoint()) {
    s.LoadCheckpoint(*from);
  } else {
    // Stopped before its first checkpoint: nothing was kept, so it starts again from step 0 (the
    // same numbers as a fresh run); the tables are rewritten at its first checkpoint.
    s.warnings.push_back("run folder '" + out.string() +
                         "' has no checkpoint yet: the run starts again from step 0");
    if (s.has_schedule()) {  // as a fresh run: the values at step 0 before the first reset
      s.ApplySchedule();
      s.StartEnvSchedule();
      s.ResetEnvs();
    }
  }
  if (steps) s.WriteConfig();
  return t;
}

const RunConfig& Trainer::config() const { return impl_->config; }

std::vector<std::string> Trainer::warnings() const {
  // Every guard is configured alike; the first speaks for all.
  std::vector<std::string> w = impl_->warnings;
  if (!impl_->guards.empty()) {
    for (const auto& g : impl_->guards[0]->warnings()) w.push_back(g);
  }
  return w;
}

bool Trainer::Impl::Loop(const std::atomic<int>* stop, std::int64_t stop_at_step,
                         const std::function<double()>& wall, Progress& bar) {
  CheckpointState& st = state;
  // A run stopped during an evaluation resumes with that evaluation, before its next step.
  bool step_first = !st.eval_pending;
  while (!step_first || st.step < config.steps) {
    if (step_first) {
      ApplySchedule();
      StepAll();
    }
    step_first = true;
    // Evaluation, checkpoints, progress and stop requests.
    bool evaluated = false;
    if (st.step >= st.next_eval) {
      if (!Evaluate(stop)) return true;
      evaluated = true;
      // Once an evaluation has reached the threshold, at the solved cadence when there is one.
      const bool solved = st.steps_to_threshold.has_value() && config.eval_every_solved > 0;
      const std::int64_t cadence = solved ? config.eval_every_solved : config.eval_every;
      while (st.next_eval <= st.step) st.next_eval += cadence;
    }
    const bool every = config.checkpoint_every > 0;
    const bool checkpoint_due = every ? st.step >= st.next_checkpoint : evaluated;
    while (every && st.next_checkpoint <= st.step) st.next_checkpoint += config.checkpoint_every;
    if ((stop != nullptr && stop->load() != 0) || (stop_at_step > 0 && st.step >= stop_at_step)) {
      return true;
    }
    if (checkpoint_due && st.step < config.steps) Checkpoint(RunFolder::kLatest, wall());
    bar.Tick(st.step, st.last_eval_mean);
  }
  return false;
}

TrainResult Trainer::Run(const std::atomic<int>* stop, std::ostream* progress,
                         bool progress_is_terminal, std::int64_t stop_at_step) {
  Impl& s = *impl_;
  CheckpointState& st = s.state;
  Progress bar(progress, progress_is_terminal, st.step, s.config.steps);
  const double wall_before = st.wall_seconds;
  const std::function<double()> wall = [&] { return wall_before + bar.elapsed(); };
  bool stopped = false;
  try {
    stopped = s.Loop(stop, stop_at_step, wall, bar);
    // A final evaluation unless the last one was at this very step.
    if (!stopped && st.last_eval_step != st.step) stopped = !s.Evaluate(stop);
  } catch (const PluginCallError& e) {
    throw Error(e.AtStep(st.step));
  }
  if (stopped) {
    s.Checkpoint(RunFolder::kLatest, wall());
  } else {
    const double w = wall();
    s.Checkpoint(RunFolder::kFinal, w);
    s.Checkpoint(RunFolder::kLatest, w);
    s.WriteSummary(wall());
  }
  bar.Print(st.step, st.last_eval_mean, true);
  TrainResult r;
  r.out = s.folder.dir();
  r.completed = !stopped;
  r.steps = st.step;
  r.final_eval_return = st.last_eval_mean.value_or(0.0);
  r.steps_to_threshold = st.steps_to_threshold;
  return r;
}

void LoadRecordedPlugins(Registry& registry, const fs::path& out) {
  const RunRecord r = RunFolder(out).ReadConfig();
  std::vector<std::pair<PluginKind, const PluginRecord*>> all = {{PluginKind::kEnv, &r.env},
                                                                 {PluginKind::kAgent, &r.agent}};
  if (r.boundary) all.emplace_back(PluginKind::kBoundary, &*r.boundary);
  for (const auto& i : r.interventions) all.emplace_back(PluginKind::kIntervention, &i);
  for (const auto& [kind, p] : all) {
    bool found = false;
    for (const auto* e : registry.List(kind)) found = found || e->name == p->name;
    if (found) continue;
    if (!fs::exists(p->file)) {
      throw PluginError(Who(kind, p->name) + " of run '" + out.string() +
                        "' is not among the plugins found, and the file the run recorded, '" +
                        p->file + "', no longer exists; give its new place with --plugin-path");
    }
    registry.AddFile(p->file);
  }
}

namespace {

/// The env an evaluation runs on: `choice`, else the run's; another env must have the run's
/// spaces (the agent's networks are sized by them).
PluginPtr<Env> EvaluationEnv(const Registry& registry, const RunConfig& config,
                             const std::optional<PluginChoice>& choice) {
  auto recorded = registry.Create<PluginKind::kEnv>(config.env.name, config.env.settings);
  if (!choice) return recorded;
  auto env = registry.Create<PluginKind::kEnv>(choice->name, choice->settings);
  const std::string have =
      Describe(env->observation_space()) + " -> " + Describe(env->action_space());
  const std::string need =
      Describe(recorded->observation_space()) + " -> " + Describe(recorded->action_space());
  SPOTTER_THROW_UNLESS(have == need, ParamError,
                       Who(PluginKind::kEnv, choice->name) + " has spaces " + have +
                           "; the run's agent was trained on " +
                           Who(PluginKind::kEnv, config.env.name) + " with " + need);
  return env;
}

}  // namespace

PluginPtr<Agent> LoadRunAgent(const Registry& registry, const fs::path& out,
                              const RunConfig& config, const fs::path& checkpoint, const Env& env,
                              const std::string& doing) {
  CheckRecordedThreads(config.threads, out, doing);
  auto agent = registry.Create<PluginKind::kAgent>(config.agent.name, config.agent.settings);
  agent->Initialize({env.observation_space(), env.action_space(),
                     DeriveSeed(config.seed, kAgentSeedStream), config.steps, config.threads});
  agent->Load(RunFolder::AgentDir(checkpoint));
  return agent;
}

EvalSummary EvaluateRun(const Registry& registry, const fs::path& out, int episodes,
                        const std::optional<PluginChoice>& env_choice) {
  SPOTTER_THROW_UNLESS(episodes > 0, ParamError,
                       "episodes = " + std::to_string(episodes) +
                           " is not allowed; it must be "
                           "at least 1");
  const RunFolder folder(out);
  const RunConfig config = folder.ReadConfig().ToRunConfig();
  EvalSummary summary;
  const auto checkpoint = folder.NewestCheckpoint();
  if (!checkpoint) {
    throw Error("run folder '" + out.string() +
                "' has no checkpoint (checkpoints/final or latest)");
  }
  summary.checkpoint = *checkpoint;
  std::vector<PluginPtr<Env>> envs;
  for (int i = 0; i < EvalLanes(episodes); ++i) {
    envs.push_back(EvaluationEnv(registry, config, env_choice));
  }
  const Env& env = *envs[0];
  summary.env = env_choice ? env_choice->name : config.env.name;
  auto agent = LoadRunAgent(registry, out, config, *checkpoint, env, "evaluate it");
  const EvalRow row = *EvaluateEpisodes(envs, Who(PluginKind::kEnv, summary.env), *agent,
                                        Who(PluginKind::kAgent, config.agent.name),
                                        DeriveSeed(config.seed, kEvalSeedStream), episodes);
  summary.mean_return = row.mean_return;
  summary.std_return = row.std_return;
  summary.mean_length = row.mean_length;
  summary.episodes = episodes;
  return summary;
}

}  // namespace spotter
