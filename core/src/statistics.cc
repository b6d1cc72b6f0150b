// The statistics of an experiment (see statistics.h and docs/sweeps.md).
#include "spotter/statistics.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace spotter {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

double Auc(const std::vector<EvalRow>& eval) {
  if (eval.size() == 1) return eval[0].mean_return;
  double area = 0;
  for (std::size_t i = 1; i < eval.size(); ++i) {
    area += 0.5 * (eval[i].mean_return + eval[i - 1].mean_return) *
            static_cast<double>(eval[i].step - eval[i - 1].step);
  }
  const double span = static_cast<double>(eval.back().step - eval.front().step);
  return span > 0 ? area / span : eval.back().mean_return;
}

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

/// The 2.5% and 97.5% points of `stats`; undefined (NaN) entries sort below every number, so a
/// bound that falls on one is undefined, and their share is Estimate::undefined.
Estimate Percentiles(double value, std::vector<double> stats) {
  const auto numbers =
      std::partition(stats.begin(), stats.end(), [](double x) { return std::isnan(x); });
  std::sort(numbers, stats.end());
  const std::size_t b = stats.size();
  const std::size_t lo = static_cast<std::size_t>(std::floor(0.025 * static_cast<double>(b)));
  std::size_t hi = static_cast<std::size_t>(std::ceil(0.975 * static_cast<double>(b)));
  hi = hi == 0 ? 0 : hi - 1;
  const double undefined = static_cast<double>(numbers - stats.begin()) / static_cast<double>(b);
  return Estimate{value, stats[std::min(lo, b - 1)], stats[std::min(hi, b - 1)], undefined};
}

/// Mean contacts per episode over the episodes that end in the first and the last 10% of the
/// steps; the first (last) episode's when none ends in a window.
void Contacts(const std::vector<EpisodeRow>& episodes, double total_steps, RunMetrics& m) {
  double early = 0, late = 0;
  int n_early = 0, n_late = 0;
  for (const auto& e : episodes) {
    const double step = static_cast<double>(e.step);
    const double contacts = static_cast<double>(e.totals.contacts);
    if (step <= 0.1 * total_steps) {
      early += contacts;
      ++n_early;
    }
    if (step > 0.9 * total_steps) {
      late += contacts;
      ++n_late;
    }
  }
  m.contacts_early =
      n_early > 0 ? early / n_early : static_cast<double>(episodes.front().totals.contacts);
  m.contacts_late =
      n_late > 0 ? late / n_late : static_cast<double>(episodes.back().totals.contacts);
}

/// Terminated training episodes, over the run and up to the steps to threshold.
void Falls(const std::vector<EpisodeRow>& episodes, RunMetrics& m) {
  int total = 0, before = 0;
  for (const auto& e : episodes) {
    if (!e.totals.terminated) continue;
    ++total;
    if (m.steps_to_threshold && static_cast<double>(e.step) <= *m.steps_to_threshold) ++before;
  }
  m.falls = static_cast<double>(total);
  m.falls_to_threshold =
      m.steps_to_threshold ? static_cast<double>(before) : std::numeric_limits<double>::infinity();
}

}  // namespace

RunMetrics ComputeRunMetrics(const std::vector<EvalRow>& eval,
                             const std::vector<EpisodeRow>& episodes, double total_steps,
                             double threshold) {
  RunMetrics m;
  m.auc = m.final_return = m.contacts_early = m.contacts_late = kNaN;
  for (const auto& e : eval) {
    // inf and nan are no returns: they never reach a threshold.
    if (std::isfinite(e.mean_return) && e.mean_return >= threshold) {
      m.steps_to_threshold = static_cast<double>(e.step);
      break;
    }
  }
  if (!eval.empty()) {
    m.final_return = eval.back().mean_return;
    m.auc = Auc(eval);
  }
  if (!episodes.empty()) Contacts(episodes, total_steps, m);
  Falls(episodes, m);
  return m;
}

double Median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

Estimate BootstrapMedian(const std::vector<double>& values, std::uint64_t seed, int resamples) {
  const std::vector<double> v = Finite(values);
  if (v.empty()) return Estimate{kNaN, kNaN, kNaN};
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
  // A baseline that never got there has no number of steps to divide by.
  if (std::isinf(b)) return kNaN;
  if (std::isinf(a)) return std::numeric_limits<double>::infinity();
  return a / b;
}

namespace {

/// The resampled ratios of BootstrapRatio; empty when a or b has no usable value.
std::vector<double> RatioResamples(const std::vector<double>& va, const std::vector<double>& vb,
                                   std::uint64_t seed, int resamples) {
  std::mt19937_64 rng(seed);
  std::vector<double> stats, sa, sb;
  if (va.empty() || vb.empty()) return stats;
  stats.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    Resample(va, rng, sa);
    Resample(vb, rng, sb);
    stats.push_back(Ratio(Median(sa), Median(sb)));
  }
  return stats;
}

}  // namespace

Estimate BootstrapRatio(const std::vector<double>& a, const std::vector<double>& b,
                        std::uint64_t seed, int resamples) {
  const std::vector<double> va = Finite(a), vb = Finite(b);
  if (va.empty() || vb.empty()) return Estimate{kNaN, kNaN, kNaN};
  return Percentiles(Ratio(Median(va), Median(vb)), RatioResamples(va, vb, seed, resamples));
}

RatioTest BootstrapRatioTest(const std::vector<double>& a, const std::vector<double>& b,
                             std::uint64_t seed, int resamples) {
  RatioTest t;
  const std::vector<double> va = Finite(a), vb = Finite(b);
  if (va.empty() || vb.empty()) {
    t.ratio = Estimate{kNaN, kNaN, kNaN};
    return t;
  }
  std::vector<double> stats = RatioResamples(va, vb, seed, resamples);
  double not_below = 0, not_above = 0;
  for (double r : stats) {
    // An undefined ratio (NaN) is evidence of neither: it counts against both.
    not_below += !(r < 1) ? 1 : 0;
    not_above += !(r > 1) ? 1 : 0;
  }
  const double n = static_cast<double>(stats.size());
  t.faster = not_below / n;
  t.slower = not_above / n;
  t.p = std::min(1.0, 2 * std::min(t.faster, t.slower));
  t.ratio = Percentiles(Ratio(Median(va), Median(vb)), std::move(stats));
  return t;
}

std::vector<double> HolmAdjust(const std::vector<double>& p) {
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return p[x] < p[y]; });
  std::vector<double> adjusted(p.size());
  double running = 0;
  const std::size_t m = p.size();
  for (std::size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    adjusted[order[k]] = running;
  }
  return adjusted;
}

std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t h) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= kFnv1a64Prime;
  }
  return h;
}

std::uint64_t Fnv1a64Words(std::string_view bytes, std::uint64_t h) {
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, bytes.data() + i, 8);
    h = (h ^ word) * kFnv1a64Prime;
  }
  return Fnv1a64(bytes.substr(i), h);
}

std::string Hex64(std::uint64_t value) {
  static const char* kHex = "0123456789abcdef";
  std::string s(16, '0');
  for (int k = 0; k < 16; ++k) s[15 - k] = kHex[(value >> (4 * k)) & 0xf];
  return s;
}

}  // namespace spotter
