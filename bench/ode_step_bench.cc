// ode_step_bench: the floor ODE sets under any env it steps. One body on one hinge (a rod like the
// pendulum's: 1 kg, 1 m, gravity 10, h = 0.05), stepped with a constant torque, in one process,
// interleaved repetitions:
//   step        dWorldStep, the world's defaults (what the pendulum plugin does)
//   step-tuned  dWorldStep with one island thread, a step-memory reservation policy and shared
//               working memory: every knob ODE offers for the step's overhead
//   quickstep   dWorldQuickStep (the iterative solver, 20 iterations by default)
//   closed-form Gymnasium's two-line pendulum update, for scale
// It prints the median microseconds per step of each and its ratio to step. No timing is asserted.
//
//     ode_step_bench [--steps N] [--repeats R]
#include <ode/ode.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

enum class Mode { kStep, kStepTuned, kQuickStep, kClosedForm };

/// Microseconds per step of `steps` steps in `mode`; `checksum` gets the sum of the angles, so
/// that no step can be optimized away (the three ODE modes should print nearly the same one).
double Run(Mode mode, long steps, double& checksum) {
  dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -10);
  dWorldSetCFM(world, 0);
  if (mode == Mode::kStepTuned) {
    dWorldSetStepIslandsProcessingMaxThreadCount(world, 1);
    dWorldStepReserveInfo reserve{};
    reserve.struct_size = sizeof(reserve);
    reserve.reserve_factor = 1.2f;
    reserve.reserve_minimum = 65536;
    dWorldSetStepMemoryReservationPolicy(world, &reserve);
    dWorldUseSharedWorkingMemory(world, nullptr);
  }
  dBodyID rod = dBodyCreate(world);
  dMass mass;
  dMassSetZero(&mass);
  dMassSetCapsuleTotal(&mass, 1.0, 3, 0.05, 1.0);
  dBodySetMass(rod, &mass);
  dBodySetPosition(rod, 0, 0, 0.5);
  dJointID hinge = dJointCreateHinge(world, nullptr);
  dJointAttach(hinge, rod, nullptr);
  dJointSetHingeAnchor(hinge, 0, 0, 0);
  dJointSetHingeAxis(hinge, 0, 1, 0);

  double theta = 0.1, theta_dot = 0, sum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long t = 0; t < steps; ++t) {
    if (mode == Mode::kClosedForm) {
      theta_dot = std::clamp(theta_dot + (15.0 * std::sin(theta) + 3.0 * 0.1) * 0.05, -8.0, 8.0);
      theta += theta_dot * 0.05;
      sum += theta;
      continue;
    }
    dBodyAddTorque(rod, 0, 0.1, 0);
    if (mode == Mode::kQuickStep) {
      dWorldQuickStep(world, 0.05);
    } else {
      dWorldStep(world, 0.05);
    }
    sum += dJointGetHingeAngle(hinge);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  dWorldDestroy(world);
  checksum = sum;
  return seconds / static_cast<double>(steps) * 1e6;
}

long ParsePositive(const char* flag, const char* text) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value <= 0) {
    std::fprintf(stderr, "ode_step_bench: %s must be a positive integer, got '%s'\n", flag, text);
    std::exit(2);
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  long steps = 300000, repeats = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--steps" || arg == "--repeats") && i + 1 < argc) {
      (arg == "--steps" ? steps : repeats) = ParsePositive(arg.c_str(), argv[++i]);
    } else {
      std::fprintf(stderr, "usage: ode_step_bench [--steps N] [--repeats R]\n");
      return arg == "--help" || arg == "-h" ? 0 : 2;
    }
  }
  if (dInitODE2(0) == 0) {
    std::fprintf(stderr, "ode_step_bench: dInitODE2 failed\n");
    return 1;
  }
  const Mode modes[] = {Mode::kStep, Mode::kStepTuned, Mode::kQuickStep, Mode::kClosedForm};
  const char* names[] = {"step", "step-tuned", "quickstep", "closed-form"};
  std::vector<std::vector<double>> times(4);
  double checksums[4] = {0, 0, 0, 0};
  for (long r = 0; r < repeats; ++r) {
    for (int m = 0; m < 4; ++m) times[m].push_back(Run(modes[m], steps, checksums[m]));
  }
  std::printf(
      "ode_step_bench: one body on one hinge, h = 0.05, %ld steps x %ld repetitions "
      "(medians)\n",
      steps, repeats);
  double base = 0;
  for (int m = 0; m < 4; ++m) {
    std::vector<double>& v = times[m];
    std::sort(v.begin(), v.end());
    const double median = v[v.size() / 2];
    if (m == 0) base = median;
    std::printf("%-12s %8.3f us/step  ratio to step %5.2f  (checksum %.6g)\n", names[m], median,
                median / base, checksums[m]);
  }
  return 0;
}
