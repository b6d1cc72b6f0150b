// guard_bench: what the guard costs. CartPole env steps per second with random actions, in one
// process, interleaved repetitions:
//   bare     env.Step() directly
//   passthru a Guard without boundary (what every unguarded training step goes through)
//   ring     a Guard with ring-angle (10.8 deg, the paper's best) and push
//   ring-6   the same at 6 deg, where contacts are frequent
// It prints the median steps/s of each, the contact rate, and each guard's cost as a ratio to
// bare. No timing is asserted.
//
//     guard_bench [--steps N] [--repeats R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "spotter/guard_factory.h"
#include "spotter/registry.h"
#include "spotter/rng.h"

namespace {

struct Timed {
  double steps_per_second = 0;
  double contact_fraction = 0;
};

/// `steps` random steps on `env`, through `guard` when given; resets at episode ends.
Timed Run(spotter::Env& env, spotter::Guard* guard, long steps) {
  spotter::Rng rng(7);
  Eigen::VectorXd obs, action(1);
  spotter::StepResult result;
  env.Reset(7, obs);
  long contacts = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long t = 0; t < steps; ++t) {
    action[0] = static_cast<double>(rng.UniformInt(2));
    if (guard != nullptr) {
      guard->Step(action, result);
      contacts += guard->record().contact ? 1 : 0;
    } else {
      env.Step(action, result);
    }
    if (result.terminated || result.truncated) env.Reset(std::nullopt, obs);
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {steps / secs, static_cast<double>(contacts) / steps};
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  long steps = 1000000;
  int repeats = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--steps") == 0)
      steps = std::atol(argv[i + 1]);
    else if (std::strcmp(argv[i], "--repeats") == 0)
      repeats = std::atoi(argv[i + 1]);
  }
  try {
    spotter::Registry registry;
    registry.AddDefaultLocations();
    const std::string env_who = "env 'cartpole'";
    auto bare_env = registry.Create<spotter::PluginKind::kEnv>("cartpole");
    auto pass_env = registry.Create<spotter::PluginKind::kEnv>("cartpole");
    auto ring_env = registry.Create<spotter::PluginKind::kEnv>("cartpole");
    auto tight_env = registry.Create<spotter::PluginKind::kEnv>("cartpole");
    spotter::GuardFactory none(registry, std::nullopt, {}, {});
    spotter::GuardFactory ring(registry, spotter::PluginChoice{"ring-angle", {{"limit", "10.8"}}},
                               {}, {});
    spotter::GuardFactory tight(registry, spotter::PluginChoice{"ring-angle", {{"limit", "6"}}}, {},
                                {});
    spotter::Guard& pass_guard = none.Make(*pass_env, env_who);
    spotter::Guard& ring_guard = ring.Make(*ring_env, env_who);
    spotter::Guard& tight_guard = tight.Make(*tight_env, env_who);

    std::vector<double> bare, pass, ring_rate, tight_rate;
    double ring_contacts = 0, tight_contacts = 0;
    for (int r = 0; r < repeats; ++r) {  // interleaved, so drifts of the machine hit all alike
      bare.push_back(Run(*bare_env, nullptr, steps).steps_per_second);
      pass.push_back(Run(*pass_env, &pass_guard, steps).steps_per_second);
      const Timed t1 = Run(*ring_env, &ring_guard, steps);
      ring_rate.push_back(t1.steps_per_second);
      ring_contacts = t1.contact_fraction;
      const Timed t2 = Run(*tight_env, &tight_guard, steps);
      tight_rate.push_back(t2.steps_per_second);
      tight_contacts = t2.contact_fraction;
    }
    const double b = Median(bare);
    std::printf("guard_bench: cartpole, %ld random steps x %d repetitions (medians)\n", steps,
                repeats);
    std::printf("bare      %.4g env steps/s\n", b);
    std::printf("passthru  %.4g env steps/s  cost %+.1f%%\n", Median(pass),
                100.0 * (b / Median(pass) - 1.0));
    std::printf("ring 10.8 %.4g env steps/s  cost %+.1f%%  contacts on %.1f%% of steps\n",
                Median(ring_rate), 100.0 * (b / Median(ring_rate) - 1.0), 100.0 * ring_contacts);
    std::printf("ring 6    %.4g env steps/s  cost %+.1f%%  contacts on %.1f%% of steps\n",
                Median(tight_rate), 100.0 * (b / Median(tight_rate) - 1.0), 100.0 * tight_contacts);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "guard_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
