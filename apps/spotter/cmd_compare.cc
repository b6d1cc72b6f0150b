// spotter compare RUN... [--threshold [ENV=]VALUE]... [--mixed]: a table of finished runs,
// grouped by setting (everything in config.json but the seed, threads and files), labelled by
// the parameters that differ between the groups, with each group's median steps to the
// threshold, its ratio to the group without boundary, and its falls (terminated training
// episodes) to the threshold and over the run. The quick look; sweeps get a full
// report. The numbers come from the experiment library (spotter/experiment.h), as the report's.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "spotter/experiment.h"
#include "spotter/format.h"

namespace spotter::cli {
namespace {

std::string Round(double v, double scale) { return FormatDouble(std::round(v * scale) / scale); }

void PrintDiffering(const Experiment& x) {
  if (x.groups.size() < 2) {
    std::cout << "one setting: the runs differ only in seed, threads and files\n";
    return;
  }
  std::cout << "settings differ in:";
  for (std::size_t k = 0; k < x.differing.size(); ++k) {
    std::cout << (k ? ", " : " ") << x.differing[k];
  }
  std::cout << "\n\n";
}

void PrintRuns(const Experiment& x, int width) {
  std::cout << std::left << std::setw(width) << column::kSetting.heading << std::setw(6) << "seed"
            << std::setw(20) << column::kSteps.heading << std::setw(19) << column::kFinal.heading
            << std::setw(10) << "wall s" << std::setw(14) << "env steps/s" << std::setw(30)
            << column::kEarly.heading << std::setw(20) << column::kFallsToThreshold.heading
            << column::kFalls.heading << '\n';
  for (const SettingGroup& g : x.groups) {
    for (std::size_t k = 0; k < g.runs.size(); ++k) {
      const ExperimentRun& r = *g.runs[k];
      const RunMetrics& m = g.metrics[k];
      std::cout << std::left << std::setw(width) << g.label << std::setw(6) << r.record.seed
                << std::setw(20)
                << (m.steps_to_threshold ? FormatDouble(*m.steps_to_threshold) : "not reached")
                << std::setw(19) << TableNumber(m.final_return, 1) << std::setw(10)
                << Round(r.summary.wall_seconds, 100) << std::setw(14)
                << Round(r.summary.steps_per_second, 1) << std::setw(30)
                << TableNumber(m.contacts_early, 2) << std::setw(20)
                << TableNumber(m.falls_to_threshold, 0) << TableNumber(m.falls, 0) << '\n';
    }
  }
}

/// Per env: the threshold, then per setting the median over seeds (a run that never reached the
/// threshold counts as +inf) and the ratio to its no-boundary setting.
void PrintMedians(const Experiment& x, int width) {
  for (const auto& env : x.Envs()) {
    const Threshold& t = x.thresholds.at(env);
    std::cout << '\n'
              << env << ": threshold " << (t.value ? FormatDouble(*t.value) : "none") << " ("
              << t.source << "); median steps to it over seeds:\n";
    for (const SettingGroup* g : x.GroupsOf(env)) {
      std::vector<double> walls, rates;
      for (const auto* r : g->runs) {
        walls.push_back(r->summary.wall_seconds);
        rates.push_back(r->summary.steps_per_second);
      }
      std::cout << "  " << std::left << std::setw(width) << g->label
                << TableNumber(g->steps.value, 0) << "  (" << g->reached << "/" << g->runs.size()
                << " seeds reached it; median wall " << Round(Median(walls), 100) << " s, "
                << Round(Median(rates), 1) << " env steps/s)";
      if (g->has_ratio) {
        std::cout << "  " << column::kRatio.heading << " " << RatioWithInterval(g->ratio, true);
      }
      if (!g->baseline) std::cout << "  " << g->verdict;
      std::cout << "\n  " << std::setw(width) << "" << column::kFallsToThreshold.heading << " "
                << WithInterval(g->falls_to_threshold, 1, true) << ", " << column::kFalls.heading
                << " " << WithInterval(g->falls, 1, true) << '\n';
    }
  }
}

}  // namespace

int RunCompare(const std::vector<std::string>& args) {
  CommonOptions common;
  std::vector<std::string> runs, thresholds;
  CompareOptions options;
  po::options_description desc("options");
  desc.add_options()("run", po::value(&runs)->multitoken(), "run folders (positional)")(
      "threshold", po::value(&thresholds)->composing(),
      "[ENV=]VALUE: the return that counts as solved, instead of the env's in summary.json")(
      "mixed", po::bool_switch(&options.mixed),
      "allow runs whose env, agent or training differ: each setting is compared with the "
      "no-boundary runs of its own training");
  AddCommonOptions(desc, common);
  po::positional_options_description positional;
  positional.add("run", -1);
  po::variables_map vm;
  if (Parse(args, desc, "usage: spotter compare RUN... [--threshold [ENV=]VALUE]... [--mixed]", vm,
            &positional)) {
    return 0;
  }
  if (runs.empty()) throw UsageError("no run folders given; usage: spotter compare RUN...");
  options.threshold = ParseThresholds(thresholds);
  const Experiment x =
      LoadRunExperiment(std::vector<std::filesystem::path>(runs.begin(), runs.end()), options);

  for (const auto& w : x.warnings) std::cerr << "spotter compare: warning: " << w << '\n';
  std::size_t width = 12;
  for (const auto& g : x.groups) width = std::max(width, g.label.size());
  PrintDiffering(x);
  PrintRuns(x, static_cast<int>(width) + 2);
  PrintMedians(x, static_cast<int>(width) + 2);
  return 0;
}

}  // namespace spotter::cli
