// cartpole_bench: env steps per second of the cartpole plugin (ODE) and of Gymnasium's bare
// CartPole-v1 equations written in C++, in the same process, with random actions.
//
//     cartpole_bench [--steps N] [--repeats R] [--set KEY=VALUE]...
//
// Each run takes N steps with uniformly random actions from a spotter::Rng, resetting when an
// episode is terminated or truncated, and is repeated R times; the median rate of each and their
// ratio are printed as plain lines. --set passes a parameter to the plugin (e.g. substeps=1).
// No timing is asserted.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "spotter/error.h"
#include "spotter/params.h"
#include "spotter/registry.h"
#include "spotter/rng.h"

namespace {

constexpr std::uint64_t kSeed = 2024;

/// Gymnasium's CartPole-v1 with its explicit Euler, reset and termination rules.
class BareCartPole {
 public:
  void Reset(spotter::Rng& rng) {
    for (double& v : s_) v = rng.Uniform(-0.05, 0.05);
    steps_ = 0;
  }
  /// One step; returns true when the episode ended (terminated or truncated).
  bool Step(int action) {
    const double force = action == 1 ? 10.0 : -10.0;
    const double x = s_[0], x_dot = s_[1], theta = s_[2], theta_dot = s_[3];
    const double sin_th = std::sin(theta), cos_th = std::cos(theta);
    const double temp = (force + 0.05 * theta_dot * theta_dot * sin_th) / 1.1;
    const double theta_acc =
        (9.8 * sin_th - cos_th * temp) / (0.5 * (4.0 / 3.0 - 0.1 * cos_th * cos_th / 1.1));
    const double x_acc = temp - 0.05 * theta_acc * cos_th / 1.1;
    s_[0] = x + 0.02 * x_dot;
    s_[1] = x_dot + 0.02 * x_acc;
    s_[2] = theta + 0.02 * theta_dot;
    s_[3] = theta_dot + 0.02 * theta_acc;
    ++steps_;
    const bool terminated = std::abs(s_[0]) > 2.4 || std::abs(s_[2]) > 12 * 2 * M_PI / 360;
    return terminated || steps_ >= 500;
  }
  double position() const { return s_[0]; }

 private:
  double s_[4] = {0, 0, 0, 0};
  int steps_ = 0;
};

/// What one timed run produced: its rate, and a checksum that keeps the work observable.
struct Run {
  double steps_per_second;
  long episodes;
  double checksum;
};

template <class F>
double Seconds(F&& body) {
  const auto start = std::chrono::steady_clock::now();
  body();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Run RunPlugin(spotter::Env& env, long steps) {
  spotter::Rng rng(kSeed);
  Eigen::VectorXd observation, action(1);
  spotter::StepResult result;
  long episodes = 0;
  double checksum = 0;
  const double seconds = Seconds([&] {
    env.Reset(kSeed, observation);
    for (long i = 0; i < steps; ++i) {
      action[0] = static_cast<double>(rng.UniformInt(2));
      env.Step(action, result);
      if (result.terminated || result.truncated) {
        checksum += result.observation[0];
        env.Reset(std::nullopt, observation);
        ++episodes;
      }
    }
  });
  return {static_cast<double>(steps) / seconds, episodes, checksum};
}

Run RunBare(long steps) {
  spotter::Rng rng(kSeed), reset_rng(kSeed);
  BareCartPole env;
  long episodes = 0;
  double checksum = 0;
  const double seconds = Seconds([&] {
    env.Reset(reset_rng);
    for (long i = 0; i < steps; ++i) {
      if (env.Step(static_cast<int>(rng.UniformInt(2)))) {
        checksum += env.position();
        env.Reset(reset_rng);
        ++episodes;
      }
    }
  });
  return {static_cast<double>(steps) / seconds, episodes, checksum};
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

void Usage() {
  std::fprintf(stderr, "usage: cartpole_bench [--steps N] [--repeats R] [--set KEY=VALUE]...\n");
}

long PositiveNumber(const char* flag, const char* text) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value <= 0) {
    throw spotter::ParamError(std::string("cartpole_bench: ") + flag + " '" + text +
                              "' is not a positive integer");
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    // Arguments.
    long steps = 1000000;
    long repeats = 5;
    spotter::Settings settings;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if ((arg == "--steps" || arg == "--repeats" || arg == "--set") && i + 1 < argc) {
        const char* value = argv[++i];
        if (arg == "--steps") steps = PositiveNumber("--steps", value);
        if (arg == "--repeats") repeats = PositiveNumber("--repeats", value);
        if (arg == "--set") settings.push_back(spotter::SplitSetting("cartpole_bench", value));
      } else {
        Usage();
        return 2;
      }
    }

    // The plugin, through the registry as the host finds it.
    spotter::Registry registry;
    registry.AddDefaultLocations();
    const auto& entry = registry.Find(spotter::PluginKind::kEnv, "cartpole");
    const spotter::ParamValues values = registry.Resolve(entry, settings);
    auto env = spotter::Registry::CreateFrom<spotter::PluginKind::kEnv>(entry, values);
    std::printf("cartpole_bench: %ld steps x %ld repetitions, random actions\n", steps, repeats);
    std::printf("plugin: %s (substeps=%lld)\n", entry.file.string().c_str(),
                static_cast<long long>(values.GetInt("substeps")));

    // Alternating repetitions, so that both see the same machine conditions.
    std::vector<double> ode_rates, bare_rates;
    double checksum = 0;
    long ode_episodes = 0, bare_episodes = 0;
    for (long r = 0; r < repeats; ++r) {
      const Run ode = RunPlugin(*env, steps);
      const Run bare = RunBare(steps);
      ode_rates.push_back(ode.steps_per_second);
      bare_rates.push_back(bare.steps_per_second);
      ode_episodes = ode.episodes;
      bare_episodes = bare.episodes;
      checksum += ode.checksum + bare.checksum;
    }

    // The medians and their ratio.
    const double ode = Median(ode_rates), bare = Median(bare_rates);
    std::printf("ode:  median %.4g env steps/s (%ld episodes per run)\n", ode, ode_episodes);
    std::printf("bare: median %.4g env steps/s (%ld episodes per run)\n", bare, bare_episodes);
    std::printf("ratio ode/bare: %.4g\n", ode / bare);
    std::printf("checksum: %.6g\n", checksum);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
