#include "sweep.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace spotter::sweep {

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
