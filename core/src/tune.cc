#include "spotter/tune.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>

#include "spotter/error.h"
#include "spotter/experiment.h"
#include "spotter/format.h"
#include "spotter/io.h"
#include "spotter/run_folder.h"

namespace spotter::tune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kTuneKeys =
    "objective, threshold, search_seeds, heldout_seeds, finalists, unreached_factor, rungs";

std::string Dashed(std::string key) {
  std::replace(key.begin(), key.end(), '-', '_');
  return key;
}

std::string ScalarOf(const YAML::Node& node, const std::string& who) {
  if (!node.IsScalar()) throw ParamError(who + " must be a single value");
  return node.Scalar();
}

template <class T>
T Whole(const std::string& text, const std::string& who, T low, T high) {
  T v{};
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < low ||
      v > high) {
    throw ParamError(who + " = '" + text + "' is not allowed; give a whole number from " +
                     std::to_string(low) + " to " + std::to_string(high));
  }
  return v;
}

double Number(const std::string& text, const std::string& who) {
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() ||
      !std::isfinite(v)) {
    throw ParamError(who + " = '" + text + "' is not a finite number");
  }
  return v;
}

/// A count N (seeds 1..N), a range "A..B", or a list of seeds; no seed twice.
std::vector<std::uint64_t> ReadSeedList(const YAML::Node& node, const std::string& who) {
  constexpr std::uint64_t kMax = 100000;
  std::vector<std::uint64_t> seeds;
  const auto max = std::numeric_limits<std::uint64_t>::max();
  if (node.IsScalar() && node.Scalar().find("..") != std::string::npos) {
    const std::string t = node.Scalar();
    const auto dots = t.find("..");
    const auto a = Whole<std::uint64_t>(t.substr(0, dots), who, 0, max);
    const auto b = Whole<std::uint64_t>(t.substr(dots + 2), who, a, a + kMax - 1);
    for (std::uint64_t s = a; s <= b; ++s) seeds.push_back(s);
  } else if (node.IsScalar()) {
    const auto n = Whole<std::uint64_t>(node.Scalar(), who, 1, kMax);
    for (std::uint64_t s = 1; s <= n; ++s) seeds.push_back(s);
  } else if (node.IsSequence() && node.size() > 0) {
    for (const auto& item : node) seeds.push_back(Whole(ScalarOf(item, who), who, 0ul, max));
  } else {
    throw ParamError(who + " must be a count N (seeds 1..N), a range such as 101..120 or a list");
  }
  std::set<std::uint64_t> seen;
  for (auto s : seeds) {
    if (!seen.insert(s).second) {
      throw ParamError(who + " lists seed " + std::to_string(s) + " twice");
    }
  }
  return seeds;
}

/// keep: a share "1/3", "0.5" in (0, 1], or a whole count >= 2 ("1" is the share 1: all).
void ReadKeep(Rung& rung, const std::string& text, const std::string& who) {
  const auto slash = text.find('/');
  double v = 0;
  if (slash != std::string::npos) {
    const double num = Number(text.substr(0, slash), who),
                 den = Number(text.substr(slash + 1), who);
    if (den <= 0) throw ParamError(who + " = '" + text + "' divides by zero or less");
    v = num / den;
  } else {
    v = Number(text, who);
  }
  if (v > 1 && v == std::floor(v)) {
    rung.keep = v;
    rung.keep_count = true;
  } else if (v > 0 && v <= 1) {
    rung.keep = v;
  } else {
    throw ParamError(who + " = '" + text +
                     "' is not allowed; give a share in (0, 1] such as 1/3 or 0.5, or a count "
                     "of settings such as 4");
  }
}

/// One rung; `who` is "FILE: 'tune.rungs[N]" without its closing quote.
Rung ReadRung(const YAML::Node& node, const std::string& who) {
  if (!node.IsMap()) {
    throw ParamError(who + "' must be a mapping {steps: N, seeds: N, keep: 1/3}");
  }
  Rung rung;
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = Dashed(kv.first.as<std::string>());
    const std::string kwho = who + "." + key + "'";
    if (!seen.insert(key).second) throw ParamError(kwho + " is given twice (give each key once)");
    const std::string v = ScalarOf(kv.second, kwho);
    if (key == "steps") {
      rung.steps = Whole<std::int64_t>(v, kwho, 1, kMaxSteps);
    } else if (key == "seeds") {
      rung.seeds = Whole<std::size_t>(v, kwho, 1, 100000);
    } else if (key == "keep") {
      ReadKeep(rung, v, kwho);
    } else {
      throw ParamError(who + "': unknown key '" + key + "'; allowed: steps, seeds, keep");
    }
  }
  if (rung.steps == 0 || rung.seeds == 0) throw ParamError(who + "' needs steps and seeds");
  return rung;
}

void ReadRungs(TuneFile& t, const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence() || node.size() == 0) {
    throw ParamError(where + ": 'tune.rungs' must be a non-empty list of {steps, seeds, keep}");
  }
  for (std::size_t r = 0; r < node.size(); ++r) {
    t.rungs.push_back(ReadRung(node[r], where + ": 'tune.rungs[" + std::to_string(r + 1) + "]"));
  }
}

/// One key of the tune section.
void ReadTuneKey(TuneFile& t, const std::string& key, const YAML::Node& value,
                 const std::string& who, const std::string& where) {
  if (key == "objective") {
    const std::string v = ScalarOf(value, who);
    if (v != "steps" && v != "auc") {
      throw ParamError(who + " = '" + v + "' is not allowed; allowed: steps, auc");
    }
    t.objective = v == "steps" ? Objective::kSteps : Objective::kAuc;
  } else if (key == "threshold") {
    t.threshold = Number(ScalarOf(value, who), who);
  } else if (key == "search_seeds") {
    t.search_seeds = ReadSeedList(value, who);
  } else if (key == "heldout_seeds") {
    t.heldout_seeds = ReadSeedList(value, who);
  } else if (key == "finalists") {
    t.finalists = Whole<std::size_t>(ScalarOf(value, who), who, 1, 1000);
  } else if (key == "unreached_factor") {
    t.unreached_factor = Number(ScalarOf(value, who), who);
    if (t.unreached_factor < 1) throw ParamError(who + " must be at least 1");
  } else if (key == "rungs") {
    ReadRungs(t, value, where);
  }
}

void ReadTuneSection(TuneFile& t, const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) throw ParamError(where + ": 'tune' must be a mapping");
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string raw = kv.first.as<std::string>();
    const std::string key = Dashed(raw);
    const std::string who = where + ": 'tune." + raw + "'";
    if (!seen.insert(key).second) throw ParamError(who + " is given twice (give each key once)");
    static const std::set<std::string> kAllowed = {"objective",     "threshold", "search_seeds",
                                                   "heldout_seeds", "finalists", "unreached_factor",
                                                   "rungs"};
    if (!kAllowed.count(key)) {
      throw ParamError(where + ": unknown key 'tune." + raw + "'; allowed: " + kTuneKeys);
    }
    ReadTuneKey(t, key, kv.second, who, where);
  }
  for (const char* required : {"search_seeds", "heldout_seeds", "rungs"}) {
    if (!seen.count(required)) {
      throw ParamError(where + ": 'tune." + required + "' is required");
    }
  }
}

/// The seeds, rungs and budgets agree with each other.
void CheckTune(const TuneFile& t, const std::string& where) {
  for (auto s : t.heldout_seeds) {
    if (std::find(t.search_seeds.begin(), t.search_seeds.end(), s) != t.search_seeds.end()) {
      throw ParamError(where + ": 'tune.heldout_seeds' shares seed " + std::to_string(s) +
                       " with 'tune.search_seeds'; the held-out seeds must never be used in "
                       "the search (give disjoint seeds)");
    }
  }
  std::int64_t previous = 0;
  for (std::size_t r = 0; r < t.rungs.size(); ++r) {
    const Rung& rung = t.rungs[r];
    const std::string who = where + ": 'tune.rungs[" + std::to_string(r + 1) + "]'";
    if (rung.seeds > t.search_seeds.size()) {
      throw ParamError(who + " asks for " + std::to_string(rung.seeds) +
                       " seeds; allowed: at most " + std::to_string(t.search_seeds.size()) +
                       " (tune.search_seeds)");
    }
    if (rung.steps < previous || rung.steps > t.steps) {
      throw ParamError(who + " has steps " + std::to_string(rung.steps) + "; allowed: from " +
                       std::to_string(previous) + " (the rung before) to " +
                       std::to_string(t.steps) + " (the top level's steps, the full budget)");
    }
    previous = rung.steps;
  }
}

/// The baseline and the competitors; no block may set steps.
void CheckGrid(TuneFile& t, const std::string& where) {
  int competitors = 0;
  for (const auto& s : t.sweep.settings) {
    for (const auto& [k, v] : s.assignments) {
      if (k == "steps") {
        throw ParamError(where + ": sweep.grid block " + std::to_string(s.block + 1) +
                         " sets 'steps'; in a tune file the rungs decide the steps");
      }
    }
    if (!s.baseline) {
      ++competitors;
    } else if (t.baseline >= 0) {
      throw ParamError(where + ": the grid has two no-boundary settings; a tune needs one");
    } else {
      t.baseline = s.index;
    }
  }
  if (t.baseline < 0) {
    throw ParamError(where +
                     ": the grid has no 'boundary: none' block; a tune needs the "
                     "no-boundary baseline");
  }
  if (competitors == 0) throw ParamError(where + ": the grid has no setting with a boundary");
}

double MeanOf(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

}  // namespace

TuneFile ParseTuneText(const std::string& text, const std::string& name) {
  const std::string where = "tune file '" + name + "'";
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError(where + ": not YAML (" + std::string(e.what()) + ")");
  }
  if (!root.IsMap() || !root["tune"]) throw ParamError(where + ": no 'tune' section");
  ParseTrainSpec(text, where, true);  // the top level's own rules, duplicates included
  TuneFile t;
  ReadTuneSection(t, root["tune"], where);
  if (!root["sweep"]) root["sweep"] = YAML::Node(YAML::NodeType::Map);
  if (root["sweep"].IsMap() && root["sweep"]["seeds"]) {
    throw ParamError(where +
                     ": 'sweep.seeds' is not used by a tune; give 'tune.search_seeds' "
                     "and 'tune.heldout_seeds'");
  }
  // The sweep's own reader, with the search seeds as its seeds.
  YAML::Node sweep_root = YAML::Clone(root);
  sweep_root.remove("tune");
  if (sweep_root["sweep"].IsMap()) sweep_root["sweep"]["seeds"] = t.search_seeds;
  YAML::Emitter out;
  out << sweep_root;
  t.sweep = sweep::ParseSweepText(out.c_str(), name);
  t.sweep.path = name;
  if (!t.threshold) t.threshold = t.sweep.threshold;
  t.steps = std::stoll(t.sweep.base.scalars.at("steps"));
  CheckTune(t, where);
  CheckGrid(t, where);
  return t;
}

TuneFile LoadTuneFile(const std::filesystem::path& file) {
  const std::string text = ReadTextFile(file, "tune file '" + file.string() + "'");
  return ParseTuneText(text, file.string());
}

sweep::SweepFile StageSweep(const TuneFile& tune, const std::vector<int>& settings,
                            std::int64_t steps, const std::vector<std::uint64_t>& seeds) {
  sweep::SweepFile s;
  s.path = tune.sweep.path;
  s.base = tune.sweep.base;
  s.base.scalars["steps"] = std::to_string(steps);
  s.seeds = seeds;
  s.threshold = tune.threshold;
  for (int i : settings) {
    sweep::Setting setting = tune.sweep.settings.at(static_cast<std::size_t>(i));
    // A sweep's runs name their setting by its place in the sweep.
    setting.index = static_cast<int>(s.settings.size());
    setting.config.scalars["steps"] = std::to_string(steps);
    setting.id = sweep::ConfigId(setting.config, std::nullopt);
    s.settings.push_back(std::move(setting));
  }
  return s;
}

std::vector<int> StageOrigins(const TuneFile& tune, const sweep::SweepFile& stage) {
  std::vector<int> origins;
  for (const auto& s : stage.settings) {
    int origin = -1;
    for (const auto& t : tune.sweep.settings) {
      sweep::ResolvedConfig c = t.config;
      c.scalars["steps"] = s.config.scalars.at("steps");
      if (sweep::ConfigId(c, std::nullopt) == s.id) origin = t.index;
    }
    if (origin < 0) throw Error("tune: the stage setting '" + s.label + "' is not in the grid");
    origins.push_back(origin);
  }
  return origins;
}

sweep::SweepFile RungSweep(const TuneFile& tune, std::size_t r, const std::vector<int>& settings) {
  const Rung& rung = tune.rungs.at(r);
  const std::vector<std::uint64_t> seeds(
      tune.search_seeds.begin(),
      tune.search_seeds.begin() + static_cast<std::ptrdiff_t>(rung.seeds));
  return StageSweep(tune, settings, rung.steps, seeds);
}

sweep::SweepFile HeldoutSweep(const TuneFile& tune, const std::vector<int>& finalists) {
  std::vector<int> settings = finalists;
  if (std::find(settings.begin(), settings.end(), tune.baseline) == settings.end()) {
    settings.push_back(tune.baseline);
  }
  return StageSweep(tune, settings, tune.steps, tune.heldout_seeds);
}

StageResult ReadStage(const sweep::SweepFile& stage, const std::filesystem::path& dir,
                      double threshold) {
  StageResult result;
  result.metrics.resize(stage.settings.size());
  result.total = stage.run_count();
  for (std::size_t i = 0; i < stage.run_count(); ++i) {
    const sweep::Run run = stage.RunAt(i);
    const sweep::Setting& s = stage.settings[static_cast<std::size_t>(run.setting)];
    const RunFolder folder(dir / s.env() / run.id);
    if (!folder.IsDone()) continue;
    ++result.finished;
    const double steps = std::stod(s.config.scalars.at("steps"));
    result.metrics[static_cast<std::size_t>(run.setting)].push_back(
        ComputeRunMetrics(folder.ReadEval(), folder.ReadEpisodes(), steps, threshold));
  }
  return result;
}

std::optional<double> StageThreshold(const TuneFile& tune, const sweep::SweepFile& stage,
                                     const std::filesystem::path& dir) {
  if (tune.threshold) return tune.threshold;
  for (std::size_t i = 0; i < stage.run_count(); ++i) {
    const sweep::Run run = stage.RunAt(i);
    const RunFolder folder(dir / stage.settings[static_cast<std::size_t>(run.setting)].env() /
                           run.id);
    if (folder.IsDone() && folder.HasSummary()) return folder.ReadSummary().threshold;
  }
  return std::nullopt;
}

double Score(Objective objective, const std::vector<RunMetrics>& runs, std::int64_t steps,
             double unreached_factor) {
  std::vector<double> v;
  for (const auto& m : runs) {
    if (objective == Objective::kAuc) {
      v.push_back(std::isfinite(m.auc) ? m.auc : -kInf);
    } else {
      v.push_back(m.steps_to_threshold.value_or(unreached_factor * static_cast<double>(steps)));
    }
  }
  return MeanOf(v);
}

std::size_t KeepCount(const Rung& rung, std::size_t competitors) {
  std::size_t k = rung.keep_count ? static_cast<std::size_t>(rung.keep)
                                  : static_cast<std::size_t>(std::ceil(
                                        rung.keep * static_cast<double>(competitors) - 1e-9));
  return std::clamp<std::size_t>(k, 1, std::max<std::size_t>(competitors, 1));
}

std::vector<SettingScore> RankStage(const TuneFile& tune, const sweep::SweepFile& stage,
                                    const StageResult& result, std::int64_t steps,
                                    std::size_t keep) {
  std::vector<SettingScore> scores;
  const bool lower = tune.objective == Objective::kSteps;
  const Objective other = lower ? Objective::kAuc : Objective::kSteps;  // the tie-break's
  const std::vector<int> origins = StageOrigins(tune, stage);
  for (std::size_t i = 0; i < stage.settings.size(); ++i) {
    const sweep::Setting& s = stage.settings[i];
    SettingScore sc;
    sc.setting = origins[i];
    sc.label = s.label;
    sc.baseline = s.baseline;
    sc.seeds = static_cast<int>(result.metrics[i].size());
    for (const auto& m : result.metrics[i]) sc.reached += m.steps_to_threshold ? 1 : 0;
    sc.score = Score(tune.objective, result.metrics[i], steps, tune.unreached_factor);
    sc.tiebreak = Score(other, result.metrics[i], steps, tune.unreached_factor);
    scores.push_back(sc);
  }
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (!scores[i].baseline) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double x = scores[a].score, y = scores[b].score;
    if (x != y) return lower ? x < y : x > y;
    const double u = scores[a].tiebreak, v = scores[b].tiebreak;  // the other objective
    if (u != v) return lower ? u > v : u < v;
    return scores[a].setting < scores[b].setting;  // then setting order
  });
  for (std::size_t r = 0; r < order.size(); ++r) {
    scores[order[r]].rank = static_cast<int>(r + 1);
    scores[order[r]].kept = r < keep;
  }
  return scores;
}

std::vector<int> Kept(const std::vector<SettingScore>& ranked) {
  std::vector<const SettingScore*> kept;
  for (const auto& s : ranked) {
    if (s.kept) kept.push_back(&s);
  }
  std::sort(kept.begin(), kept.end(), [](auto* a, auto* b) { return a->rank < b->rank; });
  std::vector<int> out;
  for (auto* s : kept) out.push_back(s->setting);
  for (const auto& s : ranked) {
    if (s.baseline) out.push_back(s.setting);
  }
  return out;
}

std::string TestVerdict(const RatioTest& t, double p, int seeds, int base_seeds, bool reached,
                        bool base_reached, double alpha) {
  if (!base_reached) return "baseline not reached";
  if (!reached) return "not reached";
  if (seeds < static_cast<int>(kMinSeedsForVerdict) ||
      base_seeds < static_cast<int>(kMinSeedsForVerdict)) {
    return "too few seeds (" + std::to_string(seeds) + " and " + std::to_string(base_seeds) +
           "; a verdict needs " + std::to_string(kMinSeedsForVerdict) + " each)";
  }
  if (p <= alpha && t.ratio.value < 1) return "faster";
  if (p <= alpha && t.ratio.value > 1) return "slower";
  return "no clear difference";
}

namespace {

std::vector<double> StepsOf(const std::vector<RunMetrics>& runs) {
  std::vector<double> v;
  for (const auto& m : runs) v.push_back(m.steps_to_threshold.value_or(kInf));
  return v;
}

HeldoutRow MakeRow(const sweep::Setting& s, int origin, const std::vector<RunMetrics>& runs) {
  HeldoutRow row;
  row.setting = origin;
  row.label = s.label;
  row.baseline = s.baseline;
  row.seeds = static_cast<int>(runs.size());
  std::vector<double> falls, auc;
  for (const auto& m : runs) {
    row.reached += m.steps_to_threshold ? 1 : 0;
    falls.push_back(m.falls_to_threshold);
    auc.push_back(m.auc);
  }
  auto seed_of = [&](const char* what) { return Fnv1a64(s.env() + "/" + s.id + "/" + what); };
  row.steps = BootstrapMedian(StepsOf(runs), seed_of("steps"));
  row.falls_to_threshold = BootstrapMedian(falls, seed_of("falls_to_threshold"));
  row.auc = BootstrapMedian(auc, seed_of("auc"));
  return row;
}

}  // namespace

std::vector<HeldoutRow> HeldoutVerdicts(const TuneFile& tune, const sweep::SweepFile& stage,
                                        const StageResult& result) {
  std::vector<HeldoutRow> rows;
  std::size_t base = 0;
  const std::vector<int> origins = StageOrigins(tune, stage);
  for (std::size_t i = 0; i < stage.settings.size(); ++i) {
    rows.push_back(MakeRow(stage.settings[i], origins[i], result.metrics[i]));
    if (origins[i] == tune.baseline) base = i;
  }
  const std::vector<double> base_steps = StepsOf(result.metrics[base]);
  std::vector<double> p;
  std::vector<std::size_t> compared;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i == base) continue;
    const sweep::Setting& s = stage.settings[i];
    rows[i].pick = compared.empty();
    rows[i].test = BootstrapRatioTest(StepsOf(result.metrics[i]), base_steps,
                                      Fnv1a64(s.env() + "/" + s.id + "/ratio"));
    p.push_back(rows[i].test.p);
    compared.push_back(i);
  }
  const std::vector<double> holm = HolmAdjust(p);
  const HeldoutRow& b = rows[base];
  for (std::size_t k = 0; k < compared.size(); ++k) {
    HeldoutRow& r = rows[compared[k]];
    r.p_holm = holm[k];
    const bool reached = !std::isinf(r.steps.value), base_reached = !std::isinf(b.steps.value);
    r.verdict = TestVerdict(r.test, r.p_holm, r.seeds, b.seeds, reached, base_reached);
    if (r.pick)
      r.verdict_own = TestVerdict(r.test, r.test.p, r.seeds, b.seeds, reached, base_reached);
  }
  return rows;
}

std::string WinnerSweepYaml(const TuneFile& tune, int winner, std::optional<double> threshold) {
  const sweep::Setting& w = tune.sweep.settings.at(static_cast<std::size_t>(winner));
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "sweep" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "seeds" << YAML::Value << YAML::Flow << tune.heldout_seeds;
  if (threshold) out << YAML::Key << "threshold" << YAML::Value << FormatDouble(*threshold);
  out << YAML::Key << "grid" << YAML::Value << YAML::BeginSeq;
  out << YAML::BeginMap << YAML::Key << "boundary" << YAML::Value << "none" << YAML::EndMap;
  out << YAML::BeginMap;
  for (const auto& [k, v] : w.assignments) out << YAML::Key << k << YAML::Value << v;
  out << YAML::EndMap << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  return "# The winner of the tune '" + tune.sweep.path.string() + "' ('" + w.label +
         "') against no boundary, on the tune's held-out seeds.\n" +
         TrainSpecYaml(tune.sweep.base) + out.c_str() + "\n";
}

}  // namespace spotter::tune
