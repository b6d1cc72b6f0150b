// spotter compare RUN... : a table of finished runs, grouped by setting (env, agent, boundary
// and its parameters), with each group's median steps to the env's threshold and its ratio to
// the group without boundary. The quick look; sweeps get a full report.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.h"
#include "spotter/format.h"

namespace spotter::cli {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

json Read(const fs::path& file) {
  std::ifstream in(file);
  if (!in)
    throw UsageError("'" + file.parent_path().string() + "' is not a finished run (no " +
                     file.filename().string() + ")");
  return json::parse(in);
}

struct RunRow {
  std::string path, setting;
  std::uint64_t seed = 0;
  std::optional<double> steps_to_threshold;
  double final_eval = 0, threshold = 0, early_contacts = 0, wall = 0, rate = 0;
  bool has_boundary = false;
};

/// "ring-angle limit=10.8 penalty=-10" (the values that differ from nothing else are shown).
std::string Setting(const json& config) {
  if (config["boundary"].is_null()) return "no boundary";
  std::string s = config["boundary"]["name"].get<std::string>();
  for (const char* key : {"limit", "low", "high", "penalty"}) {
    if (config["boundary"]["params"].contains(key)) {
      const auto& v = config["boundary"]["params"][key];
      s +=
          std::string(" ") + key + "=" + (v.is_number() ? FormatDouble(v.get<double>()) : v.dump());
    }
  }
  std::string names;
  for (const auto& i : config["interventions"]) {
    names += (names.empty() ? "" : ",") + i["name"].get<std::string>();
  }
  return s + " (" + names + ")";
}

/// Mean contacts per episode over the first tenth of the training's episodes.
double EarlyContacts(const fs::path& episodes) {
  std::ifstream in(episodes);
  std::string line;
  std::getline(in, line);
  std::vector<double> contacts;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (int i = 0; i < 6 && std::getline(row, cell, ','); ++i) {
    }
    contacts.push_back(std::stod(cell));
  }
  const std::size_t n = std::max<std::size_t>(1, contacts.size() / 10);
  double sum = 0;
  for (std::size_t i = 0; i < std::min(n, contacts.size()); ++i) sum += contacts[i];
  return contacts.empty() ? 0 : sum / std::min(n, contacts.size());
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int RunCompare(const std::vector<std::string>& args) {
  CommonOptions common;
  std::vector<std::string> runs;
  po::options_description desc("options");
  desc.add_options()("run", po::value(&runs)->multitoken(), "run folders (positional)");
  AddCommonOptions(desc, common);
  po::positional_options_description positional;
  positional.add("run", -1);
  po::variables_map vm;
  if (Parse(args, desc, "usage: spotter compare RUN...", vm, &positional)) return 0;
  if (runs.empty()) throw UsageError("no run folders given; usage: spotter compare RUN...");

  std::vector<RunRow> rows;
  for (const auto& run : runs) {
    const json summary = Read(fs::path(run) / "summary.json");
    const json config = Read(fs::path(run) / "config.json");
    RunRow r;
    r.path = run;
    r.setting = Setting(config);
    r.has_boundary = !config["boundary"].is_null();
    r.seed = config["seed"];
    if (!summary["steps_to_threshold"].is_null())
      r.steps_to_threshold = summary["steps_to_threshold"];
    r.final_eval =
        summary["final_eval_return"].is_null() ? NAN : summary["final_eval_return"].get<double>();
    r.threshold = summary["threshold"];
    r.wall = summary["wall_seconds"];
    r.rate = summary["steps_per_second"];
    r.early_contacts = EarlyContacts(fs::path(run) / "episodes.csv");
    rows.push_back(r);
  }

  std::size_t width = 12;
  for (const auto& r : rows) width = std::max(width, r.setting.size());
  std::cout << std::left << std::setw(static_cast<int>(width) + 2) << "setting" << std::setw(6)
            << "seed" << std::setw(18) << "steps to thresh." << std::setw(12) << "final eval"
            << std::setw(10) << "wall s" << std::setw(14) << "env steps/s"
            << "contacts/episode, first 10%\n";
  for (const auto& r : rows) {
    std::cout << std::left << std::setw(static_cast<int>(width) + 2) << r.setting << std::setw(6)
              << r.seed << std::setw(18)
              << (r.steps_to_threshold ? FormatDouble(*r.steps_to_threshold) : "not reached")
              << std::setw(12) << FormatDouble(std::round(r.final_eval * 10) / 10) << std::setw(10)
              << FormatDouble(std::round(r.wall * 100) / 100) << std::setw(14)
              << FormatDouble(std::round(r.rate))
              << FormatDouble(std::round(r.early_contacts * 100) / 100) << '\n';
  }

  // Per setting: the median over seeds, counting a run that never reached the threshold as
  // not reached (the median is then reported only if more than half reached it).
  std::map<std::string, std::vector<const RunRow*>> groups;
  for (const auto& r : rows) groups[r.setting].push_back(&r);
  std::optional<double> baseline;
  if (auto it = groups.find("no boundary"); it != groups.end()) {
    std::vector<double> v;
    for (const auto* r : it->second) v.push_back(r->steps_to_threshold.value_or(INFINITY));
    if (std::isfinite(Median(v))) baseline = Median(v);
  }
  std::cout << "\nmedian steps to the threshold (" << FormatDouble(rows[0].threshold)
            << ") over seeds:\n";
  for (const auto& [setting, group] : groups) {
    std::vector<double> v, walls, rates;
    int reached = 0;
    for (const auto* r : group) {
      v.push_back(r->steps_to_threshold.value_or(INFINITY));
      reached += r->steps_to_threshold ? 1 : 0;
      walls.push_back(r->wall);
      rates.push_back(r->rate);
    }
    const double m = Median(v);
    std::cout << "  " << std::left << std::setw(static_cast<int>(width) + 2) << setting
              << (std::isfinite(m) ? FormatDouble(m) : std::string("not reached")) << "  ("
              << reached << "/" << group.size() << " seeds reached it; median wall "
              << FormatDouble(std::round(Median(walls) * 100) / 100) << " s, "
              << FormatDouble(std::round(Median(rates))) << " env steps/s)";
    if (baseline && std::isfinite(m) && setting != "no boundary") {
      std::cout << "  ratio to no boundary " << FormatDouble(std::round(m / *baseline * 100) / 100);
    }
    std::cout << '\n';
  }
  return 0;
}

}  // namespace spotter::cli
