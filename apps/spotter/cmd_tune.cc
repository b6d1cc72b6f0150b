// spotter tune FILE.yaml [--jobs N] [--shard I/N] [--out DIR] [--run-timeout SECONDS] [--list]
//
// Successive halving over a sweep file's grid (its `tune:` section: the objective, the rungs,
// the search and held-out seeds), then the finalists and the no-boundary baseline on held-out
// seeds with bootstrap ratio intervals and a Holm correction. Each stage is a sweep (the same
// run folders, names, locks and child processes as `spotter sweep`) in DIR/rung-K and
// DIR/heldout, so rerunning the command after a kill resumes where it stopped. The logic is in
// spotter/tune.h; this file runs the stages and prints. See docs/sweeps.md, "Tune".
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli.h"
#include "spotter/format.h"
#include "spotter/io.h"
#include "spotter/run_folder.h"
#include "spotter/tune.h"

namespace spotter::cli {
namespace {

namespace fs = std::filesystem;
using tune::HeldoutRow;
using tune::SettingScore;
using tune::TuneFile;

/// One finished rung: its stage, its scores.
struct RungRecord {
  tune::Rung rung;
  int digits = 0;  ///< Of the score: 0 for steps, 1 for AUC.
  sweep::SweepFile stage;
  std::vector<SettingScore> scores;
  std::size_t keep = 0;
};

struct TuneResult {
  std::vector<RungRecord> rungs;
  sweep::SweepFile heldout;
  std::vector<HeldoutRow> rows;
  double threshold = 0;
};

std::vector<int> AllSettings(const TuneFile& t) {
  std::vector<int> all;
  for (const auto& s : t.sweep.settings) all.push_back(s.index);
  return all;
}

fs::path RungDir(const fs::path& out, std::size_t r) {
  return out / ("rung-" + std::to_string(r + 1));
}
fs::path HeldoutDir(const fs::path& out) { return out / "heldout"; }

std::string SeedsText(const std::vector<std::uint64_t>& seeds) {
  bool range = seeds.size() > 2;
  for (std::size_t k = 1; k < seeds.size(); ++k) range = range && seeds[k] == seeds[k - 1] + 1;
  if (range) return std::to_string(seeds.front()) + ".." + std::to_string(seeds.back());
  std::string s;
  for (auto v : seeds) s += (s.empty() ? "" : ", ") + std::to_string(v);
  return s;
}

/// Runs a stage's slice; with other shards, waits until every run of the stage is finished
/// (their DONE markers), since the next stage is chosen from all of them.
int RunStage(const Registry& registry, const sweep::SweepFile& stage, const fs::path& dir,
             SweepOptions o) {
  o.out = dir.string();
  const int code = ExecuteSweep(registry, stage, o);
  if (code != 0) return code;
  auto unfinished = [&] {
    std::size_t n = 0;
    for (std::size_t i = 0; i < stage.run_count(); ++i) {
      const sweep::Run r = stage.RunAt(i);
      n +=
          RunFolder(dir / stage.settings[static_cast<std::size_t>(r.setting)].env() / r.id).IsDone()
              ? 0
              : 1;
    }
    return n;
  };
  bool said = false;
  for (std::size_t n = unfinished(); n > 0; n = unfinished()) {
    if (!said) {
      std::cerr << "tune: " << dir.string() << ": waiting for " << n
                << " runs of other shards to finish (start every shard)\n";
      said = true;
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  return 0;
}

double ThresholdOf(const TuneFile& t, const sweep::SweepFile& stage, const fs::path& dir) {
  const auto th = tune::StageThreshold(t, stage, dir);
  if (!th) throw Error("tune: no threshold for '" + dir.string() + "' (give tune.threshold)");
  return *th;
}

void SayRung(std::size_t r, const RungRecord& rec) {
  std::cout << "tune rung " << r + 1 << " (" << rec.rung.steps << " steps x " << rec.rung.seeds
            << " seeds): kept " << rec.keep << ":";
  for (int setting : tune::Kept(rec.scores)) {  // in rank order, the baseline last
    for (const auto& s : rec.scores) {
      if (s.setting == setting && s.kept) {
        std::cout << " '" << s.label << "' (" << TableNumber(s.score, rec.digits) << ")";
      }
    }
  }
  std::cout << '\n';
}

/// The rungs, each from the survivors of the one before; the finalists in rank order.
int RunRungs(const Registry& registry, const TuneFile& t, const SweepOptions& o, TuneResult& result,
             std::vector<int>& finalists) {
  std::vector<int> settings = AllSettings(t);
  for (std::size_t r = 0; r < t.rungs.size(); ++r) {
    RungRecord rec{t.rungs[r],
                   t.objective == tune::Objective::kAuc ? 1 : 0,
                   tune::RungSweep(t, r, settings),
                   {},
                   0};
    const fs::path dir = RungDir(o.out, r);
    if (const int code = RunStage(registry, rec.stage, dir, o); code != 0) return code;
    const double th = ThresholdOf(t, rec.stage, dir);
    const std::size_t competitors = rec.stage.settings.size() - 1;
    const bool last = r + 1 == t.rungs.size();
    rec.keep = last ? std::min(t.finalists, competitors) : tune::KeepCount(rec.rung, competitors);
    rec.scores = tune::RankStage(t, rec.stage, tune::ReadStage(rec.stage, dir, th), rec.rung.steps,
                                 rec.keep);
    settings = tune::Kept(rec.scores);
    SayRung(r, rec);
    result.rungs.push_back(std::move(rec));
  }
  settings.pop_back();  // the baseline: HeldoutSweep adds it
  finalists = settings;
  return 0;
}

// ---- tune.md, tune.csv, winner.yaml

std::string ObjectiveText(const TuneFile& t, double threshold) {
  const std::string auc = "AUC (mean evaluation return over the run, unguarded evaluation";
  const std::string steps =
      "steps to " + FormatDouble(threshold) +
      " on the unguarded evaluation, the mean over seeds; a run not reaching it counts as " +
      FormatDouble(t.unreached_factor) + " x its rung's steps";
  if (t.objective == tune::Objective::kAuc) {
    return auc + "; higher is better). Equal scores: the lower " + steps +
           " (the tie-break column), then the grid's order";
  }
  return steps + " (lower is better). Equal scores: the higher " + auc +
         ", the tie-break column), then the grid's order";
}

void RungMarkdown(std::ostringstream& md, std::size_t r, const RungRecord& rec) {
  md << "## Rung " << r + 1 << ": " << rec.rung.steps << " steps x " << rec.rung.seeds << " seeds, "
     << rec.stage.settings.size() - 1 << (rec.stage.settings.size() == 2 ? " setting" : " settings")
     << " and the baseline; kept " << rec.keep
     << "\n\n| rank | setting | seeds | reached | score | tie-break | kept |\n"
     << "|---|---|---|---|---|---|---|\n";
  std::vector<const SettingScore*> order;
  for (const auto& s : rec.scores) order.push_back(&s);
  std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) {
    return (a->baseline ? 1 << 30 : a->rank) < (b->baseline ? 1 << 30 : b->rank);
  });
  for (const SettingScore* s : order) {
    md << "| " << (s->baseline ? std::string("–") : std::to_string(s->rank)) << " | " << s->label
       << " | " << s->seeds << " | " << s->reached << "/" << s->seeds << " | "
       << TableNumber(s->score, rec.digits) << " | " << TableNumber(s->tiebreak, 1 - rec.digits)
       << " | "
       << (s->baseline ? "reference"
           : s->kept   ? "yes"
                       : "no")
       << " |\n";
  }
  md << '\n';
}

std::string PValue(double p) { return p < 0.0001 ? "< 0.0001" : TableNumber(p, 4); }

void HeldoutMarkdown(std::ostringstream& md, const TuneResult& res) {
  md << "## Held-out: " << res.heldout.base.scalars.at("steps") << " steps x "
     << res.heldout.seeds.size() << " seeds (" << SeedsText(res.heldout.seeds)
     << ", never used in the search)\n\n"
     << "| setting | seeds | reached | steps to threshold | ratio to no boundary | p | Holm p | "
        "verdict (Holm) | falls to threshold | AUC |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  const HeldoutRow* pick = nullptr;
  for (const HeldoutRow& r : res.rows) {
    if (r.pick) pick = &r;
    md << "| " << r.label << (r.pick ? " (tune's pick)" : "") << " | " << r.seeds << " | "
       << r.reached << "/" << r.seeds << " | " << WithInterval(r.steps, 0, true) << " | "
       << RatioWithInterval(r.test.ratio, !r.baseline) << " | "
       << (r.baseline ? "–" : PValue(r.test.p)) << " | " << (r.baseline ? "–" : PValue(r.p_holm))
       << " | " << (r.baseline ? "baseline" : r.verdict) << " | "
       << WithInterval(r.falls_to_threshold, 0, true) << " | " << WithInterval(r.auc, 1, true)
       << " |\n";
  }
  if (pick != nullptr) {
    md << "\n### The pre-declared comparison\n\nTune's pick, '" << pick->label
       << "' (the best setting of the last rung), against no boundary, alone: ratio "
       << RatioWithInterval(pick->test.ratio, true) << ", p " << PValue(pick->test.p) << ": **"
       << pick->verdict_own << "**.\n";
  }
}

std::string TuneMarkdown(const TuneFile& t, const TuneResult& res, const std::string& figure) {
  std::ostringstream md;
  md << "# Tune: " << t.sweep.path.string() << "\n\nObjective: " << ObjectiveText(t, res.threshold)
     << ". Search seeds: " << SeedsText(t.search_seeds)
     << "; held-out seeds: " << SeedsText(t.heldout_seeds)
     << ". The baseline (no boundary) runs in every rung as the reference and goes to the "
        "held-out stage whatever its score; a survivor is restarted at the next rung's budget, "
        "not resumed. Held-out verdicts: bootstrap ratio of the median steps to threshold, a "
        "two-sided bootstrap p-value, Holm-corrected over the finalists' comparisons against "
        "the baseline ("
     << res.rows.size() - 1 << "; faster or slower at Holm p <= 0.05).\n\n";
  for (std::size_t r = 0; r < res.rungs.size(); ++r) RungMarkdown(md, r, res.rungs[r]);
  HeldoutMarkdown(md, res);
  if (!figure.empty()) md << "\n![held-out learning curves](" << figure << ")\n";
  md << "\n`winner.yaml`: the pick against no boundary as a sweep file (`spotter sweep "
        "winner.yaml --out DIR/heldout` finds its runs done). `report/`: `spotter report` of "
        "the held-out runs.\n";
  return md.str();
}

std::string Csv(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return FormatDouble(v);
}

std::string CsvQuoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string TuneCsv(const TuneResult& res) {
  std::ostringstream csv;
  csv << "stage,steps,seeds,setting,setting_id,baseline,rank,kept,reached,score,"
         "steps_to_threshold,steps_low,steps_high,ratio,ratio_low,ratio_high,ratio_undefined,"
         "p,p_holm,verdict,pick,falls_to_threshold,falls_low,falls_high,tiebreak\n";
  for (std::size_t r = 0; r < res.rungs.size(); ++r) {
    const RungRecord& rec = res.rungs[r];
    for (std::size_t i = 0; i < rec.scores.size(); ++i) {
      const SettingScore& s = rec.scores[i];
      csv << "rung-" << r + 1 << ',' << rec.rung.steps << ',' << s.seeds << ','
          << CsvQuoted(s.label) << ',' << rec.stage.settings[i].id << ',' << (s.baseline ? 1 : 0)
          << ',' << (s.baseline ? "" : std::to_string(s.rank)) << ',' << (s.kept ? 1 : 0) << ','
          << s.reached << ',' << Csv(s.score) << std::string(15, ',') << Csv(s.tiebreak) << '\n';
    }
  }
  for (std::size_t i = 0; i < res.rows.size(); ++i) {
    const HeldoutRow& h = res.rows[i];
    const Estimate& q = h.test.ratio;
    const bool b = h.baseline;
    csv << "heldout," << res.heldout.base.scalars.at("steps") << ',' << h.seeds << ','
        << CsvQuoted(h.label) << ',' << res.heldout.settings[i].id << ',' << (b ? 1 : 0) << ",,,"
        << h.reached << ",," << Csv(h.steps.value) << ',' << Csv(h.steps.low) << ','
        << Csv(h.steps.high) << ','
        << (b ? ",,,"
              : Csv(q.value) + "," + Csv(q.low) + "," + Csv(q.high) + "," + Csv(q.undefined))
        << ',' << (b ? "," : Csv(h.test.p) + "," + Csv(h.p_holm)) << ','
        << CsvQuoted(b ? "baseline" : h.verdict) << ',' << (h.pick ? 1 : 0) << ','
        << Csv(h.falls_to_threshold.value) << ',' << Csv(h.falls_to_threshold.low) << ','
        << Csv(h.falls_to_threshold.high) << ",\n";
  }
  return csv.str();
}

/// The learning curves of the held-out runs: `spotter report` of the held-out folder into
/// DIR/report, its figure copied to DIR/tune.png. The figure's name, or "" if none was drawn.
std::string Figure(const TuneFile& t, const fs::path& out, double threshold) {
  const fs::path report = out / "report";
  std::ostringstream th;
  th << FormatDouble(threshold);
  const int code = RunReport(
      {HeldoutDir(out).string(), "--out", report.string(), "--threshold", th.str(), "--html"});
  std::string env = t.sweep.base.scalars.at("env");
  for (char& c : env) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  }
  const fs::path png = report / (env + ".png");
  std::error_code ec;
  if (code != 0 || !fs::exists(png)) return "";
  fs::copy_file(png, out / "tune.png.tmp", fs::copy_options::overwrite_existing, ec);
  if (!ec) fs::rename(out / "tune.png.tmp", out / "tune.png", ec);
  return ec ? "" : "tune.png";
}

void WriteOutputs(const TuneFile& t, const TuneResult& res, const fs::path& out) {
  const std::string figure = Figure(t, out, res.threshold);
  int pick = -1;
  for (const auto& r : res.rows) {
    if (r.pick) pick = r.setting;
  }
  WriteFileAtomic(out / "tune.csv", TuneCsv(res));
  WriteFileAtomic(out / "winner.yaml", tune::WinnerSweepYaml(t, pick, res.threshold));
  WriteFileAtomic(out / "tune.md", TuneMarkdown(t, res, figure));
  std::cout << "tune " << out.string() << ": tune.md, tune.csv, winner.yaml"
            << (figure.empty() ? " (no figure: see report/)" : ", tune.png") << '\n';
  for (const auto& r : res.rows) {
    if (r.pick) {
      std::cout << "tune's pick: '" << r.label << "': ratio to no boundary "
                << RatioWithInterval(r.test.ratio, true) << " on " << r.seeds
                << " held-out seeds: " << r.verdict_own << " (alone), " << r.verdict << " (Holm)\n";
    }
  }
}

// ---- the command

/// --list: the plan, and the runs of the first rung (the later stages depend on its results).
void ListPlan(const TuneFile& t, const sweep::Shard& shard) {
  std::size_t n = t.sweep.settings.size() - 1;
  for (std::size_t r = 0; r < t.rungs.size(); ++r) {
    const bool last = r + 1 == t.rungs.size();
    const std::size_t keep = last ? std::min(t.finalists, n) : tune::KeepCount(t.rungs[r], n);
    std::cout << "# rung " << r + 1 << ": " << n << " settings and the baseline x "
              << t.rungs[r].seeds << " seeds at " << t.rungs[r].steps << " steps; keeps " << keep
              << '\n';
    n = keep;
  }
  std::cout << "# held-out: " << n << " finalists and the baseline x " << t.heldout_seeds.size()
            << " seeds at " << t.steps << " steps\n# rung 1's runs:\n";
  const sweep::SweepFile stage = tune::RungSweep(t, 0, AllSettings(t));
  for (std::size_t i = 0; i < stage.run_count(); ++i) {
    const sweep::Run r = stage.RunAt(i);
    const sweep::Setting& s = stage.settings[static_cast<std::size_t>(r.setting)];
    std::cout << r.index << '\t' << (r.index % shard.count) << '/' << shard.count << '\t' << s.env()
              << '\t' << r.id << '\t' << r.seed << '\t' << s.label << '\n';
  }
}

po::options_description TuneDescription(SweepOptions& o) {
  po::options_description desc("options");
  desc.add_options()("file", po::value(&o.file), "tune file (positional)")(
      "jobs,j", po::value(&o.jobs)->default_value(1), "runs at a time, each its own process")(
      "shard", po::value(&o.shard_text),
      "run slice I/N of each stage only (default: the MPI rank and the Slurm array task, if any)")(
      "out", po::value(&o.out), "output folder (default tunes/NAME, NAME the file's stem)")(
      "run-timeout", po::value(&o.run_timeout),
      "SECONDS a run attempt may take (as spotter sweep --run-timeout)")(
      "list", po::bool_switch(&o.list),
      "check every setting, print the plan and the first rung's runs, and exit");
  AddCommonOptions(desc, o.common);
  return desc;
}

}  // namespace

int RunTune(const std::vector<std::string>& args) {
  SweepOptions o;
  const po::options_description desc = TuneDescription(o);
  po::positional_options_description positional;
  positional.add("file", 1);
  po::variables_map vm;
  if (Parse(args, desc,
            "usage: spotter tune FILE.yaml [--jobs N] [--shard I/N] [--out DIR] "
            "[--run-timeout SECONDS] [--list]",
            vm, &positional)) {
    return 0;
  }
  if (o.file.empty()) throw UsageError("no tune file given; usage: spotter tune FILE.yaml");
  if (o.jobs < 1 || o.jobs > 1024) {
    throw UsageError("--jobs " + std::to_string(o.jobs) + " is out of range; allowed: 1 to 1024");
  }
  if (vm.count("run-timeout") && !(o.run_timeout > 0)) {
    throw UsageError("--run-timeout must be more than 0 seconds");
  }
  const TuneFile t = tune::LoadTuneFile(o.file);
  if (o.out.empty()) o.out = "tunes/" + fs::path(o.file).stem().string();
  auto registry = LoadRegistry(o.common, std::cerr);
  // Every setting at every budget, before anything runs (and before a plan is listed).
  for (std::size_t r = 0; r < t.rungs.size(); ++r) {
    ValidateSweep(*registry, tune::RungSweep(t, r, AllSettings(t)));
  }
  ValidateSweep(*registry, tune::StageSweep(t, AllSettings(t), t.steps, t.heldout_seeds));
  if (o.list) {
    ListPlan(t, SweepShard(o));
    return 0;
  }
  TuneResult res;
  std::vector<int> finalists;
  if (const int code = RunRungs(*registry, t, o, res, finalists); code != 0) return code;
  res.heldout = tune::HeldoutSweep(t, finalists);
  if (const int code = RunStage(*registry, res.heldout, HeldoutDir(o.out), o); code != 0) {
    return code;
  }
  res.threshold = ThresholdOf(t, res.heldout, HeldoutDir(o.out));
  res.rows = tune::HeldoutVerdicts(t, res.heldout,
                                   tune::ReadStage(res.heldout, HeldoutDir(o.out), res.threshold));
  WriteOutputs(t, res, o.out);
  return 0;
}

}  // namespace spotter::cli
