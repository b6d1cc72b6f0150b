// env_bench: env steps per second of each env plugin, physics alone (no agent, no guard).
//
//     env_bench [--steps N] [--repeats R] [--env NAME]... [--set KEY=VALUE]...
//
// For each env named with --env (default: every env plugin the registry discovers, so new envs
// are picked up as they are built), two runs of N steps, repeated R times, interleaved:
//   constant  the `constant` agent plugin's default action (the middle of the action space:
//             zero torque for the MuJoCo ports), acted once and held
//   random    uniformly random actions from a spotter::Rng (as the `random` agent draws them)
// Episodes are reset (Gymnasium's reset(seed=None)) when terminated or truncated. One line per
// env: the median env steps/s of each run by wall clock and by this thread's CPU time (the CPU
// figure is the per-core rate even when other jobs share the machine), and the mean episode
// length. --set passes a parameter to every env named. The load average is printed before and
// after, so a busy machine shows. No timing is asserted.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "spotter/error.h"
#include "spotter/params.h"
#include "spotter/registry.h"
#include "spotter/rng.h"

namespace {

constexpr std::uint64_t kSeed = 2024;

struct Run {
  double wall_rate = 0;  ///< env steps per wall second
  double cpu_rate = 0;   ///< env steps per CPU second of this thread
  long episodes = 0;     ///< episodes that ended inside the run
  long ended_steps = 0;  ///< steps of those episodes
  double checksum = 0;   ///< keeps the work observable
};

double ThreadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// `steps` steps of `env`; `random` draws each action from `rng`, otherwise `fixed` is held.
Run Steps(spotter::Env& env, const Eigen::VectorXd& fixed, bool random, long steps) {
  spotter::Rng rng(kSeed);
  Eigen::VectorXd observation, action = fixed;
  spotter::StepResult result;
  Run run;
  long length = 0;
  env.Reset(kSeed, observation);
  const double cpu_start = ThreadSeconds();
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < steps; ++i) {
    if (random) spotter::SampleInto(env.action_space(), rng, action);
    env.Step(action, result);
    ++length;
    if (result.terminated || result.truncated) {
      run.checksum += result.observation[0];
      run.ended_steps += length;
      length = 0;
      env.Reset(std::nullopt, observation);
      ++run.episodes;
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = ThreadSeconds() - cpu_start;
  run.wall_rate = static_cast<double>(steps) / wall;
  run.cpu_rate = static_cast<double>(steps) / cpu;
  return run;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return in ? one + " " + five + " " + fifteen : "unknown";
}

long PositiveNumber(const char* flag, const char* text) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value <= 0) {
    throw spotter::ParamError(std::string("env_bench: ") + flag + " '" + text +
                              "' is not a positive integer");
  }
  return value;
}

void Usage() {
  std::fprintf(stderr,
               "usage: env_bench [--steps N] [--repeats R] [--env NAME]... [--set KEY=VALUE]...\n");
}

/// Mean length of the episodes that ended in a run (its steps if none did).
double MeanLength(const Run& run, long steps) {
  return run.episodes > 0 ? static_cast<double>(run.ended_steps) / static_cast<double>(run.episodes)
                          : static_cast<double>(steps);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    long steps = 100000;
    long repeats = 3;
    std::vector<std::string> names;
    spotter::Settings settings;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if ((arg == "--steps" || arg == "--repeats" || arg == "--env" || arg == "--set") &&
          i + 1 < argc) {
        const char* value = argv[++i];
        if (arg == "--steps") steps = PositiveNumber("--steps", value);
        if (arg == "--repeats") repeats = PositiveNumber("--repeats", value);
        if (arg == "--env") names.emplace_back(value);
        if (arg == "--set") settings.push_back(spotter::SplitSetting("env_bench", value));
      } else {
        Usage();
        return 2;
      }
    }

    spotter::Registry registry;
    registry.AddDefaultLocations();
    for (const auto& p : registry.problems()) std::fprintf(stderr, "%s\n", p.message.c_str());
    if (names.empty()) {
      for (const auto* entry : registry.List(spotter::PluginKind::kEnv)) {
        names.push_back(entry->name);
      }
    }
    std::printf(
        "env_bench: %ld steps x %ld repetitions per env and action (medians); load "
        "average %s\n",
        steps, repeats, LoadAverage().c_str());

    for (const auto& name : names) {
      const auto& entry = registry.Find(spotter::PluginKind::kEnv, name);
      auto env = spotter::Registry::CreateFrom<spotter::PluginKind::kEnv>(
          entry, registry.Resolve(entry, settings));

      // The constant action, from the agent plugin as `spotter rollout --agent constant` acts.
      auto constant = registry.Create<spotter::PluginKind::kAgent>("constant");
      constant->Initialize({env->observation_space(), env->action_space(), kSeed});
      Eigen::VectorXd first;
      env->Reset(kSeed, first);
      Eigen::MatrixXd obs = first, actions;
      constant->Act(obs, true, actions);
      const Eigen::VectorXd fixed = actions.col(0);

      std::vector<double> constant_wall, constant_cpu, random_wall, random_cpu;
      Run constant_run, random_run;
      double checksum = 0;
      for (long r = 0; r < repeats; ++r) {
        const Run c = Steps(*env, fixed, false, steps);
        const Run u = Steps(*env, fixed, true, steps);
        constant_wall.push_back(c.wall_rate);
        constant_cpu.push_back(c.cpu_rate);
        random_wall.push_back(u.wall_rate);
        random_cpu.push_back(u.cpu_rate);
        constant_run = c;
        random_run = u;
        checksum += c.checksum + u.checksum;
      }
      std::printf(
          "%-26s constant %9.4g steps/s (cpu %9.4g), mean episode length %7.1f | random %9.4g "
          "steps/s (cpu %9.4g), mean episode length %7.1f | checksum %.4g\n",
          name.c_str(), Median(constant_wall), Median(constant_cpu),
          MeanLength(constant_run, steps), Median(random_wall), Median(random_cpu),
          MeanLength(random_run, steps), checksum);
      std::fflush(stdout);
    }
    std::printf("load average after: %s\n", LoadAverage().c_str());
    return 0;
  } catch (const spotter::ParamError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const spotter::PluginError& e) {
    std::fprintf(stderr, "env_bench: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "env_bench: %s\n", e.what());
    return 1;
  }
}
