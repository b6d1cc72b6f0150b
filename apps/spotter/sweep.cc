#include "sweep.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "cli.h"
#include "spotter/format.h"

namespace spotter::sweep {
namespace {

using cli::UsageError;

// The train command's single-valued keys (as in cmd_train.cc), and the defaults the train command
// applies when they are absent; the defaults are written into every resolved configuration so
// that the hash names what actually ran.
const std::vector<std::string> kScalarKeys = {"env",     "agent",           "boundary",
                                              "steps",   "eval-every",      "eval-episodes",
                                              "threads", "checkpoint-every"};
const std::vector<std::pair<std::string, std::string>> kTrainDefaults = {
    {"eval-every", "5000"}, {"eval-episodes", "10"}, {"threads", "1"}, {"checkpoint-every", "0"}};
const std::vector<std::string> kPrefixes = {"env", "agent", "boundary", "intervention"};
constexpr const char* kBlockKeysAllowed =
    "env, agent, boundary, intervention, steps, eval-every, eval-episodes, threads, "
    "checkpoint-every, or PREFIX.KEY with PREFIX env, agent, boundary or intervention";

std::string Dashed(std::string key) {
  for (char& c : key) c = c == '_' ? '-' : c;
  return key;
}

bool IsScalarKey(const std::string& key) {
  return std::find(kScalarKeys.begin(), kScalarKeys.end(), key) != kScalarKeys.end();
}

bool IsSetKey(const std::string& key) {
  const auto dot = key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.size()) return false;
  const std::string prefix = key.substr(0, dot);
  return std::find(kPrefixes.begin(), kPrefixes.end(), prefix) != kPrefixes.end();
}

std::string Scalar(const YAML::Node& node, const std::string& who) {
  if (!node.IsScalar()) throw UsageError(who + " must be a single value");
  return node.Scalar();
}

std::vector<std::string> SplitComma(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

void RemoveBoundary(ResolvedConfig& c) {
  c.scalars.erase("boundary");
  c.interventions.clear();
  for (auto it = c.sets.begin(); it != c.sets.end();) {
    if (StartsWith(it->first, "boundary.") || StartsWith(it->first, "intervention.")) {
      it = c.sets.erase(it);
    } else {
      ++it;
    }
  }
}

/// Applies one `key: value` of the base file or of a grid block.
void Apply(ResolvedConfig& c, const std::string& key, const std::string& value) {
  if (key == "boundary" && value == "none") {
    RemoveBoundary(c);
  } else if (key == "intervention") {
    c.interventions = SplitComma(value);
  } else if (IsScalarKey(key)) {
    c.scalars[key] = NormalizeValue(value);
  } else {
    c.sets[key] = NormalizeValue(value);
  }
}

std::string LabelPart(const std::string& key, const std::string& value) {
  if (key == "boundary") return value == "none" ? "no boundary" : value;
  if (StartsWith(key, "boundary.")) return key.substr(9) + "=" + value;
  return key + "=" + value;
}

std::vector<std::uint64_t> ReadSeeds(const YAML::Node& node, const std::string& who) {
  std::vector<std::uint64_t> seeds;
  auto parse = [&](const std::string& text) {
    std::uint64_t v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size()) {
      throw UsageError(who + " = '" + text +
                       "' is not allowed; give a count N >= 1 (seeds 1..N) or a list of "
                       "non-negative whole numbers");
    }
    return v;
  };
  if (node.IsScalar()) {
    const std::uint64_t n = parse(node.Scalar());
    if (n < 1 || n > 100000) {
      throw UsageError(who + " = " + node.Scalar() + " is out of range; allowed: 1 to 100000");
    }
    for (std::uint64_t s = 1; s <= n; ++s) seeds.push_back(s);
  } else if (node.IsSequence() && node.size() > 0) {
    std::set<std::uint64_t> seen;
    for (const auto& item : node) {
      const std::uint64_t s = parse(Scalar(item, who));
      if (!seen.insert(s).second) {
        throw UsageError(who + " lists seed " + std::to_string(s) + " twice");
      }
      seeds.push_back(s);
    }
  } else {
    throw UsageError(who + " must be a count N >= 1 or a non-empty list of seeds");
  }
  return seeds;
}

/// The runs: seeds outermost, settings within a seed (docs/sweeps.md).
void EnumerateRuns(SweepFile& s) {
  s.runs.clear();
  for (const auto seed : s.seeds) {
    for (const auto& setting : s.settings) {
      Run r;
      r.index = s.runs.size();
      r.setting = setting.index;
      r.seed = seed;
      r.id = ConfigId(setting.config, seed);
      s.runs.push_back(r);
    }
  }
}

}  // namespace

std::string NormalizeValue(const std::string& text) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && text[0] == '+') ++begin;
  std::int64_t i = 0;
  auto r = std::from_chars(begin, end, i);
  if (r.ec == std::errc() && r.ptr == end && begin != end) return std::to_string(i);
  double d = 0;
  auto rd = std::from_chars(begin, end, d);
  if (rd.ec == std::errc() && rd.ptr == end && begin != end) {
    // Whole numbers too large for int64 or written as 1e5 stay exact and readable by int parsers
    // only when they are small; keep the shortest round-trip text.
    return FormatDouble(d);
  }
  return text;
}

std::string CanonicalText(const ResolvedConfig& config, std::optional<std::uint64_t> seed) {
  nlohmann::json j = nlohmann::json::object();  // std::map underneath: sorted keys
  for (const auto& [k, v] : config.scalars) j[k] = v;
  std::string interventions;
  for (const auto& i : config.interventions) {
    interventions += (interventions.empty() ? "" : ",") + i;
  }
  j["intervention"] = interventions;
  j["set"] = nlohmann::json::object();
  for (const auto& [k, v] : config.sets) j["set"][k] = v;
  if (seed) j["seed"] = std::to_string(*seed);
  return j.dump();
}

std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string ConfigId(const ResolvedConfig& config, std::optional<std::uint64_t> seed) {
  const std::uint64_t h = Fnv1a64(CanonicalText(config, seed));
  static const char* kHex = "0123456789abcdef";
  std::string s(16, '0');
  for (int k = 0; k < 16; ++k) s[15 - k] = kHex[(h >> (4 * k)) & 0xf];
  return s;
}

std::vector<std::string> TrainArgs(const ResolvedConfig& config, std::uint64_t seed,
                                   const std::filesystem::path& out) {
  std::vector<std::string> a = {"train"};
  for (const auto& key : kScalarKeys) {
    auto it = config.scalars.find(key);
    if (it != config.scalars.end()) {
      a.push_back("--" + key);
      a.push_back(it->second);
    }
  }
  if (!config.interventions.empty()) {
    std::string list;
    for (const auto& i : config.interventions) list += (list.empty() ? "" : ",") + i;
    a.push_back("--intervention");
    a.push_back(list);
  }
  for (const auto& [k, v] : config.sets) {
    a.push_back("--set");
    a.push_back(k + "=" + v);
  }
  a.push_back("--seed");
  a.push_back(std::to_string(seed));
  a.push_back("--out");
  a.push_back(out.string());
  return a;
}

SweepFile LoadSweepFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw UsageError("sweep file '" + file.string() + "': cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  SweepFile s = ParseSweepText(text.str(), file.string());
  s.path = file;
  return s;
}

SweepFile ParseSweepText(const std::string& text, const std::string& name) {
  const std::string where = "sweep file '" + name + "'";
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw UsageError(where + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw UsageError(where + ": the top level must be a mapping");
  SweepFile s;
  s.path = name;
  for (const auto& [k, v] : kTrainDefaults) s.base.scalars[k] = v;
  YAML::Node sweep;
  bool have_sweep = false;
  for (const auto& item : root) {
    const std::string key = Dashed(item.first.as<std::string>());
    const std::string who = where + ": '" + key + "'";
    if (key == "description") continue;
    if (key == "sweep") {
      sweep = item.second;
      have_sweep = true;
    } else if (key == "seed" || key == "out") {
      throw UsageError(who + " is not allowed in a sweep file (" +
                       (key == "seed" ? std::string("seeds come from sweep.seeds")
                                      : std::string("run folders are named by the sweep; use "
                                                    "--out DIR")) +
                       ")");
    } else if (key == "intervention" || key == "interventions") {
      if (item.second.IsSequence()) {
        s.base.interventions.clear();
        for (const auto& n : item.second) s.base.interventions.push_back(Scalar(n, who));
      } else {
        s.base.interventions = SplitComma(Scalar(item.second, who));
      }
    } else if (key == "set") {
      if (item.second.IsMap()) {
        for (const auto& kv : item.second) {
          const std::string set_key = kv.first.as<std::string>();
          if (!IsSetKey(set_key)) {
            throw UsageError(who + ": '" + set_key +
                             "' is not PREFIX.KEY with PREFIX env, agent, boundary or "
                             "intervention");
          }
          s.base.sets[set_key] = NormalizeValue(Scalar(kv.second, who + "." + set_key));
        }
      } else if (item.second.IsSequence()) {
        for (const auto& n : item.second) {
          const std::string entry = Scalar(n, who);
          const auto eq = entry.find('=');
          if (eq == std::string::npos || !IsSetKey(entry.substr(0, eq))) {
            throw UsageError(who + ": '" + entry + "' is not PREFIX.KEY=VALUE");
          }
          s.base.sets[entry.substr(0, eq)] = NormalizeValue(entry.substr(eq + 1));
        }
      } else {
        throw UsageError(who + " must map PREFIX.KEY to values");
      }
    } else if (IsScalarKey(key)) {
      Apply(s.base, key, Scalar(item.second, who));
    } else {
      throw UsageError(where + ": unknown key '" + item.first.as<std::string>() +
                       "'; allowed: env, agent, boundary, intervention, set, steps, eval-every, "
                       "eval-episodes, threads, checkpoint-every, description, sweep");
    }
  }
  if (!have_sweep) throw UsageError(where + ": no 'sweep' section (it needs at least 'seeds')");
  if (!sweep.IsMap()) throw UsageError(where + ": 'sweep' must be a mapping");

  YAML::Node grid;
  bool have_grid = false, have_seeds = false;
  for (const auto& item : sweep) {
    const std::string key = Dashed(item.first.as<std::string>());
    const std::string who = where + ": 'sweep." + key + "'";
    if (key == "seeds") {
      s.seeds = ReadSeeds(item.second, who);
      have_seeds = true;
    } else if (key == "threshold") {
      const std::string t = Scalar(item.second, who);
      double v = 0;
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) {
        throw UsageError(who + " = '" + t + "' is not a finite number");
      }
      s.threshold = v;
    } else if (key == "grid") {
      grid = item.second;
      have_grid = true;
    } else {
      throw UsageError(where + ": unknown key 'sweep." + item.first.as<std::string>() +
                       "'; allowed: seeds, threshold, grid");
    }
  }
  if (!have_seeds) throw UsageError(where + ": 'sweep.seeds' is required (a count or a list)");

  // The blocks: each a mapping of keys to a value or a list of values.
  struct Axis {
    std::string key;
    std::vector<std::string> values;
  };
  std::vector<std::vector<Axis>> blocks;
  if (!have_grid) {
    blocks.emplace_back();
  } else {
    if (!grid.IsSequence() || grid.size() == 0) {
      throw UsageError(where + ": 'sweep.grid' must be a non-empty list of blocks");
    }
    for (std::size_t b = 0; b < grid.size(); ++b) {
      const std::string who = where + ": sweep.grid block " + std::to_string(b + 1);
      const YAML::Node& block = grid[b];
      std::vector<Axis> axes;
      if (block.IsNull()) {
        blocks.push_back(axes);
        continue;
      }
      if (!block.IsMap()) throw UsageError(who + " must be a mapping of keys to values");
      bool none = false;
      for (const auto& item : block) {
        // Train keys may be written with '_' (eval_every); a PREFIX.KEY is a plugin's key as is.
        const std::string raw = item.first.as<std::string>();
        const std::string key = IsSetKey(raw) ? raw : Dashed(raw);
        const std::string kwho = who + ": '" + key + "'";
        if (!IsScalarKey(key) && key != "intervention" && !IsSetKey(key)) {
          throw UsageError(who + ": key '" + item.first.as<std::string>() +
                           "' is not allowed; allowed: " + kBlockKeysAllowed);
        }
        Axis axis{key, {}};
        if (item.second.IsSequence()) {
          if (item.second.size() == 0) throw UsageError(kwho + " has an empty list of values");
          for (const auto& v : item.second) axis.values.push_back(Scalar(v, kwho));
        } else {
          axis.values.push_back(Scalar(item.second, kwho));
        }
        std::set<std::string> seen;
        for (auto& v : axis.values) {
          if (key != "intervention" && !(key == "boundary" && v == "none")) v = NormalizeValue(v);
          if (!seen.insert(v).second) throw UsageError(kwho + " lists '" + v + "' twice");
        }
        if (key == "boundary" && axis.values.size() == 1 && axis.values[0] == "none") none = true;
        for (const auto& a : axes) {
          if (a.key == key) throw UsageError(kwho + " is given twice");
        }
        axes.push_back(axis);
      }
      for (const auto& a : axes) {
        if (none && (StartsWith(a.key, "boundary.") || StartsWith(a.key, "intervention"))) {
          throw UsageError(who + ": '" + a.key +
                           "' is set with 'boundary: none' (a run without boundary has no "
                           "boundary or intervention settings)");
        }
      }
      blocks.push_back(axes);
    }
  }

  // Settings: blocks in order, lists crossed with the last varying fastest.
  std::set<std::string> ids;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto& axes = blocks[b];
    std::string last_axis;
    for (const auto& a : axes) {
      if (a.values.size() > 1) last_axis = a.key;
    }
    std::vector<std::size_t> pos(axes.size(), 0);
    while (true) {
      Setting setting;
      setting.index = static_cast<int>(s.settings.size());
      setting.block = static_cast<int>(b);
      setting.last_axis = last_axis;
      setting.config = s.base;
      std::string label, panel;
      for (std::size_t k = 0; k < axes.size(); ++k) {
        const std::string& value = axes[k].values[pos[k]];
        setting.assignments.emplace_back(axes[k].key, value);
        Apply(setting.config, axes[k].key, value);
        const std::string part = LabelPart(axes[k].key, value);
        label += (label.empty() ? "" : " ") + part;
        if (axes[k].key != last_axis) panel += (panel.empty() ? "" : " ") + part;
      }
      setting.baseline = setting.config.scalars.count("boundary") == 0;
      if (setting.baseline && !setting.config.interventions.empty()) {
        throw UsageError(where + ": sweep.grid block " + std::to_string(b + 1) +
                         " has interventions but no boundary");
      }
      setting.label = label.empty() ? (setting.baseline ? "no boundary" : "base") : label;
      setting.panel = panel;
      for (const char* required : {"env", "agent", "steps"}) {
        if (!setting.config.scalars.count(required)) {
          throw UsageError(where + ": sweep.grid block " + std::to_string(b + 1) + " ('" +
                           setting.label + "') has no '" + required +
                           "' (give it at the top level or in the block)");
        }
      }
      setting.id = ConfigId(setting.config, std::nullopt);
      if (!ids.insert(setting.id).second) {
        throw UsageError(where + ": sweep.grid block " + std::to_string(b + 1) +
                         " repeats the setting '" + setting.label + "' of an earlier block");
      }
      s.settings.push_back(std::move(setting));
      // Odometer, last axis fastest.
      int k = static_cast<int>(axes.size()) - 1;
      while (k >= 0 && ++pos[k] == axes[k].values.size()) {
        pos[k] = 0;
        --k;
      }
      if (k < 0) break;
    }
  }
  EnumerateRuns(s);
  return s;
}

void SetSeeds(SweepFile& s, const std::string& text) {
  // A count is a YAML scalar, a comma list a YAML sequence: the file's own grammar.
  YAML::Node node;
  try {
    node = YAML::Load(text.find(',') == std::string::npos ? text : "[" + text + "]");
  } catch (const YAML::Exception&) {
    node = YAML::Node(text);
  }
  s.seeds = ReadSeeds(node, "--seeds");
  EnumerateRuns(s);
}

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  int i = -1, n = -1;
  bool ok = slash != std::string::npos;
  if (ok) {
    auto r1 = std::from_chars(text.data(), text.data() + slash, i);
    auto r2 = std::from_chars(text.data() + slash + 1, text.data() + text.size(), n);
    ok = r1.ec == std::errc() && r1.ptr == text.data() + slash && r2.ec == std::errc() &&
         r2.ptr == text.data() + text.size() && n >= 1 && i >= 0 && i < n;
  }
  if (!ok) {
    throw UsageError("--shard '" + text + "' is not allowed; give I/N with 0 <= I < N (e.g. 0/4)");
  }
  return Shard{i, n};
}

std::optional<Shard> SlurmShard(const std::function<const char*(const char*)>& getenv) {
  const char* id = getenv("SLURM_ARRAY_TASK_ID");
  if (id == nullptr || *id == '\0') return std::nullopt;
  auto number = [&](const char* name, long fallback) {
    const char* v = getenv(name);
    if (v == nullptr || *v == '\0') return fallback;
    long x = 0;
    const std::string t = v;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size()) {
      throw UsageError(std::string(name) + "='" + t + "' is not a whole number");
    }
    return x;
  };
  const long task = number("SLURM_ARRAY_TASK_ID", -1);
  const long min = number("SLURM_ARRAY_TASK_MIN", 0);
  const long step = std::max(1L, number("SLURM_ARRAY_TASK_STEP", 1));
  const long count = number("SLURM_ARRAY_TASK_COUNT", -1);
  if (count < 1) {
    throw UsageError(
        "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not; pass --shard I/N");
  }
  const long index = (task - min) / step;
  if (task < min || (task - min) % step != 0 || index >= count) {
    throw UsageError("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " is not one of the " +
                     std::to_string(count) + " array tasks from SLURM_ARRAY_TASK_MIN=" +
                     std::to_string(min) + "; submit with --array=0-(N-1), or pass --shard I/N");
  }
  return Shard{static_cast<int>(index), static_cast<int>(count)};
}

std::optional<double> DefaultThreshold(const std::string& env) {
  static const std::map<std::string, double> kTable = {
      {"cartpole", 475.0},          {"pendulum", -200.0},
      {"inverted-pendulum", 950.0}, {"inverted-double-pendulum", 9100.0},
      {"hopper", 3800.0},
  };
  auto it = kTable.find(env);
  if (it == kTable.end()) return std::nullopt;
  return it->second;
}

RunMetrics ComputeRunMetrics(const std::vector<EvalPoint>& eval,
                             const std::vector<EpisodePoint>& episodes, double total_steps,
                             double threshold) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RunMetrics m;
  m.auc = m.final_return = m.contacts_early = m.contacts_late = nan;
  for (const auto& e : eval) {
    if (e.mean_return >= threshold) {
      m.steps_to_threshold = e.step;
      break;
    }
  }
  if (!eval.empty()) {
    m.final_return = eval.back().mean_return;
    if (eval.size() == 1) {
      m.auc = eval[0].mean_return;
    } else {
      double area = 0;
      for (std::size_t i = 1; i < eval.size(); ++i) {
        area += 0.5 * (eval[i].mean_return + eval[i - 1].mean_return) *
                (eval[i].step - eval[i - 1].step);
      }
      const double span = eval.back().step - eval.front().step;
      m.auc = span > 0 ? area / span : eval.back().mean_return;
    }
  }
  if (!episodes.empty()) {
    double early = 0, late = 0;
    int n_early = 0, n_late = 0;
    for (const auto& e : episodes) {
      if (e.step <= 0.1 * total_steps) {
        early += e.contacts;
        ++n_early;
      }
      if (e.step > 0.9 * total_steps) {
        late += e.contacts;
        ++n_late;
      }
    }
    m.contacts_early = n_early > 0 ? early / n_early : episodes.front().contacts;
    m.contacts_late = n_late > 0 ? late / n_late : episodes.back().contacts;
  }
  return m;
}

double Median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

namespace {

std::vector<double> Finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v) {
    if (!std::isnan(x)) out.push_back(x);
  }
  return out;
}

void Resample(const std::vector<double>& from, std::mt19937_64& rng, std::vector<double>& to) {
  to.resize(from.size());
  for (auto& x : to) x = from[rng() % from.size()];
}

Estimate Percentiles(double value, std::vector<double> stats) {
  std::sort(stats.begin(), stats.end());
  const std::size_t b = stats.size();
  const std::size_t lo = static_cast<std::size_t>(std::floor(0.025 * static_cast<double>(b)));
  std::size_t hi = static_cast<std::size_t>(std::ceil(0.975 * static_cast<double>(b)));
  hi = hi == 0 ? 0 : hi - 1;
  return Estimate{value, stats[std::min(lo, b - 1)], stats[std::min(hi, b - 1)]};
}

}  // namespace

Estimate BootstrapMedian(const std::vector<double>& values, std::uint64_t seed, int resamples) {
  const std::vector<double> v = Finite(values);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (v.empty()) return Estimate{nan, nan, nan};
  std::mt19937_64 rng(seed);
  std::vector<double> stats, sample;
  stats.reserve(static_cast<std::size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    Resample(v, rng, sample);
    stats.push_back(Median(sample));
  }
  return Percentiles(Median(v), std::move(stats));
}

double Ratio(double a, double b) {
  if (std::isinf(a) && std::isinf(b)) return 1.0;
  if (std::isinf(b)) return 0.0;
  if (std::isinf(a)) return std::numeric_limits<double>::infinity();
  return a / b;
}

Estimate BootstrapRatio(const std::vector<double>& a, const std::vector<double>& b,
                        std::uint64_t seed, int resamples) {
  const std::vector<double> va = Finite(a), vb = Finite(b);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (va.empty() || vb.empty()) return Estimate{nan, nan, nan};
  std::mt19937_64 rng(seed);
  std::vector<double> stats, sa, sb;
  stats.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    Resample(va, rng, sa);
    Resample(vb, rng, sb);
    stats.push_back(Ratio(Median(sa), Median(sb)));
  }
  return Percentiles(Ratio(Median(va), Median(vb)), std::move(stats));
}

}  // namespace spotter::sweep
