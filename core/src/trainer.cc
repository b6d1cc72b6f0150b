// The training loop and its run folder (see trainer.h).
#include "spotter/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "spotter/error.h"
#include "spotter/format.h"
#include "spotter/guard.h"
#include "spotter/io.h"

namespace spotter {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr const char* kEpisodesHeader =
    "step,episode,task_return,training_return,length,contacts,interventions,terminated,"
    "truncated";
constexpr const char* kEvalHeader = "step,mean_return,std_return,episodes,mean_length";
constexpr const char* kUpdatesHeader = "step,update,name,value";

// Seed streams: every random source of a run derives from the run's seed by its own stream.
constexpr std::uint64_t kAgentStream = 1;
constexpr std::uint64_t kEvalStream = 2;
constexpr std::uint64_t kEnvStream = 1000;

json ValueToJson(const ParamValue& v) {
  switch (v.index()) {
    case 0:
      return std::get<bool>(v);
    case 1:
      return std::get<std::int64_t>(v);
    case 2: {
      // JSON has no infinity (nlohmann writes null): an open bound is kept as its text, which
      // the parameter parser reads back.
      const double d = std::get<double>(v);
      return std::isfinite(d) ? json(d) : json(FormatDouble(d));
    }
    default:
      return std::get<std::string>(v);
  }
}

std::string JsonToText(const json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number_float()) return FormatDouble(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

json PluginJson(const PluginEntry& entry, const ParamValues& values) {
  json params = json::object();
  for (const auto& [key, value] : values.items()) params[key] = ValueToJson(value);
  return {{"name", entry.name},
          {"version", entry.version},
          {"file", entry.file.string()},
          {"params", params}};
}

PluginChoice ChoiceFromJson(const json& j) {
  PluginChoice c;
  c.name = j.at("name").get<std::string>();
  for (const auto& [key, value] : j.at("params").items())
    c.settings.emplace_back(key, JsonToText(value));
  return c;
}

json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read '" + file.string() + "'");
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw Error("'" + file.string() + "' is not valid JSON: " + e.what());
  }
}

std::vector<std::string> ReadRows(const fs::path& file, std::size_t keep) {
  std::vector<std::string> rows;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  while (rows.size() < keep && std::getline(in, line)) rows.push_back(line);
  if (rows.size() < keep) {
    throw Error("'" + file.string() + "' has fewer rows than its checkpoint recorded");
  }
  return rows;
}

void WriteRows(const fs::path& file, const char* header, const std::vector<std::string>& rows) {
  std::string text = header;
  text += '\n';
  for (const auto& r : rows) {
    text += r;
    text += '\n';
  }
  WriteFileAtomic(file, text);
}

std::string Clock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const auto s = static_cast<long>(seconds + 0.5);
  std::ostringstream out;
  if (s >= 3600)
    out << s / 3600 << ':' << std::setw(2) << std::setfill('0') << (s / 60) % 60;
  else
    out << s / 60;
  out << ':' << std::setw(2) << std::setfill('0') << s % 60;
  return out.str();
}

/// Mean and standard deviation (population) of the task return, and the mean length, of
/// `episodes` deterministic episodes of `agent` on `env`, episode e reset with seed
/// DeriveSeed(eval_seed, e): every evaluation of a run sees the same starts.
struct EvalStats {
  double mean = 0, stddev = 0, mean_length = 0;
};
EvalStats EvaluateEpisodes(Env& env, Agent& agent, std::uint64_t eval_seed, int episodes) {
  std::vector<double> returns;
  double length_sum = 0;
  Eigen::MatrixXd obs(FlatSize(env.observation_space()), 1), action;
  Eigen::VectorXd first, act;
  StepResult result;
  for (int e = 0; e < episodes; ++e) {
    env.Reset(DeriveSeed(eval_seed, e), first);
    obs.col(0) = first;
    double ret = 0;
    for (bool done = false; !done;) {
      agent.Act(obs, true, action);
      act = action.col(0);
      env.Step(act, result);
      ret += result.reward;
      length_sum += 1;
      done = result.terminated || result.truncated;
      obs.col(0) = result.observation;
    }
    returns.push_back(ret);
  }
  EvalStats stats;
  for (double r : returns) stats.mean += r;
  stats.mean /= episodes;
  double var = 0;
  for (double r : returns) var += (r - stats.mean) * (r - stats.mean);
  stats.stddev = std::sqrt(var / episodes);
  stats.mean_length = length_sum / episodes;
  return stats;
}

/// Per env instance: the running episode's numbers.
struct Running {
  double task_return = 0.0;
  double training_return = 0.0;
  std::int64_t length = 0;
  std::int64_t contacts = 0;
  std::int64_t interventions = 0;
};

}  // namespace

struct Trainer::Impl {
  const Registry* registry = nullptr;
  RunConfig config;
  fs::path out;

  // The plugins, resolved.
  const PluginEntry* env_entry = nullptr;
  const PluginEntry* agent_entry = nullptr;
  ParamValues env_values, agent_values;
  std::unique_ptr<GuardFactory> guard_factory;

  PluginPtr<Agent> agent;
  std::vector<PluginPtr<Env>> envs;
  PluginPtr<Env> eval_env;
  std::vector<Guard*> guards;  // owned by guard_factory
  int num_envs = 1;
  double threshold = 0.0;

  // The loop's state (all of it goes into a checkpoint).
  std::int64_t step = 0;
  std::int64_t episodes = 0;
  std::int64_t updates = 0;
  std::int64_t next_eval = 0;
  std::int64_t next_checkpoint = 0;
  double wall_before = 0.0;
  // Seconds spent in evaluations and in writing checkpoints, over the whole run (resumes
  // included): the summary's train_seconds is the wall time without them.
  double eval_seconds = 0.0;
  double checkpoint_seconds = 0.0;
  std::vector<Running> running;
  Eigen::MatrixXd obs;
  std::vector<std::string> episode_rows, eval_rows, update_rows;
  std::optional<double> last_eval_mean;
  std::int64_t last_eval_step = -1;
  std::optional<std::int64_t> steps_to_threshold;
  bool exact_checkpoints = true;

  void Resolve();
  void Build();
  void ResetEnvs();
  void WriteConfig() const;
  void Evaluate();
  void Checkpoint(const fs::path& where, double wall_seconds);
  void LoadCheckpoint(const fs::path& where);
  void WriteTables() const;
  void WriteSummary(double wall) const;
  json StateJson() const;
};

void Trainer::Impl::Resolve() {
  // Every plugin and value, before anything runs.
  SPOTTER_THROW_UNLESS(config.steps > 0, ParamError,
                       "--steps " + std::to_string(config.steps) + " must be positive");
  SPOTTER_THROW_UNLESS(config.eval_every > 0, ParamError,
                       "--eval-every " + std::to_string(config.eval_every) + " must be positive");
  SPOTTER_THROW_UNLESS(
      config.eval_episodes > 0, ParamError,
      "--eval-episodes " + std::to_string(config.eval_episodes) + " must be positive");
  SPOTTER_THROW_UNLESS(config.threads > 0, ParamError,
                       "--threads " + std::to_string(config.threads) + " must be positive");
  SPOTTER_THROW_UNLESS(config.checkpoint_every >= 0, ParamError,
                       "--checkpoint-every must not be negative");
  env_entry = &registry->Find(PluginKind::kEnv, config.env.name);
  env_values = registry->Resolve(*env_entry, config.env.settings);
  agent_entry = &registry->Find(PluginKind::kAgent, config.agent.name);
  agent_values = registry->Resolve(*agent_entry, config.agent.settings);
  guard_factory = std::make_unique<GuardFactory>(*registry, config.boundary, config.interventions,
                                                 config.intervention_settings);
}

void Trainer::Impl::Build() {
  // The agent decides how many env instances it wants.
  agent = Registry::CreateFrom<PluginKind::kAgent>(*agent_entry, agent_values);
  num_envs = agent->num_envs();
  SPOTTER_THROW_UNLESS(num_envs >= 1, ContractError,
                       Who(PluginKind::kAgent, agent_entry->name) + ": num_envs() < 1");
  for (int i = 0; i < num_envs; ++i) {
    envs.push_back(Registry::CreateFrom<PluginKind::kEnv>(*env_entry, env_values));
  }
  eval_env = Registry::CreateFrom<PluginKind::kEnv>(*env_entry, env_values);
  threshold = eval_env->reward_threshold();

  // A boundary and its interventions per training env; never on the evaluation env.
  for (int i = 0; i < num_envs; ++i) {
    guards.push_back(&guard_factory->Make(*envs[i], Who(PluginKind::kEnv, env_entry->name)));
  }
  agent->Initialize({envs[0]->observation_space(), envs[0]->action_space(),
                     DeriveSeed(config.seed, kAgentStream), config.steps, config.threads});
  running.assign(num_envs, Running{});
  next_eval = config.eval_every;
  next_checkpoint = config.checkpoint_every > 0 ? config.checkpoint_every : 0;
}

void Trainer::Impl::ResetEnvs() {
  obs.resize(FlatSize(envs[0]->observation_space()), num_envs);
  Eigen::VectorXd first;
  for (int i = 0; i < num_envs; ++i) {
    envs[i]->Reset(DeriveSeed(config.seed, kEnvStream + i), first);
    obs.col(i) = first;
  }
}

void Trainer::Impl::WriteConfig() const {
  json j;
  j["spotter_version"] = kSdkVersion;
  j["env"] = PluginJson(*env_entry, env_values);
  j["agent"] = PluginJson(*agent_entry, agent_values);
  const GuardFactory& g = *guard_factory;
  j["boundary"] = g.boundary() ? PluginJson(*g.boundary(), g.boundary_values()) : json(nullptr);
  j["interventions"] = json::array();
  for (std::size_t k = 0; k < g.interventions().size(); ++k) {
    j["interventions"].push_back(PluginJson(*g.interventions()[k], g.intervention_values()[k]));
  }
  j["steps"] = config.steps;
  j["seed"] = config.seed;
  j["eval_every"] = config.eval_every;
  j["eval_episodes"] = config.eval_episodes;
  j["threads"] = config.threads;
  j["checkpoint_every"] = config.checkpoint_every;
  j["num_envs"] = num_envs;
  WriteFileAtomic(out / "config.json", j.dump(2) + "\n");
}

void Trainer::Impl::Evaluate() {
  const auto started = std::chrono::steady_clock::now();
  // Deterministic episodes without boundary, with the same seeds at every evaluation.
  const EvalStats stats = EvaluateEpisodes(*eval_env, *agent, DeriveSeed(config.seed, kEvalStream),
                                           config.eval_episodes);
  const double mean = stats.mean;
  std::string row = std::to_string(step) + ",";
  AppendDouble(row, mean);
  row += ',';
  AppendDouble(row, stats.stddev);
  row += ',' + std::to_string(config.eval_episodes) + ',';
  AppendDouble(row, stats.mean_length);
  eval_rows.push_back(row);
  last_eval_mean = mean;
  last_eval_step = step;
  if (!steps_to_threshold && mean >= threshold) steps_to_threshold = step;
  eval_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

json Trainer::Impl::StateJson() const {
  json j;
  j["step"] = step;
  j["episodes"] = episodes;
  j["updates"] = updates;
  j["next_eval"] = next_eval;
  j["next_checkpoint"] = next_checkpoint;
  j["episode_rows"] = episode_rows.size();
  j["eval_rows"] = eval_rows.size();
  j["update_rows"] = update_rows.size();
  j["last_eval_mean"] = last_eval_mean ? json(*last_eval_mean) : json(nullptr);
  j["last_eval_step"] = last_eval_step;
  j["steps_to_threshold"] = steps_to_threshold ? json(*steps_to_threshold) : json(nullptr);
  json run = json::array();
  for (const auto& r : running) {
    run.push_back({r.task_return, r.training_return, r.length, r.contacts, r.interventions});
  }
  j["running"] = run;
  json o = json::array();
  for (Eigen::Index c = 0; c < obs.cols(); ++c) {
    o.push_back(std::vector<double>(obs.col(c).data(), obs.col(c).data() + obs.rows()));
  }
  j["observations"] = o;
  return j;
}

void Trainer::Impl::WriteTables() const {
  WriteRows(out / "episodes.csv", kEpisodesHeader, episode_rows);
  WriteRows(out / "eval.csv", kEvalHeader, eval_rows);
  WriteRows(out / "updates.csv", kUpdatesHeader, update_rows);
}

void Trainer::Impl::Checkpoint(const fs::path& where, double wall_seconds) {
  const auto started = std::chrono::steady_clock::now();
  // Written beside its final place, then swapped in: a checkpoint is whole or absent.
  const fs::path tmp = where.parent_path() / ("." + where.filename().string() + ".tmp");
  const fs::path old = where.parent_path() / ("." + where.filename().string() + ".old");
  fs::remove_all(tmp);
  fs::create_directories(tmp / "agent");
  agent->Save(tmp / "agent");
  bool exact = true;
  std::string blob;
  for (int i = 0; i < num_envs; ++i) {
    if (envs[i]->SaveState(blob)) {
      WriteFileAtomic(tmp / ("env_" + std::to_string(i) + ".state"), blob);
    } else {
      exact = false;
    }
  }
  json state = StateJson();
  state["wall_seconds"] = wall_seconds;
  state["eval_seconds"] = eval_seconds;
  state["checkpoint_seconds"] = checkpoint_seconds;
  state["exact"] = exact;
  WriteFileAtomic(tmp / "trainer.json", state.dump(1) + "\n");
  fs::remove_all(old);
  if (fs::exists(where)) fs::rename(where, old);
  fs::rename(tmp, where);
  fs::remove_all(old);
  WriteTables();
  checkpoint_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

void Trainer::Impl::LoadCheckpoint(const fs::path& where) {
  const json state = ReadJson(where / "trainer.json");
  agent->Load(where / "agent");
  exact_checkpoints = state.value("exact", false);
  for (int i = 0; i < num_envs; ++i) {
    const fs::path file = where / ("env_" + std::to_string(i) + ".state");
    if (exact_checkpoints) {
      std::ifstream in(file, std::ios::binary);
      std::stringstream s;
      s << in.rdbuf();
      if (!in) throw Error("cannot read '" + file.string() + "'");
      envs[i]->LoadState(s.str());
    }
  }
  step = state.at("step");
  episodes = state.at("episodes");
  updates = state.at("updates");
  next_eval = state.at("next_eval");
  next_checkpoint = state.at("next_checkpoint");
  wall_before = state.at("wall_seconds");
  eval_seconds = state.value("eval_seconds", 0.0);
  checkpoint_seconds = state.value("checkpoint_seconds", 0.0);
  last_eval_step = state.at("last_eval_step");
  if (!state.at("last_eval_mean").is_null())
    last_eval_mean = state.at("last_eval_mean").get<double>();
  if (!state.at("steps_to_threshold").is_null()) {
    steps_to_threshold = state.at("steps_to_threshold").get<std::int64_t>();
  }
  const auto& run = state.at("running");
  SPOTTER_THROW_UNLESS(run.size() == static_cast<std::size_t>(num_envs), Error,
                       "'" + (where / "trainer.json").string() + "' is for another num_envs");
  for (int i = 0; i < num_envs; ++i) {
    running[i] = {run[i][0], run[i][1], run[i][2], run[i][3], run[i][4]};
    if (exact_checkpoints) {
      const auto col = state.at("observations")[i].get<std::vector<double>>();
      obs.col(i) =
          Eigen::Map<const Eigen::VectorXd>(col.data(), static_cast<Eigen::Index>(col.size()));
    }
  }
  episode_rows = ReadRows(out / "episodes.csv", state.at("episode_rows"));
  eval_rows = ReadRows(out / "eval.csv", state.at("eval_rows"));
  update_rows = ReadRows(out / "updates.csv", state.at("update_rows"));
}

void Trainer::Impl::WriteSummary(double wall) const {
  json s;
  s["steps"] = step;
  s["wall_seconds"] = wall;
  s["steps_per_second"] = wall > 0 ? step / wall : 0.0;
  // The loop itself (acting, stepping, learning), without evaluations and checkpoint writes.
  const double train = std::max(0.0, wall - eval_seconds - checkpoint_seconds);
  s["train_seconds"] = train;
  s["train_steps_per_second"] = train > 0 ? step / train : 0.0;
  s["eval_seconds"] = eval_seconds;
  s["checkpoint_seconds"] = checkpoint_seconds;
  s["final_eval_return"] = last_eval_mean ? json(*last_eval_mean) : json(nullptr);
  s["threshold"] = threshold;
  s["steps_to_threshold"] = steps_to_threshold ? json(*steps_to_threshold) : json(nullptr);
  s["episodes"] = episodes;
  s["updates"] = updates;
  s["evaluations"] = eval_rows.size();
  s["seed"] = config.seed;
  s["env"] = env_entry->name;
  s["agent"] = agent_entry->name;
  s["boundary"] = guard_factory->boundary() ? json(guard_factory->boundary()->name) : json(nullptr);
  s["exact_resume"] = exact_checkpoints;
  s["spotter_version"] = kSdkVersion;
  WriteFileAtomic(out / "summary.json", s.dump(2) + "\n");
}

Trainer::Trainer() : impl_(std::make_unique<Impl>()) {}
Trainer::~Trainer() = default;

Trainer::Trainer(const Registry& registry, RunConfig config, fs::path out) : Trainer() {
  impl_->registry = &registry;
  impl_->config = std::move(config);
  impl_->out = std::move(out);
  impl_->Resolve();
  if (fs::exists(impl_->out / "config.json")) {
    throw ParamError("run folder '" + impl_->out.string() +
                     "' already holds a run; continue it with --resume, or choose another --out");
  }
  impl_->Build();
  impl_->ResetEnvs();
  std::error_code ec;
  fs::create_directories(impl_->out / "checkpoints", ec);
  if (ec) throw Error("cannot create run folder '" + impl_->out.string() + "': " + ec.message());
  impl_->WriteConfig();
}

std::unique_ptr<Trainer> Trainer::Resume(const Registry& registry, fs::path out,
                                         std::optional<std::int64_t> steps) {
  const json j = ReadJson(out / "config.json");
  RunConfig config;
  try {
    config.env = ChoiceFromJson(j.at("env"));
    config.agent = ChoiceFromJson(j.at("agent"));
    if (!j.at("boundary").is_null()) config.boundary = ChoiceFromJson(j.at("boundary"));
    for (const auto& i : j.at("interventions")) {
      const PluginChoice c = ChoiceFromJson(i);
      config.interventions.push_back(c.name);
      for (const auto& [key, value] : c.settings) {
        config.intervention_settings.emplace_back(c.name + "." + key, value);
      }
    }
    config.steps = j.at("steps");
    config.seed = j.at("seed");
    config.eval_every = j.at("eval_every");
    config.eval_episodes = j.at("eval_episodes");
    config.threads = j.at("threads");
    config.checkpoint_every = j.at("checkpoint_every");
  } catch (const json::exception& e) {
    throw Error("'" + (out / "config.json").string() +
                "' is not a Spotter run configuration: " + e.what());
  }
  if (steps) config.steps = *steps;
  std::unique_ptr<Trainer> t(new Trainer());
  t->impl_->registry = &registry;
  t->impl_->config = std::move(config);
  t->impl_->out = out;
  t->impl_->Resolve();
  t->impl_->Build();
  t->impl_->ResetEnvs();
  const fs::path latest = out / "checkpoints" / "latest";
  const fs::path fallback = out / "checkpoints" / ".latest.old";
  if (fs::exists(latest / "trainer.json")) {
    t->impl_->LoadCheckpoint(latest);
  } else if (fs::exists(fallback / "trainer.json")) {
    t->impl_->LoadCheckpoint(fallback);
  } else {
    throw Error("run folder '" + out.string() + "' has no checkpoint to resume from");
  }
  if (steps) t->impl_->WriteConfig();
  return t;
}

const RunConfig& Trainer::config() const { return impl_->config; }

std::vector<std::string> Trainer::warnings() const {
  // Every guard is configured alike; the first speaks for all.
  return impl_->guards.empty() ? std::vector<std::string>{} : impl_->guards[0]->warnings();
}

TrainResult Trainer::Run(const std::atomic<int>* stop, std::ostream* progress,
                         bool progress_is_terminal, std::int64_t stop_at_step) {
  Impl& s = *impl_;
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const std::int64_t start_step = s.step;
  auto last_print = start;
  // Plain progress lines every 10% of the run.
  std::int64_t next_line = s.step + std::max<std::int64_t>(1, s.config.steps / 10);
  auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
  auto report = [&](bool final_line) {
    if (progress == nullptr) return;
    const double secs = elapsed();
    const double rate = secs > 0 ? (s.step - start_step) / secs : 0.0;
    std::ostringstream line;
    line << "train " << s.step << "/" << s.config.steps << " steps  " << std::fixed
         << std::setprecision(0) << rate << " steps/s  eval "
         << (s.last_eval_mean ? FormatDouble(std::round(*s.last_eval_mean * 10) / 10) : "-")
         << "  ETA " << Clock(rate > 0 ? (s.config.steps - s.step) / rate : NAN);
    if (progress_is_terminal) {
      *progress << '\r' << line.str() << "\x1b[K" << (final_line ? "\n" : "") << std::flush;
    } else {
      *progress << line.str() << '\n' << std::flush;
    }
  };

  const Eigen::Index obs_dim = s.obs.rows();
  Eigen::MatrixXd actions, next_obs(obs_dim, s.num_envs), after(obs_dim, s.num_envs);
  Eigen::VectorXd rewards(s.num_envs), proposed, first;
  std::vector<bool> terminated(s.num_envs), truncated(s.num_envs);
  StepResult result;
  bool stopped = false;

  while (s.step < s.config.steps) {
    // 1. The agent proposes one action per env instance.
    s.agent->Act(s.obs, false, actions);
    // 2. Each guard checks, intervenes and steps; finished episodes are recorded and reset.
    for (int i = 0; i < s.num_envs; ++i) {
      proposed = actions.col(i);
      Guard& guard = *s.guards[i];
      guard.Step(proposed, result);
      const GuardRecord& rec = guard.record();
      next_obs.col(i) = result.observation;
      rewards[i] = result.reward + rec.penalty;
      terminated[i] = result.terminated;
      truncated[i] = result.truncated;
      Running& r = s.running[i];
      r.task_return += result.reward;
      r.training_return += result.reward + rec.penalty;
      r.length += 1;
      r.contacts += rec.contact ? 1 : 0;
      r.interventions += rec.interventions;
      if (result.terminated || result.truncated) {
        std::string row = std::to_string(s.step + i + 1) + "," + std::to_string(s.episodes) + ",";
        AppendDouble(row, r.task_return);
        row += ',';
        AppendDouble(row, r.training_return);
        row += ',' + std::to_string(r.length) + ',' + std::to_string(r.contacts) + ',' +
               std::to_string(r.interventions) + (result.terminated ? ",1" : ",0") +
               (result.truncated ? ",1" : ",0");
        s.episode_rows.push_back(std::move(row));
        ++s.episodes;
        r = Running{};
        s.envs[i]->Reset(std::nullopt, first);
        after.col(i) = first;
      } else {
        after.col(i) = result.observation;
      }
    }
    s.step += s.num_envs;
    // 3. The agent sees its own proposed actions and the training rewards.
    const bool update_due =
        s.agent->Observe({s.obs, actions, rewards, next_obs, terminated, truncated});
    s.obs.swap(after);
    if (update_due) {
      const auto metrics = s.agent->Update();
      ++s.updates;
      for (const auto& m : metrics) {
        std::string row =
            std::to_string(s.step) + "," + std::to_string(s.updates) + "," + m.name + ",";
        AppendDouble(row, m.value);
        s.update_rows.push_back(std::move(row));
      }
    }
    // 4. Evaluation, checkpoints, progress and stop requests.
    bool evaluated = false;
    if (s.step >= s.next_eval) {
      s.Evaluate();
      evaluated = true;
      while (s.next_eval <= s.step) s.next_eval += s.config.eval_every;
    }
    const bool checkpoint_due =
        s.config.checkpoint_every > 0 ? s.step >= s.next_checkpoint : evaluated;
    if (s.config.checkpoint_every > 0) {
      while (s.next_checkpoint <= s.step) s.next_checkpoint += s.config.checkpoint_every;
    }
    if ((stop != nullptr && stop->load() != 0) || (stop_at_step > 0 && s.step >= stop_at_step)) {
      stopped = true;
      break;
    }
    if (checkpoint_due && s.step < s.config.steps) {
      s.Checkpoint(s.out / "checkpoints" / "latest", s.wall_before + elapsed());
    }
    const auto now = clock::now();
    if (progress_is_terminal ? now - last_print > std::chrono::milliseconds(250)
                             : s.step >= next_line) {
      report(false);
      last_print = now;
      next_line = s.step + std::max<std::int64_t>(1, s.config.steps / 10);
    }
  }

  TrainResult r;
  r.out = s.out;
  if (stopped) {
    s.Checkpoint(s.out / "checkpoints" / "latest", s.wall_before + elapsed());
    report(true);
    r.completed = false;
  } else {
    // A final evaluation unless the last one was at this very step.
    if (s.last_eval_step != s.step) s.Evaluate();
    const double wall = s.wall_before + elapsed();
    s.Checkpoint(s.out / "checkpoints" / "final", wall);
    s.Checkpoint(s.out / "checkpoints" / "latest", wall);
    s.WriteSummary(s.wall_before + elapsed());
    report(true);
    r.completed = true;
  }
  r.steps = s.step;
  r.final_eval_return = s.last_eval_mean.value_or(0.0);
  r.steps_to_threshold = s.steps_to_threshold;
  return r;
}

EvalSummary EvaluateRun(const Registry& registry, const fs::path& out, int episodes) {
  SPOTTER_THROW_UNLESS(episodes > 0, ParamError,
                       "--episodes " + std::to_string(episodes) + " must be positive");
  const json j = ReadJson(out / "config.json");
  PluginChoice env_choice, agent_choice;
  std::uint64_t seed = 0;
  int threads = 1;
  std::int64_t steps = 0;
  try {
    env_choice = ChoiceFromJson(j.at("env"));
    agent_choice = ChoiceFromJson(j.at("agent"));
    seed = j.at("seed");
    threads = j.at("threads");
    steps = j.at("steps");
  } catch (const json::exception& e) {
    throw Error("'" + (out / "config.json").string() +
                "' is not a Spotter run configuration: " + e.what());
  }
  EvalSummary summary;
  summary.checkpoint = out / "checkpoints" / "final";
  if (!fs::exists(summary.checkpoint)) summary.checkpoint = out / "checkpoints" / "latest";
  if (!fs::exists(summary.checkpoint)) {
    throw Error("run folder '" + out.string() +
                "' has no checkpoint (checkpoints/final or latest)");
  }
  auto env = registry.Create<PluginKind::kEnv>(env_choice.name, env_choice.settings);
  auto agent = registry.Create<PluginKind::kAgent>(agent_choice.name, agent_choice.settings);
  agent->Initialize({env->observation_space(), env->action_space(), DeriveSeed(seed, kAgentStream),
                     steps, threads});
  agent->Load(summary.checkpoint / "agent");
  const EvalStats stats = EvaluateEpisodes(*env, *agent, DeriveSeed(seed, kEvalStream), episodes);
  summary.mean_return = stats.mean;
  summary.std_return = stats.stddev;
  summary.mean_length = stats.mean_length;
  summary.episodes = episodes;
  return summary;
}

}  // namespace spotter
