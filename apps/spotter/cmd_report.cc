// spotter report DIR... [--out DIR] [--threshold [ENV=]VALUE]...
//
// Merges the runs of sweep folders (from any number of shards and machines) and writes, per env
// and setting, medians over seeds with 95% bootstrap intervals of steps-to-threshold on the
// unguarded evaluation, area under the evaluation curve, final evaluation return, contacts per
// episode early and late in training, and the ratio of steps-to-threshold to the no-boundary
// baseline: report.md, report.csv, and PNG learning curves per env drawn with gnuplot. The
// definitions are in docs/sweeps.md.
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "cli.h"
#include "spotter/format.h"
#include "spotter/io.h"
#include "sweep.h"

extern char** environ;

namespace spotter::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using sweep::Estimate;

const double kInf = std::numeric_limits<double>::infinity();
/// Complete seeds a setting and its baseline each need before the report gives a verdict.
constexpr std::size_t kMinSeedsForVerdict = 3;

json ReadJsonFile(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read '" + file.string() + "'");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw Error("'" + file.string() + "' is not valid JSON: " + e.what());
  }
}

/// The rows of a CSV file as numbers, columns `cols` (0-based).
std::vector<std::vector<double>> ReadColumns(const fs::path& file, const std::vector<int>& cols) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read '" + file.string() + "'");
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  int max_col = *std::max_element(cols.begin(), cols.end());
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (static_cast<int>(cells.size()) <= max_col) {
      throw Error("'" + file.string() + "': a row has " + std::to_string(cells.size()) +
                  " cells, fewer than expected");
    }
    std::vector<double> row;
    for (int c : cols) {
      double v = 0;
      const std::string& t = cells[static_cast<std::size_t>(c)];
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (r.ec != std::errc()) throw Error("'" + file.string() + "': '" + t + "' is not a number");
      row.push_back(v);
    }
    rows.push_back(row);
  }
  return rows;
}

struct RunData {
  fs::path dir;
  json settings;
  bool complete = false;
  double total_steps = 0;
  std::optional<double> summary_threshold;
  std::vector<sweep::EvalPoint> eval;
  std::vector<sweep::EpisodePoint> episodes;
};

struct Group {
  std::string env, id, label, panel, base_key;
  int setting_index = 0;
  bool baseline = false;
  std::optional<double> file_threshold;
  std::vector<const RunData*> runs;  // complete runs
  int incomplete = 0;
  // Results.
  std::vector<sweep::RunMetrics> metrics;
  Estimate steps, auc, final_return, early, late, ratio;
  bool has_ratio = false;
  int reached = 0;
  std::string verdict;
  const Group* baseline_group = nullptr;
};

/// The configuration without seed, boundary and interventions: what a setting shares with its
/// no-boundary baseline.
std::string BaseKey(const json& config) {
  json c = config;
  c.erase("seed");
  c.erase("boundary");
  c.erase("intervention");
  if (c.contains("set")) {
    json sets = json::object();
    for (auto it = c["set"].begin(); it != c["set"].end(); ++it) {
      const std::string k = it.key();
      if (k.rfind("boundary.", 0) != 0 && k.rfind("intervention.", 0) != 0) sets[k] = it.value();
    }
    c["set"] = sets;
  }
  return c.dump();
}

std::string Num(double v, int digits) {
  if (std::isnan(v)) return "–";
  if (std::isinf(v)) return v > 0 ? "not reached" : "-inf";
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  std::string s = o.str();
  if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos)
    s = s[0] == '-' ? s.substr(1) : s;
  return s;
}

std::string WithInterval(const Estimate& e, int digits, bool show) {
  if (!show || std::isnan(e.value)) return "–";
  return Num(e.value, digits) + " [" + Num(e.low, digits) + ", " + Num(e.high, digits) + "]";
}

std::string CsvNum(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return FormatDouble(v);
}

std::string CsvText(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// A gnuplot single-quoted string.
std::string Quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string FileName(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  }
  return s;
}

/// Mean and standard deviation over runs of the eval return at each step of the first run
/// (other runs linearly interpolated, held flat past their ends), and the band: mean +- sd
/// clipped to the runs' range at that step (returns no run had are not drawn).
struct Curve {
  std::vector<double> step, mean, sd, low, high;
};
Curve MeanCurve(const std::vector<const RunData*>& runs) {
  Curve c;
  if (runs.empty() || runs[0]->eval.empty()) return c;
  for (const auto& p : runs[0]->eval) c.step.push_back(p.step);
  for (double x : c.step) {
    double sum = 0, sum2 = 0, lo = kInf, hi = -kInf;
    int n = 0;
    for (const auto* r : runs) {
      const auto& e = r->eval;
      if (e.empty()) continue;
      double y = e.back().mean_return;
      if (x <= e.front().step) {
        y = e.front().mean_return;
      } else {
        for (std::size_t k = 1; k < e.size(); ++k) {
          if (x <= e[k].step) {
            const double t = (x - e[k - 1].step) / (e[k].step - e[k - 1].step);
            y = e[k - 1].mean_return + t * (e[k].mean_return - e[k - 1].mean_return);
            break;
          }
        }
      }
      sum += y;
      sum2 += y * y;
      lo = std::min(lo, y);
      hi = std::max(hi, y);
      ++n;
    }
    const double mean = sum / n;
    const double sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : 0.0;
    c.mean.push_back(mean);
    c.sd.push_back(sd);
    c.low.push_back(std::max(mean - sd, lo));
    c.high.push_back(std::min(mean + sd, hi));
  }
  return c;
}

int RunGnuplot(const fs::path& script) {
  std::vector<std::string> argv = {"gnuplot", script.string()};
  std::vector<char*> a;
  for (auto& s : argv) a.push_back(s.data());
  a.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawnp(&pid, "gnuplot", nullptr, nullptr, a.data(), environ) != 0) return -1;
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int RunReport(const std::vector<std::string>& args) {
  CommonOptions common;
  std::vector<std::string> dirs, thresholds;
  std::string out;
  po::options_description desc("options");
  desc.add_options()("dir", po::value(&dirs)->multitoken(), "sweep folders (positional)")(
      "out", po::value(&out), "report folder (default reports/NAME, NAME the first folder's)")(
      "threshold", po::value(&thresholds)->composing(),
      "[ENV=]VALUE: the return that counts as solved, for ENV or every env (repeatable)");
  AddCommonOptions(desc, common);
  po::positional_options_description positional;
  positional.add("dir", -1);
  po::variables_map vm;
  if (Parse(args, desc, "usage: spotter report DIR... [--out DIR] [--threshold [ENV=]VALUE]...", vm,
            &positional)) {
    return 0;
  }
  if (dirs.empty()) throw UsageError("no sweep folders given; usage: spotter report DIR...");
  std::optional<double> threshold_all;
  std::map<std::string, double> threshold_env;
  for (const auto& t : thresholds) {
    const auto eq = t.find('=');
    const std::string value = eq == std::string::npos ? t : t.substr(eq + 1);
    double v = 0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
    if (r.ec != std::errc() || r.ptr != value.data() + value.size() || !std::isfinite(v) ||
        eq == 0) {
      throw UsageError("--threshold '" + t +
                       "' is not allowed; give VALUE or ENV=VALUE with a "
                       "finite number, e.g. 475 or cartpole=475");
    }
    if (eq == std::string::npos)
      threshold_all = v;
    else
      threshold_env[t.substr(0, eq)] = v;
  }
  if (out.empty()) {
    fs::path first = fs::path(dirs[0]).lexically_normal();
    if (first.filename().empty()) first = first.parent_path();
    out = "reports/" + first.filename().string();
  }

  // Every run folder (a settings.json) under every DIR; a run found twice counts once.
  std::vector<std::unique_ptr<RunData>> runs;
  std::set<std::string> seen;
  int duplicates = 0;
  for (const auto& d : dirs) {
    if (!fs::is_directory(d)) throw UsageError("'" + d + "' is not a folder");
    std::vector<fs::path> found;
    for (auto it = fs::recursive_directory_iterator(d); it != fs::recursive_directory_iterator();
         ++it) {
      if (it->is_directory() && it->path().filename() == "checkpoints") {
        it.disable_recursion_pending();
        continue;
      }
      if (it->path().filename() == "settings.json") found.push_back(it->path().parent_path());
    }
    std::sort(found.begin(), found.end());
    if (found.empty()) {
      throw UsageError("'" + d + "' holds no sweep runs (no settings.json below it)");
    }
    for (const auto& dir : found) {
      auto r = std::make_unique<RunData>();
      r->dir = dir;
      r->settings = ReadJsonFile(dir / "settings.json");
      const std::string id = r->settings.value("run_id", dir.filename().string());
      if (!seen.insert(id).second) {
        ++duplicates;
        continue;
      }
      r->complete = fs::exists(dir / "DONE");
      if (r->complete) {
        const json summary = ReadJsonFile(dir / "summary.json");
        r->total_steps = summary.value("steps", 0.0);
        if (summary.contains("threshold") && summary["threshold"].is_number()) {
          r->summary_threshold = summary["threshold"].get<double>();
        }
        for (const auto& row : ReadColumns(dir / "eval.csv", {0, 1})) {
          r->eval.push_back({row[0], row[1]});
        }
        for (const auto& row : ReadColumns(dir / "episodes.csv", {0, 5})) {
          r->episodes.push_back({row[0], row[1]});
        }
      }
      runs.push_back(std::move(r));
    }
  }

  // Groups by (env, setting).
  std::map<std::pair<std::string, std::string>, Group> groups;
  for (const auto& r : runs) {
    const json& s = r->settings;
    Group& g = groups[{s.at("env").get<std::string>(), s.at("setting_id").get<std::string>()}];
    if (g.id.empty()) {
      g.env = s.at("env");
      g.id = s.at("setting_id");
      g.label = s.at("setting");
      g.panel = s.value("panel", "");
      g.setting_index = s.value("setting_index", 0);
      g.baseline = s.value("baseline", false);
      g.base_key = BaseKey(s.at("config"));
      if (s.contains("threshold") && s["threshold"].is_number()) {
        g.file_threshold = s["threshold"].get<double>();
      }
    }
    if (r->complete)
      g.runs.push_back(r.get());
    else
      ++g.incomplete;
  }
  // Per env: the threshold and where it comes from.
  std::map<std::string, std::pair<std::optional<double>, std::string>> env_threshold;
  for (auto& [key, g] : groups) {
    if (env_threshold.count(g.env)) continue;
    std::optional<double> t;
    std::string source;
    if (threshold_env.count(g.env)) {
      t = threshold_env[g.env];
      source = "--threshold " + g.env + "=";
    } else if (threshold_all) {
      t = threshold_all;
      source = "--threshold";
    } else if (g.file_threshold) {
      t = g.file_threshold;
      source = "the sweep file's sweep.threshold";
    } else if (sweep::DefaultThreshold(g.env)) {
      t = sweep::DefaultThreshold(g.env);
      source = "the table of docs/sweeps.md (Gymnasium's reward_threshold)";
    } else {
      for (const auto& [k2, g2] : groups) {
        if (g2.env == g.env && !g2.runs.empty() && g2.runs[0]->summary_threshold) {
          t = g2.runs[0]->summary_threshold;
          source = "the env's reward_threshold in summary.json";
          break;
        }
      }
    }
    env_threshold[g.env] = {t, t ? source : "none: give --threshold"};
  }

  // Statistics.
  for (auto& [key, g] : groups) {
    const auto& th = env_threshold[g.env].first;
    std::vector<double> steps, auc, fin, early, late;
    for (const auto* r : g.runs) {
      const auto m =
          sweep::ComputeRunMetrics(r->eval, r->episodes, r->total_steps, th.value_or(kInf));
      g.metrics.push_back(m);
      steps.push_back(m.steps_to_threshold.value_or(kInf));
      g.reached += m.steps_to_threshold ? 1 : 0;
      auc.push_back(m.auc);
      fin.push_back(m.final_return);
      early.push_back(m.contacts_early);
      late.push_back(m.contacts_late);
    }
    auto seed_of = [&](const char* what) {
      return sweep::Fnv1a64(g.env + "/" + g.id + "/" + what);
    };
    g.steps = sweep::BootstrapMedian(steps, seed_of("steps"));
    g.auc = sweep::BootstrapMedian(auc, seed_of("auc"));
    g.final_return = sweep::BootstrapMedian(fin, seed_of("final"));
    g.early = sweep::BootstrapMedian(early, seed_of("early"));
    g.late = sweep::BootstrapMedian(late, seed_of("late"));
  }
  // Baselines and ratios.
  for (auto& [key, g] : groups) {
    if (g.baseline) continue;
    const Group* match = nullptr;
    int baselines = 0;
    const Group* only = nullptr;
    for (const auto& [k2, b] : groups) {
      if (b.env != g.env || !b.baseline) continue;
      ++baselines;
      only = &b;
      if (b.base_key == g.base_key) match = &b;
    }
    if (match == nullptr && baselines == 1) match = only;
    g.baseline_group = match;
    if (match == nullptr || match->runs.empty() || g.runs.empty() || !env_threshold[g.env].first) {
      g.verdict = match == nullptr ? "no baseline" : "–";
      continue;
    }
    std::vector<double> a, b;
    for (const auto& m : g.metrics) a.push_back(m.steps_to_threshold.value_or(kInf));
    for (const auto& m : match->metrics) b.push_back(m.steps_to_threshold.value_or(kInf));
    g.ratio = sweep::BootstrapRatio(a, b, sweep::Fnv1a64(g.env + "/" + g.id + "/ratio"));
    g.has_ratio = true;
    if (std::isinf(match->steps.value)) {
      g.verdict = "baseline not reached";
    } else if (std::isinf(g.steps.value)) {
      g.verdict = "not reached";
    } else if (g.runs.size() < kMinSeedsForVerdict || match->runs.size() < kMinSeedsForVerdict) {
      // A percentile bootstrap over one or two seeds says nothing about the spread.
      g.verdict = "too few seeds (" + std::to_string(g.runs.size()) + " and " +
                  std::to_string(match->runs.size()) + "; a verdict needs " +
                  std::to_string(kMinSeedsForVerdict) + " each)";
    } else if (g.ratio.high < 1.0) {
      g.verdict = "faster";
    } else if (g.ratio.low > 1.0) {
      g.verdict = "slower";
    } else {
      g.verdict = "no clear difference";
    }
  }

  // Ordered per env: by setting index, then label.
  std::map<std::string, std::vector<const Group*>> by_env;
  for (const auto& [key, g] : groups) by_env[g.env].push_back(&g);
  for (auto& [env, list] : by_env) {
    std::sort(list.begin(), list.end(), [](const Group* a, const Group* b) {
      return std::tie(a->setting_index, a->label) < std::tie(b->setting_index, b->label);
    });
  }

  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error("cannot create report folder '" + out + "': " + ec.message());

  // report.csv
  std::ostringstream csv;
  csv << "env,setting,setting_id,baseline,seeds,incomplete,reached,threshold,"
         "steps_to_threshold,steps_to_threshold_low,steps_to_threshold_high,"
         "ratio_to_baseline,ratio_low,ratio_high,verdict,auc,auc_low,auc_high,"
         "final_return,final_return_low,final_return_high,contacts_early,contacts_early_low,"
         "contacts_early_high,contacts_late,contacts_late_low,contacts_late_high\n";
  for (const auto& [env, list] : by_env) {
    const auto& th = env_threshold[env].first;
    for (const Group* g : list) {
      auto e3 = [&](const Estimate& e, bool show) {
        if (!show) return std::string(",,");
        return CsvNum(e.value) + "," + CsvNum(e.low) + "," + CsvNum(e.high);
      };
      csv << CsvText(env) << ',' << CsvText(g->label) << ',' << g->id << ','
          << (g->baseline ? 1 : 0) << ',' << g->runs.size() << ',' << g->incomplete << ','
          << g->reached << ',' << (th ? CsvNum(*th) : "") << ',' << e3(g->steps, th.has_value())
          << ',' << e3(g->ratio, g->has_ratio) << ',' << CsvText(g->verdict) << ','
          << e3(g->auc, true) << ',' << e3(g->final_return, true) << ','
          << e3(g->early, !g->baseline) << ',' << e3(g->late, !g->baseline) << '\n';
    }
  }
  WriteFileAtomic(fs::path(out) / "report.csv", csv.str());

  // Curves and figures.
  std::vector<std::string> figure_problems;
  std::map<std::string, std::string> figures;
  for (const auto& [env, list] : by_env) {
    const std::string base = FileName(env);
    std::ostringstream dat;
    std::vector<const Group*> drawn;
    for (const Group* g : list) {
      const Curve c = MeanCurve(g->runs);
      if (c.step.empty()) continue;
      dat << "# " << g->label << " (" << g->runs.size() << " seeds): step mean low high\n";
      for (std::size_t k = 0; k < c.step.size(); ++k) {
        dat << FormatDouble(c.step[k]) << ' ' << FormatDouble(c.mean[k]) << ' '
            << FormatDouble(c.low[k]) << ' ' << FormatDouble(c.high[k]) << '\n';
      }
      dat << "\n\n";
      drawn.push_back(g);
    }
    if (drawn.empty()) continue;
    WriteFileAtomic(fs::path(out) / (base + ".dat"), dat.str());
    // Panels: settings that differ only in their fastest-varying key share one, with the
    // baseline drawn in every panel.
    std::vector<std::string> panels;
    for (const Group* g : drawn) {
      if (!g->baseline && std::find(panels.begin(), panels.end(), g->panel) == panels.end()) {
        panels.push_back(g->panel);
      }
    }
    if (panels.empty()) panels.push_back("");
    const int cols = std::min<int>(3, static_cast<int>(panels.size()));
    const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
    const auto& th = env_threshold[env].first;
    std::ostringstream gp;
    const std::string png_tmp = (fs::path(out) / ("." + base + ".png.tmp")).string();
    gp << "# Learning curves of " << env
       << ": mean evaluation return over seeds, band +-1 sd clipped to the seeds' range.\n"
       << "set terminal pngcairo size " << 560 * cols << "," << 420 * rows
       << " font 'Sans,10'\nset output " << Quoted(png_tmp) << "\n"
       << "set termoption noenhanced\n"  // labels as written: '_' is no subscript
       << "set datafile separator ' '\nset key bottom right font ',8'\n"
       << "set xlabel 'env steps'\nset format x '%.0s%c'\nset ylabel 'evaluation return (no "
          "boundary)'\n"
       << "set xrange [0:*]\nset grid\nset style fill transparent solid 0.15 noborder\n"
       << "set multiplot layout " << rows << "," << cols << " title "
       << Quoted(env + ": mean evaluation return over seeds; band +-1 sd, within their range")
       << "\n";
    const std::string dat_path = (fs::path(out) / (base + ".dat")).string();
    static const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
    // The baseline is drawn black against the boundary settings; a sweep of baselines only (a
    // study without boundaries) gives each setting its own colour.
    const bool only_baselines =
        std::all_of(drawn.begin(), drawn.end(), [](const Group* g) { return g->baseline; });
    for (const auto& panel : panels) {
      gp << "set title " << Quoted(panel.empty() ? env : panel) << "\n";
      std::vector<std::string> fills, lines;
      int color = 0;
      for (std::size_t k = 0; k < drawn.size(); ++k) {
        const Group* g = drawn[k];
        if (!g->baseline && g->panel != panel) continue;
        std::string name = g->label;
        if (!g->baseline && !panel.empty() && name.rfind(panel + " ", 0) == 0) {
          name = name.substr(panel.size() + 1);
        }
        const bool black = g->baseline && !only_baselines;
        const std::string rgb = black ? "#000000" : kColors[color++ % 10];
        fills.push_back("'" + dat_path + "' index " + std::to_string(k) +
                        " using 1:3:4 with filledcurves lc rgb '" + rgb + "' notitle");
        lines.push_back("'" + dat_path + "' index " + std::to_string(k) +
                        " using 1:2 with linespoints pt 7 ps 0.4 lw " + (black ? "2.5" : "1.5") +
                        " lc rgb '" + rgb + "' title " +
                        Quoted(name + " (" + std::to_string(g->runs.size()) + ")"));
      }
      gp << "plot ";
      bool first = true;
      for (const auto& item : fills) {
        gp << (first ? "" : ", \\\n     ") << item;
        first = false;
      }
      for (const auto& item : lines) {
        gp << (first ? "" : ", \\\n     ") << item;
        first = false;
      }
      if (th)
        gp << ", \\\n     " << FormatDouble(*th)
           << " with lines dt 2 lc rgb '#888888' title 'threshold " << FormatDouble(*th) << "'";
      gp << '\n';
    }
    gp << "unset multiplot\n";
    const fs::path script = fs::path(out) / (base + ".gp");
    WriteFileAtomic(script, gp.str());
    const int rc = RunGnuplot(script);
    if (rc == 0 && fs::exists(png_tmp)) {
      fs::rename(png_tmp, fs::path(out) / (base + ".png"));
      figures[env] = base + ".png";
    } else {
      fs::remove(png_tmp, ec);
      figure_problems.push_back(
          env + ": " +
          (rc < 0 ? std::string("gnuplot was not found (install gnuplot-nox)")
                  : "gnuplot failed with status " + std::to_string(rc) + " on " + script.string()));
    }
  }

  // report.md
  std::ostringstream md;
  int complete = 0, incomplete = 0;
  for (const auto& r : runs) (r->complete ? complete : incomplete)++;
  md << "# Sweep report\n\n"
     << "Folders: ";
  for (std::size_t k = 0; k < dirs.size(); ++k) md << (k ? ", " : "") << "`" << dirs[k] << "`";
  md << ". Runs: " << complete << " complete, " << incomplete << " not complete (left out of "
     << "the statistics)";
  if (duplicates > 0) md << ", " << duplicates << " found twice (counted once)";
  md << ".\n\n"
     << "Each cell is the median over seeds with a 95% percentile bootstrap interval ("
     << sweep::kBootstrapResamples
     << " resamples of the seeds, fixed seed). Steps to threshold: the first evaluation "
        "(deterministic, without boundary) whose mean return reaches the threshold; a run that "
        "never does counts as infinitely slow, so a median or bound that falls on such runs "
        "reads \"not reached\". Ratio: median steps to threshold of the setting over that of "
        "the no-boundary baseline (seeds resampled independently); verdict \"faster\" when the "
        "whole interval is below 1, \"slower\" when above 1. AUC: area under the evaluation "
        "curve divided by its step span (a mean return over training). Contacts: mean per "
        "episode over the episodes that end in the first and in the last 10% of the training "
        "steps. Definitions: docs/sweeps.md.\n";
  for (const auto& [env, list] : by_env) {
    const auto& [th, source] = env_threshold[env];
    md << "\n## " << env << "\n\nThreshold: " << (th ? FormatDouble(*th) : "none") << " (" << source
       << ").\n\n"
       << "| setting | seeds | reached | steps to threshold | ratio to no boundary | verdict | "
          "AUC | final eval return | contacts/episode, first 10% | contacts/episode, last 10% "
          "|\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Group* g : list) {
      md << "| " << g->label << " | " << g->runs.size()
         << (g->incomplete ? " (+" + std::to_string(g->incomplete) + " not complete)" : "") << " | "
         << g->reached << "/" << g->runs.size() << " | "
         << WithInterval(g->steps, 0, th.has_value() && !g->runs.empty()) << " | "
         << (g->baseline ? "baseline" : WithInterval(g->ratio, 2, g->has_ratio)) << " | "
         << (g->baseline ? "" : g->verdict) << " | " << WithInterval(g->auc, 1, !g->runs.empty())
         << " | " << WithInterval(g->final_return, 1, !g->runs.empty()) << " | "
         << WithInterval(g->early, 2, !g->baseline && !g->runs.empty()) << " | "
         << WithInterval(g->late, 2, !g->baseline && !g->runs.empty()) << " |\n";
    }
    if (figures.count(env)) {
      md << "\n![" << env << " learning curves](" << figures[env] << ")\n";
    }
  }
  if (!figure_problems.empty()) {
    md << "\nFigures not drawn:\n";
    for (const auto& p : figure_problems) md << "- " << p << '\n';
  }
  WriteFileAtomic(fs::path(out) / "report.md", md.str());

  std::cout << "report " << out << ": " << groups.size() << " settings in " << by_env.size()
            << " env" << (by_env.size() == 1 ? "" : "s") << ", " << complete << " complete runs, "
            << incomplete << " not complete; report.md, report.csv";
  for (const auto& [env, f] : figures) std::cout << ", " << f;
  std::cout << '\n';
  for (const auto& p : figure_problems)
    std::cerr << "spotter report: figure not drawn: " << p << '\n';
  return figure_problems.empty() ? 0 : 1;
}

}  // namespace spotter::cli
