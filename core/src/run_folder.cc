// The run folder's files (see run_folder.h). The only file in core that names them.
#include "spotter/run_folder.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "spotter/error.h"
#include "spotter/format.h"
#include "spotter/io.h"
#include "spotter/plugin.h"
#include "spotter/schedule.h"
#include "spotter/statistics.h"

#ifndef SPOTTER_GIT_COMMIT
#define SPOTTER_GIT_COMMIT "unknown"
#endif

namespace spotter {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr const char* kConfig = "config.json";
constexpr const char* kSummary = "summary.json";
constexpr const char* kEpisodes = "episodes.csv";
constexpr const char* kEval = "eval.csv";
constexpr const char* kUpdates = "updates.csv";
constexpr const char* kSchedule = "schedule.csv";
constexpr const char* kCheckpoints = "checkpoints";
constexpr const char* kTrainerState = "trainer.json";
constexpr const char* kTrainerSum = "trainer.json.fnv";
constexpr const char* kAgentDir = "agent";
constexpr const char* kSweepInfo = "settings.json";
constexpr const char* kRunSpec = "run.yaml";
constexpr const char* kDone = "DONE";
constexpr const char* kLock = ".lock";
constexpr const char* kLog = "train.log";
constexpr const char* kAttempts = "attempts.log";

constexpr const char* kEpisodesHeader =
    "step,episode,task_return,training_return,length,contacts,interventions,terminated,"
    "truncated";
constexpr const char* kEvalHeader = "step,mean_return,std_return,episodes,mean_length";
constexpr const char* kUpdatesHeader = "step,update,name,value";
constexpr const char* kScheduleHeader = "step,key,value";

json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read '" + file.string() + "'");
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw Error("'" + file.string() + "' is not valid JSON: " + e.what());
  }
}

json Optional(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json Optional(const std::optional<std::int64_t>& v) { return v ? json(*v) : json(nullptr); }
template <class T>
std::optional<T> ReadOptional(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return j.at(key).get<T>();
}

json ValueToJson(const ParamValue& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) {
    // JSON has no infinity (nlohmann writes null): an open bound is kept as its text, which
    // the parameter parser reads back.
    return std::isfinite(*d) ? json(*d) : json(FormatDouble(*d));
  }
  return std::get<std::string>(v);
}

ParamValue JsonToValue(const json& v) {
  if (v.is_boolean()) return v.get<bool>();
  if (v.is_number_integer()) return v.get<std::int64_t>();
  if (v.is_number_float()) return v.get<double>();
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string ValueText(const ParamValue& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return FormatDouble(*d);
  return std::get<std::string>(v);
}

json PluginJson(const PluginRecord& p) {
  json params = json::object();
  for (const auto& [key, value] : p.params) params[key] = ValueToJson(value);
  json j = {{"name", p.name}, {"version", p.version}, {"file", p.file}, {"params", params}};
  if (!p.file_hash.empty()) j["file_hash"] = p.file_hash;
  return j;
}

PluginRecord PluginFromJson(const json& j) {
  PluginRecord p;
  p.name = j.at("name").get<std::string>();
  p.version = j.value("version", "");
  p.file = j.value("file", "");
  p.file_hash = j.value("file_hash", "");
  for (const auto& [key, value] : j.at("params").items())
    p.params.emplace_back(key, JsonToValue(value));
  return p;
}

json RecordJson(const RunRecord& r) {
  json j;
  j["format"] = r.format;
  j["spotter_version"] = r.spotter_version;
  j["env"] = PluginJson(r.env);
  j["agent"] = PluginJson(r.agent);
  j["boundary"] = r.boundary ? PluginJson(*r.boundary) : json(nullptr);
  j["interventions"] = json::array();
  for (const auto& i : r.interventions) j["interventions"].push_back(PluginJson(i));
  j["steps"] = r.steps;
  j["seed"] = r.seed;
  j["eval_every"] = r.eval_every;
  if (r.eval_every_solved > 0) j["eval_every_solved"] = r.eval_every_solved;
  j["eval_episodes"] = r.eval_episodes;
  j["threads"] = r.threads;
  j["checkpoint_every"] = r.checkpoint_every;
  j["num_envs"] = r.num_envs;
  j["plugin_files"] = r.plugin_files;
  if (!r.schedules.empty()) {
    j["schedules"] = json::object();
    for (const auto& [key, text] : r.schedules) j["schedules"][key] = text;
  }
  if (r.boundary_off_when) j["boundary_off_when"] = *r.boundary_off_when;
  j["provenance"] = {{"commit", r.provenance.commit},
                     {"cpu", r.provenance.cpu},
                     {"cpu_isa", r.provenance.cpu_isa}};
  return j;
}

RunRecord RecordFromJson(const json& j) {
  RunRecord r;
  r.format = j.value("format", 1);
  r.spotter_version = j.value("spotter_version", "");
  r.env = PluginFromJson(j.at("env"));
  r.agent = PluginFromJson(j.at("agent"));
  if (!j.at("boundary").is_null()) r.boundary = PluginFromJson(j.at("boundary"));
  for (const auto& i : j.at("interventions")) r.interventions.push_back(PluginFromJson(i));
  r.steps = j.at("steps");
  r.seed = j.at("seed");
  r.eval_every = j.at("eval_every");
  r.eval_every_solved = j.value("eval_every_solved", std::int64_t{0});
  r.eval_episodes = j.at("eval_episodes");
  r.threads = j.at("threads");
  r.checkpoint_every = j.at("checkpoint_every");
  r.num_envs = j.value("num_envs", 1);
  r.plugin_files = j.value("plugin_files", std::vector<std::string>{});
  if (j.contains("schedules")) {
    for (const auto& [key, text] : j.at("schedules").items()) {
      r.schedules.emplace_back(key, text.get<std::string>());
    }
  }
  r.boundary_off_when = ReadOptional<std::string>(j, "boundary_off_when");
  if (j.contains("provenance")) {
    const json& p = j.at("provenance");
    r.provenance = {p.value("commit", ""), p.value("cpu", ""), p.value("cpu_isa", "")};
  }
  return r;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
  return cells;
}

double Number(const std::string& text, const fs::path& file) {
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw Error("'" + file.string() + "': '" + text + "' is not a number");
  }
  return v;
}

/// The data rows of a CSV file, each split into exactly `columns` numbers.
std::vector<std::vector<double>> ReadNumbers(const fs::path& file, std::size_t columns) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read '" + file.string() + "'");
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = Cells(line);
    if (cells.size() != columns) {
      throw Error("'" + file.string() + "': a row has " + std::to_string(cells.size()) +
                  " cells; expected " + std::to_string(columns));
    }
    std::vector<double> row;
    for (const auto& c : cells) row.push_back(Number(c, file));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<std::string> ReadRows(const fs::path& file, std::int64_t keep) {
  std::vector<std::string> rows;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  while (static_cast<std::int64_t>(rows.size()) < keep && std::getline(in, line)) {
    rows.push_back(line);
  }
  if (static_cast<std::int64_t>(rows.size()) < keep) {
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

json TotalsJson(const EpisodeTotals& t) {
  return {t.task_return, t.training_return, t.length, t.contacts, t.interventions};
}

EpisodeTotals TotalsFromJson(const json& j, const fs::path& file) {
  if (!j.is_array() || j.size() != 5) {
    throw Error("'" + file.string() + "': a 'running' entry is not 5 numbers");
  }
  EpisodeTotals t;
  t.task_return = j[0];
  t.training_return = j[1];
  t.length = j[2];
  t.contacts = j[3];
  t.interventions = j[4];
  return t;
}

std::string TextHash(const std::string& text) { return Hex64(Fnv1a64(text)); }

/// A checkpoint file against the checksum written beside it (absent in checkpoints written
/// before checksums: those are validated field by field only).
void VerifySum(const fs::path& file, const fs::path& sum) {
  std::ifstream s(sum);
  std::string want;
  if (!(s >> want)) return;
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (TextHash(text.str()) != want) {
    throw Error("'" + file.string() + "' does not match its checksum in '" + sum.string() +
                "'; the checkpoint is damaged");
  }
}

/// What a checkpoint's numbers must satisfy for the loop to go on from them.
void CheckStateFields(const CheckpointState& s, const fs::path& file) {
  std::string bad;
  if (s.step < 0) bad = "step is negative";
  if (s.next_eval < 0) bad = "next_eval is negative";
  if (s.next_checkpoint < 0) bad = "next_checkpoint is negative";
  if (s.episodes < 0 || s.updates < 0) bad = "a count is negative";
  if (s.episode_rows < 0 || s.eval_rows < 0 || s.update_rows < 0 || s.schedule_rows < 0) {
    bad = "a row count is negative";
  }
  for (const auto& t : s.running) {
    if (t.length < 0 || !std::isfinite(t.task_return) || !std::isfinite(t.training_return)) {
      bad = "a running episode has a negative length or a non-finite return";
    }
  }
  for (const auto& o : s.observations) {
    for (double x : o) {
      if (!std::isfinite(x)) bad = "an observation is not finite";
    }
  }
  if (!bad.empty()) throw Error("'" + file.string() + "' is damaged: " + bad);
}

std::string Now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

PluginChoice PluginRecord::Choice() const {
  PluginChoice c{name, {}};
  for (const auto& [key, value] : params) c.settings.emplace_back(key, ValueText(value));
  return c;
}

RunConfig RunRecord::ToRunConfig() const {
  RunConfig c;
  c.env = env.Choice();
  c.agent = agent.Choice();
  if (boundary) c.boundary = boundary->Choice();
  for (const auto& i : interventions) {
    c.interventions.push_back(i.name);
    for (const auto& [key, value] : i.Choice().settings) {
      c.intervention_settings.emplace_back(i.name + "." + key, value);
    }
  }
  c.steps = steps;
  c.seed = seed;
  c.eval_every = eval_every;
  c.eval_every_solved = eval_every_solved;
  c.eval_episodes = eval_episodes;
  c.threads = threads;
  c.checkpoint_every = checkpoint_every;
  for (const auto& f : plugin_files) c.plugin_files.emplace_back(f);
  for (const auto& [key, text] : schedules) {
    c.schedules.push_back(ParseSchedule(key, text, "config.json: schedule"));
  }
  if (boundary_off_when) {
    c.boundary_off_when = ParseOffCondition(*boundary_off_when, "config.json: boundary_off_when");
  }
  return c;
}

std::map<std::string, std::string> RunRecord::Setting() const {
  std::map<std::string, std::string> s;
  auto plugin = [&](const std::string& prefix, const PluginRecord& p) {
    s[prefix] = p.name;
    s[prefix + ":version"] = p.version;
    for (const auto& [key, value] : p.params) s[prefix + "." + key] = ValueText(value);
  };
  plugin("env", env);
  plugin("agent", agent);
  if (boundary) {
    plugin("boundary", *boundary);
  } else {
    s["boundary"] = "none";
  }
  std::string names;
  for (const auto& i : interventions) {
    names += (names.empty() ? "" : ",") + i.name;
    plugin("intervention." + i.name, i);
    s.erase("intervention." + i.name);
  }
  if (boundary) s["interventions"] = names;
  s["steps"] = std::to_string(steps);
  s["eval_every"] = std::to_string(eval_every);
  if (eval_every_solved > 0) s["eval_every_solved"] = std::to_string(eval_every_solved);
  s["eval_episodes"] = std::to_string(eval_episodes);
  s["checkpoint_every"] = std::to_string(checkpoint_every);
  s["num_envs"] = std::to_string(num_envs);
  for (const auto& [key, text] : schedules) s[key + "@schedule"] = text;
  if (boundary_off_when) s["boundary:off_when"] = *boundary_off_when;
  return s;
}

std::optional<std::int64_t> StepsToThreshold(const std::vector<EvalRow>& eval, double threshold) {
  for (const auto& e : eval) {
    if (std::isfinite(e.mean_return) && e.mean_return >= threshold) return e.step;
  }
  return std::nullopt;
}

EvalRow EvalRowOf(const std::vector<double>& returns, double length_sum) {
  EvalRow row;
  const auto n = static_cast<double>(returns.size());
  for (double r : returns) row.mean_return += r;
  row.mean_return /= n;
  double var = 0;
  for (double r : returns) var += (r - row.mean_return) * (r - row.mean_return);
  row.std_return = std::sqrt(var / n);
  row.episodes = static_cast<int>(returns.size());
  row.mean_length = length_sum / n;
  return row;
}

RunFolder::RunFolder(fs::path dir) : dir_(std::move(dir)) {}

bool RunFolder::HasConfig() const { return fs::exists(dir_ / kConfig); }
void RunFolder::RequireRun() const {
  if (!HasConfig()) {
    throw ParamError("'" + dir_.string() + "' is not a run folder (no " + kConfig + ")");
  }
}
bool RunFolder::HasSummary() const { return fs::exists(dir_ / kSummary); }
bool RunFolder::IsDone() const { return fs::exists(dir_ / kDone); }
bool RunFolder::IsFinished() const { return HasSummary() && FindCheckpoint(kFinal).has_value(); }

std::optional<fs::path> RunFolder::FindCheckpoint(const std::string& name) const {
  const fs::path dir = dir_ / kCheckpoints;
  for (const fs::path& p : {dir / name, dir / ("." + name + ".old")}) {
    if (fs::exists(p / kTrainerState)) return p;
  }
  return std::nullopt;
}

std::optional<fs::path> RunFolder::NewestCheckpoint() const {
  if (auto f = FindCheckpoint(kFinal)) return f;
  return FindCheckpoint(kLatest);
}

fs::path RunFolder::CheckpointPath(const std::string& name) const {
  return dir_ / kCheckpoints / name;
}

void RunFolder::WriteConfig(const RunRecord& record) const {
  std::error_code ec;
  fs::create_directories(dir_ / kCheckpoints, ec);
  if (ec) throw Error("cannot create run folder '" + dir_.string() + "': " + ec.message());
  WriteFileAtomic(dir_ / kConfig, RecordJson(record).dump(2) + "\n");
}

RunRecord RunFolder::ReadConfig() const {
  RequireRun();
  const fs::path file = dir_ / kConfig;
  const json j = ReadJson(file);
  RunRecord r;
  try {
    r = RecordFromJson(j);
  } catch (const json::exception& e) {
    throw Error("'" + file.string() + "' is not a Spotter run configuration: " + e.what());
  }
  if (r.format > kRunFormat || r.format < 1) {
    throw ParamError("'" + file.string() + "' has run folder format " + std::to_string(r.format) +
                     "; this spotter reads formats 1 to " + std::to_string(kRunFormat));
  }
  return r;
}

void RunFolder::WriteSummary(const RunSummary& s) const {
  json j;
  j["steps"] = s.steps;
  j["wall_seconds"] = s.wall_seconds;
  j["steps_per_second"] = s.steps_per_second;
  j["train_seconds"] = s.train_seconds;
  j["train_steps_per_second"] = s.train_steps_per_second;
  j["eval_seconds"] = s.eval_seconds;
  j["checkpoint_seconds"] = s.checkpoint_seconds;
  j["final_eval_return"] = Optional(s.final_eval_return);
  j["threshold"] = s.threshold;
  j["steps_to_threshold"] = Optional(s.steps_to_threshold);
  j["episodes"] = s.episodes;
  j["updates"] = s.updates;
  j["evaluations"] = s.evaluations;
  j["seed"] = s.seed;
  j["env"] = s.env;
  j["agent"] = s.agent;
  j["boundary"] = s.boundary ? json(*s.boundary) : json(nullptr);
  j["exact_resume"] = s.exact_resume;
  j["spotter_version"] = s.spotter_version;
  WriteFileAtomic(dir_ / kSummary, j.dump(2) + "\n");
}

RunSummary RunFolder::ReadSummary() const {
  const fs::path file = dir_ / kSummary;
  if (!fs::exists(file)) {
    throw ParamError("'" + dir_.string() + "' is not a finished run (no " + kSummary + ")");
  }
  const json j = ReadJson(file);
  RunSummary s;
  try {
    s.steps = j.at("steps");
    s.wall_seconds = j.at("wall_seconds");
    s.steps_per_second = j.value("steps_per_second", 0.0);
    s.train_seconds = j.value("train_seconds", 0.0);
    s.train_steps_per_second = j.value("train_steps_per_second", 0.0);
    s.eval_seconds = j.value("eval_seconds", 0.0);
    s.checkpoint_seconds = j.value("checkpoint_seconds", 0.0);
    s.final_eval_return = ReadOptional<double>(j, "final_eval_return");
    s.threshold = j.at("threshold");
    s.steps_to_threshold = ReadOptional<std::int64_t>(j, "steps_to_threshold");
    s.episodes = j.value("episodes", 0);
    s.updates = j.value("updates", 0);
    s.evaluations = j.value("evaluations", 0);
    s.seed = j.value("seed", std::uint64_t{0});
    s.env = j.value("env", "");
    s.agent = j.value("agent", "");
    s.boundary = ReadOptional<std::string>(j, "boundary");
    s.exact_resume = j.value("exact_resume", true);
    s.spotter_version = j.value("spotter_version", "");
  } catch (const json::exception& e) {
    throw Error("'" + file.string() + "' is not a Spotter run summary: " + e.what());
  }
  return s;
}

std::vector<EpisodeRow> RunFolder::ReadEpisodes() const {
  std::vector<EpisodeRow> rows;
  for (const auto& n : ReadNumbers(dir_ / kEpisodes, 9)) {
    EpisodeRow r;
    r.step = static_cast<std::int64_t>(n[0]);
    r.episode = static_cast<std::int64_t>(n[1]);
    r.totals.task_return = n[2];
    r.totals.training_return = n[3];
    r.totals.length = static_cast<std::int64_t>(n[4]);
    r.totals.contacts = static_cast<std::int64_t>(n[5]);
    r.totals.interventions = static_cast<std::int64_t>(n[6]);
    r.totals.terminated = n[7] != 0;
    r.totals.truncated = n[8] != 0;
    rows.push_back(r);
  }
  return rows;
}

std::vector<ScheduleRow> RunFolder::ReadSchedule() const {
  std::vector<ScheduleRow> rows;
  if (!fs::exists(dir_ / kSchedule)) return rows;
  std::ifstream in(dir_ / kSchedule);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto cells = Cells(line);
    if (cells.size() != 3) {
      throw Error("'" + (dir_ / kSchedule).string() + "': a row has " +
                  std::to_string(cells.size()) + " cells; expected 3");
    }
    rows.push_back(
        {static_cast<std::int64_t>(Number(cells[0], dir_ / kSchedule)), cells[1], cells[2]});
  }
  return rows;
}

std::vector<EvalRow> RunFolder::ReadEval() const {
  std::vector<EvalRow> rows;
  for (const auto& n : ReadNumbers(dir_ / kEval, 5)) {
    rows.push_back({static_cast<std::int64_t>(n[0]), n[1], n[2], static_cast<int>(n[3]), n[4]});
  }
  return rows;
}

void RunFolder::WriteSweepInfo(const SweepRunInfo& i) const {
  if (HasSweepInfo()) return;
  json j;
  j["sweep_file"] = i.sweep_file;
  j["env"] = i.env;
  j["setting"] = i.setting;
  j["panel"] = i.panel;
  j["setting_id"] = i.setting_id;
  j["setting_index"] = i.setting_index;
  j["block"] = i.block;
  j["baseline"] = i.baseline;
  j["seed"] = i.seed;
  j["run_id"] = i.run_id;
  j["run_index"] = i.run_index;
  j["runs_in_sweep"] = i.runs_in_sweep;
  j["shard"] = i.shard;
  j["threshold"] = Optional(i.threshold);
  json a = json::array();
  for (const auto& [k, v] : i.assignments) a.push_back({k, v});
  j["assignments"] = a;
  j["config"] = json::parse(i.config_text);
  WriteFileAtomic(dir_ / kSweepInfo, j.dump(2) + "\n");
}

bool RunFolder::HasSweepInfo() const { return fs::exists(dir_ / kSweepInfo); }

SweepRunInfo RunFolder::ReadSweepInfo() const {
  const fs::path file = dir_ / kSweepInfo;
  const json j = ReadJson(file);
  SweepRunInfo i;
  try {
    i.sweep_file = j.value("sweep_file", "");
    i.env = j.at("env");
    i.setting = j.at("setting");
    i.panel = j.value("panel", "");
    i.setting_id = j.at("setting_id");
    i.setting_index = j.value("setting_index", 0);
    i.block = j.value("block", 0);
    i.baseline = j.value("baseline", false);
    i.seed = j.value("seed", std::uint64_t{0});
    i.run_id = j.value("run_id", dir_.filename().string());
    i.run_index = j.value("run_index", std::size_t{0});
    i.runs_in_sweep = j.value("runs_in_sweep", std::size_t{0});
    i.shard = j.value("shard", "");
    i.threshold = ReadOptional<double>(j, "threshold");
    for (const auto& a : j.value("assignments", json::array()))
      i.assignments.emplace_back(a[0], a[1]);
    i.config_text = j.contains("config") ? j.at("config").dump() : "{}";
  } catch (const json::exception& e) {
    throw Error("'" + file.string() + "' is not a sweep run's settings: " + e.what());
  }
  return i;
}

std::vector<fs::path> RunFolder::FindSweepRuns(const fs::path& root) {
  if (!fs::is_directory(root)) throw ParamError("'" + root.string() + "' is not a folder");
  std::vector<fs::path> found;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_directory() && it->path().filename() == kCheckpoints) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->path().filename() == kSweepInfo) found.push_back(it->path().parent_path());
  }
  std::sort(found.begin(), found.end());
  if (found.empty()) {
    throw ParamError("'" + root.string() + "' holds no sweep runs (no " + kSweepInfo +
                     " below it)");
  }
  return found;
}

void RunFolder::WriteRunSpec(const std::string& yaml) const {
  WriteFileAtomic(dir_ / kRunSpec, yaml);
}
fs::path RunFolder::RunSpecFile() const { return dir_ / kRunSpec; }

std::string RunFolder::Format(const EpisodeRow& r) {
  const EpisodeTotals& t = r.totals;
  std::string row = std::to_string(r.step) + "," + std::to_string(r.episode) + ",";
  AppendDouble(row, t.task_return);
  row += ',';
  AppendDouble(row, t.training_return);
  row += ',' + std::to_string(t.length) + ',' + std::to_string(t.contacts) + ',' +
         std::to_string(t.interventions) + (t.terminated ? ",1" : ",0") +
         (t.truncated ? ",1" : ",0");
  return row;
}

std::string RunFolder::Format(const EvalRow& r) {
  std::string row = std::to_string(r.step) + ",";
  AppendDouble(row, r.mean_return);
  row += ',';
  AppendDouble(row, r.std_return);
  row += ',' + std::to_string(r.episodes) + ',';
  AppendDouble(row, r.mean_length);
  return row;
}

std::string RunFolder::Format(const ScheduleRow& r) {
  return std::to_string(r.step) + "," + r.key + "," + r.value;
}

std::string RunFolder::Format(const UpdateRow& r) {
  std::string row = std::to_string(r.step) + "," + std::to_string(r.update) + "," + r.name + ",";
  AppendDouble(row, r.value);
  return row;
}

void RunFolder::WriteTables(const Tables& t) const {
  WriteRows(dir_ / kEpisodes, kEpisodesHeader, t.episodes);
  FaultPoint();
  WriteRows(dir_ / kEval, kEvalHeader, t.eval);
  FaultPoint();
  WriteRows(dir_ / kUpdates, kUpdatesHeader, t.updates);
  FaultPoint();
  if (!t.has_schedule) return;
  WriteRows(dir_ / kSchedule, kScheduleHeader, t.schedule);
  FaultPoint();
}

RunFolder::Tables RunFolder::ReadTables(const CheckpointState& s, bool has_schedule) const {
  Tables t{ReadRows(dir_ / kEpisodes, s.episode_rows),
           ReadRows(dir_ / kEval, s.eval_rows),
           ReadRows(dir_ / kUpdates, s.update_rows),
           {},
           has_schedule};
  if (has_schedule) t.schedule = ReadRows(dir_ / kSchedule, s.schedule_rows);
  return t;
}

fs::path RunFolder::BeginCheckpoint(const std::string& name) const {
  const fs::path tmp = dir_ / kCheckpoints / ("." + name + ".tmp");
  fs::remove_all(tmp);
  fs::create_directories(tmp / kAgentDir);
  return tmp;
}

fs::path RunFolder::AgentDir(const fs::path& checkpoint) { return checkpoint / kAgentDir; }

fs::path RunFolder::EnvStateFile(const fs::path& checkpoint, int i) {
  return checkpoint / ("env_" + std::to_string(i) + ".state");
}

void RunFolder::WriteState(const fs::path& checkpoint, const CheckpointState& s) {
  json j;
  j["step"] = s.step;
  j["episodes"] = s.episodes;
  j["updates"] = s.updates;
  j["next_eval"] = s.next_eval;
  j["next_checkpoint"] = s.next_checkpoint;
  j["episode_rows"] = s.episode_rows;
  j["eval_rows"] = s.eval_rows;
  j["update_rows"] = s.update_rows;
  j["last_eval_mean"] = Optional(s.last_eval_mean);
  j["last_eval_step"] = s.last_eval_step;
  j["steps_to_threshold"] = Optional(s.steps_to_threshold);
  j["running"] = json::array();
  for (const auto& t : s.running) j["running"].push_back(TotalsJson(t));
  j["observations"] = s.observations;
  j["wall_seconds"] = s.wall_seconds;
  j["eval_seconds"] = s.eval_seconds;
  j["checkpoint_seconds"] = s.checkpoint_seconds;
  j["exact"] = s.exact;
  j["env_state_hashes"] = s.env_state_hashes;
  j["eval_pending"] = s.eval_pending;
  j["eval_returns"] = s.eval_returns;
  j["eval_length_sum"] = s.eval_length_sum;
  if (s.schedule_rows > 0 || !s.scheduled.empty() || s.boundary_off) {
    j["schedule_rows"] = s.schedule_rows;
    j["scheduled"] = s.scheduled;
    j["boundary_off"] = s.boundary_off;
    j["env_scheduled"] = s.env_scheduled;
  }
  const std::string text = j.dump(1) + "\n";
  WriteFileAtomic(checkpoint / kTrainerState, text);
  FaultPoint();
  WriteFileAtomic(checkpoint / kTrainerSum, TextHash(text) + "\n");
  FaultPoint();
}

CheckpointState RunFolder::ReadState(const fs::path& checkpoint) {
  const fs::path file = checkpoint / kTrainerState;
  VerifySum(file, checkpoint / kTrainerSum);
  const json j = ReadJson(file);
  CheckpointState s;
  try {
    s.step = j.at("step");
    s.episodes = j.at("episodes");
    s.updates = j.at("updates");
    s.next_eval = j.at("next_eval");
    s.next_checkpoint = j.at("next_checkpoint");
    s.episode_rows = j.at("episode_rows");
    s.eval_rows = j.at("eval_rows");
    s.update_rows = j.at("update_rows");
    s.last_eval_mean = ReadOptional<double>(j, "last_eval_mean");
    s.last_eval_step = j.at("last_eval_step");
    s.steps_to_threshold = ReadOptional<std::int64_t>(j, "steps_to_threshold");
    for (const auto& r : j.at("running")) s.running.push_back(TotalsFromJson(r, file));
    s.observations = j.value("observations", std::vector<std::vector<double>>{});
    s.wall_seconds = j.at("wall_seconds");
    s.eval_seconds = j.value("eval_seconds", 0.0);
    s.checkpoint_seconds = j.value("checkpoint_seconds", 0.0);
    s.exact = j.value("exact", false);
    s.env_state_hashes = j.value("env_state_hashes", std::vector<std::string>{});
    s.eval_pending = j.value("eval_pending", false);
    s.eval_returns = j.value("eval_returns", std::vector<double>{});
    s.eval_length_sum = j.value("eval_length_sum", 0.0);
    s.schedule_rows = j.value("schedule_rows", std::int64_t{0});
    s.scheduled = j.value("scheduled", std::vector<std::pair<std::string, double>>{});
    s.boundary_off = j.value("boundary_off", false);
    s.env_scheduled = j.value("env_scheduled", decltype(s.env_scheduled){});
  } catch (const json::exception& e) {
    throw Error("'" + file.string() + "' is not a Spotter trainer state: " + e.what());
  }
  CheckStateFields(s, file);
  return s;
}

std::string RunFolder::ReadEnvState(const fs::path& checkpoint, const CheckpointState& s, int i) {
  const fs::path file = EnvStateFile(checkpoint, i);
  std::ifstream in(file, std::ios::binary);
  std::stringstream blob;
  blob << in.rdbuf();
  if (!in) throw Error("cannot read '" + file.string() + "'");
  const std::string text = blob.str();
  const auto k = static_cast<std::size_t>(i);
  if (k < s.env_state_hashes.size() && TextHash(text) != s.env_state_hashes[k]) {
    throw Error("'" + file.string() + "' does not match the checksum its checkpoint recorded (" +
                s.env_state_hashes[k] + "); the checkpoint is damaged");
  }
  return text;
}

std::optional<fs::path> RunFolder::ResumePoint() const {
  // The newer of the latest and the final checkpoint: a run stopped between writing the final
  // one and the latest resumes from the final.
  const auto latest = FindCheckpoint(kLatest), final = FindCheckpoint(kFinal);
  if (!latest || !final) return latest ? latest : final;
  return ReadState(*final).step > ReadState(*latest).step ? final : latest;
}

void RunFolder::CommitCheckpoint(const std::string& name) const {
  // Swapped in whole: the old checkpoint is kept aside until the new one is in place.
  const fs::path dir = dir_ / kCheckpoints;
  const fs::path where = dir / name, tmp = dir / ("." + name + ".tmp");
  const fs::path old = dir / ("." + name + ".old");
  fs::remove_all(old);
  if (fs::exists(where)) fs::rename(where, old);
  FaultPoint();
  fs::rename(tmp, where);
  FaultPoint();
  fs::remove_all(old);
}

void RunFolder::FaultPoint() {
  // A test hook: SPOTTER_FAULT_KILL_AT_WRITE=N kills this process with SIGKILL at the Nth write
  // point of the run folder, as an OOM kill or a lost node would.
  static const long at = [] {
    const char* v = std::getenv("SPOTTER_FAULT_KILL_AT_WRITE");
    return v != nullptr ? std::atol(v) : 0L;
  }();
  static long count = 0;
  if (at > 0 && ++count == at) std::raise(SIGKILL);
}

void RunFolder::MarkDone(const std::string& host, const std::string& shard) const {
  const RunSummary s = ReadSummary();
  json m;
  m["completed"] = Now();
  m["host"] = host;
  m["shard"] = shard;
  m["steps"] = s.steps;
  m["final_eval_return"] = Optional(s.final_eval_return);
  m["steps_to_threshold"] = Optional(s.steps_to_threshold);
  m["wall_seconds"] = s.wall_seconds;
  WriteFileAtomic(dir_ / kDone, m.dump(2) + "\n");
}

fs::path RunFolder::LogFile() const { return dir_ / kLog; }

void RunFolder::AppendAttempt(const std::string& line) const {
  std::ofstream log(dir_ / kAttempts, std::ios::app);
  log << line << ' ' << Now() << '\n';
}

bool RunFolder::TryLock(const std::string& holder) const {
  const fs::path file = dir_ / kLock;
  // Kept open for the life of the process: closing it would release the lock.
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot open '" + file.string() + "': " + std::strerror(errno));
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (::fcntl(fd, F_SETLK, &fl) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EAGAIN || err == EACCES) return false;
    throw Error("cannot lock '" + file.string() + "': " + std::strerror(err) +
                " (the sweep needs a file system with POSIX locks, e.g. NFS with lockd, Lustre "
                "mounted with -o flock)");
  }
  // The holder's name is for people reading the file; the lock itself is what counts.
  if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, holder.data(), holder.size(), 0) < 0) {
  }
  return true;
}

std::optional<pid_t> RunFolder::LockHolder() const {
  // F_GETLK: the kernel's word, so a lock of a dead process never counts.
  const int fd = ::open((dir_ / kLock).c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  std::optional<pid_t> holder;
  if (::fcntl(fd, F_GETLK, &fl) == 0 && fl.l_type != F_UNLCK) holder = fl.l_pid;
  ::close(fd);
  return holder;
}

void RunFolder::RemoveRunFiles() const {
  for (const char* f : {kCheckpoints, kSummary, kConfig, kEpisodes, kEval, kUpdates, kSchedule}) {
    fs::remove_all(dir_ / f);
  }
}

namespace {

/// `hash` over the file's bytes, read in pieces of 64 KiB (a whole number of words, as
/// Fnv1a64Words needs), as hex; "" if the file cannot be read.
std::string HashFile(const fs::path& file, std::uint64_t (*hash)(std::string_view, std::uint64_t)) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  std::uint64_t h = kFnv1a64Basis;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    h = hash(std::string_view(buf, static_cast<std::size_t>(in.gcount())), h);
  }
  return Hex64(h);
}

}  // namespace

std::string FileHash(const fs::path& file) { return HashFile(file, Fnv1a64); }

std::string LibraryHash(const fs::path& file) {
  const std::string hex = HashFile(file, Fnv1a64Words);
  return hex.empty() ? hex : "w:" + hex;
}

bool SameLibrary(const fs::path& file, const std::string& recorded) {
  const bool words = recorded.rfind("w:", 0) == 0;
  return (words ? LibraryHash(file) : FileHash(file)) == recorded;
}

Provenance CurrentProvenance() {
  Provenance p;
  p.commit = SPOTTER_GIT_COMMIT;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      p.cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  // The PPO kernels' rule (plugins/agents/common/gemm.cc): AVX-512 F/DQ/BW/VL, else AVX2 with FMA.
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")) {
    p.cpu_isa = "avx512";
  } else if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    p.cpu_isa = "avx2";
  } else {
    p.cpu_isa = "generic";
  }
  return p;
}

}  // namespace spotter
